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

Without numba, the same traced loop is written as C (:func:`c_source`) and
compiled by the C compiler itself (:func:`library` with ``c=True``): the loops of the fused
backend for an installation without the ``fast`` extra. The C is compiled
without floating-point contraction or fast-math, so each operation rounds as
it does in NumPy; ``atan2``, ``hypot`` and the other functions are libm's.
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


_compilers: dict[str, str | None] = {}


def compiler() -> str | None:
    """The C compiler's path (``$CC``, else ``cc``), or None (looked up once per name: it is asked per call)."""
    cc = os.environ.get("CC") or "cc"
    if cc not in _compilers:
        _compilers[cc] = shutil.which(cc)
    return _compilers[cc]


_c_tag: dict[str, str] = {}
# IEEE rounding of every operation as written (no contraction into FMA, no fast-math), errno never set so that
# sqrt stays an instruction; code for this CPU (the folder is named after it)
C_FLAGS = ("-O3", "-march=native", "-ffp-contract=off", "-fno-math-errno", "-fPIC", "-shared")


def c_folder(base: Path) -> Path | None:
    """The folder of this machine's C-compiled loops: named after the CPU, the compiler and its flags."""
    cc = compiler()
    if cc is None:
        return None
    if cc not in _c_tag:
        real = os.path.realpath(cc)
        seed = repr((platform.machine(), _cpu_flags(), real, os.stat(real).st_mtime_ns, C_FLAGS))
        _c_tag[cc] = hashlib.sha256(seed.encode()).hexdigest()[:16]
    return base / "c" / _c_tag[cc]


_C_NAMES = {"math.nan": "NAN", "math.inf": "INFINITY", "math.": "", "True": "1", "False": "0"}


def _c_expr(expr: str) -> str:
    """One traced right-hand side (:mod:`xyzw._trace`: names, literals, operators, selects, math calls) as C."""
    if expr.startswith("(") and " if " in expr:  # "(a if c else b)": operands are names or literals
        a, rest = expr[1:-1].split(" if ", 1)
        c, b = rest.split(" else ", 1)
        expr = f"({c} ? {a} : {b})"
    elif expr.startswith(("max(", "min(")):  # Python's max(a, b) is b if b > a else a (NaN and -0.0 included)
        a, b = expr[4:-1].split(", ")
        expr = f"({b} {'>' if expr[1] == 'a' else '<'} {a} ? {b} : {a})"
    elif expr.startswith("not "):
        expr = f"!{expr[4:]}"
    elif " ** " in expr:
        a, b = expr.split(" ** ")
        expr = f"pow({a}, {b})"
    for py, c in _C_NAMES.items():
        expr = expr.replace(py, c)
    return expr


# elements per tile of the C loops: their inputs and outputs, one array per component, stay in L1
C_TILE = 64
_LIBM_CALLS = ("math.sin(", "math.cos(", "math.tan(", "math.exp(", "math.log(", "math.atan2(", "math.hypot(", " ** ")


def worth_tiling(lines: list[str]) -> bool:
    """Whether a traced kernel's C loop runs in tiles (:func:`c_source`): when it takes a square root, calls
    no libm function and is short. Vectorising then pays for the copies in and out of the tiles (normalising
    10⁶ quaternions on one core: 9.8 ms in tiles, 18.5 ms without). A libm call keeps the tile's loop scalar
    anyway, and the other kernels are bound by memory or too wide to tile: without tiles the 4x4 inverse
    took 83 ms instead of 145, the quaternion product 4.3 instead of 5.8 and one rotation applied to 10⁶
    vectors 1.85 instead of 1.96."""
    return len(lines) < 100 and any("math.sqrt(" in x for x in lines) and not any(f in x for x in lines for f in _LIBM_CALLS)


def c_source(
    lines: list[str],
    booleans: list[bool],
    in_names: list[list[str]],
    refs: list[str],
    finite_refs: list[str],
    strides: tuple[int, ...],
    tiled: bool | None = None,
) -> str:
    """A traced kernel as a C function ``SYMBOL(inputs..., out, n)`` over flat float64 arrays (the inputs at
    compile-time strides, like the numba loops) that returns whether any of ``finite_refs`` is non-finite.

    In tiles (``tiled``, by default :func:`worth_tiling`) the loop runs :data:`C_TILE` elements at a time:
    the interleaved inputs are copied into one array per component, the kernel runs over those, and its
    outputs are interleaved back. gcc vectorises the middle loop; over the interleaved arrays themselves it
    vectorised nothing. Otherwise the kernel runs over the interleaved arrays, an element at a time.
    """
    if tiled is None:
        tiled = worth_tiling(lines)
    width = len(refs)
    index = "i0 + k" if tiled else "k"
    gather = [
        f"c{i}_{j}[k] = p{i}[{len(comps)} * (i0 + k) + {j}];" for i, comps in enumerate(in_names) if strides[i] for j in range(len(comps))
    ]
    body = [
        f"const double {c} = {(f'c{i}_{j}[k]' if tiled else f'p{i}[{len(comps)} * k + {j}]') if strides[i] else f'p{i}[{j}]'};"
        for i, comps in enumerate(in_names)
        for j, c in enumerate(comps)
    ]
    for line, boolean in zip(lines, booleans, strict=True):
        name, expr = line.split(" = ", 1)
        body.append(f"const {'int' if boolean else 'double'} {name} = {_c_expr(expr)};")
    body += [f"{f'o{j}[k]' if tiled else f'out[{width} * k + {j}]'} = {_c_expr(r)};" for j, r in enumerate(refs)]
    if finite_refs:  # r - r is NaN exactly when r is inf or NaN (the numba loops' test)
        body += [f"const double nf = {' + '.join(f'({r} - {r})' for r in finite_refs)};", "bad |= nf != nf;"]
    scatter = [f"out[{width} * ({index}) + {j}] = o{j}[k];" for j in range(width)]
    arrays = [f"c{i}_{j}" for i, comps in enumerate(in_names) if strides[i] for j in range(len(comps))] + [f"o{j}" for j in range(width)]
    params = "".join(f"const double *restrict p{i}, " for i in range(len(in_names)))

    def loop(stmts: list[str], bound: str = "m", indent: str = "        ") -> str:
        return f"{indent}for (int64_t k = 0; k < {bound}; k++) {{\n" + "".join(f"{indent}    {x}\n" for x in stmts) + f"{indent}}}\n"

    head = f"#include <math.h>\n#include <stdint.h>\n\nint32_t {SYMBOL}({params}double *restrict out, int64_t n) {{\n    int64_t bad = 0;\n"
    if not tiled:
        return f"{head}{loop(body, 'n', '    ')}    return bad != 0;\n}}\n"
    return (
        f"{head}    double {', '.join(f'{a}[{C_TILE}]' for a in arrays)};\n"
        f"    for (int64_t i0 = 0; i0 < n; i0 += {C_TILE}) {{\n        const int64_t m = n - i0 < {C_TILE} ? n - i0 : {C_TILE};\n"
        f"{loop(gather) if gather else ''}{loop(body)}{loop(scatter)}    }}\n    return bad != 0;\n}}\n"
    )


CHUNKS = "xyzw_chunks"


def chunks_source(rows: list[int], width: int) -> str:
    """C for :data:`CHUNKS` ``(inputs..., out, n, next, chunk)``: :data:`SYMBOL`'s loop over the chunks of
    ``chunk`` elements that it claims from the shared counter ``*next``, until none is left; returns whether
    any output was non-finite. ``rows``: each input's floats per element (0 for a broadcast one).

    Every thread of a batch calls it with the same counter, so a thread that starts late or shares its
    core with another library's spinning threads does less of the batch instead of holding up the others:
    with a fixed half per thread, a batch took as long as its slower half (one rotation applied to 10⁶
    vectors right after scipy's call, on two cores: 2.5 ms with halves, 1.35-1.45 with chunks)."""
    params = "".join(f"const double *p{i}, " for i in range(len(rows)))
    args = "".join(f"p{i} + {r} * lo, " for i, r in enumerate(rows))
    return (
        f"\n#include <stdint.h>\n\nint32_t {SYMBOL}({'const double *, ' * len(rows)}double *, int64_t);\n\n"
        f"int32_t {CHUNKS}({params}double *out, int64_t n, int64_t *next, int64_t chunk) {{\n"
        "    int32_t bad = 0;\n    for (;;) {\n"
        "        const int64_t lo = __atomic_fetch_add(next, chunk, __ATOMIC_RELAXED);\n"
        "        if (lo >= n) return bad;\n"
        f"        bad |= {SYMBOL}({args}out + {width} * lo, n - lo < chunk ? n - lo : chunk);\n"
        "    }\n}\n"
    )


def _bind(path: Path, n_pointers: int) -> Any:
    """The library's loop, with its chunked form (:func:`chunks_source`) as ``fn.chunks``."""
    lib = ctypes.CDLL(str(path))
    fn = getattr(lib, SYMBOL)
    fn.argtypes = [ctypes.c_void_p] * n_pointers + [ctypes.c_int64]
    fn.restype = ctypes.c_int32
    chunks = getattr(lib, CHUNKS)
    chunks.argtypes = [ctypes.c_void_p] * n_pointers + [ctypes.c_int64, ctypes.c_void_p, ctypes.c_int64]
    chunks.restype = ctypes.c_int32
    fn._xyzw_library, fn.chunks = lib, chunks  # the handle lives as long as the function
    return fn


def library(base: Path, name: str, source: str, n_pointers: int, *, c: bool, chunks: str) -> Any:
    """This machine's library for ``name`` and its function: loaded when it was built before (no numba
    import), else built from ``source`` (a numba module defining the cfunc ``cloop``, or with ``c`` the C
    of :func:`c_source`) and the C of ``chunks`` (:func:`chunks_source`) unless a build failed before;
    None when there is none."""
    folder = c_folder(base) if c else _folder(base)
    if folder is None:
        return None
    path = folder / f"{name}.so"
    if path.exists():
        try:
            return _bind(path, n_pointers)
        except (OSError, AttributeError):
            pass  # a damaged library: built again below
    if name in _failed or (folder / f"{name}.failed").exists():
        return None
    files = _c_files(source + chunks) if c else _numba_files(name, source, chunks)
    return link(folder, name, files, lambda so: _bind(so, n_pointers))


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


def _numba_files(name: str, source: str, chunks: str) -> Any:
    """What the linker gets for a numba loop: the cfunc's object file, the helpers it references and its
    chunked form."""

    def files(folder: Path) -> tuple[dict[str, bytes], list[str]]:
        namespace: dict[str, Any] = {}
        exec(compile(source, str(folder / f"{name}.py"), "exec"), namespace)
        helpers = (_HELPERS_C + chunks).encode()
        return {"loop.o": _emit_object(namespace["cloop"]), "helpers.c": helpers}, ["-shared", "-fPIC", "-O2"]

    return files


def _c_files(source: str) -> Any:
    """What the compiler gets for a C loop: its source, with :data:`C_FLAGS`."""
    return lambda folder: ({"loop.c": source.encode()}, list(C_FLAGS))


def link(folder: Path, name: str, files: Any, bind: Any, suffix: str = ".so") -> Any:
    """``cc`` over the files that ``files(folder)`` makes (name -> bytes) with its flags into ``folder/name`` +
    ``suffix``, published only once ``bind(path)`` loads it; what ``bind`` returns, or None (and
    ``name.failed``) when anything fails."""
    cc = compiler()
    if cc is None:
        return None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        contents, flags = files(folder)
        with tempfile.TemporaryDirectory(dir=folder) as tmp, atomic_path(folder / f"{name}{suffix}") as so:
            paths = []
            for fname, data in contents.items():
                paths.append(Path(tmp, fname))
                paths[-1].write_bytes(data)
            done = subprocess.run([cc, *flags, "-o", str(so), *map(str, paths), "-lm"], capture_output=True, text=True, timeout=120)
            if done.returncode != 0:
                raise OSError(f"{cc} failed: {done.stderr.strip()[:2000]}")
            fn = bind(so)  # loads before it is published
        return fn
    except Exception as exc:  # no usable compiler, an unwritable cache, a numba that emits other helpers
        _failed.add(name)
        with contextlib.suppress(OSError):  # the in-process record still stops retries
            (folder / f"{name}.failed").write_text(f"{type(exc).__name__}: {exc}\n")
        return None


@contextlib.contextmanager
def atomic_path(path: Path) -> Any:
    """A temporary path beside ``path``, renamed onto it only if the block succeeds."""
    tmp = path.with_name(f".{path.name}.xyzw-tmp-{os.getpid()}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
