"""Assertions and Hypothesis strategies for users' own tests (and ours).

Rotations are compared by the angle between them, so q and −q are equal;
tolerances scale with the dtype. The strategies need Hypothesis
(a test-only dependency), imported when first used.

>>> import numpy as np, xyzw as xw
>>> from xyzw.testing import assert_rotations_close
>>> q = xw.Rotation.about_z(0.3)
>>> assert_rotations_close(q, xw.Rotation.from_quat_wxyz(-np.asarray(q.wxyz)))
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform

__all__ = [
    "TRICKY_ANGLES",
    "angles",
    "assert_rotations_close",
    "assert_transforms_close",
    "batch_shapes",
    "quaternions",
    "rotations",
    "transforms",
]

TRICKY_ANGLES = (0.0, -0.0, 1e-300, 1e-12, 1e-8, 1e-4, np.pi / 2, -np.pi / 2, np.pi, -np.pi, np.pi - 1e-8, np.pi - 1e-12, 2 * np.pi, 7.0)


def _rotation_tol(*dtypes: Any) -> float:
    return 1e-5 if any(_checks.eps(d) > 1e-10 for d in dtypes) else 1e-10


def assert_rotations_close(actual: Rotation, desired: Rotation, atol: float | None = None) -> None:
    """Fail unless every pair is within ``atol`` radians (default 1e-10, or 1e-5 with float32), q ≡ −q."""
    if not isinstance(actual, Rotation) or not isinstance(desired, Rotation):
        raise TypeError("assert_rotations_close compares two xyzw.Rotation values")
    tol = _rotation_tol(actual.dtype, desired.dtype) if atol is None else float(atol)
    ang = np.asarray(_checks.to_numpy(actual.angle_to(desired)), dtype=np.float64)
    if ang.size and not np.all(ang <= tol):
        i = np.unravel_index(int(np.argmax(np.where(np.isnan(ang), np.inf, ang))), ang.shape) if ang.ndim else ()
        raise AssertionError(
            f"rotations differ by {float(np.max(ang)):.3g} rad at batch index {tuple(int(v) for v in i)} (atol {tol:.1g} rad)"
        )


def assert_transforms_close(actual: Any, desired: Any, atol: float | None = None) -> None:
    """Fail unless the matrices agree to ``atol`` · (1 + |entry|) (default 64 eps of the dtype).

    Rotations are accepted too and compared as rotations (double cover aware).
    """
    if isinstance(actual, Rotation) and isinstance(desired, Rotation):
        assert_rotations_close(actual, desired, atol)
        return
    a = _checks.to_numpy(actual.matrix if isinstance(actual, Transform) else np.asarray(actual, dtype=float))
    d = _checks.to_numpy(desired.matrix if isinstance(desired, Transform) else np.asarray(desired, dtype=float))
    try:
        a, d = np.broadcast_arrays(a, d)
    except ValueError:
        raise AssertionError(f"transforms have incompatible shapes {np.shape(a)} and {np.shape(d)}") from None
    tol = 64 * max(_checks.eps(a.dtype), _checks.eps(d.dtype)) if atol is None else float(atol)
    err = np.abs(a.astype(np.float64) - d.astype(np.float64)) / (1 + np.abs(d.astype(np.float64)))
    if err.size and not np.all(err <= tol):
        raise AssertionError(f"transforms differ: worst scaled error {float(np.nanmax(err)):.3g} > {tol:.1g}")


# --- Hypothesis strategies ----------------------------------------------------------------------------
def _st() -> Any:
    try:
        from hypothesis import strategies
    except ImportError:
        raise ImportError("the strategies of xyzw.testing need hypothesis: pip install hypothesis") from None
    return strategies


def batch_shapes() -> Any:
    """Batch shapes: a single value, a short batch, and a 2-D batch."""
    return _st().sampled_from([(), (1,), (5,), (2, 3)])


def angles() -> Any:
    """Angles in radians: the tricky ones (0, ±0.0, tiny, ±π/2, ±π, π − δ, 2π) and uniform ones."""
    st = _st()
    return st.one_of(st.sampled_from(TRICKY_ANGLES), st.floats(-10, 10, allow_nan=False, allow_infinity=False))


def quaternions(shape: tuple[int, ...] | None = None) -> Any:
    """Non-zero quaternion arrays ``(*shape, 4)``: random, axis-aligned ±1 with signed zeros, and tiny or huge scales."""
    st = _st()

    @st.composite  # type: ignore[untyped-decorator]
    def build(draw: Any) -> Any:
        from hypothesis.extra import numpy as hnp

        sh = draw(batch_shapes()) if shape is None else shape
        kind = draw(st.sampled_from(["random", "axis", "scaled"]))
        if kind == "axis":
            q = np.zeros((*sh, 4)) * draw(st.sampled_from([1.0, -1.0]))
            q[..., draw(st.integers(0, 3))] = draw(st.sampled_from([1.0, -1.0]))
            return q
        q = draw(hnp.arrays(np.float64, (*sh, 4), elements=st.floats(-1, 1, allow_nan=False, width=64)))
        q = np.where(np.all(np.abs(q) < 1e-3, axis=-1, keepdims=True), np.array([1.0, 0, 0, 0]), q)
        if kind == "scaled":
            q = q * draw(st.sampled_from([1e-150, 1e-10, 1.0, 1e10, 1e150]))
        return q

    return build()


def rotations(shape: tuple[int, ...] | None = None) -> Any:
    """Rotations built from :func:`quaternions`."""
    return quaternions(shape).map(Rotation.from_quat_wxyz)


def transforms(shape: tuple[int, ...] | None = None) -> Any:
    """Transforms of every kind (identity … affine with shear), of one batch shape."""
    st = _st()

    @st.composite  # type: ignore[untyped-decorator]
    def build(draw: Any) -> Any:
        from hypothesis.extra import numpy as hnp

        sh = draw(batch_shapes()) if shape is None else shape
        kind = draw(st.sampled_from(["identity", "translation", "rotation", "scale", "rigid", "similarity", "orthogonal", "affine"]))
        t = draw(hnp.arrays(np.float64, (*sh, 3), elements=st.floats(-100, 100, allow_nan=False, width=64)))
        R = Transform.from_rotation(draw(rotations(sh)))
        T = Transform.from_translation(t)
        if kind == "identity":
            return Transform.identity(sh)
        if kind == "translation":
            return T
        if kind == "rotation":
            return R
        if kind == "scale":
            s = draw(hnp.arrays(np.float64, (*sh, 3), elements=st.floats(0.1, 10, width=64))) * draw(st.sampled_from([1.0, -1.0]))
            return Transform.from_scaling(s)
        if kind == "rigid":
            return T @ R
        if kind == "similarity":
            return T @ R @ Transform.from_scaling(draw(st.floats(0.1, 10, width=64)))
        if kind == "orthogonal":
            return T @ R @ Transform.from_scaling([-1.0, 1.0, 1.0])
        s = draw(hnp.arrays(np.float64, (*sh, 3), elements=st.floats(0.2, 5, width=64)))
        return T @ R @ Transform.from_shear(xy=draw(st.floats(-2, 2, width=64))) @ Transform.from_scaling(s)

    return build()
