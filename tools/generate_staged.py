"""A block at a time: NumPy's own loops for the C library's costlier functions, for :mod:`generate_extension`.

A scalar loop that calls ``atan2``, ``tan``, ``exp``, ``log``, ``sin`` or ``cos`` runs each block of elements
in passes. A pass computes, for every element of the block, the arguments of the calls whose arguments are
ready (into buffers), then each such call runs over the whole block through the loop of NumPy's ufunc
(``np.arctan2``, ``np.tan``, ``np.exp``, ``np.log``, ``np.sin``, ``np.cos``), which the extension finds when
it is imported (``extension_main.c``); the next pass reads the results. A last pass computes the outputs,
each call's value read from its buffer.

NumPy's loops are where a NumPy build has vectorised code for these functions (SVML's on AVX-512), and they
are the functions that the NumPy path calls: so a loop gives the NumPy path's bits for them, wherever NumPy
runs, and the C library's where NumPy calls the C library. A call that only one side of a select needs (the
side of a gimbal lock) runs only for a block in which some element takes that side, and then for the whole
block, as the NumPy path runs it over the whole array; the select then takes the same value.
Every batch loop therefore gives the NumPy path's bits. That has a price where a kernel takes the ``sin`` and
the ``cos`` of one angle (the Euler angles' half angles), which the C library computes in one ``sincos`` call
and NumPy in two loops; a ``sin`` alone (slerp's three) is cheaper through NumPy's loop.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

# the functions staged, with the NumPy ufunc whose float64 loop computes each, and its number of inputs
FUNCTIONS = {
    "atan2": ("arctan2", 2), "tan": ("tan", 1), "exp": ("exp", 1), "log": ("log", 1), "sin": ("sin", 1), "cos": ("cos", 1),
}  # fmt: skip
STAGE = 256  # elements per block: a call's buffers stay in the first-level cache

_NAME = re.compile(r"\bt\d+\b")
_CALL = re.compile(r"math\.(\w+)\((.*)\)")


@dataclass
class Plan:
    parsed: list[tuple[str, str]]
    calls: dict[int, tuple[str, list[str]]]  # statement -> (function, arguments)
    levels: dict[int, int]  # statement of a call -> the pass that computes its arguments
    needs: dict[int, tuple[str, bool]]  # a call that only one side of a select needs -> (condition, side)


def _staged_calls(exprs: list[str]) -> dict[int, tuple[str, list[str]]]:
    """The staged calls among a kernel's assignments: position -> (function, arguments)."""
    calls = {}
    for i, expr in enumerate(exprs):
        m = _CALL.fullmatch(expr)
        if m and m.group(1) in FUNCTIONS:
            calls[i] = (m.group(1), m.group(2).split(", "))
    return calls


def stages(lines: list[str]) -> bool:
    """Whether a traced kernel calls a staged function (its loop then runs in passes)."""
    return bool(_staged_calls([line.split(" = ", 1)[1] for line in lines]))


def plan(lines: list[str], sides: dict[int, tuple[str, bool]]) -> Plan | None:
    """The passes of a traced kernel: each call's pass is the first in which all its arguments are ready.
    ``sides`` names the assignments that only one side of a select needs (``generate_extension.sides``): a
    call among them whose select's condition is ready in its pass runs only for a block that chooses it."""
    parsed = [(name, expr) for name, expr in (line.split(" = ", 1) for line in lines)]
    index = {name: i for i, (name, _) in enumerate(parsed)}
    calls = _staged_calls([expr for _, expr in parsed])
    if not calls:
        return None
    ready: list[int] = []  # per statement: the first pass that can compute it
    levels = {}
    for i, (_, expr) in enumerate(parsed):
        at = max((ready[index[r]] for r in _NAME.findall(expr)), default=0)
        if i in calls:
            levels[i] = at
            at += 1  # its value is read from its buffer from the next pass on
        ready.append(at)
    needs = {i: sides[i] for i in calls if i in sides and ready[index[sides[i][0]]] <= levels[i]}
    return Plan(parsed, calls, levels, needs)


def final_lines(p: Plan) -> list[str]:
    """The kernel's assignments with each staged call read from its buffer (for the last pass)."""
    return [f"{name} = R{i}[j]" if i in p.calls else f"{name} = {expr}" for i, (name, expr) in enumerate(p.parsed)]


def buffers(p: Plan) -> list[str]:
    """The buffers of a block's arguments and results. A call that a block may skip leaves its results as
    they were, which the selects then do not choose: they start as zeros, never unset memory."""
    out = []
    for i, (_, args) in p.calls.items():
        out += [f"double A{i}_{m}[{STAGE}];" for m in range(len(args))]
        out.append(f"double R{i}[{STAGE}]{' = {0}' if i in p.needs else ''};")
    return out


def passes(p: Plan, booleans: list[bool], c_expr: Any, loads: list[str]) -> str:
    """The C of every pass before the last, inside the loop over blocks (elements ``b`` to ``e``): per pass,
    a loop that computes the arguments of its calls into their buffers, then the calls. Where every call of
    a pass is needed by one side of a select only, a first loop finds whether any element of the block
    takes that side, and the block skips the pass where none does (at a gimbal lock, a tiny angle)."""
    index = {name: i for i, (name, _) in enumerate(p.parsed)}

    def closure(names: list[str]) -> list[str]:
        needed: set[int] = set()
        todo = list(names)
        while todo:
            k = index[todo.pop()]
            if k not in needed:
                needed.add(k)
                if k not in p.calls:  # a staged value is read, not recomputed
                    todo += _NAME.findall(p.parsed[k][1])
        out = []
        for k in sorted(needed):
            name, expr = p.parsed[k]
            out.append(f"const {'int' if booleans[k] else 'double'} {name} = {f'R{k}[j]' if k in p.calls else c_expr(expr)};")
        return out

    def loop(stmts: list[str], pad: str) -> str:
        inner = "".join(f"{pad}    {s}\n" for s in [*loads, *stmts])
        return f"{pad}for (int64_t k = b; k < e; k++) {{\n{pad}    const int64_t j = k - b;\n{inner}{pad}}}\n"

    def flag(i: int) -> str:
        c, side = p.needs[i]
        return f"need{i} |= {c if side else '!' + c};"

    src = ""
    for level in range(max(p.levels.values()) + 1):
        mine = [i for i, lv in p.levels.items() if lv == level]
        args = [r for i in mine for a in p.calls[i][1] for r in _NAME.findall(a)]
        stores = [f"A{i}_{m}[j] = {c_expr(a)};" for i in mine for m, a in enumerate(p.calls[i][1])]
        calls = []
        for i in mine:
            fn, ins = p.calls[i]
            bufs = "".join(f"A{i}_{m}, " for m in range(len(ins)))
            call = f"xyzw_staged_{len(ins)}(XYZW_STAGED_{fn.upper()}, {bufs}R{i}, e - b);"
            calls.append(f"if (need{i}) {call}" if i in p.needs else call)
        flags = [i for i in mine if i in p.needs]
        src += "".join(f"        int need{i} = 0;\n" for i in flags)
        if flags and len(flags) == len(mine):  # the whole pass for the rarer side: skipped where none takes it
            src += loop([*closure([p.needs[i][0] for i in flags]), *(flag(i) for i in flags)], "        ")
            src += f"        if ({' | '.join(f'need{i}' for i in flags)}) {{\n"
            src += loop([*closure(args), *stores], "            ")
            src += "".join(f"            {c}\n" for c in calls) + "        }\n"
        else:
            src += loop([*closure(args + [p.needs[i][0] for i in flags]), *stores, *(flag(i) for i in flags)], "        ")
            src += "".join(f"        {c}\n" for c in calls)
    return src


def prelude() -> str:
    """Declarations for the parts: the table of loops (filled in by ``extension_main.c``) and its calls."""
    names = "".join(f"#define XYZW_STAGED_{fn.upper()} {k}\n" for k, fn in enumerate(FUNCTIONS))
    return (
        "\n/* NumPy's loops of the staged functions (tools/generate_staged.py), found when the module is imported */\n"
        "typedef void (*xyzw_ufunc_loop)(char **args, const Py_intptr_t *n, const Py_intptr_t *steps, void *data);\n"
        "typedef struct { xyzw_ufunc_loop fn; void *data; } xyzw_staged_t;\n"
        f"extern xyzw_staged_t xyzw_staged[{len(FUNCTIONS)}];\n{names}"
        "static XYZW_INLINE void xyzw_staged_1(int f, const double *x, double *out, int64_t n) {\n"
        "    char *args[2] = {(char *)x, (char *)out};\n"
        "    const Py_intptr_t len = (Py_intptr_t)n, steps[2] = {sizeof(double), sizeof(double)};\n"
        "    xyzw_staged[f].fn(args, &len, steps, xyzw_staged[f].data);\n}\n"
        "static XYZW_INLINE void xyzw_staged_2(int f, const double *x, const double *y, double *out, int64_t n) {\n"
        "    char *args[3] = {(char *)x, (char *)y, (char *)out};\n"
        "    const Py_intptr_t len = (Py_intptr_t)n, steps[3] = {sizeof(double), sizeof(double), sizeof(double)};\n"
        "    xyzw_staged[f].fn(args, &len, steps, xyzw_staged[f].data);\n}\n"
    )


def table() -> str:
    """For ``extension_main.c``: the table, first holding loops of the C library's functions (what a NumPy
    without a loop of its own would call), and ``xyzw_find_numpy_loops``, which puts NumPy's in their place."""
    src = [
        "/* the staged functions' loops (tools/generate_staged.py): the C library's until NumPy's are found */\n"
        "typedef void (*xyzw_ufunc_loop)(char **args, const npy_intp *n, const npy_intp *steps, void *data);\n"
        "typedef struct { xyzw_ufunc_loop fn; void *data; } xyzw_staged_t;\n"
    ]
    for fn, (_, nin) in FUNCTIONS.items():
        ins = ", ".join(f"((const double *)a[{m}])[i]" for m in range(nin))
        src.append(
            f"static void xyzw_libm_{fn}(char **a, const npy_intp *n, const npy_intp *s, void *d) {{\n"
            f"    (void)s, (void)d;\n    for (npy_intp i = 0; i < n[0]; i++) ((double *)a[{nin}])[i] = {fn}({ins});\n}}\n"
        )
    rows = ", ".join(f"{{xyzw_libm_{fn}, NULL}}" for fn in FUNCTIONS)
    src.append(f"xyzw_staged_t xyzw_staged[{len(FUNCTIONS)}] = {{{rows}}};\n")
    names = ", ".join(f'{{"{np_name}", {nin}}}' for np_name, nin in FUNCTIONS.values())
    src.append(f"static const struct {{ const char *name; int nin; }} STAGED_UFUNCS[{len(FUNCTIONS)}] = {{{names}}};\n" + _FIND)
    return "".join(src)


_FIND = r"""
/* each staged function's float64 loop from NumPy's ufunc (the public PyUFuncObject's table of loops); the
   module's STAGED_FROM_NUMPY names the ufuncs whose loops were found */
static int xyzw_find_numpy_loops(PyObject *m) {
    PyObject *np = PyImport_ImportModule("numpy");
    if (np == NULL) return -1;
    PyObject *add = PyObject_GetAttrString(np, "add"), *found = PyList_New(0);
    if (add == NULL || found == NULL) { Py_XDECREF(add); Py_XDECREF(found); Py_DECREF(np); return -1; }
    for (int f = 0; f < (int)(sizeof STAGED_UFUNCS / sizeof STAGED_UFUNCS[0]); f++) {
        PyObject *u = PyObject_GetAttrString(np, STAGED_UFUNCS[f].name);
        if (u == NULL) { PyErr_Clear(); continue; }
        if (Py_TYPE(u) == Py_TYPE(add)) { /* a numpy.ufunc */
            const PyUFuncObject *uf = (const PyUFuncObject *)u;
            for (int i = 0; uf->nin == STAGED_UFUNCS[f].nin && uf->nout == 1 && i < uf->ntypes; i++) {
                int all_double = 1;
                for (int j = 0; j < uf->nargs; j++) all_double &= uf->types[i * uf->nargs + j] == NPY_DOUBLE;
                if (all_double && uf->functions[i] != NULL) {
                    xyzw_staged[f].fn = (xyzw_ufunc_loop)uf->functions[i];
                    xyzw_staged[f].data = uf->data != NULL ? uf->data[i] : NULL;
                    PyObject *name = PyUnicode_FromString(STAGED_UFUNCS[f].name);
                    if (name == NULL || PyList_Append(found, name) < 0) { Py_XDECREF(name); Py_DECREF(u); goto fail; }
                    Py_DECREF(name);
                    break;
                }
            }
        }
        Py_DECREF(u);
    }
    Py_DECREF(add);
    Py_DECREF(np);
    PyObject *names = PyList_AsTuple(found);
    Py_DECREF(found);
    if (names == NULL) return -1;
    if (PyModule_AddObject(m, "STAGED_FROM_NUMPY", names) < 0) {
        Py_DECREF(names);
        return -1;
    }
    return 0;
fail:
    Py_DECREF(add);
    Py_DECREF(found);
    Py_DECREF(np);
    return -1;
}
"""
