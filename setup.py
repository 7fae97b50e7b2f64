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
SOURCES = [f"build/xyzw-generated/_ext_part{k}.c" for k in range(PARTS)] + ["build/xyzw-generated/_ext_main.c"]

# each + - * / and sqrt rounded as Python and NumPy round it: no contraction into FMA, no fast-math; without
# errno and trapping, sqrt is an instruction and both sides of a select may be computed, so the loops vectorise
# -g0: no debugging sections, which would make the library five times the size of its code
UNIX_FLAGS = ["-O3", "-g0", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math", "-std=c99", "-Wno-unused-function"]
MSVC_FLAGS = ["/O2", "/fp:precise"]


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

        def compile_parallel(sources: list[str], *args: Any, **kwargs: Any) -> list[str]:
            # the generated parts of the one extension compile side by side
            with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
                return [obj for objs in pool.map(lambda s: compile_one([s], *args, **kwargs), sources) for obj in objs]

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
