"""What the rotation types take, parsed and checked: quaternions, Euler sequences and frames, tolerances.

The constructors of :class:`xyzw.Rotation` and :class:`xyzw.Euler` call these at the public edge, so that
the kernels behind them trust their input (``xw.euler.parse_seq``, ``parse_frame`` and ``lock_tolerance``
are these functions).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import Traced, call_finite, traced
from xyzw.errors import DegenerateInputError, ShapeError, format_indices
from xyzw.kernels import quat as _q


def quaternion_array(q: Any, name: str) -> Any:
    """Quaternions ``(..., 4)`` as a float array (a list of four Python numbers too, however large)."""
    if isinstance(q, (list, tuple)) and len(q) == 4 and all(np.ndim(c) == 0 for c in q):
        try:
            q = np.asarray(q, dtype=float)
        except OverflowError:
            q = _checks.object_to_float(np.asarray(q, dtype=object), name)
        except (TypeError, ValueError):
            pass  # float_array says what it is
    a = _checks.float_array(q, name, (4,), keep=False, finite=False)
    if not isinstance(a, np.ndarray):
        _checks.check_finite(a, name, 1)
    # a NumPy batch is checked after normalising instead: NaN or inf anywhere in the input makes the
    # output non-finite, which normalized tests anyway (one pass over memory instead of two)
    return a


def normalized(a: Any, name: str, kernel: Any) -> Any:
    """``kernel`` normalises quaternions; a zero one comes out as NaN (0/0), named here."""
    try:
        with np.errstate(all="ignore"):
            out, clean = call_finite(kernel, a, tol=4 * _checks.eps(getattr(a, "dtype", None)))
    except ZeroDivisionError:  # a single value runs on Python floats, where 0/0 raises
        _checks.check_finite(a, name, 1)
        raise DegenerateInputError(f"Cannot normalize `{name}`: zero norm at batch index [()]") from None
    if clean is None:  # another library's array: a zero quaternion comes out NaN (0/0)
        host = _checks.host(out)
        if host is None:  # lazy: it stays NaN
            return out
        clean = _checks.sum_is_finite(host)
    if not clean:
        _checks.check_finite(a, name, 1)
        zero = np.all(_checks.to_numpy(a) == 0, axis=-1)
        raise DegenerateInputError(f"Cannot normalize `{name}`: zero norm at batch index {format_indices(zero)}")
    return out


def default_atol(a: Any) -> float:
    """The default angle tolerance of comparisons: 1e-8 rad (float64), 3e-4 rad (float32)."""
    return 3e-4 if _checks.is_float32(a) else 1e-8


AXES = {"X": 0, "Y": 1, "Z": 2}
FRAMES = ("intrinsic", "extrinsic")
_PARSED: dict[str, tuple[str, tuple[int, int, int]]] = {}  # valid sequences as given (at most 12 sequences x 8 letter cases)


def parse_seq(seq: Any) -> tuple[str, tuple[int, int, int]]:
    """A validated, upper-cased sequence and its axis indices."""
    known = _PARSED.get(seq) if type(seq) is str else None
    if known is not None:
        return known
    if not isinstance(seq, str):
        raise TypeError(f"`seq` must be a string such as 'XYZ' or 'ZYZ', got {type(seq).__name__}")
    s = seq.upper()
    if len(s) != 3 or any(c not in AXES for c in s):
        raise ValueError(f"Expected `seq` to be 3 axes from 'x', 'y', 'z' (any case), got {seq!r}")
    if s[0] == s[1] or s[1] == s[2]:
        raise ValueError(f"Expected consecutive axes of `seq` to be different, got {seq!r}")
    parsed = _PARSED[seq] = s, (AXES[s[0]], AXES[s[1]], AXES[s[2]])
    return parsed


def parse_frame(frame: Any) -> str:
    if frame not in FRAMES:
        raise ValueError(f"`frame` must be 'intrinsic' (body axes) or 'extrinsic' (fixed axes), got {frame!r}")
    return str(frame)


# Five float32 ulps of π/2: lock data sits up to three away, and every ulp of band costs 2·eps in rotation error.
_LOCK_FLOAT32 = 5 * 2.0**-23


def lock_tolerance(dtype: Any) -> float:
    """How close the middle angle must be to its singular value to count as gimbal lock.

    5e-15 rad in float64 and 5·eps(float32) = 5.96e-7 rad in float32. Data
    meant to be at a lock computes to within 1.4e-15 rad (float64) and 3.6e-7
    rad (float32: three float32 ulps of π/2) of its singular value, so it is
    always caught, and the rule "third angle = 0" costs at most twice the band
    in rotation error: 1e-14 rad in float64, 1.2e-6 in float32.
    """
    return _LOCK_FLOAT32 if "float32" in str(dtype) else 5e-15


_TO_QUAT: dict[tuple[tuple[int, int, int], str], Traced] = {}


def one_triple(axes: tuple[int, int, int], frame: str) -> Traced:
    """The unit quaternion of one triple of floats, ``one_triple(axes, frame).f(a0, a1, a2)``: the kernel
    traced into one function of them (the extension's, where it is built)."""
    t = _TO_QUAT.get((axes, frame))
    if t is None:
        t = _TO_QUAT[(axes, frame)] = traced(_q.from_euler_angles, (3,), {"axes": axes, "intrinsic": frame == "intrinsic"})
    return t


def padded_euler(angles: Any, seq: str) -> tuple[Any, str]:
    """One or two axes: the angles padded to a proper three-axis sequence whose missing angles are 0, and
    that sequence."""
    s = seq.upper()
    if any(c not in AXES for c in s) or (len(s) == 2 and s[0] == s[1]):
        raise ValueError(f"Expected `seq` of 1 to 3 axes from 'x', 'y', 'z', consecutive ones different, got {seq!r}")
    a = _checks.float_array(angles, "angles", keep=False)
    if len(s) == 1 and a.ndim == 0:  # one angle about one axis; otherwise the last axis holds the angles
        a = a[..., None]
    if a.ndim == 0 or a.shape[-1] != len(s):
        raise ShapeError(f"Expected last dimension of `angles` to be {len(s)} for seq {seq!r} (shape (..., {len(s)})), got shape {tuple(a.shape)}")
    other = "XYZ"[(AXES[s[0]] + 1) % 3]
    full = s + s[0] if len(s) == 2 else s + other + s
    zeros = np.zeros((*a.shape[:-1], 3 - len(s)), dtype=a.dtype)
    return np.concatenate([a, zeros], axis=-1), full


def t_value(t: Any) -> Any:
    if type(t) is float and t - t == 0.0:
        return t
    a = _checks.float_array(t, "t")
    if isinstance(a, np.ndarray) and a.ndim == 0:
        return float(a)
    return a
