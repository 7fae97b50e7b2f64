"""How values show themselves: LaTeX (pmatrix, as the course writes them), HTML, and ``explain``.

The formatting of arrays is :mod:`xyzw.arrays.format`, which the types call; this module adds ``explain``."""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays.format import fmt, latex_array

_fmt = fmt


def repr_latex(value: Any) -> str | None:
    """The value's ``_repr_latex_`` (single values only; batches show as HTML)."""
    method = getattr(value, "_repr_latex_", None)
    return None if method is None else method()  # type: ignore[no-any-return]


def repr_html(value: Any) -> str | None:
    """The value's ``_repr_html_`` (a compact table for batches)."""
    method = getattr(value, "_repr_html_", None)
    return None if method is None else method()  # type: ignore[no-any-return]


def explain(expression: str, latex: bool = False, *, degrees: bool = False, radians: bool = False) -> str:
    """What ``xyzw explain`` prints: the composed matrix, its kind, decomposition, inverse and basis
    (``degrees`` and ``radians`` as in :func:`xyzw.expr.parse`)."""
    from xyzw.interop.expr import parse
    from xyzw.types.transform_kind import TransformKind as K

    T = parse(expression, degrees=degrees, radians=radians)
    rules = {
        K.IDENTITY: "the identity is its own inverse",
        K.TRANSLATION: "rule 2: negate the translation",
        K.ROTATION: "rule 1: the inverse of a rotation is its transpose",
        K.SCALE: "rule 3: reciprocal scale factors",
        K.RIGID: "rules 1, 2, 4: [R t]⁻¹ = [Rᵀ, −Rᵀt]",
        K.SIMILARITY: "[sR t]⁻¹ = [Rᵀ/s, −Rᵀt/s]",
        K.ORTHOGONAL: "[Q t]⁻¹ = [Qᵀ, −Qᵀt] (Q may reflect)",
        K.AFFINE: "the general inverse: minors → cofactors → adjugate ÷ determinant",
    }
    lines = []
    M = np.round(np.asarray(T.matrix), 12) + 0.0
    if latex:
        lines.append(f"M = {latex_array(M)}")
    else:
        lines += ["matrix:", _block(M)]
    lines.append(f"kind: {T.kind.value}")
    try:
        d = T.decompose()
        axis, angle = d.rotation.as_axis_angle()
        lines.append(
            f"decomposition: translation {_vec(d.translation)}, rotation {np.degrees(float(angle)):.6g}° about {_vec(axis)}, "
            f"scale {_vec(d.scale)}, shear {_vec(d.shear)}"
        )
        inv = np.round(np.asarray(T.inverse().matrix), 12) + 0.0
        lines.append(f"inverse ({rules[T.kind]}):")
        lines.append(f"M^{{-1}} = {latex_array(inv)}" if latex else _block(inv))
    except ValueError as exc:
        lines.append(f"decomposition and inverse: none ({str(exc).splitlines()[0]})")
    names = "ijk"
    for name, b in zip(names, T.basis, strict=True):
        lines.append(f"M {name} = {latex_array(b.array) if latex else _vec(b.array)}")
    return "\n".join(lines)


def _vec(v: Any) -> str:
    return "(" + ", ".join(_fmt(x, 6) for x in np.asarray(v, dtype=float) + 0.0) + ")"


def _block(m: Any) -> str:
    return np.array2string(m, precision=6, suppress_small=True, separator="  ", max_line_width=160)
