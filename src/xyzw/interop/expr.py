"""A small language for transform chains, as ``xyzw explain`` reads them.

Grammar (whitespace is free; juxtaposition, ``@`` and ``*`` all compose, and
the rightmost factor applies first, as with matrices)::

    chain   := factor (("@" | "*")? factor)*
    factor  := call | "(" chain ")" | "inv" "(" chain ")"
    call    := NAME "(" [number ("," number)*] ")"
    number  := ["-" | "+"] (FLOAT | "pi" | FLOAT "pi") ["/" FLOAT] ["deg" | "rad"]

    T(x, y, z)          translation          S(s) or S(sx, sy, sz)    scale
    Rx(a) Ry(a) Rz(a)   rotation about x, y, z (an angle: 90deg, pi/2, 0.5rad; see below)
    R(ax, ay, az, a)    rotation by a about the axis (ax, ay, az)
    Q(w, x, y, z)       rotation by a quaternion, wxyz order
    I()                 identity

An angle without a unit is in radians (in degrees with ``degrees=True``), but a bare angle above 2π
is refused with a hint, since it is almost always a forgotten ``deg`` (``radians=True`` accepts it):
``Rz(90)`` raises "did you mean 90deg?". A multiple of ``pi`` is radians.

>>> import xyzw as xw
>>> xw.expr.parse("T(1, 2, 3) Ry(90deg) S(2)").kind
<TransformKind.SIMILARITY: 'similarity'>
>>> xw.expr.parse("T(1,0,0) @ Rz(pi/2)").apply_points([1, 0, 0]).round(12) + 0.0
array([1., 1., 0.])
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from xyzw.errors import XyzwError
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform

_TOKEN = re.compile(r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z_0-9]*)|(?P<op>[(),@*/+\-⁻¹^]))")


class ExpressionError(XyzwError):
    """A transform expression that does not follow the grammar; the message shows where."""


TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class Quantity:
    """A number as written: ``value`` (in radians when ``unit`` is ``"deg"``, ``"rad"`` or ``"pi"``, a
    multiple of π), the unit or None for a bare number, and the text it came from."""

    value: float
    unit: str | None
    text: str

    def angle(self, *, degrees: bool = False, radians: bool = False, what: str = "angle") -> float:
        """The angle in radians. A bare number is in degrees when ``degrees``, else in radians, but a bare
        number above 2π in magnitude is refused (a forgotten ``deg``) unless ``radians`` says it is meant."""
        if self.unit is not None:
            return self.value
        if degrees:
            return math.radians(self.value)
        if abs(self.value) > TWO_PI and not radians:
            raise ExpressionError(
                f"{what} {self.text} has no unit and is more than 2π radians: did you mean {self.text}deg? "
                f"(write {self.text}rad, or give --radians, if radians are meant)"
            )
        return self.value

    def plain(self, what: str = "number") -> float:
        """The number, which is not an angle: ``deg`` and ``rad`` are refused."""
        if self.unit in ("deg", "rad"):
            raise ExpressionError(f"{what} {self.text} is not an angle: write it without {self.unit!r}")
        return self.value


@dataclass
class _Tok:
    kind: str
    text: str
    pos: int


def _tokens(src: str) -> list[_Tok]:
    out = []
    i = 0
    while i < len(src):
        if src[i].isspace():
            i += 1
            continue
        m = _TOKEN.match(src, i)
        if not m or m.end() == i:
            raise ExpressionError(_where(src, i, f"unexpected character {src[i]!r}"))
        kind = m.lastgroup or "op"
        out.append(_Tok(kind, m.group(kind), m.start(kind)))
        i = m.end()
    out.append(_Tok("end", "", len(src)))
    return out


def _where(src: str, pos: int, msg: str) -> str:
    return f"{msg} at column {pos + 1}: {src!r}" + ("" if len(src) > 60 else f"\n    {src}\n    {' ' * pos}^")


class _Parser:
    def __init__(self, src: str, degrees: bool = False, radians: bool = False) -> None:
        self.src = src
        self.toks = _tokens(src)
        self.i = 0
        self.degrees, self.radians = degrees, radians

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def take(self, text: str | None = None, kind: str | None = None) -> _Tok:
        t = self.peek()
        if (text is not None and t.text != text) or (kind is not None and t.kind != kind):
            want = repr(text) if text is not None else kind
            got = repr(t.text) if t.kind != "end" else "the end"
            raise ExpressionError(_where(self.src, t.pos, f"expected {want}, got {got}"))
        self.i += 1
        return t

    def chain(self) -> Transform:
        out = self.factor()
        while True:
            t = self.peek()
            if t.text in ("@", "*"):
                self.i += 1
                out = out.compose(self.factor())
            elif t.kind == "name" or t.text == "(":
                out = out.compose(self.factor())
            else:
                return out

    def factor(self) -> Transform:
        t = self.peek()
        if t.text == "(":
            self.i += 1
            inner = self.chain()
            self.take(")")
            return self.postfix(inner)
        name = self.take(kind="name")
        if name.text == "inv":
            self.take("(")
            inner = self.chain()
            self.take(")")
            return inner.inverse()
        self.take("(")
        args: list[tuple[Quantity, int]] = []
        if self.peek().text != ")":
            args.append((self.quantity(), self.peek().pos))
            while self.peek().text == ",":
                self.i += 1
                args.append((self.quantity(), self.peek().pos))
        self.take(")")
        return self.postfix(self.build(name, args))

    def postfix(self, t: Transform) -> Transform:
        if self.peek().text == "^":
            self.i += 1
            self.take("-")
            one = self.take(kind="num")
            if float(one.text) != 1:
                raise ExpressionError(_where(self.src, one.pos, "only ^-1 (the inverse) is supported"))
            return t.inverse()
        if self.peek().text == "⁻":
            self.i += 1
            self.take("¹")
            return t.inverse()
        return t

    def number(self) -> float:
        return self.quantity().value

    def quantity(self) -> Quantity:
        start = self.peek().pos
        unit: str | None = None
        sign = 1.0
        while self.peek().text in ("-", "+"):
            sign *= -1.0 if self.take().text == "-" else 1.0
        t = self.peek()
        if t.kind == "num":
            value = float(self.take().text)
            if self.peek().text == "pi":
                self.i += 1
                value *= math.pi
                unit = "pi"
        elif t.text == "pi":
            self.i += 1
            value = math.pi
            unit = "pi"
        else:
            raise ExpressionError(
                _where(self.src, t.pos, f"expected a number, got {t.text!r}" if t.kind != "end" else "expected a number, got the end")
            )
        if self.peek().text == "/":
            self.i += 1
            d = self.take(kind="num")
            if float(d.text) == 0:
                raise ExpressionError(_where(self.src, d.pos, "division by zero"))
            value /= float(d.text)
        u = self.peek()
        if u.kind == "name" and u.text in ("deg", "rad"):
            self.i += 1
            unit = u.text
            if u.text == "deg":
                value = math.radians(value)
        if not math.isfinite(value):
            raise ExpressionError(_where(self.src, t.pos, "numbers must be finite"))
        end = self.peek().pos if self.peek().kind != "end" else len(self.src)
        return Quantity(sign * value, unit, self.src[start:end].strip())

    def build(self, name: _Tok, quantities: list[tuple[Quantity, int]]) -> Transform:
        n = name.text
        angles = {"Rx": (0,), "Ry": (0,), "Rz": (0,), "R": (3,)}.get(n, ())
        a: list[float] = []
        for i, (q, pos) in enumerate(quantities):
            try:
                a.append(q.angle(degrees=self.degrees, radians=self.radians, what=f"{n}()'s angle") if i in angles
                         else q.plain(f"{n}()'s argument"))  # fmt: skip
            except ExpressionError as exc:
                raise ExpressionError(_where(self.src, pos - len(q.text), str(exc))) from None
        arity = {"T": (3,), "S": (1, 3), "Rx": (1,), "Ry": (1,), "Rz": (1,), "R": (4,), "Q": (4,), "I": (0,)}
        if n not in arity:
            raise ExpressionError(_where(self.src, name.pos, f"unknown transform {n!r}; use T, S, Rx, Ry, Rz, R, Q or I"))
        if len(a) not in arity[n]:
            want = " or ".join(str(k) for k in arity[n])
            raise ExpressionError(_where(self.src, name.pos, f"{n}() takes {want} numbers, got {len(a)}"))
        if n == "T":
            return Transform.from_translation(a)
        if n == "S":
            return Transform.from_scaling(a[0] if len(a) == 1 else a)
        if n in ("Rx", "Ry", "Rz"):
            elementary: Transform = getattr(Transform, f"from_rotation_{n[1]}")(a[0])
            return elementary
        if n == "R":
            return Transform.from_rotation(Rotation.from_axis_angle(a[:3], a[3]))
        if n == "Q":
            return Transform.from_rotation(Rotation.from_quat_wxyz(a))
        return Transform.identity()


def parse(src: str, *, degrees: bool = False, radians: bool = False) -> Transform:
    """The transform an expression denotes (raises :class:`ExpressionError` showing where it went wrong).

    Angles without a unit are in degrees with ``degrees=True``, else in radians, where a bare one above 2π
    is refused unless ``radians=True`` (see the module docstring)."""
    if not isinstance(src, str):
        raise TypeError(f"expression must be a string, got {type(src).__name__}")
    if not src.strip():
        raise ExpressionError("empty expression: write a chain such as 'T(1, 2, 3) Ry(90deg) S(2)'")
    p = _Parser(src, degrees=degrees, radians=radians)
    out = p.chain()
    p.take(kind="end")
    return out


def parse_number(text: str) -> float:
    """One number of the grammar: ``30deg``, ``-pi/2``, ``1e-3``, ``0.5rad``."""
    return parse_quantity(text).value


def parse_quantity(text: str) -> Quantity:
    """One number of the grammar with its unit as written (:class:`Quantity`)."""
    p = _Parser(text)
    v = p.quantity()
    p.take(kind="end")
    return v
