"""Z-buffered rasterisation of triangles and lines with NumPy (no Python loop per pixel).

Each triangle's bounding box becomes candidate pixels in one vectorised
pass; barycentric coordinates decide coverage, depth interpolates linearly
in screen space (NDC z is affine there), and the nearest fragment per pixel
wins by a stable sort.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from xyzw.errors import ResourceLimitError

_CHUNK = 4_000_000  # candidate pixels per pass: bounds memory for large triangles
BYTES_PER_PIXEL = 64  # colour (3 float64), depth (float64), the uint8 image and the temporaries of making it
_CANDIDATE_BYTES = 48  # per candidate pixel of one pass: coordinates, weights, depth, keys


def estimate_bytes(width: int, height: int) -> int:
    """The memory a raster of ``width`` x ``height`` pixels needs at most, in bytes (an estimate)."""
    n = int(width) * int(height)
    return n * BYTES_PER_PIXEL + min(n, _CHUNK) * _CANDIDATE_BYTES


def available_bytes() -> int | None:
    """The memory the system can give without swapping (Linux's MemAvailable, else free pages); None if unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return None


def parse_bytes(text: str | int | float) -> int:
    """``"2G"``, ``"500M"``, ``"64k"`` or a number of bytes (binary units: 1k = 1024)."""
    if isinstance(text, (int, float)):
        value = float(text)
    else:
        t = str(text).strip().upper().removesuffix("B").removesuffix("I")
        units = {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}
        mult = units.get(t[-1:], 1)
        try:
            value = float(t[:-1] if t[-1:] in units else t) * mult
        except ValueError:
            raise ValueError(f"`max_memory` must be a size such as 2G, 500M or 1048576, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise ValueError(f"`max_memory` must be a positive size, got {text!r}")
    return int(value)


def check_raster_size(width: int, height: int, max_memory: str | int | float | None = None) -> None:
    """Refuse, before allocating, a raster whose estimated memory exceeds ``max_memory`` (bytes or ``"2G"``;
    by default half the memory the system has available), with the estimate in the message."""
    need = estimate_bytes(width, height)
    if max_memory is None:
        avail = available_bytes()
        if avail is None:
            return
        limit, what = avail // 2, f"half the available memory ({_size(avail)})"
    else:
        limit = parse_bytes(max_memory)
        what = f"the limit max_memory={_size(limit)}"
    if need > limit:
        raise ResourceLimitError(
            f"a {width}x{height} image needs about {_size(need)}, more than {what}; "
            f"render a smaller image or raise the limit (`max_memory`, or --max-memory in `xyzw render`)"
        )


def _size(n: int) -> str:
    for unit, k in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("kB", 2**10)):
        if n >= k:
            return f"{n / k:.1f} {unit}"
    return f"{n} B"


class Canvas:
    """An RGB image ``(height, width, 3)`` in [0, 1] with a depth buffer."""

    def __init__(self, width: int, height: int, background: Any = (1.0, 1.0, 1.0), *, nearer_is_smaller: bool = True) -> None:
        self.width, self.height = int(width), int(height)
        self.color = np.empty((self.height, self.width, 3))
        self.color[:] = np.asarray(background, float)
        self.sign = 1.0 if nearer_is_smaller else -1.0
        self.depth = np.full((self.height, self.width), np.inf)  # stores sign * depth

    def image(self) -> Any:
        """The picture as ``uint8`` ``(height, width, 3)``."""
        return (np.clip(self.color, 0, 1) * 255 + 0.5).astype(np.uint8)

    def _resolve(self, pix: Any, depth: Any, colors: Any) -> None:
        """Keep, per pixel, the nearest fragment, then z-test against the buffer."""
        if len(pix) == 0:
            return
        key = pix[:, 1] * self.width + pix[:, 0]
        order = np.lexsort((depth, key))
        key, depth, colors = key[order], depth[order], colors[order]
        first = np.ones(len(key), dtype=bool)
        first[1:] = key[1:] != key[:-1]
        key, depth, colors = key[first], depth[first], colors[first]
        flat_depth = self.depth.reshape(-1)
        win = depth < flat_depth[key]
        flat_depth[key[win]] = depth[win]
        self.color.reshape(-1, 3)[key[win]] = colors[win]

    def triangles(self, screen: Any, colors: Any) -> None:
        """Fill triangles given as ``(T, 3, 3)`` screen coordinates (x_px, y_px, depth)."""
        s = np.asarray(screen, dtype=float)
        if len(s) == 0:
            return
        x, y, z = s[..., 0], s[..., 1], s[..., 2] * self.sign
        area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
        x0 = np.clip(np.floor(x.min(axis=1) - 0.5), 0, self.width - 1).astype(np.int64)
        x1 = np.clip(np.ceil(x.max(axis=1) - 0.5), 0, self.width - 1).astype(np.int64)
        y0 = np.clip(np.floor(y.min(axis=1) - 0.5), 0, self.height - 1).astype(np.int64)
        y1 = np.clip(np.ceil(y.max(axis=1) - 0.5), 0, self.height - 1).astype(np.int64)
        onscreen = (x.max(axis=1) >= 0) & (x.min(axis=1) <= self.width) & (y.max(axis=1) >= 0) & (y.min(axis=1) <= self.height)
        ok = (area != 0) & np.isfinite(area) & onscreen & np.all(np.isfinite(s.reshape(len(s), -1)), axis=1)
        ids = np.nonzero(ok)[0]
        w = x1 - x0 + 1
        h = y1 - y0 + 1
        n = w * h
        start = 0
        while start < len(ids):
            # a batch of triangles whose candidate pixels fit the chunk budget
            cum = np.cumsum(n[ids[start:]])
            stop = start + max(1, int(np.searchsorted(cum, _CHUNK, side="right")))
            self._fill(ids[start:stop], x, y, z, area, x0, y0, w, n, colors)
            start = stop

    def _fill(self, ids: Any, x: Any, y: Any, z: Any, area: Any, x0: Any, y0: Any, w: Any, n: Any, colors: Any) -> None:
        counts = n[ids]
        tri = np.repeat(ids, counts)
        offs = np.arange(len(tri)) - np.repeat(np.cumsum(counts) - counts, counts)
        px = x0[tri] + offs % w[tri]
        py = y0[tri] + offs // w[tri]
        cx, cy = px + 0.5, py + 0.5
        xa, xb, xc = x[tri, 0], x[tri, 1], x[tri, 2]
        ya, yb, yc = y[tri, 0], y[tri, 1], y[tri, 2]
        inv = 1.0 / area[tri]
        b0 = ((xb - cx) * (yc - cy) - (xc - cx) * (yb - cy)) * inv
        b1 = ((xc - cx) * (ya - cy) - (xa - cx) * (yc - cy)) * inv
        b2 = 1.0 - b0 - b1
        eps = -1e-9
        inside = (b0 >= eps) & (b1 >= eps) & (b2 >= eps)
        depth = b0 * z[tri, 0] + b1 * z[tri, 1] + b2 * z[tri, 2]
        sel = inside
        pix = np.stack([px[sel], py[sel]], axis=1)
        self._resolve(pix, depth[sel], np.asarray(colors)[tri[sel]])

    def lines(self, screen: Any, colors: Any, *, width: int = 1, depth_test: bool = True, bias: float = 1e-4) -> None:
        """Draw segments ``(N, 2, 3)`` in screen coordinates, sampled every half pixel."""
        s = np.asarray(screen, dtype=float)
        ok = np.all(np.isfinite(s.reshape(len(s), -1)), axis=1)
        s, c = s[ok], np.asarray(colors, float)[ok]
        if len(s) == 0:
            return
        length = np.hypot(s[:, 1, 0] - s[:, 0, 0], s[:, 1, 1] - s[:, 0, 1])
        k = np.clip(np.nan_to_num(np.ceil(length * 2), posinf=0.0), 1, 8 * (self.width + self.height)).astype(np.int64)
        seg = np.repeat(np.arange(len(s)), k + 1)
        t = (np.arange(len(seg)) - np.repeat(np.cumsum(k + 1) - (k + 1), k + 1)) / np.repeat(k, k + 1)
        p = s[seg, 0] + (s[seg, 1] - s[seg, 0]) * t[:, None]
        px = np.floor(p[:, 0]).astype(np.int64)
        py = np.floor(p[:, 1]).astype(np.int64)
        depth = p[:, 2] * self.sign - bias
        cols = c[seg]
        offsets = (
            [(0, 0)]
            if width <= 1
            else [(dx, dy) for dx in range(-(width // 2), width - width // 2) for dy in range(-(width // 2), width - width // 2)]
        )
        for dx, dy in offsets:
            qx, qy = px + dx, py + dy
            on = (qx >= 0) & (qx < self.width) & (qy >= 0) & (qy < self.height)
            if not depth_test:
                self.color[qy[on], qx[on]] = cols[on]
                continue
            self._resolve(np.stack([qx[on], qy[on]], axis=1), depth[on], cols[on])
