"""The course's formulas, derived by the library's own kernels on sympy symbols.

Every operation here calls the same kernel the numeric types use (the
components are sympy expressions instead of floats); nothing is written a
second time. Needs sympy (``pip install 'xyzw[symbolic]'``).

>>> from xyzw import symbolic as s
>>> A = s.matrix3("a")
>>> (A @ s.vector("x"))[0]
a11*x_x + a12*x_y + a13*x_z
>>> s.rotation_x("theta").inverse().simplify() == s.rotation_x("theta").T
True
"""

from __future__ import annotations

from typing import Any

from xyzw.kernels import affine as _aff
from xyzw.kernels import mat as _mat
from xyzw.kernels import quat as _q
from xyzw.kernels import vec as _vec


def _sympy() -> Any:
    try:
        import sympy
    except ImportError:
        raise ImportError("symbolic math needs sympy: pip install 'xyzw[symbolic]'") from None
    return sympy


def _exact(x: Any) -> Any:
    """Kernels write constants as floats (0.0, 1.0, 2.0); symbolically they are integers."""
    sp = _sympy()
    e = sp.sympify(x)
    floats = {f: sp.Integer(int(f)) for f in e.atoms(sp.Float) if float(f).is_integer()}
    return e.xreplace(floats) if floats else e


def _simplify(e: Any) -> Any:
    sp = _sympy()
    return sp.trigsimp(sp.simplify(e))


class _Sym:
    """What the symbolic twins share: components ``c``, simplification, LaTeX and equality by simplification."""

    c: tuple[Any, ...]

    def _like(self, comps: Any) -> Any:
        raise NotImplementedError

    def sympy(self) -> Any:
        raise NotImplementedError

    def simplify(self) -> Any:
        return self._like([_simplify(x) for x in self.c])

    def latex(self) -> str:
        return str(_sympy().latex(self.sympy(), mat_str="pmatrix", mat_delim=""))

    def _repr_latex_(self) -> str:
        return f"$${self.latex()}$$"

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self) or len(other.c) != len(self.c):  # type: ignore[attr-defined]
            return NotImplemented
        return all(_simplify(a - b) == 0 for a, b in zip(self.c, other.c, strict=True))  # type: ignore[attr-defined]

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return repr(self.sympy())


class SymMatrix(_Sym):
    """An n×n matrix of sympy expressions (row-major components), n = 2, 3, 4."""

    def __init__(self, comps: Any, n: int) -> None:
        self.c = tuple(_exact(x) for x in comps)
        self.n = n
        if len(self.c) != n * n:
            raise ValueError(f"a {n}x{n} matrix needs {n * n} components, got {len(self.c)}")

    def __getitem__(self, ij: tuple[int, int]) -> Any:
        i, j = ij
        return self.c[i * self.n + j]

    def __matmul__(self, other: Any) -> Any:
        if isinstance(other, SymMatrix):
            return SymMatrix(_mat.matmul(self.c, other.c, self.n), self.n)
        if isinstance(other, SymVector):
            if len(other.c) == self.n:
                return SymVector(_mat.matvec(self.c, other.c, self.n))
            if self.n == 4 and len(other.c) == 3:  # a point: w = 1
                return SymVector(_aff.apply_point(self.c, other.c))
        return NotImplemented

    @property
    def T(self) -> SymMatrix:
        return SymMatrix(_mat.transpose(self.c, self.n), self.n)

    def det(self) -> Any:
        return _mat.det(self.c, self.n)

    def minors(self) -> SymMatrix:
        return SymMatrix(_mat.minors(self.c, self.n), self.n)

    def cofactors(self) -> SymMatrix:
        return SymMatrix(_mat.cofactors(self.c, self.n), self.n)

    def adjugate(self) -> SymMatrix:
        return SymMatrix(_mat.adjugate(self.c, self.n), self.n)

    def inverse(self) -> SymMatrix:
        """By cofactors: adjugate / determinant (the kernel the numeric inverse uses)."""
        inv, _ = _mat.inverse(self.c, self.n)
        return SymMatrix(inv, self.n)

    def inverse_affine(self) -> SymMatrix:
        """The inverse of a 4x4 with last row 0 0 0 1: [L⁻¹, −L⁻¹ t] (cofactors on the 3x3)."""
        inv, _ = _aff.inverse_affine(self.c)
        return SymMatrix(inv, 4)

    def _like(self, comps: Any) -> SymMatrix:
        return SymMatrix(comps, self.n)

    def subs(self, *args: Any, **kwargs: Any) -> SymMatrix:
        return SymMatrix([x.subs(*args, **kwargs) for x in self.c], self.n)

    def sympy(self) -> Any:
        return _sympy().Matrix(self.n, self.n, list(self.c))


class SymVector(_Sym):
    """A vector of sympy expressions."""

    def __init__(self, comps: Any) -> None:
        self.c = tuple(_exact(x) for x in comps)

    def __getitem__(self, i: int) -> Any:
        return self.c[i]

    def __len__(self) -> int:
        return len(self.c)

    def dot(self, other: SymVector) -> Any:
        return _vec.dot(self.c, other.c)

    def cross(self, other: SymVector) -> SymVector:
        return SymVector(_vec.cross(self.c, other.c))

    def _like(self, comps: Any) -> SymVector:
        return SymVector(comps)

    def sympy(self) -> Any:
        return _sympy().Matrix(list(self.c))


class SymQuaternion(_Sym):
    """[w, v] with sympy components, through the quaternion kernels."""

    def __init__(self, comps: Any) -> None:
        self.c = tuple(_exact(x) for x in comps)

    @property
    def w(self) -> Any:
        return self.c[0]

    @property
    def vector(self) -> SymVector:
        return SymVector(self.c[1:])

    def __mul__(self, other: SymQuaternion) -> SymQuaternion:
        return SymQuaternion(_q.mul(self.c, other.c))  # type: ignore[arg-type]

    def conjugate(self) -> SymQuaternion:
        return SymQuaternion(_q.conj(self.c))  # type: ignore[arg-type]

    def norm(self) -> Any:
        return _q.norm(self.c)  # type: ignore[arg-type]

    def inverse(self) -> SymQuaternion:
        """q* / ‖q‖²."""
        return SymQuaternion(_q.inverse(self.c))  # type: ignore[arg-type]

    def sandwich(self, p: SymVector) -> SymVector:
        """q p q⁻¹ for a pure quaternion p = [0, p]."""
        return SymVector(_q.sandwich(self.c, p.c))  # type: ignore[arg-type]

    def to_matrix(self) -> SymMatrix:
        """The rotation matrix of a unit quaternion."""
        return SymMatrix(_q.to_matrix(self.c), 3)  # type: ignore[arg-type]

    def _like(self, comps: Any) -> SymQuaternion:
        return SymQuaternion(comps)

    def sympy(self) -> Any:
        return _sympy().Matrix(list(self.c))

    def latex(self) -> str:
        sp = _sympy()
        w, x, y, z = (sp.latex(c) for c in self.c)
        return f"\\left[{w} \\;\\; \\left({x}, {y}, {z}\\right)\\right]"

    def __repr__(self) -> str:
        return f"SymQuaternion{self.c}"


def _sym(name: Any, **assumptions: Any) -> Any:
    sp = _sympy()
    return sp.Symbol(name, real=True, **assumptions) if isinstance(name, str) else sp.sympify(name)


def matrix3(name: str = "a") -> SymMatrix:
    """[[a11, a12, a13], …, [a31, a32, a33]]."""
    return SymMatrix([_sym(f"{name}{i}{j}") for i in range(1, 4) for j in range(1, 4)], 3)


def matrix4(name: str = "r", *, affine: bool = True) -> SymMatrix:
    """A 4x4 homogeneous matrix: [[r11 r12 r13 t_x] … [0 0 0 1]] (``affine=False``: all 16 entries symbols)."""
    if not affine:
        return SymMatrix([_sym(f"{name}{i}{j}") for i in range(1, 5) for j in range(1, 5)], 4)
    lin = [_sym(f"{name}{i}{j}") for i in range(1, 4) for j in range(1, 4)]
    t = [_sym(f"t_{ax}") if name == "r" else _sym(f"{name}_{ax}") for ax in "xyz"]
    return SymMatrix(_aff.build(lin, t), 4)  # type: ignore[arg-type]


def vector(name: str = "x") -> SymVector:
    """(x_x, x_y, x_z); ``vector("xyz")``-style names give (x, y, z)."""
    if name == "xyz":
        return SymVector([_sym(c) for c in "xyz"])
    return SymVector([_sym(f"{name}_{ax}") for ax in "xyz"])


def quaternion(name: str = "q") -> SymQuaternion:
    """[q_w, (q_x, q_y, q_z)]."""
    return SymQuaternion([_sym(f"{name}_{ax}") for ax in "wxyz"])


def _angle(theta: Any) -> Any:
    return _sym(theta)


def rotation_x(theta: Any = "theta") -> SymMatrix:
    """The course's homogeneous Rx(θ)."""
    return SymMatrix(_aff.build(_aff.rotation_x(_angle(theta)), (0, 0, 0)), 4)


def rotation_y(theta: Any = "theta") -> SymMatrix:
    return SymMatrix(_aff.build(_aff.rotation_y(_angle(theta)), (0, 0, 0)), 4)


def rotation_z(theta: Any = "theta") -> SymMatrix:
    return SymMatrix(_aff.build(_aff.rotation_z(_angle(theta)), (0, 0, 0)), 4)


def translation(name: str = "t") -> SymMatrix:
    """T(t) with symbols t_x, t_y, t_z."""
    return SymMatrix(_aff.translation(tuple(_sym(f"{name}_{ax}") for ax in "xyz")), 4)  # type: ignore[arg-type]


def scaling(name: str = "s") -> SymMatrix:
    """S(s) with symbols s_x, s_y, s_z."""
    return SymMatrix(_aff.scaling(tuple(_sym(f"{name}_{ax}", nonzero=True) for ax in "xyz")), 4)  # type: ignore[arg-type]


def linear4(m: SymMatrix) -> SymMatrix:
    """A 3x3 as the linear part of a homogeneous 4x4 (translation 0)."""
    return SymMatrix(_aff.build(m.c, (0, 0, 0)), 4)


def camera(u: Any = "u", v: Any = "v", n: Any = "n", q: Any = "q") -> SymMatrix:
    """The generalised camera's view matrix [u; v; n | −u·q, −v·q, −n·q] from basis rows and the VRP."""
    U, V, N, Q = (vector(x) if isinstance(x, str) else x for x in (u, v, n, q))
    R = (*U.c, *V.c, *N.c)
    t = _mat.matvec(R, Q.c, 3)
    return SymMatrix(_aff.build(R, (-t[0], -t[1], -t[2])), 4)


def quaternion_from_axis_angle(axis: Any = "n", theta: Any = "theta") -> SymQuaternion:
    """[cos(θ/2), sin(θ/2) n̂] for a unit axis given by symbols (or a SymVector)."""
    ax = vector(axis) if isinstance(axis, str) else axis
    return SymQuaternion(_q.from_axis_angle(ax.c, _angle(theta)))  # type: ignore[arg-type]
