"""Four elements at a time: the lane form of a scalar loop's body, for :mod:`generate_extension`.

A loop that the compiler is not left to vectorise (its de-interleaving would cost more than it saves) still
does arithmetic that four elements can share: here each traced assignment becomes one operation on a vector
of four doubles, one lane per element (GCC's and Clang's vector extensions). Each lane rounds exactly as the
scalar statement does (``+ - * /`` and ``sqrt`` are correctly rounded either way, ``fabs`` and the selects
are bit operations, and contraction stays off), so the lanes give the scalar loop's bits.

The elements' components are brought into lanes and back by 4 x 4 transposes where a float64 value's width
is a multiple of four (a quaternion, a 4x4 matrix), by six shuffles where it is three (a vector), else one
number at a time. The lanes run in the usual stride pattern (every array one value per element, every
number one for the batch) and in the one where the first array is one value for the batch (one rotation
applied to many vectors: its numbers are the same in every lane); the scalar loop does the rest of each
block, and every other pattern.
"""

from __future__ import annotations

import re
from typing import Any

# arithmetic per number read or written at which four lanes beat one: below it, moving the numbers into
# lanes and back costs about what the shared arithmetic saves (the 4x4 rigid inverse mostly copies)
LANE_WORK = 1.5

_NAME = re.compile(r"^(t\d+|a\d+_\d+)$")
_NUMBER = re.compile(r"^-?(\d+\.?\d*(e[+-]?\d+)?|inf|nan)$")
_LITERALS = {"math.nan": "NAN", "math.inf": "INFINITY", "-math.inf": "(-INFINITY)"}
_ARITHMETIC = ("+", "-", "*", "/")
_COMPARISONS = ("<", "<=", ">", ">=", "==", "!=")
_CALLS = {"math.fabs": "XYZW_ABS", "math.sqrt": "xyzw_sqrt_d4", "math.floor": "xyzw_floor_d4", "math.ceil": "xyzw_ceil_d4"}

PRELUDE = r"""
/* four elements at a time in the lanes of a vector (GCC's and Clang's vector extensions) */
#if defined(__GNUC__)
#define XYZW_LANES 1
typedef double xyzw_d4 __attribute__((vector_size(32)));
typedef long long xyzw_m4 __attribute__((vector_size(32)));
#define XYZW_D4(x) ((xyzw_d4){(x), (x), (x), (x)})
#define XYZW_M4(x) ((xyzw_m4){(x), (x), (x), (x)})
#if defined(__clang__)
#define XYZW_SHUF(a, b, i, j, k, l) __builtin_shufflevector((a), (b), i, j, k, l)
#else
#define XYZW_SHUF(a, b, i, j, k, l) __builtin_shuffle((a), (b), (xyzw_m4){i, j, k, l})
#endif
#define XYZW_SEL(c, a, b) ((xyzw_d4)(((c) & (xyzw_m4)(a)) | (~(c) & (xyzw_m4)(b))))
#define XYZW_SELM(c, a, b) (((c) & (a)) | (~(c) & (b)))
#define XYZW_ABS(x) ((xyzw_d4)((xyzw_m4)(x) & XYZW_M4(0x7fffffffffffffffLL)))
/* component m of the four elements k..k+3 of width w, one number at a time */
#define XYZW_GATHER(p, w, k, m) \
    ((xyzw_d4){(double)(p)[(w) * (k) + (m)], (double)(p)[(w) * ((k) + 1) + (m)], (double)(p)[(w) * ((k) + 2) + (m)], (double)(p)[(w) * ((k) + 3) + (m)]})
#define XYZW_SCATTER(type, p, w, k, m, v)                                                                   \
    do {                                                                                                    \
        const xyzw_d4 v_ = (v);                                                                             \
        (p)[(w) * (k) + (m)] = (type)v_[0], (p)[(w) * ((k) + 1) + (m)] = (type)v_[1];                       \
        (p)[(w) * ((k) + 2) + (m)] = (type)v_[2], (p)[(w) * ((k) + 3) + (m)] = (type)v_[3];                 \
    } while (0)
/* components 4g..4g+3 of the four float64 elements k..k+3 of width w: a 4x4 transpose, and back */
#define XYZW_TRANSPOSE(r0, r1, r2, r3, c0, c1, c2, c3)                                                      \
    do {                                                                                                    \
        const xyzw_d4 u0_ = XYZW_SHUF(r0, r1, 0, 4, 2, 6), u1_ = XYZW_SHUF(r0, r1, 1, 5, 3, 7);            \
        const xyzw_d4 u2_ = XYZW_SHUF(r2, r3, 0, 4, 2, 6), u3_ = XYZW_SHUF(r2, r3, 1, 5, 3, 7);            \
        c0 = XYZW_SHUF(u0_, u2_, 0, 1, 4, 5), c1 = XYZW_SHUF(u1_, u3_, 0, 1, 4, 5);                        \
        c2 = XYZW_SHUF(u0_, u2_, 2, 3, 6, 7), c3 = XYZW_SHUF(u1_, u3_, 2, 3, 6, 7);                        \
    } while (0)
#define XYZW_LOAD4X4(p, w, k, g, c0, c1, c2, c3)                                                            \
    do {                                                                                                    \
        xyzw_d4 r0_, r1_, r2_, r3_;                                                                         \
        memcpy(&r0_, (p) + (w) * (k) + 4 * (g), 32), memcpy(&r1_, (p) + (w) * ((k) + 1) + 4 * (g), 32);     \
        memcpy(&r2_, (p) + (w) * ((k) + 2) + 4 * (g), 32), memcpy(&r3_, (p) + (w) * ((k) + 3) + 4 * (g), 32); \
        XYZW_TRANSPOSE(r0_, r1_, r2_, r3_, c0, c1, c2, c3);                                                 \
    } while (0)
#define XYZW_STORE4X4(p, w, k, g, c0, c1, c2, c3)                                                           \
    do {                                                                                                    \
        xyzw_d4 r0_, r1_, r2_, r3_;                                                                         \
        XYZW_TRANSPOSE(c0, c1, c2, c3, r0_, r1_, r2_, r3_);                                                 \
        memcpy((p) + (w) * (k) + 4 * (g), &r0_, 32), memcpy((p) + (w) * ((k) + 1) + 4 * (g), &r1_, 32);     \
        memcpy((p) + (w) * ((k) + 2) + 4 * (g), &r2_, 32), memcpy((p) + (w) * ((k) + 3) + 4 * (g), &r3_, 32); \
    } while (0)
/* the four float64 elements k..k+3 of width 3 (12 numbers: x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3) as
   their three components' lanes, and back */
#define XYZW_LOAD3X4(p, k, c0, c1, c2)                                                                      \
    do {                                                                                                    \
        xyzw_d4 r0_, r1_, r2_;                                                                              \
        memcpy(&r0_, (p) + 3 * (k), 32), memcpy(&r1_, (p) + 3 * (k) + 4, 32), memcpy(&r2_, (p) + 3 * (k) + 8, 32); \
        c0 = XYZW_SHUF(XYZW_SHUF(r0_, r1_, 0, 3, 6, 6), r2_, 0, 1, 2, 5);                                  \
        c1 = XYZW_SHUF(XYZW_SHUF(r0_, r1_, 1, 4, 7, 7), r2_, 0, 1, 2, 6);                                  \
        c2 = XYZW_SHUF(XYZW_SHUF(r0_, r1_, 2, 5, 5, 5), r2_, 0, 1, 4, 7);                                  \
    } while (0)
#define XYZW_STORE3X4(p, k, c0, c1, c2)                                                                     \
    do {                                                                                                    \
        const xyzw_d4 r0_ = XYZW_SHUF(XYZW_SHUF(c0, c1, 0, 4, 1, 1), c2, 0, 1, 4, 2);                       \
        const xyzw_d4 r1_ = XYZW_SHUF(XYZW_SHUF(c1, c2, 1, 5, 2, 2), c0, 0, 1, 6, 2);                       \
        const xyzw_d4 r2_ = XYZW_SHUF(XYZW_SHUF(c0, c2, 6, 3, 3, 7), c1, 0, 1, 7, 3);                       \
        memcpy((p) + 3 * (k), &r0_, 32), memcpy((p) + 3 * (k) + 4, &r1_, 32), memcpy((p) + 3 * (k) + 8, &r2_, 32); \
    } while (0)
#if defined(__x86_64__) || defined(_M_X64)
#include <emmintrin.h>
static XYZW_INLINE xyzw_d4 xyzw_sqrt_d4(xyzw_d4 x) { /* two lanes an instruction in SSE2, which every x86-64 has */
    const __m128d lo = _mm_sqrt_pd((__m128d){x[0], x[1]}), hi = _mm_sqrt_pd((__m128d){x[2], x[3]});
    return (xyzw_d4){lo[0], lo[1], hi[0], hi[1]};
}
#else
static XYZW_INLINE xyzw_d4 xyzw_sqrt_d4(xyzw_d4 x) { return (xyzw_d4){sqrt(x[0]), sqrt(x[1]), sqrt(x[2]), sqrt(x[3])}; }
#endif
static XYZW_INLINE xyzw_d4 xyzw_floor_d4(xyzw_d4 x) { return (xyzw_d4){floor(x[0]), floor(x[1]), floor(x[2]), floor(x[3])}; }
static XYZW_INLINE xyzw_d4 xyzw_ceil_d4(xyzw_d4 x) { return (xyzw_d4){ceil(x[0]), ceil(x[1]), ceil(x[2]), ceil(x[3])}; }
#endif
"""


class _NoLaneFormError(Exception):
    """An assignment that has no lane form here: the loop stays scalar."""


def worth_lanes(t: Any, first: bool = False) -> bool:
    """Whether the loop of ``t`` does enough arithmetic for each number it moves (:data:`LANE_WORK`);
    ``first``: in the pattern where the first array is one value for the batch (it is read once)."""
    streamed = sum(len(c) for c in t.in_names[int(first) : t.n_arrays]) + len(t.refs)
    return len(t.lines) >= LANE_WORK * streamed


def lanes_source(i: int, t: Any, ctype: str, first: bool = False) -> str | None:
    """``lanes_i_suffix(p0, ..., out, k)`` (``lanes_i_suffix_first`` with ``first``): elements k..k+3 of
    entry ``i`` in the usual stride pattern (or the one where the first array is one value for the batch), or
    None where an assignment has no lane form (then the loop is scalar throughout)."""
    booleans = {line.split(" = ", 1)[0]: b for line, b in zip(t.lines, t.booleans, strict=True)}
    try:
        body = [_assignment(line, booleans) for line in t.lines]
    except _NoLaneFormError:
        return None
    f64 = ctype == "double"
    loads = []
    for j, comps in enumerate(t.in_names):
        w = len(comps)
        if j >= t.n_arrays or (first and j == 0):  # a number, or the first array, one for the whole batch
            loads += [f"const xyzw_d4 {c} = XYZW_D4(p{j}[{m}]);" for m, c in enumerate(comps)]
        elif f64 and w == 3:
            loads.append(f"xyzw_d4 {', '.join(comps)};")
            loads.append(f"XYZW_LOAD3X4(p{j}, k, {', '.join(comps)});")
        elif f64 and w % 4 == 0:
            for g in range(w // 4):
                names = comps[4 * g : 4 * g + 4]
                loads.append(f"xyzw_d4 {', '.join(names)};")
                loads.append(f"XYZW_LOAD4X4(p{j}, {w}, k, {g}, {', '.join(names)});")
        else:
            loads += [f"const xyzw_d4 {c} = XYZW_GATHER(p{j}, {w}, k, {m});" for m, c in enumerate(comps)]
    width = len(t.refs)
    values = [f"XYZW_SEL({ref}, XYZW_D4(1.0), XYZW_D4(0.0))" if flag else _operand(ref)
              for ref, flag in zip(t.refs, t.flags, strict=True)]  # fmt: skip
    stores = [f"const xyzw_d4 o{m} = {v};" for m, v in enumerate(values)]
    if f64 and width == 3:
        stores.append("XYZW_STORE3X4(out, k, o0, o1, o2);")
    elif f64 and width % 4 == 0:
        stores += [f"XYZW_STORE4X4(out, {width}, k, {g}, {', '.join(f'o{4 * g + n}' for n in range(4))});" for g in range(width // 4)]
    else:
        stores += [f"XYZW_SCATTER({ctype}, out, {width}, k, {m}, o{m});" for m in range(width)]
    types = [ctype if j < t.n_arrays else "double" for j in range(len(t.in_names))]
    params = "".join(f"const {types[j]} *restrict p{j}, " for j in range(len(t.in_names)))
    suffix = "f64" if f64 else "f32"
    inner = "".join(f"    {s}\n" for s in loads + body + stores)
    fn = f"static XYZW_INLINE void lanes_{i}_{suffix}{'_first' if first else ''}({params}{ctype} *restrict out, int64_t k) {{\n{inner}}}\n"
    return f"#if XYZW_LANES\n{fn}#endif\n\n"  # the vector extensions: GCC and Clang (not MSVC)


def _operand(x: str) -> str:
    x = x.strip()
    if _NAME.match(x):
        return x
    if x in ("True", "False"):
        raise _NoLaneFormError(x)  # a constant flag: not worth a form of its own
    if x in _LITERALS:
        return f"XYZW_D4({_LITERALS[x]})"
    if _NUMBER.match(x):
        return f"XYZW_D4({x})"
    raise _NoLaneFormError(x)


def _number(x: str, booleans: dict[str, bool]) -> str:
    """An operand that must be a number (not a flag)."""
    if booleans.get(x.strip(), False):
        raise _NoLaneFormError(x)
    return _operand(x)


def _flag(x: str, booleans: dict[str, bool]) -> str:
    """An operand that must be a flag (a lane mask)."""
    if not booleans.get(x.strip(), False):
        raise _NoLaneFormError(x)
    return x.strip()


def _assignment(line: str, booleans: dict[str, bool]) -> str:
    name, expr = line.split(" = ", 1)
    kind = "xyzw_m4" if booleans[name] else "xyzw_d4"
    return f"const {kind} {name} = {_expression(expr, booleans[name], booleans)};"


def _expression(expr: str, boolean: bool, booleans: dict[str, bool]) -> str:
    if expr.startswith("(") and " if " in expr:  # "(a if c else b)"
        a, rest = expr[1:-1].split(" if ", 1)
        c, b = rest.split(" else ", 1)
        if boolean:
            return f"XYZW_SELM({_flag(c, booleans)}, {_flag(a, booleans)}, {_flag(b, booleans)})"
        return f"XYZW_SEL({_flag(c, booleans)}, {_number(a, booleans)}, {_number(b, booleans)})"
    if expr.startswith(("max(", "min(")):  # Python's max(a, b) is b if b > a else a (NaN and -0.0 included)
        a, b = (_number(x, booleans) for x in expr[4:-1].split(", "))
        return f"XYZW_SEL({b} {'>' if expr[1] == 'a' else '<'} {a}, {b}, {a})"
    if expr.startswith("not "):
        return f"~{_flag(expr[4:], booleans)}"
    call = re.fullmatch(r"(math\.\w+)\((\w+)\)", expr)
    if call:
        if call.group(1) not in _CALLS:
            raise _NoLaneFormError(expr)
        return f"{_CALLS[call.group(1)]}({_number(call.group(2), booleans)})"
    if expr.startswith("-") and _NAME.match(expr[1:]):
        return f"-{_number(expr[1:], booleans)}"
    parts = expr.split(" ")
    if len(parts) == 3:
        a, op, b = parts
        if op in _ARITHMETIC or op in _COMPARISONS:
            return f"{_number(a, booleans)} {op} {_number(b, booleans)}"
        if op in ("&", "|"):
            return f"{_flag(a, booleans)} {op} {_flag(b, booleans)}"
    if len(parts) == 1:
        return _flag(expr, booleans) if boolean else _number(expr, booleans)
    raise _NoLaneFormError(expr)
