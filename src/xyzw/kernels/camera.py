"""Camera kernels: view matrices from a viewing basis, on components."""

from __future__ import annotations

from typing import Any

from xyzw.kernels import affine as _aff
from xyzw.kernels import num
from xyzw.kernels import vec as _vec

V = tuple[Any, Any, Any]


def view_from_axes(x: V, y: V, z: V, q: V) -> tuple[Any, ...]:
    """M = [R, −R q] where R has the rows x, y, z (the course's [u; v; n | −u·q, −v·q, −n·q])."""
    return _aff.build((*x, *y, *z), (-_vec.dot(x, q), -_vec.dot(y, q), -_vec.dot(z, q)))


def from_vrp(vrp: V, vpn: V, vuv: V) -> tuple[Any, ...]:
    """n = VPN/‖VPN‖, u = n × VUV/‖n × VUV‖, v = u × n (left-handed viewing coordinates)."""
    n = _vec.normalize(vpn)
    u = _vec.normalize(_vec.cross(n, _vec.normalize(vuv)))
    v = _vec.cross(u, n)
    return view_from_axes(u, v, n, vrp)


def look_at_rh(eye: V, target: V, up: V) -> tuple[Any, ...]:
    """gluLookAt: f = (target − eye)/‖…‖, s = f × up/‖…‖, u = s × f; rows s, u, −f."""
    f = _vec.normalize(_vec.sub(target, eye))
    s = _vec.normalize(_vec.cross(f, _vec.normalize(up)))
    u = _vec.cross(s, f)
    return view_from_axes(s, u, _vec.neg(f), eye)


def look_at_rh_stored(eye: V, target: V, up: V) -> tuple[Any, ...]:
    """:func:`look_at_rh` as a camera stores it: each entry + 0.0, so no entry is −0.0 (−0.0 + 0.0 = +0.0)."""
    return tuple(x + 0.0 for x in look_at_rh(eye, target, up))


def sin_between(a: V, b: V) -> Any:
    """sin of the angle between two non-zero directions: ‖â × b̂‖."""
    return _vec.norm(_vec.cross(_vec.normalize(a), _vec.normalize(b)))


def look_at_rh_checked(eye: V, target: V, up: V) -> tuple[Any, ...]:
    """:func:`look_at_rh_stored`, then 1.0 where the view is defined (sin∠(target − eye, up) ≥ 10⁻⁶: eye ≠
    target, up ≠ 0 and not parallel to the view direction, the checks of ``Camera.look_at``), else 0.0."""
    ok = num.where(sin_between(_vec.sub(target, eye), up) >= 1e-6, 1.0, 0.0)
    return (*look_at_rh_stored(eye, target, up), ok)
