"""The build of xyzw's one compiled extension, ``xyzw._ext``: C generated from the kernels when the package
is built (``tools/generate_extension.py``), then compiled here, once. Where no C compiler is at hand the
extension is left out and the same kernels run on NumPy and Python floats."""

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
GENERATED = HERE / "build" / "xyzw-generated"
PARTS = 4  # tools/generate_extension.py PARTS
SCALAR_PARTS = [f"build/xyzw-generated/_ext_part{k}.c" for k in range(PARTS)]
SOURCES = [*SCALAR_PARTS, "build/xyzw-generated/_ext_vector.c", "build/xyzw-generated/_ext_main.c"]

# each + - * / and sqrt rounded as Python and NumPy round it: no contraction into FMA, no fast-math; without
# errno and trapping, sqrt is an instruction and both sides of a select may be computed, so the loops vectorise
# -g0: no debugging sections, which would make the library five times the size of its code
UNIX_FLAGS = ["-O3", "-g0", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math", "-std=c99", "-Wno-unused-function"]
MSVC_FLAGS = ["/O2", "/fp:precise"]
# the parts whose loops run scalar (tools/generate_extension.py vectorised): only the test of each block's
# outputs is vectorised there, by its `omp simd` (no OpenMP library: -fopenmp-simd reads the pragma alone)
UNIX_SCALAR_FLAGS = ["-fno-tree-vectorize", "-fopenmp-simd", "-DXYZW_OPENMP_SIMD"]


class BuildExt(build_ext):
    def run(self) -> None:
        # the generator imports the kernels from this tree, never an extension built before
        env = {**os.environ, "XYZW_PURE": "1", "PYTHONDONTWRITEBYTECODE": "1"}
        subprocess.run([sys.executable, str(HERE / "tools" / "generate_extension.py"), str(GENERATED)], check=True, env=env)
        super().run()

    def build_extensions(self) -> None:
        flags = MSVC_FLAGS if self.compiler.compiler_type == "msvc" else UNIX_FLAGS
        for ext in self.extensions:
            ext.extra_compile_args = flags
        compile_one = self.compiler.compile

        if self.compiler.compiler_type == "msvc":
            scalar = []  # MSVC's vectoriser is left as it is
        elif sys.platform.startswith("linux"):
            scalar = UNIX_SCALAR_FLAGS
        else:
            scalar = UNIX_SCALAR_FLAGS[:1]  # -fopenmp-simd only where the compiler is known to take it

        def compile_parallel(sources: list[str], *args: Any, **kwargs: Any) -> list[str]:
            # the generated parts of the one extension compile side by side
            def compile_part(source: str) -> list[str]:
                extra = kwargs.get("extra_postargs") or []
                if any(source.replace(os.sep, "/").endswith(p) for p in SCALAR_PARTS):
                    extra = [*extra, *scalar]
                return compile_one([source], *args, **{**kwargs, "extra_postargs": extra})

            with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
                return [obj for objs in pool.map(compile_part, sources) for obj in objs]

        self.compiler.compile = compile_parallel
        super().build_extensions()


def _numpy_include() -> list[str]:
    import numpy  # a build requirement (pyproject.toml): the extension reads one value's array through its C API

    return [numpy.get_include()]


setup(
    ext_modules=[
        Extension("xyzw._ext", sources=SOURCES, include_dirs=_numpy_include(), optional=os.environ.get("XYZW_REQUIRE_EXTENSION") != "1")
    ],
    cmdclass={"build_ext": BuildExt},
)
