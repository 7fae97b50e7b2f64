"""Square matrices as plain ``(..., n, n)`` arrays, n = 2, 3, 4 (API §2).

The inverse is the course's method of cofactors, written as one closed-form
kernel: matrix of minors → matrix of cofactors → adjugate → divide by the
determinant. Singularity is judged by conditioning, never by ``det == 0``:
an element is singular when its 1-norm condition number exceeds
``1 / (n · eps)``.

>>> import numpy as np, xyzw as xw
>>> xw.linalg.det(np.array([[2.0, 0.0], [0.0, 3.0]]))
np.float64(6.0)
>>> xw.linalg.inverse(np.diag([2.0, 4.0, 5.0]))
array([[0.5 , 0.  , 0.  ],
       [0.  , 0.25, 0.  ],
       [0.  , 0.  , 0.2 ]])
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import Traced, call, traced
from xyzw.backend.values import packed, readonly
from xyzw.errors import ShapeError, SingularMatrixError, format_indices
from xyzw.kernels import mat as _mat
from xyzw.kernels import num

__all__ = [
    "Classification",
    "adjugate",
    "classify",
    "cofactors",
    "condition_number",
    "det",
    "inverse",
    "is_rotation",
    "minors",
    "orthonormalize",
    "transpose",
]


def _square(m: Any, name: str = "m", sizes: tuple[int, ...] = (2, 3, 4)) -> Any:
    a = _checks.float_array(m, name, keep=False)
    if a.ndim < 2 or a.shape[-1] != a.shape[-2] or a.shape[-1] not in sizes:
        want = " or ".join(f"(..., {n}, {n})" for n in sizes)
        raise ShapeError(f"Expected `{name}` to have shape {want}, got {tuple(a.shape)}")
    return a


def _run(kernel: Any, a: Any, n: int, square_out: bool = True) -> Any:
    if square_out:
        return call(kernel, a, n=n, matrix=(True,), trailing=(n, n))
    return call(kernel, a, n=n, matrix=(True,), out="scalar")


def det(m: Any) -> Any:
    """The determinant of each matrix, of the batch shape."""
    a = _square(m)
    return _run(_mat.det, a, a.shape[-1], square_out=False)


def minors(m: Any) -> Any:
    """The matrix of minors: (i, j) is the determinant without row i and column j."""
    a = _square(m)
    return _run(_mat.minors, a, a.shape[-1])


def cofactors(m: Any) -> Any:
    """The matrix of cofactors: the minors times (−1)^(i+j)."""
    a = _square(m)
    return _run(_mat.cofactors, a, a.shape[-1])


def adjugate(m: Any) -> Any:
    """The adjugate (classical adjoint): the transpose of the cofactor matrix."""
    a = _square(m)
    return _run(_mat.adjugate, a, a.shape[-1])


def transpose(m: Any) -> Any:
    """The transpose of each matrix."""
    a = _square(m)
    return _run(_mat.transpose, a, a.shape[-1])


def _norm1(a: Any) -> Any:
    return np.max(np.sum(np.abs(a), axis=-2), axis=-1)


def condition_number(m: Any) -> Any:
    """The 1-norm condition number ‖A‖₁‖A⁻¹‖₁ (inf for an exactly singular matrix)."""
    a = _square(m)
    _inv, _d, cond = _inverse_unchecked(a)
    return readonly(cond)


def _inverse_unchecked(a: Any) -> tuple[Any, Any, Any]:
    n = a.shape[-1]
    xp = num.namespace(a)
    with np.errstate(all="ignore"):  # det may overflow to inf for a huge, well-conditioned matrix
        flat = call(_mat.inverse_checked, a, matrix=(True,), traced=True, n=n)
    inv = xp.reshape(flat[..., : n * n], (*flat.shape[:-1], n, n)) + 0.0  # no -0.0 from the cofactor signs
    d = flat[..., n * n]
    cond = flat[..., n * n + 1]
    if xp is np:
        d, cond = np.asarray(d), np.asarray(cond)
        cond = np.where(np.isfinite(cond), cond, np.inf)
    else:
        cond = xp.where(xp.isfinite(cond), cond, xp.asarray(float("inf"), dtype=cond.dtype))
    return inv, d, cond


def inverse(m: Any, *, name: str = "m") -> Any:
    """The inverse of each matrix by cofactors; a singular element raises.

    Raises :class:`SingularMatrixError` naming the batch indices, determinant
    and condition number when cond₁(A) > 1 / (n · eps(dtype)). On lazy arrays
    (under ``jax.jit``, Dask) the singular elements come out NaN instead.
    """
    one = _inverse_of_one_matrix(m)
    if one is not None:
        return one
    return readonly(_checked_batch_inverse(_square(m, name), name))


def _inverse_of_one_matrix(m: Any) -> Any:
    """The inverse of one finite, invertible float64 ``(n, n)`` matrix (n = 2, 3, 4), from its entries as
    Python floats through the kernel traced into one function (the extension's, where it is built); None for
    anything else, which the batch path checks and refuses with its messages."""
    if type(m) is np.ndarray and m.dtype is _F64 and m.ndim == 2 and m.shape[0] == m.shape[1]:
        n = m.shape[0]
        one = _ONE_INVERSE.get(n)
        if one is not None:
            vals = m.ravel().tolist()
            if math.isfinite(sum(vals)):
                out = one.f(*vals)
                if out[-1] <= _LIMIT[n]:
                    if not math.isfinite(sum(out[:-1])) and not all(math.isfinite(v) for v in out[:-1]):
                        raise _checks.overflow_error("mat.inverse")  # a tiny, well-conditioned matrix
                    return packed(out[:-1], (n, n))
    return None


_F64 = np.dtype(np.float64)
_ONE_INVERSE: dict[int, Traced] = {n: traced(_mat.inverse_and_condition, (n * n,), {"n": n}) for n in (2, 3, 4)}
_LIMIT = {n: 1.0 / (n * float(np.finfo(np.float64).eps)) for n in (2, 3, 4)}


def checked_inverse(a: Any, name: str) -> Any:
    """The inverse of each of the square matrices ``a``; a singular element raises (see :func:`inverse`)."""
    one = _inverse_of_one_matrix(a)  # a single matrix: on Python floats (the batch path makes a dozen small arrays)
    return one if one is not None else _checked_batch_inverse(a, name)


def _checked_batch_inverse(a: Any, name: str) -> Any:
    n = a.shape[-1]
    inv, d, cond = _inverse_unchecked(a)
    limit = 1.0 / (n * _checks.eps(a.dtype))
    bad = ~(cond <= limit)
    host_bad = _checks.host(bad)
    if host_bad is None:
        return _checks.poison(inv, bad, 2)
    if np.any(host_bad):
        hc, hd = _checks.to_numpy(cond), _checks.to_numpy(d)
        idx = tuple(np.argwhere(np.atleast_1d(host_bad))[0]) if np.ndim(host_bad) else ()
        c = float(np.asarray(hc)[idx]) if np.ndim(hc) else float(hc)
        dv = float(np.asarray(hd)[idx]) if np.ndim(hd) else float(hd)
        raise SingularMatrixError(
            f"`{name}` is singular to working precision at batch index {format_indices(host_bad)}: cond ≈ {c:.3g} > {limit:.3g}, det = {dv:.6g}"
        )
    if isinstance(inv, np.ndarray):
        if not _checks.sum_is_finite(inv):  # a tiny, well-conditioned matrix: an inverse beyond the range
            _checks.raise_if_overflowed("mat.inverse", inv, 2)
        return inv.astype(a.dtype, copy=False)
    return inv


def _default_atol(a: Any) -> float:
    """How far from orthonormal a user's rotation matrix may be: max |RᵀR − I| ≤ 1e-5 (float32: 1e-4).

    RᵀR − I is about twice the deviation of the singular values from 1, so
    this accepts matrices whose axes are off by up to ~5e-6 (real calibration
    and mocap data sit at 1e-7 to 1e-6) and rejects scale, shear and garbage.
    """
    return 1e-4 if _checks.is_float32(a) else 1e-5


def orthonormalize(m: Any, method: str = "svd") -> Any:
    """The nearest orthogonal matrix (``"svd"``: the polar factor U Vᵀ) or the
    Gram–Schmidt orthonormalisation of the columns in order (``"gram-schmidt"``, 3x3).

    Repairs matrix creep; a rank-deficient matrix raises :class:`SingularMatrixError`
    (on lazy arrays it comes out NaN). A matrix with negative determinant gives
    an orthogonal matrix that reflects.
    """
    a = _square(m, "m", (2, 3))
    n = a.shape[-1]
    if method not in ("svd", "gram-schmidt"):
        raise ValueError(f"`method` must be 'svd' or 'gram-schmidt', got {method!r}")
    if method == "gram-schmidt" and n != 3:
        raise ShapeError(f"method='gram-schmidt' takes (..., 3, 3) matrices, got {tuple(a.shape)}")
    if _checks.is_dask(a):  # per chunk, on NumPy blocks of whole matrices
        from xyzw.backend.dask_blocks import map_matrices

        return map_matrices(a, lambda b: orthonormalize(b, method=method), tuple(a.shape[-2:]))
    host = _checks.host(a)
    if host is not None:
        u, sv, vt = np.linalg.svd(host)
        bad = sv[..., -1] <= n * _checks.eps(a.dtype) * sv[..., 0]
        if np.any(bad):
            why = "no unique nearest orthogonal matrix" if method == "svd" else "its columns are not independent"
            raise SingularMatrixError(f"`m` is rank-deficient at batch index {format_indices(bad)}: {why}")
        if method == "svd" and isinstance(a, np.ndarray):
            return readonly((u @ vt).astype(a.dtype, copy=False))
    if method == "gram-schmidt":
        return call(_mat.gram_schmidt3_q, a, matrix=(True,), trailing=(3, 3))
    # other namespaces: a 2x2 in closed form; a 3x3 by Newton's iteration, differentiable
    # (an SVD's gradient is NaN at repeated singular values, i.e. at every rotation)
    out = call(_mat.polar2, a, matrix=(True,), trailing=(2, 2)) if n == 2 else _polar(a, steps=10, scaled=True)
    if host is None:  # lazy: rank-deficient elements come out NaN
        _inv, _d, cond = _inverse_unchecked(a)
        out = _checks.poison(out, ~(cond <= 1.0 / (n * _checks.eps(a.dtype))), 2)
    return readonly(out)


def _polar(a: Any, *, steps: int, scaled: bool) -> Any:
    """The orthogonal polar factor of non-singular matrices in any array namespace, by Newton's
    iteration X ← (γX + X⁻ᵀ/γ)/2, with Higham's scaling γ = √(‖X⁻¹‖_F/‖X‖_F) when ``scaled``.

    An orthogonal matrix is a fixed point, so its derivative there is exact (an
    SVD's gradient is NaN at repeated singular values, i.e. at every rotation).
    From a matrix within 1e-5 of orthogonal three unscaled steps reach working
    precision; ten scaled steps reach it from any conditioning up to 1e12. Written
    with whole-matrix operations: unrolled component by component, the gradient of
    ten steps takes XLA minutes to compile.
    """
    xp = num.namespace(a)
    x = a
    for _ in range(steps):
        inv_t = xp.matrix_transpose(xp.linalg.inv(x))
        if scaled:
            g = xp.sqrt(xp.sqrt(xp.sum(inv_t * inv_t, axis=(-2, -1))) / xp.sqrt(xp.sum(x * x, axis=(-2, -1))))[..., None, None]
            x = (g * x + inv_t / g) * 0.5
        else:
            x = (x + inv_t) * 0.5
    return x


def rotation_measures(a: Any) -> tuple[Any, Any]:
    """(det A, max |AᵀA − I|) per matrix: how far each is from a proper rotation.

    NumPy input gives host NumPy arrays (float64); other arrays stay in their
    namespace. 3x3 matrices go through the ``rotation_check`` kernel (compiled for
    NumPy batches); huge entries measure as an infinite error, never NaN.
    """
    n = a.shape[-1]
    if not isinstance(a, np.ndarray):
        if n == 3:
            checks = call(_mat.rotation_check, a, matrix=(True,))
            xp = num.namespace(a)
            err = checks[..., 1]
            return checks[..., 0], xp.where(xp.isnan(err), xp.asarray(float("inf"), dtype=err.dtype), err)
        a = _checks.to_numpy(a)
    host = a.astype(np.float64, copy=False)
    with np.errstate(all="ignore"):
        if n == 3:
            checks = call(_mat.rotation_check, host, matrix=(True,))
            d, err = np.asarray(checks[..., 0]), np.asarray(checks[..., 1])
        else:
            g = np.swapaxes(host, -1, -2) @ host - np.eye(n)
            err = np.max(np.abs(g.reshape(*g.shape[:-2], n * n)), axis=-1) if host.size else np.zeros(host.shape[:-2])
            d = np.linalg.det(host) if host.size else np.zeros(host.shape[:-2])
    return d, np.where(np.isnan(err), np.inf, err)


def orthonormality_error(a: Any) -> Any:
    """max |AᵀA − I| per matrix."""
    return rotation_measures(a)[1]


def is_rotation(m: Any, atol: float | None = None) -> Any:
    """True per matrix when max |MᵀM − I| ≤ atol and det M > 0.

    ``atol`` defaults to 1e-5 (float64) / 1e-4 (float32) on max |MᵀM − I|,
    the validation tolerance for matrices from user data.
    """
    a = _square(m, "m", (2, 3))
    tol = _default_atol(a) if atol is None else float(atol)
    d, err = rotation_measures(a)
    ok = (err <= tol) & (d > 0)
    return readonly(np.asarray(ok) if isinstance(ok, np.ndarray | np.bool_) else ok)


class Classification:
    """Per-element flags describing what a 3x3 (linear) or 4x4 (affine) matrix does.

    With L the linear part, its polar decomposition L = Q P and QR
    decomposition L = Q K D (K unit upper triangular):
    ``orthogonal``: LᵀL = I; ``reflection``: det L < 0; ``rotation``: orthogonal,
    det > 0 and no translation; ``rigid``: orthogonal with det > 0;
    ``uniform_scale``: L = s Q with s ≠ 1; ``nonuniform_scale``: the singular values
    of L differ; ``skew``: LᵀL is not diagonal (K ≠ I); ``translation``: t ≠ 0;
    ``singular``: rank-deficient; ``projective``: a 4x4 whose last row is not 0 0 0 1.

    The flags are read-only; two classifications are equal when every flag is. (A plain class, not a
    dataclass, so that ``import xyzw`` need not import ``dataclasses``.)
    """

    __slots__ = _FLAGS = (
        "orthogonal",
        "reflection",
        "rotation",
        "rigid",
        "uniform_scale",
        "nonuniform_scale",
        "skew",
        "translation",
        "singular",
        "projective",
    )
    orthogonal: Any
    reflection: Any
    rotation: Any
    rigid: Any
    uniform_scale: Any
    nonuniform_scale: Any
    skew: Any
    translation: Any
    singular: Any
    projective: Any

    def __init__(
        self,
        orthogonal: Any,
        reflection: Any,
        rotation: Any,
        rigid: Any,
        uniform_scale: Any,
        nonuniform_scale: Any,
        skew: Any,
        translation: Any,
        singular: Any,
        projective: Any,
    ) -> None:
        flags = (orthogonal, reflection, rotation, rigid, uniform_scale, nonuniform_scale, skew, translation, singular, projective)
        for name, value in zip(self._FLAGS, flags, strict=True):
            object.__setattr__(self, name, value)

    def __reduce__(self) -> tuple[type, tuple[Any, ...]]:
        return Classification, tuple(getattr(self, f) for f in self._FLAGS)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Classification is read-only: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Classification is read-only: cannot delete {name!r}")

    def __eq__(self, other: object) -> bool:
        if type(other) is not Classification:
            return NotImplemented
        return all(np.array_equal(getattr(self, f), getattr(other, f)) for f in self._FLAGS)

    __hash__ = None  # type: ignore[assignment]  # the flags are arrays

    def __repr__(self) -> str:
        return "Classification(" + ", ".join(f"{f}={getattr(self, f)!r}" for f in self._FLAGS) + ")"


def classify(m: Any, atol: float | None = None) -> Classification:
    """Classify each 3x3 or 4x4 matrix (see :class:`Classification`).

    ``atol`` defaults to 64 · eps(dtype) relative to the matrix scale, so that
    the flags hold to working precision.
    """
    a = _square(m, "m", (3, 4))
    _checks.require_concrete(a, "classify")
    return classify_array(_checks.to_numpy(a), atol)


def classify_array(host: Any, atol: float | None) -> Classification:
    n = host.shape[-1]
    e = _checks.eps(host.dtype)
    raw = host[..., :3, :3].astype(np.float64)
    scale = (
        np.maximum(np.max(np.abs(raw.reshape(*raw.shape[:-2], 9)), axis=-1), np.finfo(np.float64).tiny)
        if raw.size
        else np.ones(raw.shape[:-2])
    )
    # judge shape on the matrix scaled to a largest entry of 1, so huge and tiny matrices neither overflow nor underflow
    lin = raw / scale[..., None, None]
    tol = 64 * e if atol is None else float(atol)
    if n == 4:
        last = host[..., 3, :]
        projective = np.any(np.abs(last - np.array([0, 0, 0, 1.0])) > tol, axis=-1)
        t = host[..., :3, 3]
        translation = np.any(np.abs(t) > tol * np.maximum(1.0, np.max(np.abs(t), axis=-1, keepdims=True)), axis=-1)
    else:
        projective = np.zeros(host.shape[:-2], dtype=bool)
        translation = np.zeros(host.shape[:-2], dtype=bool)
    sv = np.linalg.svd(lin, compute_uv=False)
    singular = sv[..., -1] <= 3 * e * sv[..., 0]
    d = np.linalg.det(lin)
    gram = np.swapaxes(lin, -1, -2) @ lin
    off = np.abs(gram - gram * np.eye(3)).reshape(*gram.shape[:-2], 9).max(axis=-1) if gram.size else np.zeros(gram.shape[:-2])
    skew = off > tol
    uniform = (sv[..., 0] - sv[..., -1]) <= tol * sv[..., 0]
    with np.errstate(over="ignore"):
        unit = np.abs(sv * scale[..., None] - 1.0).max(axis=-1) <= tol if sv.size else np.zeros(sv.shape[:-1], dtype=bool)
    orthogonal = unit & ~singular
    reflection = d < 0
    rigid = orthogonal & ~reflection
    rotation = rigid & ~translation
    return Classification(
        orthogonal=orthogonal & ~projective,
        reflection=reflection,
        rotation=rotation & ~projective,
        rigid=rigid & ~projective,
        uniform_scale=uniform & ~unit & ~singular,
        nonuniform_scale=~uniform,
        skew=skew,
        translation=translation,
        singular=singular,
        projective=projective,
    )
