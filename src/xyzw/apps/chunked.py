"""Point clouds beyond memory, and beyond one machine, with Dask (the ``xyzw[dask]`` extra).

Any xyzw operation on a ``dask.array`` is lazy and runs once per chunk, on
NumPy blocks, through the compiled loop (see :mod:`xyzw.backend.dask_blocks`)::

    import dask.array as da, xyzw as xw
    pts = da.random.default_rng(0).standard_normal((10**8, 3), chunks=(5_000_000, 3))
    moved = xw.Rotation.about_z(0.5).apply(pts)      # nothing computed yet
    centroid = moved.mean(axis=0).compute()          # one pass, a chunk per task

This module adds ``.npy`` files as Dask arrays that every worker reads and
writes by path (so the file is never shipped through the scheduler), and
:func:`transform_npy`, which the command's ``xyzw transform --dask`` runs:
the output appears atomically, only when every chunk is written.
"""

from __future__ import annotations

import contextlib
import os
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PeakMemory", "client", "read_npy", "transform_npy", "write_npy"]


def require_dask() -> Any:
    try:
        import dask.array as da  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("Dask is needed for chunked and distributed work: pip install 'xyzw[dask]'") from None
    return da


def _header(path: Path) -> tuple[tuple[int, ...], Any]:
    from xyzw.apps.io import _open_npy

    a = _open_npy(path)  # the point-file checks of the streaming reader: numeric, (N, 3) or (N, 6)
    return tuple(a.shape), a.dtype


def _read_block(path: str, start: int, stop: int) -> Any:
    from xyzw.apps.io import _check_rows

    block = np.array(np.load(path, mmap_mode="r")[start:stop], dtype=np.float64)
    _check_rows(block, Path(path).name, start)  # a non-finite row fails the run, as it does when streaming
    return block


def read_npy(path: str | os.PathLike[str], chunk: int = 1_000_000) -> Any:
    """An ``(N, k)`` ``.npy`` file of points as a float64 Dask array of ``chunk`` rows per block, each
    read (and checked for non-finite rows) by its own task."""
    da = require_dask()
    from dask import delayed  # type: ignore[import-untyped]

    if isinstance(chunk, bool) or not isinstance(chunk, int | np.integer) or chunk <= 0:
        raise ValueError(f"`chunk` must be a positive number of rows, got {chunk!r}")
    p = Path(path)
    (n, k), _dtype = _header(p)
    dtype = np.dtype(np.float64)
    blocks = [
        da.from_delayed(delayed(_read_block)(str(p), s, min(s + chunk, n)), shape=(min(s + chunk, n) - s, k), dtype=dtype)
        for s in range(0, n, chunk)
    ]
    if not blocks:
        return da.zeros((0, k), dtype=dtype, chunks=(1, k))
    return da.concatenate(blocks, axis=0)


class _NpyRegion:
    """A ``.npy`` file as a Dask ``store`` target: each task opens it by path and writes its rows."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __setitem__(self, index: Any, value: Any) -> None:
        out = np.load(self.path, mmap_mode="r+")
        out[index] = value
        out.flush()
        del out


def write_npy(array: Any, path: str | os.PathLike[str]) -> None:
    """Compute ``array`` chunk by chunk into the ``.npy`` file ``path`` (created atomically)."""
    from xyzw.apps.io import atomic_output

    da = require_dask()
    with atomic_output(path) as tmp:
        np.lib.format.open_memmap(tmp, mode="w+", dtype=array.dtype, shape=array.shape).flush()
        da.store(array, _NpyRegion(str(tmp)), lock=False)


@contextlib.contextmanager
def client(scheduler: str | None) -> Iterator[Any]:
    """A ``dask.distributed`` client for ``scheduler`` (an address such as ``tcp://host:8786``), or
    ``None``: Dask's local threaded scheduler (the compiled loops release the GIL)."""
    if scheduler is None:
        yield None
        return
    try:
        from distributed import Client  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("a scheduler address needs dask.distributed: pip install 'xyzw[dask]'") from None
    c = Client(scheduler, timeout="10s")  # type: ignore[no-untyped-call]
    try:
        yield c
    finally:
        c.close()  # type: ignore[no-untyped-call]


def transform_npy(src: str | os.PathLike[str], dst: str | os.PathLike[str], transform: Any, *, chunk: int = 1_000_000,
                  scheduler: str | None = None) -> int:  # fmt: skip
    """``transform`` applied to the points (and normals, columns 3–5) of an ``.npy`` file, chunk by chunk.

    Returns the number of rows. With ``scheduler`` the chunks run on that
    ``dask.distributed`` cluster, whose workers must see ``src`` and ``dst`` at
    the same paths (a shared file system).
    """
    da = require_dask()
    s = Path(src)
    (_n, k), _ = _header(s)
    rows = read_npy(s, chunk)
    parts = [transform.apply_points(rows[:, :3])]
    if k == 6:
        parts.append(transform.apply_normals(rows[:, 3:]))
    out = parts[0] if k == 3 else da.concatenate(parts, axis=1)
    with client(scheduler):
        write_npy(out, dst)
    return int(out.shape[0])


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


_sampler: dict[str, Any] = {}


def _start_sampling(interval: float) -> None:
    stop = threading.Event()
    _sampler.update(stop=stop, peak=_rss_bytes())

    def loop() -> None:
        while not stop.wait(interval):
            _sampler["peak"] = max(_sampler["peak"], _rss_bytes())

    t = threading.Thread(target=loop, daemon=True)
    t.start()
    _sampler["thread"] = t


def _stop_sampling() -> int:
    _sampler["stop"].set()
    _sampler["thread"].join()
    return int(max(_sampler["peak"], _rss_bytes()))


class PeakMemory:
    """The peak resident memory of every worker of a ``dask.distributed`` client while the block runs (Linux).

    Sampled every ``interval`` seconds from ``/proc/self/statm`` in each worker
    process (``ru_maxrss`` would also count what a worker inherited from the
    process that started it). ``peaks`` maps worker addresses to bytes.
    """

    def __init__(self, client: Any, interval: float = 0.05) -> None:
        self.client, self.interval = client, interval
        self.peaks: dict[str, int] = {}

    def __enter__(self) -> PeakMemory:
        self.client.run(_start_sampling, self.interval)
        return self

    def __exit__(self, *exc: object) -> None:
        self.peaks = self.client.run(_stop_sampling)
