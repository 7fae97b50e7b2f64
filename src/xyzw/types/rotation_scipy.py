"""The operations of scipy's ``Rotation`` beyond the course's, as methods of :class:`xyzw.Rotation`: Wahba's
alignment of vectors, Davenport angles, modified Rodrigues parameters, the symmetry groups, the chordal mean,
and the conversion to and from scipy's own ``Rotation`` (docs/from-scipy.md).

:class:`ScipyMethods` is a base of ``Rotation`` that holds no data. Its methods make rotations through the
class they are called on (``cls._trusted``, ``cls.from_quat_xyzw``), so that this module imports no type
above the vectors; the arrays they need load on each method's first call.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from xyzw.arrays import rotation_checks as _rc
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.backend.values import readonly
from xyzw.kernels import quat as _q
from xyzw.types.vector import plain3

if TYPE_CHECKING:
    from xyzw.types.rotation import Rotation


class _Rotations(Protocol):
    """What these methods use of the class they are a base of (:class:`xyzw.Rotation`)."""

    @property
    def wxyz(self) -> Any: ...

    @classmethod
    def _trusted(cls, wxyz: Any, to: str | None = None, frm: str | None = None) -> Rotation: ...

    @classmethod
    def from_quat_xyzw(cls, xyzw: Any) -> Rotation: ...

    def as_quat_xyzw(self, canonical: bool = False) -> Any: ...


class ScipyMethods:
    """scipy's operations on rotations that the course does not teach (a base of :class:`xyzw.Rotation`)."""

    __slots__ = ()

    @classmethod
    def align_vectors(cls: type[_Rotations], a: Any, b: Any, weights: Any = None, *, return_sensitivity: bool = False) -> tuple[Any, ...]:
        """Wahba's problem: ``(R, rssd)``, or ``(R, rssd, sensitivity)``, with a ≈ R b for pairs ``(N, 3)``.

        ``weights`` ``(N,)`` (non-negative; one +inf makes that pair exact); one pair gives the shortest
        arc. Kabsch's SVD with the reflection fixed; rssd and sensitivity as scipy defines them
        (:mod:`xyzw.arrays.alignment`). Collinear vectors, zero weights or zero vectors raise
        :class:`~xyzw.errors.DegenerateInputError`."""
        from xyzw.arrays import alignment

        out = alignment.align_vectors(a, b, weights, return_sensitivity=return_sensitivity)
        return (cls._trusted(readonly(out[0])), *out[1:])

    @classmethod
    def from_davenport(cls: type[_Rotations], axes: Any, angles: Any, *, frame: str, degrees: bool = False) -> Rotation:
        """Rotations about three (or fewer) axes ``(..., k, 3)``, consecutive ones orthogonal, by ``angles``
        ``(..., k)``: intrinsic R = R₁(a₁) R₂(a₂) R₃(a₃), extrinsic R = R₃(a₃) R₂(a₂) R₁(a₁). A batch of axis
        sets broadcasts with the angles' batch; float32 angles give float32 rotations."""
        from xyzw.arrays import davenport

        f = _rc.parse_frame(frame)
        ang = _checks.float_array(angles, "angles", keep=False)
        ang = ang * (np.pi / 180.0) if degrees else ang
        return cls._trusted(readonly(np.asarray(davenport.from_davenport(axes, ang, f == "intrinsic"))))

    def as_davenport(self: _Rotations, axes: Any, *, frame: str, degrees: bool = False) -> Any:
        """The Davenport angles ``(..., 3)`` about ``axes`` ``(..., 3, 3)`` (see :meth:`from_davenport`; a batch
        of axis sets broadcasts with the rotations' batch); at gimbal lock the third is 0.

        The first and third angles lie in [−π, π], the second in [−|λ|, π − |λ|] where λ ≥ 0 and in
        [−(π − |λ|), |λ|] where λ < 0, λ = atan2(n₃·(n₁×n₂), n₃·n₁) the angle from the first axis to the third
        (scipy's angles; its documentation gives the first range for both). A third axis along ±the first to within
        rounding (|n₃·(n₁×n₂)| ≤ 8ε) counts as exactly so, λ = 0 or π: there scipy picks between the two sets
        of angles by the sign of the rounding error, and may give the other set."""
        from xyzw.arrays import davenport

        f = _rc.parse_frame(frame)
        out = davenport.as_davenport(self.wxyz, axes, f == "intrinsic")
        return readonly(out * (180.0 / np.pi) if degrees else out)

    @classmethod
    def create_group(cls: type[_Rotations], name: str, axis: str = "Z") -> Rotation:
        """The rotation group ``"I"`` (icosahedral, 60), ``"O"`` (octahedral, 24), ``"T"`` (tetrahedral, 12),
        ``"Cn"`` (cyclic, about ``axis``) or ``"Dn"`` (dihedral), as a 1-d batch in scipy's order."""
        from xyzw.arrays import groups

        return cls.from_quat_xyzw(groups.group_xyzw(name, axis))

    @classmethod
    def from_mrp(cls: type[_Rotations], mrp: Any) -> Rotation:
        """From modified Rodrigues parameters p = n̂ tan(θ/4) ``(..., 3)``: q = [1 − ‖p‖², 2p]/(1 + ‖p‖²)."""
        return cls._trusted(call(_q.from_mrp, plain3(mrp, "mrp")))

    def as_mrp(self: _Rotations) -> Any:
        """The shortest modified Rodrigues parameters ``(..., 3)`` (‖p‖ ≤ 1): p = v/(1 + w) for w ≥ 0."""
        return call(_q.to_mrp, self.wxyz)

    def mean(self: _Rotations, weights: Any = None, *, axis: Any = None) -> Rotation:
        """The chordal L2 mean (Markley): the eigenvector of Σ wᵢ qᵢ qᵢᵀ with the largest eigenvalue.

        ``R.mean()`` averages the whole batch; ``axis`` (an int or a tuple) averages over those batch axes
        only, as NumPy's reductions do; ``weights`` (non-negative) has the batch shape. ``Rotation.mean(rs)``
        is the same call.
        """
        from xyzw.arrays import rotation_mean

        return type(self)._trusted(rotation_mean.mean_wxyz(self.wxyz, weights, axis))

    @classmethod
    def from_scipy(cls: type[_Rotations], rotation: Any) -> Rotation:
        """From a ``scipy.spatial.transform.Rotation`` (its quaternions, scalar-last, reordered to wxyz; its
        batch shape kept). scipy is imported only here."""
        try:
            from scipy.spatial.transform import Rotation as ScipyRotation  # type: ignore[import-untyped]
        except ImportError:
            raise ImportError("Rotation.from_scipy needs scipy: pip install scipy") from None
        if not isinstance(rotation, ScipyRotation):
            raise TypeError(f"`rotation` must be a scipy.spatial.transform.Rotation, got {type(rotation).__name__}")
        return cls.from_quat_xyzw(np.asarray(rotation.as_quat(canonical=False), dtype=np.float64))

    def to_scipy(self: _Rotations) -> Any:
        """The same rotations as a ``scipy.spatial.transform.Rotation`` (scalar-last quaternions; a batch of
        shape ``()`` is scipy's single rotation). scipy is imported only here."""
        try:
            from scipy.spatial.transform import Rotation as ScipyRotation  # type: ignore[import-untyped]
        except ImportError:
            raise ImportError("Rotation.to_scipy needs scipy: pip install scipy") from None
        return ScipyRotation.from_quat(np.asarray(_checks.to_numpy(self.as_quat_xyzw()), dtype=np.float64))
