"""Trace a kernel into straight-line code.

A :class:`Tracer` is a number system of its own: running a kernel on tracers
records every operation (branches included: ``num.where`` and ``num.guard``
become selects with both sides computed) into a list of assignments. The
fused backend turns that list into one loop over the batch, so the kernel
source stays the only statement of each formula.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any, ClassVar

from xyzw.backend.checks import floats_are_finite, overflow_error
from xyzw.kernels.num import NONFINITE_OK

_MATH = {"sqrt", "sin", "cos", "tan", "exp", "log", "floor", "ceil", "atan2", "hypot", "copysign", "fabs"}


class Program:
    """The recorded assignments of one traced kernel."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.booleans: list[bool] = []  # per line: whether it assigns a boolean (the C loops declare its type)
        self.count = 0

    def emit(self, expr: str, boolean: bool = False) -> Tracer:
        name = f"t{self.count}"
        self.count += 1
        self.lines.append(f"{name} = {expr}")
        self.booleans.append(boolean)
        return Tracer(self, name, boolean)


def _ref(x: Any) -> str:
    if isinstance(x, Tracer):
        return x.name
    if isinstance(x, bool):
        return "True" if x else "False"
    if isinstance(x, (int, float)):
        return literal(float(x))
    raise TypeError(f"cannot trace a value of type {type(x).__name__}")


def literal(v: float) -> str:
    """Python source for a float constant (inf and nan need the math module)."""
    if v != v:
        return "math.nan"
    if v in (float("inf"), float("-inf")):
        return "math.inf" if v > 0 else "-math.inf"
    return repr(v)


class Tracer:
    """A recorded value: arithmetic and comparisons emit assignments."""

    __slots__ = ("boolean", "name", "prog")
    xyzw_namespace: ClassVar[Any]  # the functions num.namespace hands a kernel running on tracers (set below)

    def __init__(self, prog: Program, name: str, boolean: bool = False) -> None:
        self.prog, self.name, self.boolean = prog, name, boolean

    def _bin(self, op: str, other: Any, rev: bool = False, boolean: bool = False) -> Tracer:
        a, b = (_ref(other), self.name) if rev else (self.name, _ref(other))
        return self.prog.emit(f"{a} {op} {b}", boolean)

    def __add__(self, o: Any) -> Tracer:
        return self._bin("+", o)

    def __radd__(self, o: Any) -> Tracer:
        return self._bin("+", o, True)

    def __sub__(self, o: Any) -> Tracer:
        return self._bin("-", o)

    def __rsub__(self, o: Any) -> Tracer:
        return self._bin("-", o, True)

    def __mul__(self, o: Any) -> Tracer:
        return self._bin("*", o)

    def __rmul__(self, o: Any) -> Tracer:
        return self._bin("*", o, True)

    def __truediv__(self, o: Any) -> Tracer:
        return self._bin("/", o)

    def __rtruediv__(self, o: Any) -> Tracer:
        return self._bin("/", o, True)

    def __pow__(self, o: Any) -> Tracer:
        return self._bin("**", o)

    def __neg__(self) -> Tracer:
        return self.prog.emit(f"-{self.name}")

    def __pos__(self) -> Tracer:
        return self

    def __lt__(self, o: Any) -> Tracer:
        return self._bin("<", o, boolean=True)

    def __le__(self, o: Any) -> Tracer:
        return self._bin("<=", o, boolean=True)

    def __gt__(self, o: Any) -> Tracer:
        return self._bin(">", o, boolean=True)

    def __ge__(self, o: Any) -> Tracer:
        return self._bin(">=", o, boolean=True)

    def __eq__(self, o: Any) -> Tracer:  # type: ignore[override]
        return self._bin("==", o, boolean=True)

    def __ne__(self, o: Any) -> Tracer:  # type: ignore[override]
        return self._bin("!=", o, boolean=True)

    def __and__(self, o: Any) -> Tracer:
        return self._bin("&", o, boolean=True)  # on booleans: no short-circuit branch to stop vectorising

    __rand__ = __and__

    def __or__(self, o: Any) -> Tracer:
        return self._bin("|", o, boolean=True)

    __ror__ = __or__

    def __invert__(self) -> Tracer:
        return self.prog.emit(f"not {self.name}", True)

    def __bool__(self) -> bool:
        raise TypeError("a kernel branched on a traced value with `if`; use num.where")

    __hash__ = None  # type: ignore[assignment]


def _first_prog(xs: tuple[Any, ...]) -> Program:
    return next(x.prog for x in xs if isinstance(x, Tracer))


def _call(fn: str):  # type: ignore[no-untyped-def]
    def f(*xs: Any) -> Tracer:
        return _first_prog(xs).emit(f"math.{fn}({', '.join(_ref(x) for x in xs)})")

    return f


def _where(cond: Any, a: Any, b: Any) -> Any:
    if not isinstance(cond, Tracer):
        return a if cond else b
    boolean = all(isinstance(x, bool) or (isinstance(x, Tracer) and x.boolean) for x in (a, b))
    return cond.prog.emit(f"({_ref(a)} if {cond.name} else {_ref(b)})", boolean)


def _max(a: Any, b: Any) -> Tracer:
    p = _first_prog((a, b))
    return p.emit(f"max({_ref(a)}, {_ref(b)})")


def _min(a: Any, b: Any) -> Tracer:
    p = _first_prog((a, b))
    return p.emit(f"min({_ref(a)}, {_ref(b)})")


NAMESPACE = SimpleNamespace(
    sqrt=_call("sqrt"), sin=_call("sin"), cos=_call("cos"), tan=_call("tan"), exp=_call("exp"), log=_call("log"),
    floor=_call("floor"), ceil=_call("ceil"), atan2=_call("atan2"), hypot=_call("hypot"), copysign=_call("copysign"),
    abs=_call("fabs"), where=_where, maximum=_max, minimum=_min, raw=True,
)  # fmt: skip


def trace(kernel: Any, widths: tuple[int, ...], scalars: tuple[bool, ...], params: dict[str, Any]) -> tuple[Program, list[list[str]], Any]:
    """Run ``kernel`` on tracers: ``widths[i]`` components for input i (a bare
    component when ``scalars[i]``). Returns the program, the input names and the output."""
    prog = Program()
    names: list[list[str]] = []
    args = []
    for i, (k, bare) in enumerate(zip(widths, scalars, strict=True)):
        comps = [Tracer(prog, f"a{i}_{j}") for j in range(k)]
        names.append([c.name for c in comps])
        args.append(comps[0] if bare else tuple(comps))
    out = kernel(*args, **params)
    return prog, names, out


Tracer.xyzw_namespace = NAMESPACE


_python_functions: dict[Any, Any] = {}


def _refuser(kernel: Any) -> Any:
    name = f"{getattr(kernel, '__module__', '')}.{getattr(kernel, '__qualname__', 'kernel')}"

    def refuse(res: Any) -> None:
        if res is None or not floats_are_finite(res):
            raise overflow_error(name)

    return refuse


def python_function(
    kernel: Any, widths: tuple[int, ...], bare: tuple[bool, ...], static: dict[str, Any], dyn_names: tuple[str, ...]
) -> Any:
    """The kernel traced into one plain-Python function of floats (no dispatch per operation): the single
    values' path where the extension is not built. None when the kernel cannot be traced."""
    key = (kernel, widths, bare, tuple(sorted(static.items())), dyn_names)
    fn = _python_functions.get(key, False)
    if fn is not False:
        return fn
    n_pos = len(widths) - len(dyn_names)

    def wrapped(*xs: Any) -> Any:
        return kernel(*xs[:n_pos], **static, **dict(zip(dyn_names, xs[n_pos:], strict=True)))

    try:
        prog, names, out = trace(wrapped, widths, bare, {})
        outs = out if isinstance(out, tuple) else (out,)
        refs = [o.name if isinstance(o, Tracer) else literal(float(o)) for o in outs]
        args = ", ".join(c for comps in names for c in comps)
        body = "".join(f"    {line}\n" for line in prog.lines)
        ret = f"({', '.join(refs)},)" if isinstance(out, tuple) else refs[0]
        if kernel in NONFINITE_OK:
            src = f"def f({args}):\n{body}    return {ret}\n"
        else:  # finite input, so a result that is not finite overflowed: refused (see dispatch.call)
            total = "_sum(_r)" if isinstance(out, tuple) else "_r"
            inner = "".join(f"        {line}\n" for line in prog.lines)  # math raises OverflowError for some
            src = (f"def f({args}):\n    try:\n{inner}    except OverflowError:\n        _refuse(None)\n"
                   f"    _r = {ret}\n    _s = {total}\n    if _s - _s != 0.0:\n        _refuse(_r)\n    return _r\n")
        ns: dict[str, Any] = {"math": math, "_sum": sum, "_refuse": _refuser(kernel)}
        exec(compile(src, f"<xyzw kernel {getattr(kernel, '__name__', 'kernel')}>", "exec"), ns)
        fn = ns["f"]
    except Exception:  # not traceable (a boolean output, an unhashable parameter): the caller runs the kernel itself
        fn = None
    _python_functions[key] = fn
    return fn
