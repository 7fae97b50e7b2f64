"""The Jacobians of SO(3) and SE(3) on plain arrays (``xyzw.lie``; the conventions: docs/lie.md).

ω is a rotation vector ``(..., 3)``; ξ = (v, ω) is ``(..., 6)``, translation part first. With
perturbations on the right,

    exp(ω + δ) ≈ exp(ω) exp(Jr(ω) δ),        exp(ω + δ) ≈ exp(Jl(ω) δ) exp(ω),

and the same for SE(3). Each is exact at 0 and stable near it (Taylor series below θ = 0.1); the
``_inverse`` forms are singular at θ = 2π, the usual limit of exponential coordinates.

>>> import numpy as np, xyzw as xw
>>> xw.lie.so3_right_jacobian(np.zeros(3))
array([[1., 0., 0.],
       [0., 1., 0.],
       [0., 0., 1.]])
>>> J = xw.lie.se3_left_jacobian([1.0, 0, 0, 0, 0, 0.5])
>>> bool(np.allclose(J @ xw.lie.se3_left_jacobian_inverse([1.0, 0, 0, 0, 0, 0.5]), np.eye(6)))
True
"""

from __future__ import annotations

from typing import Any

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.kernels import lie as _lie

__all__ = [
    "se3_left_jacobian",
    "se3_left_jacobian_inverse",
    "se3_right_jacobian",
    "se3_right_jacobian_inverse",
    "so3_left_jacobian",
    "so3_left_jacobian_inverse",
    "so3_right_jacobian",
    "so3_right_jacobian_inverse",
]


def _so3(kernel: Any, omega: Any) -> Any:
    return call(kernel, _checks.float_array(omega, "omega", (3,), keep=False), trailing=(3, 3))


def _se3(kernel: Any, xi: Any) -> Any:
    return call(kernel, _checks.float_array(xi, "xi", (6,), keep=False), trailing=(6, 6))


def so3_right_jacobian(omega: Any) -> Any:
    """Jr(ω) ``(..., 3, 3)``: exp(ω + δ) ≈ exp(ω) exp(Jr(ω) δ); Jr = I − a[ω]× + b[ω]×²."""
    return _so3(_lie.so3_right_jacobian, omega)


def so3_left_jacobian(omega: Any) -> Any:
    """Jl(ω) ``(..., 3, 3)``: exp(ω + δ) ≈ exp(Jl(ω) δ) exp(ω); Jl(ω) = Jr(−ω)."""
    return _so3(_lie.so3_left_jacobian, omega)


def so3_right_jacobian_inverse(omega: Any) -> Any:
    """Jr(ω)⁻¹ ``(..., 3, 3)`` in closed form (singular at θ = 2π)."""
    return _so3(_lie.so3_right_jacobian_inverse, omega)


def so3_left_jacobian_inverse(omega: Any) -> Any:
    """Jl(ω)⁻¹ ``(..., 3, 3)`` in closed form (singular at θ = 2π)."""
    return _so3(_lie.so3_left_jacobian_inverse, omega)


def se3_right_jacobian(xi: Any) -> Any:
    """Jr(ξ) ``(..., 6, 6)`` for ξ = (v, ω): exp(ξ + δ) ≈ exp(ξ) exp(Jr(ξ) δ); Jr(ξ) = Jl(−ξ)."""
    return _se3(_lie.se3_right_jacobian, xi)


def se3_left_jacobian(xi: Any) -> Any:
    """Jl(ξ) ``(..., 6, 6)`` = [[Jl(ω), Q(v, ω)], [0, Jl(ω)]]: exp(ξ + δ) ≈ exp(Jl(ξ) δ) exp(ξ)."""
    return _se3(_lie.se3_left_jacobian, xi)


def se3_right_jacobian_inverse(xi: Any) -> Any:
    """Jr(ξ)⁻¹ ``(..., 6, 6)`` in closed form (singular at θ = 2π)."""
    return _se3(_lie.se3_right_jacobian_inverse, xi)


def se3_left_jacobian_inverse(xi: Any) -> Any:
    """Jl(ξ)⁻¹ ``(..., 6, 6)`` = [[Jl⁻¹, −Jl⁻¹ Q Jl⁻¹], [0, Jl⁻¹]] (singular at θ = 2π)."""
    return _se3(_lie.se3_left_jacobian_inverse, xi)
