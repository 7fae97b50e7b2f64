"""Arrays as text for people: LaTeX ``pmatrix`` (a vector as a column, as the course writes it) and the
compact HTML table of a batch. It formats arrays and knows no value type: each type's ``_repr_latex_`` and
``_repr_html_`` call these."""

from __future__ import annotations

from typing import Any

import numpy as np


def fmt(x: Any, digits: int = 6) -> str:
    """One number: an integer where it is one to ``digits`` places, else ``digits`` significant digits."""
    v = float(x)
    if v == 0:
        return "0"
    if abs(v - round(v)) < 10 ** (-digits) and abs(v) < 1e6:
        return str(round(v))
    return f"{v:.{digits}g}"


def nsimplify_matrix(m: Any) -> Any:
    """Numbers to exact forms where they are (√3/2, π/6), as a sympy Matrix: readable LaTeX for numeric
    matrices. A vector becomes a column, as the course writes it. Needs sympy."""
    import sympy as sp

    a = np.asarray(m, dtype=float)
    rows = [
        [sp.nsimplify(float(x), [sp.pi], tolerance=1e-10, rational=False) if abs(x) > 1e-14 else sp.Integer(0) for x in row]
        for row in np.atleast_2d(a)
    ]
    M = sp.Matrix(rows)
    return M.T if a.ndim == 1 else M


def latex_array(a: Any, digits: int = 6) -> str:
    """A vector or matrix as a LaTeX ``pmatrix`` (a vector as a column, as the course writes it).

    With sympy installed the entries go through the symbolic path, so √3/2
    prints as ``\\frac{\\sqrt{3}}{2}``; without it, as decimals.
    """
    m = np.asarray(a, dtype=float)
    if m.ndim in (1, 2) and m.size <= 64:
        try:
            import sympy

            return str(sympy.latex(nsimplify_matrix(m), mat_str="pmatrix", mat_delim=""))
        except ImportError:
            pass
    if m.ndim == 0:
        return fmt(m, digits)
    if m.ndim == 1:
        m = m[:, None]
    rows = [" & ".join(fmt(x, digits) for x in row) for row in m]
    return "\\begin{pmatrix} " + " \\\\ ".join(rows) + " \\end{pmatrix}"


def latex_quaternion(wxyz: Any) -> str:
    """``[w (x, y, z)]``, the course's ``[w v]``."""
    w, x, y, z = (float(c) for c in np.asarray(wxyz))
    return f"[{fmt(w)} \\;\\; ({fmt(x)}, {fmt(y)}, {fmt(z)})]"


def html_batch(type_name: str, shape: tuple[int, ...], arr: Any, extra: str = "") -> str | None:
    """A compact ``_repr_html_`` for a batch: type, batch shape, dtype and the first rows (None for one value)."""
    if shape == ():
        return None
    a = np.asarray(arr)
    flat = a.reshape(-1, *a.shape[len(shape) :])
    n = flat.shape[0]
    rows = "".join(
        f"<tr><td>{i}</td><td><code>{np.array2string(flat[i], precision=4, suppress_small=True, max_line_width=120)}</code></td></tr>"
        for i in range(min(n, 5))
    )
    more = f"<tr><td colspan=2>… {n - 5} more</td></tr>" if n > 5 else ""
    return f"<b>{type_name}</b> batch {shape}, {a.dtype}{extra}<table>{rows}{more}</table>"
