"""The fused loops as native shared libraries, loaded later without numba.

numba compiles each loop once, as a C-callable function over raw pointers; its
machine code is linked by the system C compiler (``cc``, or ``$CC``) into a
shared library in the cache folder. Later processes load that library with
ctypes and call it directly. Importing numba and loading a loop from numba's
own cache would cost about 450 ms on the first call of every process (numba
registers its typing and lowering tables then); loading the library costs
about a millisecond.

Linux only. Where there is no C compiler, or anything in building or loading a
library fails, the loops run through numba and its cache as before (a
``.failed`` file beside the library records why, so that the build is not
retried in every process). ``XYZW_FUSED_NATIVE=0`` turns this layer off.

The library is specific to the CPU it was built on: its folder is named after
a hash of the CPU's feature flags (and numba's CPU settings), so a cache
folder shared between machines never hands one machine another's code.
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import importlib.util
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

SYMBOL = "xyzw_loop"

# The cfunc wrapper numba emits reports a Python exception by taking the GIL through numba's helper library,
# which a library loaded without numba lacks. The loops raise nothing (error_model="numpy", no allocation,
# no bounds checks), so these definitions only make the library loadable; they forward to CPython the way
# numba's own helpers do.
_HELPERS_C = r"""
typedef int xyzw_gil_state;
extern xyzw_gil_state PyGILState_Ensure(void);
extern void PyGILState_Release(xyzw_gil_state);
void numba_gil_ensure(xyzw_gil_state *state) { *state = PyGILState_Ensure(); }
void numba_gil_release(xyzw_gil_state *state) { PyGILState_Release(*state); }
void NRT_MemInfo_call_dtor(void *meminfo) { (void)meminfo; } /* the loops allocate nothing */
"""

_tag: list[str | None] = []
_failed: set[str] = set()


def enabled() -> bool:
    return sys.platform.startswith("linux") and os.environ.get("XYZW_FUSED_NATIVE", "1") != "0"


def _cpu_flags() -> list[str]:
    try:
        text = Path("/proc/cpuinfo").read_text(errors="replace")
    except OSError:
        return []
    return sorted({line.split(":", 1)[-1].strip() for line in text.splitlines() if line.startswith(("flags", "Features", "model name"))})


def tag() -> str | None:
    """The folder name for this machine's libraries: a hash of the CPU and of the compiler that made them."""
    if not _tag:
        spec = importlib.util.find_spec("numba")
        if spec is None or spec.origin is None:
            _tag.append(None)
        else:
            numba_stamp = (spec.origin, os.stat(spec.origin).st_mtime_ns)
            settings = tuple(os.environ.get(k, "") for k in ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NUMBA_OPT"))
            seed = repr((platform.machine(), _cpu_flags(), numba_stamp, settings, sys.version_info[:2]))
            _tag.append(hashlib.sha256(seed.encode()).hexdigest()[:16])
    return _tag[0]


def _folder(base: Path) -> Path | None:
    t = tag()
    return None if t is None else base / "native" / t


def _bind(path: Path, n_pointers: int) -> Any:
    lib = ctypes.CDLL(str(path))
    fn = getattr(lib, SYMBOL)
    fn.argtypes = [ctypes.c_void_p] * n_pointers + [ctypes.c_int64]
    fn.restype = ctypes.c_int32
    fn._xyzw_library = lib  # the handle lives as long as the function
    return fn


def load(base: Path, name: str, n_pointers: int) -> Any:
    """The library's function for ``name`` if it was built on this machine, else None (no numba import)."""
    folder = _folder(base)
    if folder is None:
        return None
    path = folder / f"{name}.so"
    if not path.exists():
        return None
    try:
        return _bind(path, n_pointers)
    except (OSError, AttributeError):
        return None


def failed_before(base: Path, name: str) -> bool:
    folder = _folder(base)
    return folder is None or name in _failed or (folder / f"{name}.failed").exists()


def _emit_object(cfunc: Any) -> bytes:
    """The cfunc's optimised code as a position-independent object file, its entry point renamed to ``SYMBOL``."""
    import llvmlite.binding as ll
    import numba

    module = ll.parse_assembly(str(cfunc._library._final_module))
    module.get_function(cfunc.native_name).name = SYMBOL
    config: Any = numba.config  # its settings are set at import, unknown to a type checker
    cpu = config.CPU_NAME or ll.get_host_cpu_name()
    features = config.CPU_FEATURES if config.CPU_FEATURES is not None else ll.get_host_cpu_features().flatten()
    target = ll.Target.from_triple(module.triple)
    machine = target.create_target_machine(cpu=cpu, features=features, opt=3, reloc="pic", codemodel="default")
    return bytes(machine.emit_object(module))


def build(base: Path, name: str, source: str, n_pointers: int) -> Any:
    """Compile ``source`` (a module defining the cfunc ``cloop``) into this machine's library for ``name``
    and return its function, or None when that fails (the reason is kept in ``name.failed``)."""
    folder = _folder(base)
    compiler = shutil.which(os.environ.get("CC") or "cc")
    if folder is None or compiler is None:
        return None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        namespace: dict[str, Any] = {}
        exec(compile(source, str(folder / f"{name}.py"), "exec"), namespace)
        obj = _emit_object(namespace["cloop"])
        from .io import atomic_output

        with tempfile.TemporaryDirectory(dir=folder) as tmp, atomic_output(folder / f"{name}.so") as so:
            o, c = Path(tmp, "loop.o"), Path(tmp, "helpers.c")
            o.write_bytes(obj)
            c.write_text(_HELPERS_C)
            done = subprocess.run([compiler, "-shared", "-fPIC", "-O2", "-o", str(so), str(o), str(c), "-lm"],
                                  capture_output=True, text=True, timeout=120)  # fmt: skip
            if done.returncode != 0:
                raise OSError(f"{compiler} failed: {done.stderr.strip()[:2000]}")
            fn = _bind(so, n_pointers)  # loads before it is published
        return fn
    except Exception as exc:  # no usable compiler, an unwritable cache, a numba that emits other helpers
        _failed.add(name)
        with contextlib.suppress(OSError):  # the in-process record still stops retries
            (folder / f"{name}.failed").write_text(f"{type(exc).__name__}: {exc}\n")
        return None
