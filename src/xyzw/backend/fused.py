"""The fused backend (``pip install 'xyzw[fast]'``): each kernel compiled into one loop.

A kernel is traced once (:mod:`xyzw._trace`) into straight-line code; numba
compiles that code into a loop over the batch. Where a C compiler is at hand
(Linux), the loop's machine code is linked into a shared library in the cache
folder (:mod:`xyzw._native`), which later processes load with ctypes without
importing numba; otherwise the loop is a module in the cache folder compiled
with numba's own on-disk cache. Large batches run the loop on every
core, each thread claiming chunks of the batch as it goes. The kernel source stays the only statement of each formula; tests
assert both paths agree.

Without numba, the same loop is written as C and compiled by the system C
compiler (Linux; :func:`xyzw._native.c_source`), so an installation without
the ``fast`` extra still runs each kernel as one loop. ``XYZW_FUSED_BACKEND``
picks one: ``numba`` or ``c`` (the default is numba when it is installed, else
C when a compiler is found; with neither, the NumPy component path runs).

NumPy batches of at least ``XYZW_FUSED_MIN`` elements (default 20,000) take
this path when a backend is available. ``XYZW_FUSED=0`` (or
``xyzw.set_fused(False)``) turns it off; results do not depend on it.
"""

from __future__ import annotations

import ctypes
import hashlib
import importlib.util
import inspect
import os
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from xyzw.backend import native as _native
from xyzw.backend.trace import Tracer, literal, trace

_state: dict[str, Any] = {
    "enabled": os.environ.get("XYZW_FUSED", "1") != "0",
    "min": int(os.environ.get("XYZW_FUSED_MIN", "20000")),
    "backend": os.environ.get("XYZW_FUSED_BACKEND", ""),
}
_programs: dict[Any, Any] = {}
_unfusable: set[Any] = set()
_lock = threading.Lock()
_numba_installed: bool | None = None


def set_fused(enabled: bool) -> None:
    """Use (or stop using) the fused loops (numba's, or the C compiler's without numba) for large NumPy batches."""
    _state["enabled"] = bool(enabled)


def backend() -> str | None:
    """``"numba"``, ``"c"`` or None: what compiles the loops here (``XYZW_FUSED_BACKEND`` or the default:
    numba when it is installed, found without importing it, else the C compiler on Linux)."""
    global _numba_installed
    if _numba_installed is None:
        _numba_installed = importlib.util.find_spec("numba") is not None
    wanted = _state["backend"]
    if wanted not in ("", "numba", "c"):
        raise ValueError(f"XYZW_FUSED_BACKEND must be 'numba', 'c' or unset, got {wanted!r}")
    if wanted != "c" and _numba_installed:
        return "numba"
    if wanted != "numba" and _native.enabled() and _native.compiler() is not None:
        return "c"
    return None


def available() -> bool:
    """Whether a fused backend is available (numba, or a C compiler)."""
    return backend() is not None


def applies(size: int) -> bool:
    """Whether a NumPy batch of ``size`` numbers takes the fused loops (:func:`xyzw._value.call`'s test:
    large enough, turned on, a backend available)."""
    return size >= _state["min"] and bool(_state["enabled"]) and available()


def cache_dir() -> Path:
    base = os.environ.get("XYZW_CACHE_DIR") or os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "xyzw")
    d = Path(base) / "fused"
    d.mkdir(parents=True, exist_ok=True)
    return d


def _key(kernel: Any, widths: tuple[int, ...], bare: tuple[bool, ...], static: dict[str, Any], names: tuple[str, ...]) -> Any:
    code = getattr(kernel, "__code__", None)
    cells = tuple(c.cell_contents for c in (getattr(kernel, "__closure__", None) or ()))
    return (code, cells, widths, bare, tuple(sorted(static.items())), names)


_vector_src: list[str] = []


def _vector_math(body: list[str]) -> tuple[str, list[str]]:
    """The branch-free atan2 and hypot (:mod:`xyzw._vector_math`) as module source, and the body calling them."""
    from xyzw.backend import vector_math as vm

    calls = [f"math.{name}(" for name in vm.FUNCTIONS]
    if not any(c in line for line in body for c in calls):
        return "", body
    if not _vector_src:  # read from the installed source, so only kernels that call them need it
        _vector_src.append("".join(f'@numba.njit(inline="always")\n{inspect.getsource(f)}\n\n' for f in vm.SOURCES))
    for name in vm.FUNCTIONS:
        body = [line.replace(f"math.{name}(", f"{name}(") for line in body]
    return _vector_src[0], body


class Loop:
    """One kernel's loop over a flat batch: ``loop(*inputs, out)`` returns whether any output is non-finite.

    ``native`` tells whether it is this machine's shared library (:mod:`xyzw._native`, called through
    ctypes, no numba import: numba's code, or the C compiler's) or numba's compiled function. A native
    loop's ``chunks(*inputs, out, threads)`` runs it on ``threads`` threads that claim chunks of the batch
    as they go (:func:`xyzw._native.chunks_source`); None otherwise.
    """

    __slots__ = ("c_source", "call", "cfunc_source", "chunks", "native", "njit_source")

    def __init__(self, call: Any, native: bool, sources: tuple[str, str, str], chunks: Any = None) -> None:
        self.call, self.native, self.chunks = call, native, chunks
        self.njit_source, self.cfunc_source, self.c_source = sources

    def __call__(self, *arrays: Any) -> bool:
        return bool(self.call(*arrays))


def _codegen(prog: Any, in_names: list[list[str]], out: Any, strides: tuple[int, ...]) -> tuple[tuple[str, str, str], int, bool]:
    """((numba ``njit`` module source, numba ``cfunc`` module source, C source), output width, scalar output)
    of a traced kernel: the same loop body, over arrays or over raw pointers."""
    outs = out if isinstance(out, tuple) else (out,)
    refs = []
    for o in outs:
        if isinstance(o, Tracer):
            refs.append(o.name)
        elif isinstance(o, (bool, int, float)):
            refs.append(literal(float(o)))
        else:
            raise TypeError("kernel output is not traceable")
    n_in, width = len(in_names), len(refs)
    # every array is read flat with compile-time strides (a broadcast input at offset j, the others at
    # width * i + j): constant-stride accesses are what LLVM vectorises (2-D indexing carries runtime strides)
    body = [
        f"{c} = f{i}[{f'{len(comps)} * i + {j}' if strides[i] else j}]" for i, comps in enumerate(in_names) for j, c in enumerate(comps)
    ]
    body += prog.lines
    body += [f"of[{width} * i + {j}] = {r}" for j, r in enumerate(refs)]
    # r - r is 0 for a finite r and NaN for inf or NaN: an "or" over the batch, which LLVM vectorises, tells
    # the callers that check their results whether any is non-finite without another pass over memory
    traced_refs = [r for r, o in zip(refs, outs, strict=True) if isinstance(o, Tracer) and not o.boolean]
    if traced_refs:
        body += [f"nf = {' + '.join(f'({r} - {r})' for r in traced_refs)}", "bad = bad | (nf != nf)"]
    helpers, body = _vector_math(body)
    inner = "".join(f"        {line}\n" for line in body)
    head = f"import math\n\nimport numba\n\n\n{helpers}"
    args = ", ".join(f"x{i}" for i in range(n_in))
    flats = "".join(f"    f{i} = x{i}.reshape(-1)\n" for i in range(n_in)) + "    of = out.reshape(-1)\n"
    njit_src = (
        f'{head}@numba.njit(cache=True, error_model="numpy", nogil=True)\n'
        f"def loop({args}, out):\n{flats}    bad = False\n    for i in range(out.shape[0]):\n{inner}    return bad\n"
    )
    pointers = ", ".join(["CPointer(float64)"] * (n_in + 1))
    views = "".join(
        f"    f{i} = numba.carray(p{i}, ({len(comps)} * n,))\n" if strides[i] else f"    f{i} = numba.carray(p{i}, ({len(comps)},))\n"
        for i, comps in enumerate(in_names)
    )
    views += f"    of = numba.carray(pout, ({width} * n,))\n"
    cfunc_src = (
        f'{head}@numba.cfunc("int32({pointers}, int64)", error_model="numpy")\n'
        f"def cloop({''.join(f'p{i}, ' for i in range(n_in))}pout, n):\n{views}    bad = False\n    for i in range(n):\n{inner}"
        "    return 1 if bad else 0\n"
    )
    c_src = _native.c_source(prog.lines, prog.booleans, in_names, refs, traced_refs, strides)
    return (njit_src, cfunc_src, c_src), width, not isinstance(out, tuple)


def _pointers(fn: Any, widths: Sequence[int], strides: Sequence[int], width: int) -> tuple[Any, Any]:
    """A native loop over C-contiguous float64 arrays (the flat inputs and the output, or rows of them),
    and its chunked form over several threads (:class:`Loop`).

    The library reads and writes raw memory, so each array's layout and size is checked first: anything
    else raises (and the caller takes the component path) instead of touching memory it does not own.
    """
    sizes = [(w, bool(st)) for w, st in zip(widths, strides, strict=True)] + [(width, True)]

    def addresses(arrays: Sequence[Any]) -> list[int]:
        n = arrays[-1].shape[0]
        for a, (w, strided) in zip(arrays, sizes, strict=True):
            if type(a) is not np.ndarray or a.dtype != np.float64 or not a.flags.c_contiguous or a.size != (w * n if strided else w):
                raise TypeError("a native fused loop takes C-contiguous float64 arrays of its own sizes")
        return [a.__array_interface__["data"][0] for a in arrays]

    def call(*arrays: Any) -> int:
        return int(fn(*addresses(arrays), arrays[-1].shape[0]))

    def chunks(*arrays: Any, threads: int) -> bool:
        return _run_chunks(fn.chunks, addresses(arrays), arrays[-1].shape[0], threads)

    return call, chunks


# chunks per thread: small enough that the threads finish together, large enough for the loop's vector code
_CHUNKS_PER_THREAD = 32


def _run_chunks(fn: Any, pointers: list[int], n: int, threads: int) -> bool:
    """``fn`` (:func:`xyzw._native.chunks_source`) on this thread and ``threads - 1`` workers, which share
    one counter of the elements claimed. A worker that has not started when this thread runs out of
    chunks is cancelled, so a slow wake-up costs nothing."""
    from xyzw.backend.lift import workers

    counter = ctypes.c_int64(0)
    chunk = max(_native.C_TILE, n // (threads * _CHUNKS_PER_THREAD) // _native.C_TILE * _native.C_TILE)
    args = (*pointers, n, ctypes.addressof(counter), chunk)
    futures = [workers(threads - 1).submit(fn, *args) for _ in range(threads - 1)]
    bad = fn(*args)
    for f in futures:
        if not f.cancel():
            bad |= f.result()
    return bool(bad)


def _module(src: str) -> Any:
    digest = hashlib.sha256(src.encode()).hexdigest()[:20]
    name = f"xyzw_fused_{digest}"
    mod = sys.modules.get(name)
    if mod is not None:
        return mod
    path = cache_dir() / f"{name}.py"
    if not path.exists():
        with _native.atomic_path(path) as tmp:
            tmp.write_text(src)
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load the fused module {path}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def _threads() -> int:
    """numba's thread count (``NUMBA_NUM_THREADS``, else every core), read without importing numba."""
    from xyzw.backend.lift import cores

    try:
        return max(1, int(os.environ.get("NUMBA_NUM_THREADS") or cores()))
    except ValueError:
        return cores()


def _spread(loop: Any, flat: list[Any], strides: Sequence[int], out: Any) -> bool:
    """Run the loop over ``out``'s rows, over every core for large batches (:func:`xyzw._lift.span_threads`);
    returns whether any output is non-finite. A native loop's threads claim chunks as they go
    (:func:`_run_chunks`), numba's own function runs in one contiguous span per thread
    (:func:`xyzw._lift.spread`).

    The threads run the same serial loop (it releases the GIL), so each is the
    vectorised code: numba's ``prange`` version of a large kernel was not
    vectorised and ran slower on two cores than the serial loop on one.
    """
    from xyzw.backend.lift import span_threads, spread

    threads = span_threads(out.shape[0], _threads())
    if loop.chunks is not None and threads > 1:
        return bool(loop.chunks(*flat, out, threads=threads))

    def span(lo: int, hi: int) -> bool:
        return bool(loop(*(x[lo:hi] if st else x for x, st in zip(flat, strides, strict=True)), out[lo:hi]))

    return any(spread(out.shape[0], span, threads))


def _loop(sources: tuple[str, str, str], widths: Sequence[int], strides: Sequence[int], width: int) -> Loop:
    """numba's loop (this machine's native library of it when there is one or it can be built), or the
    C compiler's library of the loop (:func:`backend`)."""
    njit_src, cfunc_src, c_src = sources
    base, n_pointers = cache_dir(), len(widths) + 1
    chunks = _native.chunks_source([w if st else 0 for w, st in zip(widths, strides, strict=True)], width)
    c = backend() == "c"
    src = c_src if c else cfunc_src
    name = f"xyzw_{'c' if c else 'fused'}_{hashlib.sha256((src + chunks).encode()).hexdigest()[:20]}"
    fn = _native.library(base, name, src, n_pointers, c=c, chunks=chunks) if c or _native.enabled() else None
    if fn is not None:
        call, chunked = _pointers(fn, widths, strides, width)
        return Loop(call, True, sources, chunked)
    if c:
        raise OSError(f"no C-compiled loop {name} (see {_native.c_folder(base)})")  # the component path runs instead
    return Loop(_module(njit_src).loop, False, sources)


def compiled(
    kernel: Any,
    widths: tuple[int, ...],
    bare: tuple[bool, ...],
    static: dict[str, Any],
    dyn_names: tuple[str, ...],
    strides: tuple[int, ...],
    key: Any = None,
) -> tuple[Loop, int, bool]:
    """(the loop, output width, scalar output) for a kernel signature and stride pattern (``key``: its
    :func:`_key`, strides and backend, when the caller has it)."""
    if key is None:
        key = (_key(kernel, widths, bare, static, dyn_names), strides, backend())
    hit = _programs.get(key)
    if hit is not None:
        return hit  # type: ignore[no-any-return]
    with _lock:
        n_pos = len(widths) - len(dyn_names)

        def wrapped(*xs: Any) -> Any:
            return kernel(*xs[:n_pos], **static, **dict(zip(dyn_names, xs[n_pos:], strict=True)))

        prog, names, out = trace(wrapped, widths, bare, {})
        sources, width, scalar_out = _codegen(prog, names, out, strides)
        entry = (_loop(sources, [len(c) for c in names], strides, width), width, scalar_out)
        _programs[key] = entry
        return entry


def run(kernel: Any, arrays: tuple[Any, ...], params: dict[str, Any], matrix: tuple[bool, ...] | None = None) -> Any:
    """(the kernel's result over the batch as a float64 array ``(N, k)`` or ``(N,)``, whether all of it is
    finite), or None when the fused path does not apply (disabled, numba missing, small or non-NumPy batch)."""
    if not _state["enabled"] or not available():
        return None
    from xyzw.backend.lift import flatten

    fb = flatten(arrays, params, matrix)
    if fb is None or fb.n < _state["min"]:
        return None
    n, shape, dyn, static, widths, bare, strides = fb.n, fb.shape, fb.dyn, fb.static, fb.widths, fb.bare, fb.strides
    flat = [np.ascontiguousarray(x, dtype=np.float64) for x in fb.inputs]
    sig = (_key(kernel, tuple(widths), tuple(bare), static, tuple(dyn)), tuple(strides), backend())
    if sig in _unfusable:
        return None
    try:
        loop, width, scalar_out = compiled(kernel, tuple(widths), tuple(bare), static, tuple(dyn), tuple(strides), sig)
        out = output(n, width)
        bad = _spread(loop, flat, strides, out)
    except MemoryError:
        raise
    except Exception:  # a kernel numba cannot compile, or an unwritable cache: the component path gives the same numbers
        _unfusable.add(sig)
        return None
    return (out.reshape(*shape) if scalar_out else out.reshape(*shape, width)), not bad


# --- large outputs: memory written before ---------------------------------------------------------
# Fresh memory costs the kernel's zeroing of each page as much as the loop's own writing of it: the rigid
# inverse of 10⁶ matrices writes 128 MB, in 10.5 ms into memory written before and 21 ms into fresh memory.
# So the buffer of a large output is kept in a small pool when its array is dropped, and handed out again
# for the next output of its size: a buffer is free when nothing but the pool refers to it (every view of
# it refers to it, NumPy's views of views included).
_OUTPUT_MIN_BYTES = 8 << 20
_outputs: list[Any] = []  # oldest first
_outputs_lock = threading.Lock()


def _output_cache_bytes() -> int:
    """``XYZW_OUTPUT_CACHE_MB`` (0: no pool), by default 1 GiB or an eighth of the memory, the smaller."""
    text = os.environ.get("XYZW_OUTPUT_CACHE_MB")
    if text is not None:
        try:
            return max(0, int(text)) << 20
        except ValueError:
            raise ValueError(f"XYZW_OUTPUT_CACHE_MB must be a whole number of MiB, got {text!r}") from None
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        memory = 8 << 30
    return min(1 << 30, memory // 8)


# refcounts tell only where the GIL orders them (CPython with its GIL)
_OUTPUT_CACHE = _output_cache_bytes() if hasattr(sys, "getrefcount") and getattr(sys, "_is_gil_enabled", lambda: True)() else 0


def _refs(i: int) -> int:
    return sys.getrefcount(_outputs[i])


def _unreferenced() -> int:
    """What :func:`_refs` gives for a pooled buffer that nothing else refers to (measured: how Python counts
    the references of a call's arguments differs between versions)."""
    with _outputs_lock:
        _outputs.append(np.empty(0))
        try:
            return _refs(len(_outputs) - 1)
        finally:
            _outputs.pop()


_UNREFERENCED = _unreferenced()


def _free() -> list[int]:
    """The indices of the pooled buffers that nothing else refers to (no array, no view), oldest first."""
    return [i for i in range(len(_outputs)) if _refs(i) <= _UNREFERENCED]


def output(n: int, width: int) -> Any:
    """A float64 array ``(n, width)`` for a loop to fill: a pooled buffer of its size that nothing refers to
    any more, else a new one, pooled when it is large (at most :data:`_OUTPUT_CACHE` bytes, four buffers)."""
    size = n * width
    if size * 8 < _OUTPUT_MIN_BYTES or size * 8 > _OUTPUT_CACHE:
        return np.empty((n, width))
    with _outputs_lock:
        free = _free()
        for i in free:
            if _outputs[i].size == size:
                buf = _outputs.pop(i)
                _outputs.append(buf)  # the most recently used last
                return buf.reshape(n, width)
        held, drop = sum(b.nbytes for b in _outputs), list[int]()
        for i in free:  # the oldest go first, until the new one fits
            if held + size * 8 <= _OUTPUT_CACHE and len(_outputs) - len(drop) < 4:
                break
            drop.append(i)
            held -= _outputs[i].nbytes
        for i in reversed(drop):
            del _outputs[i]
        buf = np.empty(size)
        if held + size * 8 <= _OUTPUT_CACHE and len(_outputs) < 4:
            _outputs.append(buf)
        return buf.reshape(n, width)


def release_outputs() -> None:
    """Drop the pooled buffers that no array refers to (their memory goes back to the system)."""
    with _outputs_lock:
        for i in reversed(_free()):
            del _outputs[i]


# --- the scalar path -----------------------------------------------------------------------------
_scalar_fns: dict[Any, Any] = {}


def scalar_function(
    kernel: Any, widths: tuple[int, ...], bare: tuple[bool, ...], static: dict[str, Any], dyn_names: tuple[str, ...]
) -> Any:
    """The kernel traced into one plain-Python function of floats (no dispatch per operation).

    Used for single values; None when the kernel cannot be traced.
    """
    key = _key(kernel, widths, bare, static, dyn_names)
    fn = _scalar_fns.get(key, False)
    if fn is not False:
        return fn
    n_pos = len(widths) - len(dyn_names)

    def wrapped(*xs: Any) -> Any:
        return kernel(*xs[:n_pos], **static, **dict(zip(dyn_names, xs[n_pos:], strict=True)))

    try:
        prog, names, out = trace(wrapped, widths, bare, {})
        outs = out if isinstance(out, tuple) else (out,)
        refs = [o.name if isinstance(o, Tracer) else literal(float(o)) for o in outs]
        args = ", ".join(c for comps in names for c in comps)
        body = "".join(f"    {line}\n" for line in prog.lines)
        ret = f"({', '.join(refs)},)" if isinstance(out, tuple) else refs[0]
        src = f"def f({args}):\n{body}    return {ret}\n"
        ns: dict[str, Any] = {"math": __import__("math")}
        exec(compile(src, f"<xyzw scalar kernel {getattr(kernel, '__name__', 'kernel')}>", "exec"), ns)
        fn = ns["f"]
        # what compiling it takes (xyzw._compiled_scalar.named_source): the program, its arguments, its results
        flags = [isinstance(o, Tracer) and o.boolean for o in outs]
        arg_names = [c for comps in names for c in comps]
        fn.xyzw_program = (prog.lines, prog.booleans, arg_names, list(zip(refs, flags, strict=True)), not isinstance(out, tuple))
    except Exception:  # not traceable (e.g. a boolean output): the dispatching path handles it
        fn = None
    _scalar_fns[key] = fn
    return fn
