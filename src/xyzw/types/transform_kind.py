"""What a transform is known to be: :class:`TransformKind` and how composition propagates it.

A kind is a claim about the whole batch, decided where a transform is made (from its constructor, or by
measuring a matrix once, :func:`infer_kind`) and carried by composition (:func:`compose_kind`) and
inversion, so that ``T.inverse()`` can take the fast rule of its kind (API §3): a rotation's inverse is its
transpose, a translation's its negation, a scale's its reciprocal.
"""

from __future__ import annotations

import enum
from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import traced
from xyzw.kernels import affine as _aff


class TransformKind(enum.Enum):
    """What a transform is known to be; composition and inversion propagate it.

    The kind is an upper bound on the structure, for the whole batch:
    ``identity`` ⊂ ``translation``; ``rotation`` ⊂ ``rigid`` ⊂ ``similarity``
    (uniform scale s > 0); ``rigid`` ⊂ ``orthogonal`` (may reflect); ``scale``
    (diagonal); everything ⊂ ``affine``.
    """

    IDENTITY = "identity"
    TRANSLATION = "translation"
    ROTATION = "rotation"
    SCALE = "scale"
    RIGID = "rigid"
    SIMILARITY = "similarity"
    ORTHOGONAL = "orthogonal"
    AFFINE = "affine"


K = TransformKind
# the kinds whose linear part is a rotation (T.rotation)
ROTATION_KINDS = frozenset({TransformKind.IDENTITY, TransformKind.TRANSLATION, TransformKind.ROTATION, TransformKind.RIGID})
# the linear part's class and whether a translation may be present
_I, _SO3, _DIAG, _SIM, _O3, _GL = "I", "SO3", "DIAG", "SIM", "O3", "GL"
PARTS = {
    K.IDENTITY: (_I, False),
    K.TRANSLATION: (_I, True),
    K.ROTATION: (_SO3, False),
    K.SCALE: (_DIAG, False),
    K.RIGID: (_SO3, True),
    K.SIMILARITY: (_SIM, True),
    K.ORTHOGONAL: (_O3, True),
    K.AFFINE: (_GL, True),
}


def kind_of(lin: str, has_t: bool) -> TransformKind:
    if lin == _I:
        return K.TRANSLATION if has_t else K.IDENTITY
    if lin == _SO3:
        return K.RIGID if has_t else K.ROTATION
    if lin == _DIAG:
        return K.AFFINE if has_t else K.SCALE
    return {_SIM: K.SIMILARITY, _O3: K.ORTHOGONAL}.get(lin, K.AFFINE)


def join_linear(a: str, b: str) -> str:
    if a == _I:
        return b
    if b == _I:
        return a
    if a == b:
        return a
    pair = {a, b}
    if pair == {_SO3, _SIM}:
        return _SIM
    if pair == {_SO3, _O3}:
        return _O3
    return _GL


def scale_class(m: Any) -> str:
    """A diagonal linear part seen as a class: identity, uniform, a reflection or general."""
    h = _checks.host(m)
    if h is None:
        return _DIAG
    return scale_class_of(h[..., [0, 1, 2], [0, 1, 2]])


def scale_class_of(factors: Any) -> str:
    """Scale factors ``(..., 3)`` seen as a class (see :func:`scale_class`)."""
    d = _checks.host(factors)
    if d is None:
        return _DIAG
    if np.all(d == 1):
        return _I
    if np.all(d == d[..., :1]) and np.all(d > 0):
        return _SIM
    if np.all(np.abs(d) == 1):
        return _O3
    return _DIAG


_COMPOSED: dict[tuple[str, str], TransformKind] = {}  # by the kinds' values (an Enum member hashes in Python)


def compose_kind(ka: TransformKind, kb: TransformKind, a: Any, b: Any) -> TransformKind:
    """The kind of ``a @ b`` (``a``, ``b`` the transforms, whose matrices decide only for scales)."""
    key = (ka._value_, kb._value_)
    known = _COMPOSED.get(key)
    if known is not None:
        return known
    if ka is K.SCALE and kb is K.SCALE:
        return K.SCALE
    la, ta = PARTS[ka]
    lb, tb = PARTS[kb]
    fixed = True  # whether the kinds alone decide (not a scale's matrix): then it is kept for the next time
    if la == _DIAG and lb not in (_I, _DIAG):
        la, fixed = scale_class(a.matrix), False
    if lb == _DIAG and la not in (_I, _DIAG):
        lb, fixed = scale_class(b.matrix), False
    kind = kind_of(join_linear(la, lb), ta or tb)
    if fixed:
        _COMPOSED[key] = kind
    return kind


def trs_kind(rotates: bool, factors: Any) -> TransformKind:
    """The kind of T · R · S with a translation, a rotation (when ``rotates``) and the scale ``factors``."""
    lin = join_linear(PARTS[K.ROTATION if rotates else K.IDENTITY][0], scale_class_of(factors))
    return kind_of(lin, True)


_KIND_MEASURES = traced(_aff.kind_measures, (9,))
_EPS = _checks.eps(np.dtype(np.float64))
_TOL64 = 64 * _EPS  # linalg.classify_array's tolerance for float64
_MARGIN = 16 * _EPS  # more than the rounding by which two ways of computing a Gram entry differ


def kind_of_one(c: tuple[float, ...]) -> TransformKind | None:
    """:func:`infer_kind` of one float64 matrix (its 16 floats, last row exact) decided on the floats where
    the decision is clear of its tolerances, else None (then the batch path's SVD decides).

    As in :func:`xyzw.linalg.classify_array`, the linear part L is judged scaled to a largest entry of 1,
    where ``unit`` asks every singular value of L within ``tol`` of 1, ``uniform`` the largest and smallest
    within ``tol`` of each other, and ``skew`` an off-diagonal entry of the Gram matrix LᵀL over ``tol``.
    The eigenvalues of LᵀL are the squared singular values and differ from its diagonal by at most its
    deviation from diagonal, so a Gram matrix within tol/2 of the identity (of its mean diagonal) is
    unit (uniform) with room to spare, and one with an entry 3·tol away (12·tol times the mean) is not;
    in between, None. The measures are :func:`xyzw.kernels.affine.kind_measures`.
    """
    lin = (c[0], c[1], c[2], c[4], c[5], c[6], c[8], c[9], c[10])
    tmax = max(abs(c[3]), abs(c[7]), abs(c[11]))
    has_t = tmax > _TOL64 * (tmax if tmax > 1.0 else 1.0)  # classify_array's translation test
    if lin == (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0):
        return K.TRANSLATION if has_t else K.IDENTITY
    if not has_t and lin[1] == 0.0 and lin[2] == 0.0 and lin[3] == 0.0 and lin[5] == 0.0 and lin[6] == 0.0 and lin[7] == 0.0:
        return K.SCALE
    scale, frob_unit, dev_unit, det, mean, frob_uniform, dev_uniform, off = _KIND_MEASURES.f(*lin)
    if not 1e-150 < scale < 1e150:  # a zero matrix, or one whose Gram matrix would leave the range: the SVD judges it
        return None
    if frob_unit <= 0.5 * _TOL64:  # orthogonal: rigid (or a rotation) unless it reflects
        if det > 0.0:
            return K.RIGID if has_t else K.ROTATION
        return K.ORTHOGONAL
    if dev_unit <= 3 * _TOL64:
        return None
    if frob_uniform > 0.5 * _TOL64 * mean:
        # an eigenvalue spread over 12 tol·mean (at least 4 tol times the largest): singular values 2 tol apart
        if max(dev_uniform, off) > 12 * _TOL64 * mean:
            return K.AFFINE  # not a uniform scale (and not orthogonal): nothing smaller holds
        return None
    if abs(off - _TOL64) <= _MARGIN:
        return None
    return K.SIMILARITY if det > 0.0 and off <= _TOL64 else K.AFFINE


def infer_kind(m: Any) -> TransformKind:
    """The smallest kind that holds every element to working precision (affine for lazy arrays)."""
    host = _checks.host(m)
    if host is None:
        return K.AFFINE
    c = linalg.classify_array(host, None)
    lin = host[..., :3, :3]
    has_t = bool(np.any(c.translation))
    if np.all(lin == np.eye(3)):
        return K.TRANSLATION if has_t else K.IDENTITY
    offdiag = lin * (1 - np.eye(3))
    if not has_t and np.all(offdiag == 0):
        return K.SCALE
    if np.all(c.rigid):
        return K.RIGID if has_t else K.ROTATION
    if np.all(c.orthogonal):
        return K.ORTHOGONAL
    if np.all((c.uniform_scale | c.rigid) & ~c.reflection & ~c.skew):
        return K.SIMILARITY
    return K.AFFINE


def composed_kinds() -> dict[tuple[TransformKind, TransformKind], TransformKind]:
    """The kinds of products that the kinds alone decide (a scale's matrix decides the others)."""
    out = {}
    for ka in TransformKind:
        for kb in TransformKind:
            la, lb = PARTS[ka][0], PARTS[kb][0]
            if (la == _DIAG and lb not in (_I, _DIAG)) or (lb == _DIAG and la not in (_I, _DIAG)):
                continue
            out[(ka, kb)] = compose_kind(ka, kb, None, None)
    return out
