"""scipy.spatial.transform's names over xyzw: a names-only adapter (no maths here), for running scipy's own
rotation tests against xyzw (``python tools/scipy_suite/run.py``)."""
import numpy as np

import xyzw as xw


def _seq(seq):
    if not isinstance(seq, str):
        raise ValueError("seq must be a string")
    if seq.isupper():
        return seq, "intrinsic"
    if seq.islower():
        return seq.upper(), "extrinsic"
    raise ValueError(f"Expected seq to be all upper or all lower case, got {seq}")


def _order(order):
    o = {"e": "extrinsic", "extrinsic": "extrinsic", "i": "intrinsic", "intrinsic": "intrinsic"}
    if order not in o:
        raise ValueError(f"order should be 'e'/'extrinsic' or 'i'/'intrinsic', got {order}")
    return o[order]


class Rotation:
    def __init__(self, quat=None, normalize=True, copy=True, scalar_first=False, *, _r=None):
        if _r is None:
            q = np.asarray(quat)
            _r = xw.Rotation.from_quat_wxyz(q) if scalar_first else xw.Rotation.from_quat_xyzw(q)
        self._r = _r

    @classmethod
    def _w(cls, r):
        return cls(_r=r)

    @classmethod
    def from_quat(cls, quat, *, scalar_first=False):
        return cls(quat, scalar_first=scalar_first)

    def as_quat(self, canonical=False, *, scalar_first=False):
        return self._r.as_quat_wxyz(canonical=canonical) if scalar_first else self._r.as_quat_xyzw(canonical=canonical)

    @classmethod
    def from_matrix(cls, matrix, *, assume_valid=False):
        return cls._w(xw.Rotation.from_matrix(matrix, assume_valid=assume_valid, orthonormalize=True))

    def as_matrix(self):
        return self._r.as_matrix()

    @classmethod
    def from_rotvec(cls, rotvec, degrees=False):
        return cls._w(xw.Rotation.from_rotvec(rotvec, degrees=degrees))

    def as_rotvec(self, degrees=False):
        return self._r.as_rotvec(degrees=degrees)

    @classmethod
    def from_euler(cls, seq, angles, degrees=False):
        s, f = _seq(seq)
        return cls._w(xw.Rotation.from_euler(angles, s, frame=f, degrees=degrees))

    def as_euler(self, seq, degrees=False, *, suppress_warnings=False):
        s, f = _seq(seq)
        return self._r.as_euler(s, frame=f, degrees=degrees).angles

    @classmethod
    def from_davenport(cls, axes, order, angles, degrees=False):
        return cls._w(xw.Rotation.from_davenport(axes, angles, frame=_order(order), degrees=degrees))

    def as_davenport(self, axes, order, degrees=False, *, suppress_warnings=False):
        return self._r.as_davenport(axes, frame=_order(order), degrees=degrees)

    @classmethod
    def from_mrp(cls, mrp):
        return cls._w(xw.Rotation.from_mrp(mrp))

    def as_mrp(self):
        return self._r.as_mrp()

    @classmethod
    def concatenate(cls, rotations):
        return cls._w(xw.Rotation.concatenate([r._r for r in rotations]) if not isinstance(rotations, Rotation) else rotations._r)

    def apply(self, vectors, inverse=False):
        return self._r.apply(vectors, inverse=inverse)

    def __mul__(self, other):
        if not isinstance(other, Rotation):
            return NotImplemented
        return self._w(self._r @ other._r)

    def __pow__(self, n, modulus=None):
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        return self._w(self._r.power(n))

    def inv(self):
        return self._w(self._r.inverse())

    def magnitude(self):
        return self._r.angle

    def approx_equal(self, other, atol=None, degrees=False):
        atol = 1e-8 if atol is None else atol
        if degrees:
            atol = np.radians(atol)
        return self._r.angle_to(other._r) < atol

    def mean(self, weights=None, axis=None):
        return self._w(self._r.mean(weights, axis=axis))

    def reduce(self, left=None, right=None, return_indices=False):
        out = self._r.reduce(None if left is None else left._r, None if right is None else right._r, return_indices=return_indices)
        if return_indices:
            r, a, b = out
            return self._w(r), a, b
        return self._w(out)

    @classmethod
    def create_group(cls, group, axis="Z"):
        return cls._w(xw.Rotation.create_group(group, axis))

    @classmethod
    def identity(cls, num=None, *, shape=None):
        s = shape if shape is not None else (() if num is None else (num,))
        return cls._w(xw.Rotation.identity(s))

    @classmethod
    def random(cls, num=None, rng=None, *, shape=None, random_state=None):
        s = shape if shape is not None else (() if num is None else (num,))
        return cls._w(xw.Rotation.random(s, rng=rng if rng is not None else random_state))

    @classmethod
    def align_vectors(cls, a, b, weights=None, return_sensitivity=False):
        out = xw.Rotation.align_vectors(a, b, weights, return_sensitivity=return_sensitivity)
        return (cls._w(out[0]), *out[1:])

    def __getitem__(self, i):
        return self._w(self._r[i])

    def __len__(self):
        return len(self._r)

    @property
    def single(self):
        return self._r.shape == ()

    @property
    def shape(self):
        return self._r.shape

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    def __repr__(self):
        return repr(self._r)

    def __getstate__(self):
        return {"q": np.asarray(self._r.wxyz)}

    def __setstate__(self, s):
        self._r = xw.Rotation.from_quat_wxyz(s["q"])


class Slerp:
    def __init__(self, times, rotations):
        self._s = xw.Slerp(times, rotations._r)

    def __call__(self, times):
        return Rotation._w(self._s(times))


class RotationSpline:
    def __init__(self, times, rotations):
        self._s = xw.RotationSpline(times, rotations._r)

    def __call__(self, times, order=0):
        out = self._s(times, order)
        return Rotation._w(out) if order == 0 else out




def _setitem(self, i, value):
    self._r[i] = value._r if isinstance(value, Rotation) else value


def _bool(self):
    return bool(self._r)


Rotation.__setitem__ = _setitem
Rotation.__bool__ = _bool
