"""Generate the C source of xyzw's compiled extension from the kernels (run by the build, not by users).

Every signature of :mod:`xyzw.kernels.catalogue` is traced (:mod:`xyzw.backend.trace`) into straight-line
code, which becomes C twice over:

* a loop over a flat batch, for float64 and for float32 arrays (the arithmetic in double either way, as the
  NumPy path computes float32 batches in float64 and rounds once), with each input either one value per
  element or one value for the whole batch. The usual stride patterns get their own copy of the loop, so
  that the compiler sees constant strides (except where a vectorised loop reads a width the vectoriser
  cannot de-interleave, :func:`interleaves`); any other pattern takes a copy with strides read at run time;
* a function of one value's floats, which returns the result as Python floats.

Where one side of a select needs assignments of its own that call the C library, they run in a branch, only
where that side is chosen (:func:`_block`); every value that is used comes from the same operations.

A loop that calls ``atan2``, ``tan``, ``exp``, ``log``, ``sin`` or ``cos`` runs each block of elements in
passes, with NumPy's own loops of those functions between them (:mod:`generate_staged`): the NumPy path's
bits, and NumPy's vectorised functions where it has them. Those passes, and the loops with enough
arithmetic for each number they move, are left to the compiler's vectoriser (:func:`vectorised`, in
``_ext_vector.c``); the others are compiled without it (``setup.py``), test their outputs for inf and NaN a
block at a time, and run four elements at a time in the lanes of a vector where they do enough arithmetic
(:mod:`generate_lanes`). No choice changes an operation, so none changes a bit.

The C is compiled without floating-point contraction (``-ffp-contract=off``) and without fast-math, so each
``+ - * /`` and ``sqrt`` rounds as it does on Python floats and NumPy arrays; ``sin``, ``atan2`` and the
other functions of one value are the C library's, as Python's ``math`` module calls them.

    python tools/generate_extension.py OUT_DIR      # writes OUT_DIR/_ext*.c
"""

from __future__ import annotations

import hashlib
import importlib
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tools"))

from generate_lanes import PRELUDE as LANES_PRELUDE  # noqa: E402
from generate_lanes import lanes_source, worth_lanes  # noqa: E402
from generate_staged import STAGE, buffers, final_lines, passes, plan, stages  # noqa: E402
from generate_staged import prelude as staged_prelude  # noqa: E402
from generate_staged import table as staged_table  # noqa: E402

from xyzw.backend.extension import signature, source_hash, source_stamps  # noqa: E402
from xyzw.backend.trace import Tracer, literal, trace  # noqa: E402
from xyzw.kernels import catalogue  # noqa: E402
from xyzw.kernels.num import NONFINITE_OK  # noqa: E402

PARTS = 4  # source files, compiled in parallel


@dataclass
class Traced:
    sig: str
    lines: list[str]
    booleans: list[bool]
    in_names: list[list[str]]  # per input (the arrays, then the numbers)
    n_arrays: int
    refs: list[str]  # per output component: a name or a literal
    flags: list[bool]  # per output component: a boolean
    single: bool  # the kernel gives one number, not a tuple
    finite: bool  # a non-finite result of finite input is an overflow, refused (not a kernel marked nonfinite_ok)


def resolve(dotted: str) -> Any:
    mod, _, name = dotted.rpartition(".")
    obj: Any = importlib.import_module(mod)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def trace_entry(e: catalogue.Entry) -> Traced:
    kernel = resolve(e.kernel)
    n_pos = len(e.widths)
    static, dyn = dict(e.static), tuple(e.dyn)

    def wrapped(*xs: Any) -> Any:
        return kernel(*xs[:n_pos], **static, **dict(zip(dyn, xs[n_pos:], strict=True)))

    widths = (*e.widths, *(1,) * len(dyn))
    bare = (*(False,) * n_pos, *(True,) * len(dyn))
    prog, names, out = trace(wrapped, widths, bare, {})
    outs = out if isinstance(out, tuple) else (out,)
    refs, flags = [], []
    for o in outs:
        if isinstance(o, Tracer):
            refs.append(o.name)
            flags.append(o.boolean)
        elif isinstance(o, (bool, int, float)):
            if not math.isfinite(o):  # a loop's test of its block of outputs counts every output as a number
                raise ValueError(f"{e.kernel}: output {o!r} is a constant inf or NaN")
            refs.append(literal(float(o)))
            flags.append(False)
        else:
            raise TypeError(f"{e.kernel}: output {o!r} is not traceable")
    sig = signature(e.kernel, tuple(e.widths), static, dyn)
    return Traced(sig, prog.lines, prog.booleans, names, n_pos, refs, flags, not isinstance(out, tuple), kernel not in NONFINITE_OK)


_C_NAMES = {"math.nan": "NAN", "math.inf": "INFINITY", "math.": "", "True": "1", "False": "0"}


def c_expr(expr: str) -> str:
    """One traced right-hand side (names, literals, operators, selects, math calls) as C."""
    if expr.startswith("(") and " if " in expr:  # "(a if c else b)": operands are names or literals
        a, rest = expr[1:-1].split(" if ", 1)
        c, b = rest.split(" else ", 1)
        expr = f"({c} ? {a} : {b})"
    elif expr.startswith(("max(", "min(")):  # Python's max(a, b) is b if b > a else a (NaN and -0.0 included)
        a, b = expr[4:-1].split(", ")
        expr = f"({b} {'>' if expr[1] == 'a' else '<'} {a} ? {b} : {a})"
    elif expr.startswith("not "):
        expr = f"!{expr[4:]}"
    elif " ** " in expr:
        a, b = expr.split(" ** ")
        expr = f"pow({a}, {b})"
    for py, c in _C_NAMES.items():
        expr = expr.replace(py, c)
    return expr


_NAME = re.compile(r"\bt\d+\b")
# calls into the C library (not single instructions): worth a branch that skips them, where a select does not
# need them; a loop that calls one is not vectorised anyway, so the branch costs it nothing
_COSTLY = re.compile(r"\bmath\.(?!sqrt\(|fabs\(|floor\(|ceil\(|copysign\()\w+\(| \*\* ")


def statements(t: Traced) -> list[str]:
    """The kernel's assignments as C, the ones that only one side of a select needs moved into a branch of it
    where they call the C library (:func:`_block`); the same operations on every value that is used."""
    parsed, index, users = _parse(t)
    return _block(list(range(len(parsed))), parsed, index, users, t.booleans, _value_numbers(parsed))


def sides(t: Traced) -> dict[int, tuple[str, bool]]:
    """Per assignment that :func:`statements` runs in a branch of an outermost select: the select's condition
    and the side (True for the condition's) whose value needs it."""
    parsed, index, users = _parse(t)
    members = list(range(len(parsed)))
    out = {}
    for at, (cone_a, cone_b) in _branches(members, parsed, index, users, _value_numbers(parsed))[1].items():
        c = _select(parsed[at][1])[0]  # type: ignore[index]
        out |= {i: (c, True) for i in cone_a} | {i: (c, False) for i in cone_b}
    return out


def _parse(t: Traced) -> tuple[list[tuple[str, str]], dict[str, int], list[list[int]]]:
    """The assignments as (name, expression), each name's index, and each assignment's users (-1: an output)."""
    parsed = []
    for line in t.lines:
        name, expr = line.split(" = ", 1)
        parsed.append((name, expr))
    index = {name: i for i, (name, _) in enumerate(parsed)}
    users: list[list[int]] = [[] for _ in parsed]
    for i, (_, expr) in enumerate(parsed):
        for ref in _NAME.findall(expr):
            users[index[ref]].append(i)
    for ref in t.refs:  # an output is needed whatever the selects choose
        if ref in index:
            users[index[ref]].append(-1)
    return parsed, index, users


def _select(expr: str) -> tuple[str, str, str] | None:
    if expr.startswith("(") and " if " in expr:
        a, rest = expr[1:-1].split(" if ", 1)
        c, b = rest.split(" else ", 1)
        return c, a, b
    return None


def _cone(arm: str, at: int, members: set[int], parsed: list[tuple[str, str]], index: dict[str, int],
          users: list[list[int]]) -> set[int]:  # fmt: skip
    """The assignments among ``members`` that only the select at ``at`` needs, through its side ``arm``."""
    i = index.get(arm)
    if i is None or i not in members or users[i] != [at]:
        return set()
    cone = {i}
    grown = True
    while grown:
        grown = False
        for j in list(cone):
            for ref in _NAME.findall(parsed[j][1]):
                k = index[ref]
                if k in members and k not in cone and all(u in cone for u in users[k]):
                    cone.add(k)
                    grown = True
    return cone


_SIN_COS = re.compile(r"math\.(sin|cos)\((\w+)\)")


def _worth_a_branch(cone: set[int], parsed: list[tuple[str, str]], free: set[int], numbers: tuple[list[str], dict[str, str]]) -> bool:
    """Whether the assignments ``cone`` call the C library, other than a sine (cosine) whose cosine (sine) of
    the same angle stays outside: the compiler makes the two one ``sincos`` call only where both always run."""
    keys, first = numbers
    outside = {keys[k] for k in free - cone}
    for j in cone:
        expr = parsed[j][1]
        if not _COSTLY.search(expr):
            continue
        m = _SIN_COS.fullmatch(expr)
        if m is None:
            return True
        angle = m.group(2)
        if _NAME.fullmatch(angle):
            angle = first[keys[int(angle[1:])]]
        if f"math.{'cos' if m.group(1) == 'sin' else 'sin'}({angle})" not in outside:
            return True
    return False


def _value_numbers(parsed: list[tuple[str, str]]) -> tuple[list[str], dict[str, str]]:
    """Per assignment, its expression with every name replaced by the first name of an equal expression; and
    from each such expression, that first name."""
    first: dict[str, str] = {}
    keys: list[str] = []
    for name, expr in parsed:
        key = _NAME.sub(lambda m: first[keys[int(m.group()[1:])]], expr)
        first.setdefault(key, name)
        keys.append(key)
    return keys, first


def _branches(members: list[int], parsed: list[tuple[str, str]], index: dict[str, int], users: list[list[int]],
              numbers: tuple[list[str], dict[str, str]]) -> tuple[set[int], dict[int, tuple[set[int], set[int]]]]:  # fmt: skip
    """The selects among ``members`` that become an ``if`` (:func:`_block`), each with the assignments that only
    its sides need, and the members left outside every branch."""
    free = set(members)
    branches: dict[int, tuple[set[int], set[int]]] = {}
    for at in reversed(members):  # the outermost select first: a side's cone may hold selects of its own
        sel = _select(parsed[at][1]) if at in free else None
        if sel is None:
            continue
        _, a, b = sel
        cone_a = _cone(a, at, free, parsed, index, users) if a != b else set()
        cone_b = _cone(b, at, free, parsed, index, users) if a != b else set()
        if _worth_a_branch(cone_a | cone_b, parsed, free, numbers):
            branches[at] = (cone_a, cone_b)
            free -= cone_a | cone_b
    return free, branches


def _block(members: list[int], parsed: list[tuple[str, str]], index: dict[str, int], users: list[list[int]],
           booleans: list[bool], numbers: tuple[list[str], dict[str, str]]) -> list[str]:  # fmt: skip
    """C for the assignments ``members`` (in order). A select whose side needs assignments that nothing else
    needs, one of them a call into the C library, becomes an ``if``: those assignments run only where that
    side is chosen (at a gimbal lock, a tiny angle, a zero norm), which gives the same bits."""
    free, branches = _branches(members, parsed, index, users, numbers)
    out = []
    for i in members:
        if i not in free:
            continue
        name, expr = parsed[i]
        kind = "int" if booleans[i] else "double"
        if i not in branches:
            out.append(f"const {kind} {name} = {c_expr(expr)};")
            continue
        c, a, b = _select(expr)  # type: ignore[misc]
        cone_a, cone_b = branches[i]
        inner_a = _block(sorted(cone_a), parsed, index, users, booleans, numbers)
        inner_b = _block(sorted(cone_b), parsed, index, users, booleans, numbers)
        out.append(f"{kind} {name};")
        out.append(f"if ({c_expr(c)}) {{")
        out += [f"    {s}" for s in inner_a] + [f"    {name} = {c_expr(a)};", "} else {"]
        out += [f"    {s}" for s in inner_b] + [f"    {name} = {c_expr(b)};", "}"]
    return out


def vectorised(t: Traced) -> bool:
    """Whether the loop of ``t`` is left to the compiler's vectoriser: where it does at least
    :data:`VECTOR_WORK` operations for each number it reads or writes, and calls no C library function
    (which would keep it scalar anyway). Below that, the vector code's de-interleaving of each element's
    components (a quaternion's four numbers into four registers and back) costs more than the vector
    arithmetic saves, as the batch benchmark measured for the quaternion product and the 4x4 rigid
    inverse; above it, the rotation of vectors and the 4x4 inverse gained from vectorising."""
    if any(_COSTLY.search(line) for line in t.lines):
        return False
    streamed = sum(len(c) for c in t.in_names) + len(t.refs)
    return len(t.lines) >= VECTOR_WORK * streamed


VECTOR_WORK = 5.5


def interleaves(width: int) -> bool:
    """Whether gcc's vectoriser de-interleaves elements of ``width`` consecutive numbers read at a constant
    stride: groups of a power of two or of three. For another width (a 3x3 matrix's nine) it gives up on a
    constant stride and leaves the loop scalar, where a stride known only at run time is vectorised with one
    load per lane (``from_matrix_checked`` became twice as fast)."""
    while width % 2 == 0:
        width //= 2
    return width in (1, 3)


def loop_source(i: int, t: Traced, ctype: str, vector: bool) -> str:
    """The loop of entry ``i`` over arrays of ``ctype``: an inline body with strides as arguments, and the
    copies of it that the dispatcher picks (constant strides for the usual patterns, run-time ones else).

    A vectorised loop (:func:`vectorised`) tests each element's outputs as it goes. A scalar loop runs in
    blocks and tests each block's outputs in a second, vectorised loop over them, while they are in the
    first-level cache."""
    suffix = "f64" if ctype == "double" else "f32"
    n_in = len(t.in_names)
    width = len(t.refs)
    types = [ctype if j < t.n_arrays else "double" for j in range(n_in)]
    params = "".join(f"const {types[j]} *restrict p{j}, int64_t s{j}, " for j in range(n_in))
    staged = plan(t.lines, sides(t))
    vector = vector and staged is None  # a staged loop's passes are vectorised, it is not: it runs in blocks
    loads = [f"const double {c} = (double)p{j}[s{j} * k + {m}];" for j, comps in enumerate(t.in_names) for m, c in enumerate(comps)]
    body = [*loads, *statements(t)]
    n_computed = len(body)
    finite = []
    for m, (ref, boolean) in enumerate(zip(t.refs, t.flags, strict=True)):
        if vector:
            body.append(f"const {ctype} o{m} = ({ctype})({c_expr(ref)});")
            body.append(f"out[{width} * k + {m}] = o{m};")
        else:
            body.append(f"out[{width} * k + {m}] = ({ctype})({c_expr(ref)});")
        if not boolean and ref[0] in "ta":  # a traced value (a literal is finite)
            finite.append(m)
    fn = f"body_{i}_{suffix}"
    scalar = not vector and not any(_COSTLY.search(line) for line in t.lines)
    # four elements at a time in the usual stride pattern (1) and in the one where the first array is one value
    # for the batch (2), where either is worth it; the body is given which one its caller's pattern is
    modes = {
        m: src
        for m, first in ((1, False), (2, True))
        if scalar and (not first or t.n_arrays >= 2) and worth_lanes(t, first) and (src := lanes_source(i, t, ctype, first))
    }
    lanes = "".join(modes.values())
    # a vectorised loop's flag has the outputs' type, which keeps it vectorisable; a scalar loop's is an int
    head = (
        f"static XYZW_INLINE int {fn}({params}{ctype} *restrict out, int64_t lo, int64_t hi{', const int lanes' if lanes else ''}) {{\n"
        f"    {ctype if vector else 'int'} bad = 0;\n"
    )
    # a block's outputs are flags (0 or 1) and finite literals (trace_entry refuses others) besides the numbers,
    # so one pass over the whole block finds what a test of the numbers' columns would, and it vectorises
    check = f"        bad |= xyzw_nonfinite_{suffix}(out + {width} * b, {width} * (e - b));\n" if finite else ""
    if vector:  # o - o is NaN exactly when o is inf or NaN
        if finite:
            body += [f"const {ctype} nf = {' + '.join(f'(o{m} - o{m})' for m in finite)};", "bad = nf != nf ? 1 : bad;"]
        inner = "".join(f"        {s}\n" for s in body)
        src = f"{head}    for (int64_t k = lo; k < hi; k++) {{\n{inner}    }}\n    return bad != 0;\n}}\n\n"
    elif staged is not None:  # passes over each block, NumPy's loops for the costlier calls between them
        final = Traced(t.sig, final_lines(staged), t.booleans, t.in_names, t.n_arrays, t.refs, t.flags, t.single, t.finite)
        last = [*loads, *statements(final), *body[n_computed:]]
        src = f"{head}" + "".join(f"    {s}\n" for s in buffers(staged))
        src += f"    for (int64_t b = lo; b < hi; b += {STAGE}) {{\n        const int64_t e = hi - b > {STAGE} ? b + {STAGE} : hi;\n"
        src += passes(staged, t.booleans, c_expr, loads)
        inner = "".join(f"            {s}\n" for s in last)
        src += f"        for (int64_t k = b; k < e; k++) {{\n            const int64_t j = k - b;\n{inner}        }}\n"
        src += f"{check}    }}\n    return bad;\n}}\n\n"
    else:
        inner = "".join(f"            {s}\n" for s in body)
        # four elements at a time where the strides are the usual ones, the rest of the block one at a time
        args = "".join(f"p{j}, " for j in range(n_in))
        four = "".join(
            f"        if (lanes == {m})\n            for (; k + 4 <= e; k += 4) lanes_{i}_{suffix}{'_first' if m == 2 else ''}({args}out, k);\n"
            for m in modes
        )
        four = f"#if XYZW_LANES\n{four}#endif\n" if four else ""
        src = (
            f"{lanes}{head}    for (int64_t b = lo; b < hi; b += XYZW_BLOCK({width})) {{\n"
            f"        const int64_t e = hi - b > XYZW_BLOCK({width}) ? b + XYZW_BLOCK({width}) : hi;\n"
            f"        int64_t k = b;\n{four}        for (; k < e; k++) {{\n{inner}        }}\n{check}    }}\n    return bad;\n}}\n\n"
        )
    widths = [len(c) for c in t.in_names]

    def call(strides: list[str], mode: int = 0) -> str:
        args = "".join(f"(const {types[j]} *)p[{j}], {strides[j]}, " for j in range(n_in))
        return f"    return {fn}({args}({ctype} *)out, lo, hi{f', {mode}' if lanes else ''});\n"

    head = "(void *const *p, const int64_t *st, void *out, int64_t lo, int64_t hi)"
    # every array one value per element, every number one for the batch; a vectorised loop (or pass) is
    # given the stride of an array whose width the vectoriser cannot de-interleave at run time (it equals
    # the width)
    constant = not (vector or staged is not None)

    def stride(j: int) -> str:
        if j >= t.n_arrays:
            return "0"
        return str(widths[j]) if constant or interleaves(widths[j]) else f"st[{j}]"

    usual = [stride(j) for j in range(n_in)]

    def unused(strides: list[str]) -> str:
        return "" if any(x.startswith("st[") for x in strides) else "    (void)st;\n"

    src += f"static XYZW_CLONES int loop_{i}_{suffix}_usual{head} {{\n{unused(usual)}{call(usual, 1)}}}\n\n"
    if t.n_arrays >= 2:  # the first array one value for the batch (one rotation applied to many vectors)
        first = ["0", *usual[1:]]
        src += f"static XYZW_CLONES int loop_{i}_{suffix}_first{head} {{\n{unused(first)}{call(first, 2)}}}\n\n"
    src += f"static XYZW_CLONES int loop_{i}_{suffix}_any{head} {{\n{call([f'st[{j}]' for j in range(n_in)])}}}\n\n"
    return src


def scalar_source(i: int, t: Traced) -> str:
    """``compute_i(x, out)``: the kernel on one value's doubles (what the fast methods call), and
    ``scalar_i(*floats)``, which returns them as a Python float or a tuple."""
    args = [c for comps in t.in_names for c in comps]
    n, k = len(args), len(t.refs)
    body = "".join(f"    const double {a} = x[{m}];\n" for m, a in enumerate(args))
    body += "".join(f"    {s}\n" for s in statements(t))
    body += "".join(f"    out[{m}] = {c_expr(ref)};\n" for m, ref in enumerate(t.refs))
    flags = "".join("1" if f else "0" for f in t.flags)
    numbers = [f"(out[{m}] - out[{m}])" for m, f in enumerate(t.flags) if not f]
    check = f"    if ({' + '.join(numbers)} != 0.0) return xyzw_overflow({i});\n" if t.finite and numbers else ""
    src = f"void xyzw_compute_{i}(const double *x, double *out) {{\n    (void)x;\n{body}}}\n\n"
    src += (
        f"PyObject *xyzw_scalar_{i}(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {{\n"
        f"    (void)self;\n    double x[{max(n, 1)}], out[{k}];\n"
        f"    if (xyzw_read_args(args, nargs, {n}, x) < 0) return NULL;\n"
        f"    xyzw_compute_{i}(x, out);\n{check}"
        f'    return xyzw_box(out, {k}, "{flags}", {int(t.single)});\n}}\n\n'
    )
    return src


PRELUDE = r"""/* Generated by tools/generate_extension.py from xyzw's kernels: do not edit. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>

#if defined(__GNUC__)
#define XYZW_INLINE inline __attribute__((always_inline))
#else
#define XYZW_INLINE __forceinline
#endif
/* code for the CPU found at run time (gcc's function multi-versioning, on x86-64 Linux) */
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
#define XYZW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define XYZW_CLONES
#endif
#if !defined(__STDC_VERSION__) || defined(_MSC_VER)
#define restrict __restrict
#endif
#include <string.h>
#if defined(_OPENMP) || defined(XYZW_OPENMP_SIMD)
#define XYZW_PRAGMA(x) _Pragma(#x)
#define XYZW_SIMD_OR(v) XYZW_PRAGMA(omp simd reduction(| : v))
#else
#define XYZW_SIMD_OR(v)
#endif

/* elements a loop computes before it checks their outputs: 1024 numbers (8 KiB of float64) */
#define XYZW_BLOCK(width) ((int64_t)(1024 / (width) > 0 ? 1024 / (width) : 1))

/* whether any of the n numbers at x is inf or NaN: its exponent bits all set (an integer test, which
   vectorises without reordering any floating-point operation) */
#define XYZW_NONFINITE(suffix, type, bits, exponent)                                  \
    static XYZW_INLINE int xyzw_nonfinite_##suffix(const type *x, int64_t n) {        \
        bits any = 0;                                                                 \
        XYZW_SIMD_OR(any)                                                             \
        for (int64_t i = 0; i < n; i++) {                                             \
            bits u;                                                                   \
            memcpy(&u, x + i, sizeof u);                                              \
            any |= (u & exponent) == exponent;                                        \
        }                                                                             \
        return any != 0;                                                              \
    }
XYZW_NONFINITE(f64, double, uint64_t, 0x7ff0000000000000u)
XYZW_NONFINITE(f32, float, uint32_t, 0x7f800000u)

typedef int (*xyzw_loop)(void *const *p, const int64_t *st, void *out, int64_t lo, int64_t hi);
int xyzw_read_args(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t n, double *x);
PyObject *xyzw_box(const double *out, int k, const char *flags, int single);
PyObject *xyzw_overflow(int entry);
"""


def part_source(items: list[tuple[int, Traced]], vector: bool = False) -> str:
    """A C file of the entries ``items``, their loops all vectorised or all scalar (:func:`vectorised`)."""
    src = [PRELUDE, staged_prelude()] if vector else [PRELUDE, LANES_PRELUDE, staged_prelude()]
    for i, t in items:
        src.append(loop_source(i, t, "double", vector))
        src.append(loop_source(i, t, "float", vector))
        src.append(scalar_source(i, t))
        loops = []
        for suffix in ("f64", "f32"):
            first = f"loop_{i}_{suffix}_first" if t.n_arrays >= 2 else "NULL"
            loops.append(f"loop_{i}_{suffix}_usual, {first}, loop_{i}_{suffix}_any")
        src.append(f"const xyzw_loop xyzw_loops_{i}[6] = {{{', '.join(loops)}}};\n\n")
    return "".join(src)


def main_source(traced: list[Traced], files: tuple[str, ...], digest: str) -> str:
    decls = "".join(
        f"extern const xyzw_loop xyzw_loops_{i}[6];\nPyObject *xyzw_scalar_{i}(PyObject *, PyObject *const *, Py_ssize_t);\n"
        f"void xyzw_compute_{i}(const double *, double *);\n"
        for i in range(len(traced))
    )
    computes = ",\n".join(f"    {{xyzw_compute_{i}, {sum(len(c) for c in t.in_names)}, {len(t.refs)}}}" for i, t in enumerate(traced))
    entries = ",\n".join(
        f"    {{xyzw_loops_{i}, {len(t.in_names)}, {t.n_arrays}, {len(t.refs)}, {{{', '.join(str(len(c)) for c in t.in_names)}}}}}"
        for i, t in enumerate(traced)
    )
    methods = "".join(
        f'    {{"scalar_{i}", (PyCFunction)(void (*)(void))xyzw_scalar_{i}, METH_FASTCALL, NULL}},\n' for i in range(len(traced))
    )
    max_in = max(len(t.in_names) for t in traced)
    here = Path(__file__).parent
    # the module around the loops, with the value types' C (storage and makers, then fast operations) inside
    parts = (here / "extension_values.c").read_text() + "\n" + (here / "extension_fast.c").read_text()
    template = (here / "extension_main.c").read_text().replace("/*VALUE_TYPES*/", parts)
    return (
        template.replace("/*DECLS*/", decls)
        .replace("/*STAGED*/", staged_table())
        .replace("/*ENTRIES*/", entries)
        .replace("/*COMPUTES*/", computes)
        .replace("/*METHODS*/", methods)
        .replace("/*MAX_IN*/", str(max_in))
        .replace("/*N_ENTRIES*/", str(len(traced)))
        .replace("/*LOOP_SIGNATURES*/", ",\n".join(f"    {_c_string(t.sig)}" for t in traced))
        .replace("/*LOOP_WIDTHS*/", ", ".join(f"{len(t.refs)}, {int(t.single)}" for t in traced))
        .replace("/*SOURCE_FILES*/", ", ".join(_c_string(f) for f in files))
        .replace("/*N_SOURCE_FILES*/", str(len(files)))
        .replace("/*SOURCE_HASH*/", _c_string(digest))
        .replace("/*SOURCE_STAMPS*/", _c_string(source_stamps(files)))
    )


def _c_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def generate(out_dir: Path) -> list[Path]:
    entries = catalogue.entries()
    traced = [trace_entry(e) for e in entries]
    sigs = [t.sig for t in traced]
    if len(set(sigs)) != len(sigs):
        raise ValueError("the catalogue names a signature twice")
    files = catalogue.source_files()
    digest = source_hash(files)
    out_dir.mkdir(parents=True, exist_ok=True)
    # a staged loop's passes call nothing, and vectorise: the compiler is left to them
    vector = [vectorised(t) or stages(t.lines) for t in traced]
    items = [it for it in enumerate(traced) if not vector[it[0]]]
    paths = []
    # the long kernels spread over the parts, so that they compile in about the same time
    order = sorted(items, key=lambda it: -len(it[1].lines))
    parts: list[list[tuple[int, Traced]]] = [[] for _ in range(PARTS)]
    for k, it in enumerate(order):
        parts[k % PARTS].append(it)
    for k, part in enumerate(parts):
        paths.append(_write(out_dir / f"_ext_part{k}.c", part_source(sorted(part, key=lambda it: it[0]))))
    # the loops left to the compiler's vectoriser: the build compiles only this part with it on
    paths.append(_write(out_dir / "_ext_vector.c", part_source([it for it in enumerate(traced) if vector[it[0]]], vector=True)))
    paths.append(_write(out_dir / "_ext_main.c", main_source(traced, files, digest)))
    return paths


def _write(path: Path, text: str) -> Path:
    """Write ``text`` unless the file holds it already (an unchanged part is not compiled again)."""
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path


if __name__ == "__main__":
    for p in generate(Path(sys.argv[1] if len(sys.argv) > 1 else "build/generated")):
        print(p, hashlib.sha256(p.read_bytes()).hexdigest()[:12])
