"""A small language for transform chains, as ``xyzw explain`` reads them.

Grammar (whitespace is free; juxtaposition, ``@`` and ``*`` all compose, and
the rightmost factor applies first, as with matrices)::

    chain   := factor (("@" | "*")? factor)*
    factor  := call | "(" chain ")" | "inv" "(" chain ")"
    call    := NAME "(" [number ("," number)*] ")"
    number  := ["-" | "+"] (FLOAT | "pi" | FLOAT "pi") ["/" FLOAT] ["deg" | "rad"]

    T(x, y, z)          translation          S(s) or S(sx, sy, sz)    scale
    Rx(a) Ry(a) Rz(a)   rotation about x, y, z (radians unless "deg")
    R(ax, ay, az, a)    rotation by a about the axis (ax, ay, az)
    Q(w, x, y, z)       rotation by a quaternion, wxyz order
    I()                 identity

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
    def __init__(self, src: str) -> None:
        self.src = src
        self.toks = _tokens(src)
        self.i = 0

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
        args: list[float] = []
        if self.peek().text != ")":
            args.append(self.number())
            while self.peek().text == ",":
                self.i += 1
                args.append(self.number())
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
        sign = 1.0
        while self.peek().text in ("-", "+"):
            sign *= -1.0 if self.take().text == "-" else 1.0
        t = self.peek()
        if t.kind == "num":
            value = float(self.take().text)
            if self.peek().text == "pi":
                self.i += 1
                value *= math.pi
        elif t.text == "pi":
            self.i += 1
            value = math.pi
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
        unit = self.peek()
        if unit.kind == "name" and unit.text in ("deg", "rad"):
            self.i += 1
            if unit.text == "deg":
                value = math.radians(value)
        if not math.isfinite(value):
            raise ExpressionError(_where(self.src, t.pos, "numbers must be finite"))
        return sign * value

    def build(self, name: _Tok, a: list[float]) -> Transform:
        n = name.text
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


def parse(src: str) -> Transform:
    """The transform an expression denotes (raises :class:`ExpressionError` showing where it went wrong)."""
    if not isinstance(src, str):
        raise TypeError(f"expression must be a string, got {type(src).__name__}")
    if not src.strip():
        raise ExpressionError("empty expression: write a chain such as 'T(1, 2, 3) Ry(90deg) S(2)'")
    p = _Parser(src)
    out = p.chain()
    p.take(kind="end")
    return out


def parse_number(text: str) -> float:
    """One number of the grammar: ``30deg``, ``-pi/2``, ``1e-3``, ``0.5rad``."""
    p = _Parser(text)
    v = p.number()
    p.take(kind="end")
    return v
