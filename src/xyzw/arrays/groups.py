"""The rotation groups of the regular solids and the cyclic and dihedral groups, as unit quaternions
(``Rotation.create_group``, scipy's tables), and the reduction of rotations by them (``R.reduce``).

Quaternions here are in (x, y, z, w) order, as scipy lists them; ``Rotation.create_group`` reorders them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.errors import ArgumentTypeError, XyzwError

GOLDEN = (1 + np.sqrt(5)) / 2


def _tetrahedral() -> Any:
    c = 0.5
    g2 = np.array([
        [c, -c, -c, +c], [c, -c, +c, +c], [c, +c, -c, +c], [c, +c, +c, +c],
        [c, -c, -c, -c], [c, -c, +c, -c], [c, +c, -c, -c], [c, +c, +c, -c],
    ])  # fmt: skip
    return np.concatenate([np.eye(4), g2])


def _octahedral() -> Any:
    c = np.sqrt(2) / 2
    g2 = np.array([
        [+c, 0, 0, +c], [0, +c, 0, +c], [0, 0, +c, +c], [0, 0, -c, +c], [0, -c, 0, +c], [-c, 0, 0, +c],
        [0, +c, +c, 0], [0, -c, +c, 0], [+c, 0, +c, 0], [-c, 0, +c, 0], [+c, +c, 0, 0], [-c, +c, 0, 0],
    ])  # fmt: skip
    return np.concatenate([_tetrahedral(), g2])


def _icosahedral() -> Any:
    a, b, c = 0.5, 0.5 / GOLDEN, GOLDEN / 2
    g2 = np.array([
        [+a, +b, +c, 0], [+a, +b, -c, 0], [+a, +c, 0, +b], [+a, +c, 0, -b],
        [+a, -b, +c, 0], [+a, -b, -c, 0], [+a, -c, 0, +b], [+a, -c, 0, -b],
        [+a, 0, +b, +c], [+a, 0, +b, -c], [+a, 0, -b, +c], [+a, 0, -b, -c],
        [+b, +a, 0, +c], [+b, +a, 0, -c], [+b, +c, +a, 0], [+b, +c, -a, 0],
        [+b, -a, 0, +c], [+b, -a, 0, -c], [+b, -c, +a, 0], [+b, -c, -a, 0],
        [+b, 0, +c, +a], [+b, 0, +c, -a], [+b, 0, -c, +a], [+b, 0, -c, -a],
        [+c, +a, +b, 0], [+c, +a, -b, 0], [+c, +b, 0, +a], [+c, +b, 0, -a],
        [+c, -a, +b, 0], [+c, -a, -b, 0], [+c, -b, 0, +a], [+c, -b, 0, -a],
        [+c, 0, +a, +b], [+c, 0, +a, -b], [+c, 0, -a, +b], [+c, 0, -a, -b],
        [0, +a, +c, +b], [0, +a, +c, -b], [0, +a, -c, +b], [0, +a, -c, -b],
        [0, +b, +a, +c], [0, +b, +a, -c], [0, +b, -a, +c], [0, +b, -a, -c],
        [0, +c, +b, +a], [0, +c, +b, -a], [0, +c, -b, +a], [0, +c, -b, -a],
    ])  # fmt: skip
    return np.concatenate([_tetrahedral(), g2])


def _cyclic(n: int, axis: int) -> Any:
    theta = np.linspace(0, 2 * np.pi, n, endpoint=False)
    q = np.zeros((n, 4))
    q[:, axis] = np.sin(theta / 2)
    q[:, 3] = np.cos(theta / 2)
    return q


def _dicyclic(n: int, axis: int) -> Any:
    theta = np.linspace(0, np.pi, n, endpoint=False)
    axes = np.roll(np.stack([np.zeros(n), np.cos(theta), np.sin(theta)], axis=1), axis, axis=1)
    # half turns about axes perpendicular to `axis`, as the exponential map gives them (w = cos(π/2))
    flips = np.concatenate([axes * np.sin(np.pi / 2), np.full((n, 1), np.cos(np.pi / 2))], axis=1)
    turns = _cyclic(n, axis)
    turns[turns[:, 3] < 0] *= -1  # through the rotation vector, as scipy makes them: w ≥ 0
    return np.concatenate([turns, flips])


def group_xyzw(name: str, axis: str = "Z") -> Any:
    """The quaternions (x, y, z, w) of the group ``"I"``, ``"O"``, ``"T"``, ``"Cn"`` or ``"Dn"``."""
    group = name
    if not isinstance(group, str):
        raise ArgumentTypeError(f"`name` must be a string ('I', 'O', 'T', 'Cn' or 'Dn'), got {type(group).__name__}")
    if not isinstance(axis, str) or axis.upper() not in ("X", "Y", "Z"):
        raise XyzwError(f"`axis` must be one of 'X', 'Y', 'Z' (any case), got {axis!r}")
    ax = "XYZ".index(axis.upper())
    if group in ("I", "O", "T"):
        return {"I": _icosahedral, "O": _octahedral, "T": _tetrahedral}[group]()
    if group[:1] in ("C", "D") and group[1:].isdigit():
        n = int(group[1:])
        if n < 1:
            raise XyzwError(f"Group order must be positive: `name` {group!r} asks for order {group[1:]}")
        return _cyclic(n, ax) if group[0] == "C" else _dicyclic(n, ax)
    raise XyzwError(f"`name` must be one of 'I', 'O', 'T', 'Dn', 'Cn' (n a positive integer), got {group!r}")


def reduce_wxyz(p: Any, left: Any, right: Any) -> tuple[Any, Any, Any]:
    """q = l p r with l, r from ``left`` ``(L, 4)`` and ``right`` ``(R, 4)`` (wxyz; None: the identity)
    chosen so that q turns the least (the largest |w|); returns (q, left indices, right indices)."""
    p2 = np.atleast_2d(p)
    ls = np.array([[1.0, 0, 0, 0]]) if left is None else np.atleast_2d(left)
    rs = np.array([[1.0, 0, 0, 0]]) if right is None else np.atleast_2d(right)

    def mul(a: Any, b: Any) -> Any:
        aw, av, bw, bv = a[..., 0], a[..., 1:], b[..., 0], b[..., 1:]
        w = aw * bw - np.sum(av * bv, axis=-1)
        v = aw[..., None] * bv + bw[..., None] * av + np.cross(av, bv)
        return np.concatenate([w[..., None], v], axis=-1)

    # the scalar part of l p r, term by term in scipy's order (so that ties between equally small
    # results are broken the same way): l_w p_w r_w − l_w p·r − p_w l·r − r_w l·p − (l × p)·r
    lw, lv, pw, pv, rw, rv = ls[:, 0], ls[:, 1:], p2[:, 0], p2[:, 1:], rs[:, 0], rs[:, 1:]
    term1 = lw[:, None, None] * pw[None, :, None] * rw[None, None, :]
    term2 = lw[:, None, None] * np.sum(pv[:, None, :] * rv[None, :, :], axis=-1)[None, :, :]
    term3 = pw[None, :, None] * np.sum(lv[:, None, :] * rv[None, :, :], axis=-1)[:, None, :]
    term4 = rw[None, None, :] * np.sum(lv[:, None, :] * pv[None, :, :], axis=-1)[:, :, None]
    term5 = np.sum(np.cross(lv[:, None, :], pv[None, :, :])[:, :, None, :] * rv[None, None, :, :], axis=-1)
    w = np.abs(term1 - term2 - term3 - term4 - term5)  # (L, N, R)
    best = np.argmax(np.moveaxis(w, 1, 0).reshape(len(p2), -1), axis=1)
    li, ri = best // len(rs), best % len(rs)
    q = mul(ls[li], mul(p2, rs[ri]))
    return q, li, ri
