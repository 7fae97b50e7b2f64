"""Reading and writing point clouds and meshes, in chunks, atomically.

Point files: ``.npy`` (``(N, 3)``, or ``(N, 6)`` with normals), ``.csv``
(optional header; ``x,y,z`` or ``x,y,z,nx,ny,nz``), ``.xyz`` (whitespace
separated, same columns). Meshes: ``.ply``, ``.obj``, ``.stl`` through trimesh
(``pip install 'xyzw[io]'``).

Every writer goes to a temporary file in the destination's folder and is
renamed into place only when complete, so an interrupted or failing run
leaves no partial output.
"""

from __future__ import annotations

import contextlib
import os
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from xyzw.errors import NonFiniteError, XyzwError

POINT_SUFFIXES = (".npy", ".csv", ".xyz", ".txt")
MESH_SUFFIXES = (".ply", ".obj", ".stl")


class FileFormatError(XyzwError):
    """A file that cannot be read as the format its name promises."""


def require_trimesh() -> Any:
    try:
        import trimesh
    except ImportError:
        raise ImportError("reading and writing PLY, OBJ and STL needs trimesh: pip install 'xyzw[io]'") from None
    return trimesh


TEMP_MARK = ".xyzw-tmp-"  # temporary outputs are named .NAME.RANDOM.xyzw-tmp-PID, beside their target


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a new temporary path beside ``path``; move it onto ``path`` only if the block succeeds.

    The file is created with ``O_CREAT | O_EXCL`` under an unpredictable name (``tempfile.mkstemp`` in the
    target's folder), so a planted file or symlink is never opened. It gets the target's permission bits
    when the target exists, else those the umask allows; it is flushed to disk, renamed over the target in
    one step, and the folder is flushed too. Whatever happens, no temporary file is left: on an error or an
    interrupt it is removed, and temporary files of xyzw processes that were killed (SIGKILL cannot be
    caught) are removed by the next write into the same folder.
    """
    dest = Path(path)
    folder = dest.parent
    if dest.is_dir():
        raise IsADirectoryError(f"cannot write {str(path)!r}: it is a directory; give a file name")
    if not folder.is_dir():
        raise FileNotFoundError(f"cannot write {str(path)!r}: its folder {str(folder)!r} does not exist")
    remove_stale_temporaries(folder)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=f"{TEMP_MARK}{os.getpid()}", dir=folder)
    except PermissionError:
        raise PermissionError(f"cannot write {str(path)!r}: no permission to create files in {str(folder)!r}") from None
    tmp = Path(name)
    try:
        os.chmod(fd if os.chmod in os.supports_fd else tmp, _mode_for(dest))
        os.close(fd)
        yield tmp
        with open(tmp, "rb+") as f:  # flushed before the rename: the target is never a file half on disk
            os.fsync(f.fileno())
        os.replace(tmp, dest)
        _sync_folder(folder)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def _mode_for(dest: Path) -> int:
    """The permission bits of an existing target, else what the umask leaves of rw-rw-rw-."""
    try:
        return stat.S_IMODE(os.stat(dest).st_mode)
    except FileNotFoundError:
        return 0o666 & ~_umask()


def _umask() -> int:
    try:  # Linux tells it without changing it (changing it is not thread-safe)
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _sync_folder(folder: Path) -> None:
    if os.name != "posix":
        return
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def remove_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove this user's temporary outputs in ``folder`` whose xyzw process is gone (killed by SIGKILL or
    a power cut); those of live processes and of other users are left alone. Returns what was removed."""
    removed: list[Path] = []
    try:
        names = [n for n in os.listdir(folder) if n.startswith(".") and TEMP_MARK in n]
    except OSError:
        return removed
    for n in names:
        pid_text = n.rpartition(TEMP_MARK)[2]
        if not pid_text.isdigit():
            continue
        p = Path(folder, n)
        try:
            st = os.lstat(p)
        except OSError:
            continue
        if not stat.S_ISREG(st.st_mode) or (hasattr(os, "getuid") and st.st_uid != os.getuid()):
            continue
        if not _process_gone(int(pid_text)):
            continue
        with contextlib.suppress(OSError):
            p.unlink()
            removed.append(p)
    return removed


def _process_gone(pid: int) -> bool:
    if pid == os.getpid():
        return False
    if os.name != "posix":
        return False  # no cheap, safe liveness test: leave it
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False  # alive, another user's
    return False


class Progress:
    """A one-line progress bar on stderr (only when asked, or when stderr is a terminal)."""

    def __init__(self, total: int, enabled: bool | None = None, label: str = "transform") -> None:
        self.total = max(int(total), 1)
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.label = label
        self.done = 0

    def update(self, n: int) -> None:
        self.done += n
        if self.enabled:
            frac = min(self.done / self.total, 1.0)
            bar = "#" * int(frac * 30)
            sys.stderr.write(f"\r{self.label} [{bar:<30}] {frac:6.1%}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")


def _check_rows(a: Any, where: str, first_row: int) -> None:
    if a.ndim != 2 or a.shape[1] not in (3, 6):
        raise FileFormatError(f"{where}: expected 3 columns (x y z) or 6 (x y z nx ny nz), got shape {a.shape}")
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        raise NonFiniteError(f"{where}: row {first_row + int(np.argmax(bad)) + 1} holds a non-finite value")


# --- point files --------------------------------------------------------------------------
def _text_chunks(path: Path, chunk: int, delimiter: str | None) -> Iterator[tuple[Any, int]]:
    try:
        yield from _text_chunks_unchecked(path, chunk, delimiter)
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"{path.name}: not a text file (byte {exc.start} is not UTF-8)") from None


def _text_chunks_unchecked(path: Path, chunk: int, delimiter: str | None) -> Iterator[tuple[Any, int]]:
    with open(path, encoding="utf-8", errors="strict") as f:
        row = 0
        lines: list[str] = []
        header_checked = False
        lineno = 0
        for line in f:
            lineno += 1
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            if not header_checked:
                header_checked = True
                tokens = s.replace(",", " ").split()
                if not tokens:
                    raise FileFormatError(f"{path.name}: line {lineno} holds no numbers: {s[:60]!r}")
                try:
                    float(tokens[0])
                except ValueError:
                    continue  # a header line
            lines.append(s)
            if len(lines) >= chunk:
                yield _parse_lines(lines, path, row, delimiter), row
                row += len(lines)
                lines = []
        if lines:
            yield _parse_lines(lines, path, row, delimiter), row


def _parse_lines(lines: list[str], path: Path, row0: int, delimiter: str | None) -> Any:
    try:
        rows = [np.array(s.split(delimiter) if delimiter else s.split(), dtype=float) for s in lines]
    except ValueError as exc:
        for i, s in enumerate(lines):
            try:
                np.array(s.split(delimiter) if delimiter else s.split(), dtype=float)
            except ValueError:
                raise FileFormatError(f"{path.name}: data row {row0 + i + 1} is not numbers: {s[:60]!r}") from None
        raise FileFormatError(f"{path.name}: {exc}") from None
    widths = {len(r) for r in rows}
    if len(widths) != 1:
        w0 = len(rows[0])
        i = next(i for i, r in enumerate(rows) if len(r) != w0)
        raise FileFormatError(f"{path.name}: data row {row0 + i + 1} has {len(rows[i])} columns, expected {w0}")
    a = np.stack(rows)
    _check_rows(a, path.name, row0)
    return a


def _npy_chunks(path: Path, chunk: int) -> Iterator[tuple[Any, int]]:
    """Read an .npy file with plain reads (no memory map), so memory stays at one chunk."""
    a = _open_npy(path)  # validates the header, shape and dtype
    rows, cols, dtype, fortran = a.shape[0], a.shape[1], a.dtype, bool(np.isfortran(a))
    del a
    if fortran:
        raise FileFormatError(f"{path.name}: Fortran-ordered arrays are not supported; save it in C order")
    with open(path, "rb") as f:
        version = np.lib.format.read_magic(f)
        if version == (1, 0):
            np.lib.format.read_array_header_1_0(f)
        else:
            np.lib.format.read_array_header_2_0(f)
        start = 0
        while start < rows:
            n = min(chunk, rows - start)
            block = np.fromfile(f, dtype=dtype, count=n * cols)
            if block.size != n * cols:
                raise FileFormatError(f"{path.name}: the file is truncated at row {start + block.size // cols + 1} of {rows}")
            block = block.reshape(n, cols).astype(float, copy=False)
            _check_rows(block, path.name, start)
            yield block, start
            start += n


def _open_npy(path: Path) -> Any:
    try:
        a = np.load(path, mmap_mode="r", allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise FileFormatError(f"{path.name}: not a readable .npy file ({exc})") from None
    if a.dtype.kind not in "fiu":
        raise FileFormatError(f"{path.name}: expected a numeric array, got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[1] not in (3, 6):
        raise FileFormatError(f"{path.name}: expected shape (N, 3) or (N, 6), got {a.shape}")
    return a


def read_point_chunks(path: str | os.PathLike[str], chunk: int = 1_000_000) -> Iterator[tuple[Any, int]]:
    """Yield ``(rows (n, 3 or 6), first row index)`` from a point file, ``chunk`` rows at a time."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".npy":
        yield from _npy_chunks(p, chunk)
    elif suffix == ".csv":
        yield from _text_chunks(p, chunk, ",")
    elif suffix in (".xyz", ".txt"):
        yield from _text_chunks(p, chunk, None)
    else:
        raise FileFormatError(f"{p.name}: unknown point-file type {suffix!r}; use {', '.join(POINT_SUFFIXES)}")


def read_points(path: str | os.PathLike[str]) -> Any:
    """A whole point file as one array ``(N, 3)`` or ``(N, 6)``."""
    parts = [c for c, _ in read_point_chunks(path)]
    if not parts:
        return np.zeros((0, 3))
    return np.concatenate(parts)


_NPY_HEADER = 128  # bytes reserved for the .npy header, rewritten with the final row count


def _npy_header(rows: int, cols: int) -> bytes:
    d = f"{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}"
    body = d + " " * (_NPY_HEADER - 10 - len(d) - 1) + "\n"
    return b"\x93NUMPY\x01\x00" + len(body).to_bytes(2, "little") + body.encode("latin1")


class PointWriter:
    """Append chunks to a point file of format ``fmt`` (``.npy``, ``.csv``, ``.xyz``)."""

    def __init__(self, path: Path, cols: int, fmt: str) -> None:
        self.path, self.fmt, self.cols = path, fmt, cols
        if fmt not in POINT_SUFFIXES:
            raise FileFormatError(f"unknown point-file type {fmt!r}; use {', '.join(POINT_SUFFIXES)}")
        self.written = 0
        self._fh: BinaryIO = open(path, "wb")  # noqa: SIM115 - closed in close()
        if fmt == ".npy":
            self._fh.write(_npy_header(0, cols))
        elif fmt == ".csv":
            self._fh.write((",".join(["x", "y", "z", "nx", "ny", "nz"][:cols]) + "\n").encode())

    def write(self, rows: Any) -> None:
        if self.fmt == ".npy":
            self._fh.write(np.ascontiguousarray(rows, dtype="<f8").tobytes())
        else:
            np.savetxt(self._fh, rows, delimiter="," if self.fmt == ".csv" else " ", fmt="%.17g")
        self.written += len(rows)

    def close(self) -> None:
        if self.fmt == ".npy" and not self._fh.closed:
            self._fh.seek(0)
            self._fh.write(_npy_header(self.written, self.cols))
        self._fh.close()


def write_points(path: str | os.PathLike[str], points: Any) -> Path:
    """Write ``(N, 3)`` points (or ``(N, 6)`` with normals) to ``path`` atomically; the format follows the
    suffix (``.npy``, ``.csv``, ``.xyz``, ``.txt``)."""
    p = Path(path)
    a = np.asarray(points, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] not in (3, 6):
        raise FileFormatError(f"`points` must have shape (N, 3) or (N, 6), got {a.shape}")
    if not np.isfinite(a).all():
        raise NonFiniteError("`points` contains non-finite values (NaN or inf)")
    with atomic_output(p) as tmp:
        w = PointWriter(tmp, a.shape[1], p.suffix.lower())
        try:
            w.write(a)
        finally:
            w.close()
    return p


def transform_point_file(src: str | os.PathLike[str], dst: str | os.PathLike[str], apply: Callable[[Any], Any], *,
                         chunk: int = 1_000_000, progress: bool | None = None) -> int:  # fmt: skip
    """Stream ``src`` through ``apply(rows) -> rows`` into ``dst`` atomically; returns the row count.

    Memory stays at a few chunks whatever the file size.
    """
    s, d = Path(src), Path(dst)
    first = next(iter(read_point_chunks(s, chunk=min(chunk, 1000))), None)
    cols = first[0].shape[1] if first is not None else 3
    bar = Progress(s.stat().st_size, progress)
    n = 0
    with atomic_output(d) as tmp:
        w = PointWriter(tmp, cols, d.suffix.lower())
        try:
            for rows, _ in read_point_chunks(s, chunk):
                w.write(apply(rows))
                n += len(rows)
                bar.update(int(s.stat().st_size * len(rows) / max(count_hint(s, cols), 1)))
        finally:
            w.close()
            bar.close()
    return n


def count_hint(path: Path, cols: int) -> int:
    """Roughly how many rows a point file holds (for the progress bar)."""
    if path.suffix.lower() == ".npy":
        return int(_open_npy(path).shape[0])
    return max(path.stat().st_size // (cols * 12), 1)


# --- meshes ------------------------------------------------------------------------------------
def read_mesh(path: str | os.PathLike[str]) -> Any:
    """A mesh file as a trimesh object (PLY, OBJ, STL)."""
    p = Path(path)
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise FileFormatError(f"{p.name}: a mesh file must end in {', '.join(MESH_SUFFIXES)}, got {p.suffix or 'no suffix'!r}")
    trimesh = require_trimesh()
    try:
        mesh = trimesh.load(p, force="mesh", process=False)
    except ImportError:  # trimesh guesses the encoding of text that is not UTF-8 with an optional package
        raise FileFormatError(f"{p.name}: not a readable {p.suffix} mesh (its text is not UTF-8)") from None
    except Exception as exc:  # trimesh raises many types for malformed files
        raise FileFormatError(f"{p.name}: not a readable {p.suffix} mesh ({type(exc).__name__}: {str(exc)[:120]})") from None
    if not hasattr(mesh, "vertices") or len(mesh.vertices) == 0:
        raise FileFormatError(f"{p.name}: the file holds no mesh vertices")
    v = np.asarray(mesh.vertices)
    if not np.isfinite(v).all():
        raise NonFiniteError(f"{p.name}: a vertex holds a non-finite value")
    f = np.asarray(getattr(mesh, "faces", np.zeros((0, 3), int)))
    if f.size and (f.min() < 0 or f.max() >= len(v)):
        raise FileFormatError(
            f"{p.name}: a face refers to vertex {int(f.max() if f.max() >= len(v) else f.min())}, but there are {len(v)} vertices"
        )
    return mesh


def write_mesh(mesh: Any, path: str | os.PathLike[str]) -> None:
    """Write a trimesh object atomically; the format follows the suffix."""
    p = Path(path)
    with atomic_output(p) as tmp:
        data = mesh.export(file_type=p.suffix.lower().lstrip("."))
        tmp.write_bytes(data if isinstance(data, bytes) else data.encode())
