"""Operations on single values as compiled methods: ``A @ B``, ``a + b``, ``v.cross(w)`` without Python between.

For one pair of single transforms the arithmetic of ``A @ B`` (36 products)
is the smallest part of its cost: Python's call of ``__matmul__``, the frame
check, the kernel's call with 32 floats, the composed kind and a new
immutable value with its slots took 0.9 µs where ``np.dot`` of two 4x4
arrays takes 0.4. A :class:`Method` is compiled into the module of its
kernel's compiled function (:mod:`xyzw._compiled_scalar`, whose ``compute``
it calls, so the formula is still the kernel's, traced once) as a C method
of the type: it reads the values' floats from their slots, checks their
frame tags and kinds by the method's rule, runs the kernel and fills the
slots of the new value (0.2 µs for ``A @ B``).

Anything else it hands, unchanged, to the method it replaced (the Python one,
or another compiled one for another operand type): an operand of another
type (a subclass included), keyword arguments, a batch, floats that are not
exact Python floats, tags or kinds outside its rule (the Python method
decides, and raises its errors). It is bound when the kernel's compiled
function is put in place, after :data:`xyzw._value.COMPILE_AFTER` calls.
"""

from __future__ import annotations

from typing import Any

_COMMON = r"""
#include <structmember.h>
#define SLOT(o, at) (*(PyObject **)((char *)(o) + (at)))
#define NOT_MINE Py_NotImplemented  /* borrowed: "the replaced method decides" (never a result here) */
#define KINDS 128

static int slot_offset(PyObject *descr, Py_ssize_t *at) {
    if (!Py_IS_TYPE(descr, &PyMemberDescr_Type) || ((PyMemberDescrObject *)descr)->d_member->type != T_OBJECT_EX) {
        PyErr_SetString(PyExc_TypeError, "expected the descriptor of a slot");
        return -1;
    }
    *at = ((PyMemberDescrObject *)descr)->d_member->offset;
    return 0;
}

/* a and b agree: equal, or either untagged (None) */
static int agree(PyObject *a, PyObject *b) {
    if (a == b || a == Py_None || b == Py_None) return 1;
    int same = PyObject_RichCompareBool(a, b, Py_EQ);
    if (same < 0) PyErr_Clear();
    return same == 1;
}

/* the floats of one single value (an exact tuple of `width` exact floats) into x, else 0 */
static int floats(PyObject *c, Py_ssize_t width, double *x) {
    if (c == NULL || !PyTuple_CheckExact(c) || PyTuple_GET_SIZE(c) != width) return 0;
    for (Py_ssize_t i = 0; i < width; i++) {
        PyObject *u = PyTuple_GET_ITEM(c, i);
        if (!PyFloat_CheckExact(u)) return 0;
        x[i] = PyFloat_AS_DOUBLE(u);
    }
    return 1;
}

/* the replaced method, called as it would have been */
static PyObject *hand_over(PyObject *fallback, PyObject *self, PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) {
    Py_ssize_t total = nargs + (kwnames == NULL ? 0 : PyTuple_GET_SIZE(kwnames));
    PyObject *small[9], **all = small;
    if (total >= 9 && (all = PyMem_Malloc((size_t)(total + 1) * sizeof(PyObject *))) == NULL) return PyErr_NoMemory();
    all[0] = self;
    for (Py_ssize_t i = 0; i < total; i++) all[i + 1] = args[i];
    PyObject *r = PyObject_Vectorcall(fallback, all, (size_t)(nargs + 1), kwnames);
    if (all != small) PyMem_Free(all);
    return r;
}
"""

# tag rules: the slots each operand must have untagged or agreeing, and where the result's tags come from
FRAMES = ("chain", "join", "untagged", "none", "keep", "swap")


class Method:
    """The method ``name`` of ``cls`` on single values, compiled with the kernel it runs.

    ``self`` (of exactly ``cls``) and ``other`` (of exactly ``other``; None: a method of ``self`` alone)
    give the kernel their floats, and the result is a new ``result`` whose ``_c`` is the kernel's tuple.
    Its tags follow ``frames``:

    - ``"chain"`` (maps ``to``/``frm``): ``self.frm`` and ``other.to`` agree (equal, or either None);
      the result maps ``other.frm`` to ``self.to``;
    - ``"join"`` (``frame``): the two frames agree; the result's is the one that is set;
    - ``"untagged"``: every tag of ``self`` and ``other`` is None, and so is the result's ``frame``;
    - ``"none"``: the result has no tags, and the operands' are not read;
    - ``"keep"``: the result's ``frame`` is ``self.frame``; ``"swap"``: it maps ``self.to`` to ``self.frm``.

    ``kind_of`` (a function of two kinds: the kind of the product, or None where the kinds do not decide
    it) gives the result's ``kind`` from a table kept by the pair; ``kinds`` (a tuple) takes ``self``
    only when its ``kind`` is one of them, and the result keeps it. ``nonzero``: ``self`` is taken only
    when one of its floats is not zero. Anything outside these goes to the method replaced.
    """

    def __init__(
        self,
        cls: type,
        name: str,
        result: type,
        other: type | None = None,
        *,
        frames: str = "none",
        kind_of: Any = None,
        kinds: tuple[Any, ...] = (),
        nonzero: bool = False,
    ) -> None:
        if frames not in FRAMES:
            raise ValueError(f"Expected `frames` to be one of {FRAMES}, got {frames!r}")
        self.cls, self.name, self.result, self.other = cls, name, result, other
        self.frames, self.kind_of, self.kinds, self.nonzero = frames, kind_of, kinds, nonzero
        self.python = _found(cls, name)  # the Python method, whose signature and docstring this one takes
        self.fallback: Any = None  # the method replaced, while this one is bound
        self.descriptor: Any = None  # this one, bound

    # --- the C code ----------------------------------------------------------------------------
    def _slots(self) -> list[tuple[str, str]]:
        """(operand, slot) of every slot the C code reads or fills, in the order ``bind`` passes them."""
        s = [("self", "_c"), ("result", "_c")] + ([("other", "_c")] if self.other is not None else [])
        tags = {
            "chain": [("self", "to"), ("self", "frm"), ("other", "to"), ("other", "frm"), ("result", "to"), ("result", "frm")],
            "join": [("self", "frame"), ("other", "frame"), ("result", "frame")],
            "untagged": [
                *self._tags_of("self", self.cls),
                *(self._tags_of("other", self.other) if self.other else []),
                ("result", "frame"),
            ],
            "none": [],
            "keep": [("self", "frame"), ("result", "frame")],
            "swap": [("self", "to"), ("self", "frm"), ("result", "to"), ("result", "frm")],
        }[self.frames]
        kind = [("self", "kind"), ("result", "kind")] + ([("other", "kind")] if self.kind_of is not None else [])
        return s + tags + (kind if self.kind_of is not None or self.kinds else [])

    @staticmethod
    def _tags_of(role: str, cls: Any) -> list[tuple[str, str]]:
        return [(role, name) for name in ("to", "frm", "frame") if hasattr(cls, name)]

    def glue(self, i: int, widths: tuple[int, ...]) -> tuple[str, str]:
        """The C code of this method as the ``i``-th of its kernel's module (``widths``: the kernel's
        inputs), and its entry of the module's method table (``bind_<i>``)."""
        p = f"m{i}_"
        slots = self._slots()
        at = {s: f"{p}at[{j}]" for j, s in enumerate(slots)}

        def slot(role: str, name: str) -> str:
            return f"SLOT({role}, {at[role, name]})"

        binary = self.other is not None
        w1 = widths[0]
        w2 = widths[1] if binary else 0
        lines = [f"    if (Py_TYPE(self) != {p}cls) return NOT_MINE;"]
        if binary:
            lines.append(f"    if (Py_TYPE(other) != {p}other) return NOT_MINE;")
        lines.append(f"    double x[{w1 + w2}];")
        lines.append(f"    if (!floats({slot('self', '_c')}, {w1}, x)) return NOT_MINE;")
        if binary:
            lines.append(f"    if (!floats({slot('other', '_c')}, {w2}, x + {w1})) return NOT_MINE;")
        sets: list[tuple[str, str]] = []  # (result slot, borrowed reference to store)
        fetch = {s: f"{s[0][0]}_{s[1]}" for s in slots if s[0] != "result" and s[1] != "_c"}
        for (role, name), var in fetch.items():
            lines.append(f"    PyObject *{var} = {slot(role, name)};")
            lines.append(f"    if ({var} == NULL) return NOT_MINE;")
        if self.frames == "chain":
            lines.append("    if (!agree(s_frm, o_to)) return NOT_MINE;")
            sets += [("to", "s_to"), ("frm", "o_frm")]
        elif self.frames == "join":
            lines.append("    if (!agree(s_frame, o_frame)) return NOT_MINE;")
            sets.append(("frame", "(s_frame != Py_None ? s_frame : o_frame)"))
        elif self.frames == "untagged":
            for (_role, name), var in fetch.items():
                if name in ("to", "frm", "frame"):
                    lines.append(f"    if ({var} != Py_None) return NOT_MINE;")
            sets.append(("frame", "Py_None"))
        elif self.frames == "keep":
            sets.append(("frame", "s_frame"))
        elif self.frames == "swap":
            sets += [("to", "s_frm"), ("frm", "s_to")]
        if self.kind_of is not None:
            lines.append(f"    PyObject *k = {p}kind(s_kind, o_kind);")
            lines.append("    if (k == NULL || k == NOT_MINE) return k;")
            sets.append(("kind", "k"))
        elif self.kinds:
            tests = " && ".join(f"s_kind != PyTuple_GET_ITEM({p}kinds, {j})" for j in range(len(self.kinds)))
            lines.append(f"    if ({tests}) return NOT_MINE;")
            sets.append(("kind", "s_kind"))
        if self.nonzero:
            lines.append(f"    if ({' && '.join(f'x[{j}] == 0.0' for j in range(w1))}) return NOT_MINE;")
        lines += [
            "    PyObject *out = compute(x);",
            "    if (out == NULL) return NULL;",
            f"    PyObject *obj = {p}result->tp_alloc({p}result, 0);",
            "    if (obj == NULL) { Py_DECREF(out); return NULL; }",
            f"    SLOT(obj, {at['result', '_c']}) = out;",
        ]
        for name, ref in sets:
            lines += [f"    Py_INCREF({ref});", f"    SLOT(obj, {at['result', name]}) = {ref};"]
        lines.append("    return obj;")
        nargs = 1 if binary else 0
        kind_table = ""
        if self.kind_of is not None:
            kind_table = f"""
static PyObject *{p}table[KINDS][3];  /* (kind of self, kind of other, kind of the result), by identity */
static int {p}n;

static PyObject *{p}kind(PyObject *ka, PyObject *kb) {{
    for (int i = 0; i < {p}n; i++)
        if ({p}table[i][0] == ka && {p}table[i][1] == kb) return {p}table[i][2];
    PyObject *pair[2] = {{ka, kb}};
    PyObject *k = PyObject_Vectorcall({p}kind_of, pair, 2, NULL);
    if (k == NULL) return NULL;
    if (k == Py_None || {p}n == KINDS) {{ Py_DECREF(k); return NOT_MINE; }}  /* the kinds do not decide it */
    Py_INCREF(ka); Py_INCREF(kb);
    {p}table[{p}n][0] = ka; {p}table[{p}n][1] = kb; {p}table[{p}n][2] = k;  /* the table keeps k */
    {p}n++;
    return k;
}}
"""
        doc = self._doc()
        body = "\n".join(lines)
        n_slots = len(slots)
        code = f"""
static PyTypeObject *{p}cls, *{p}other, *{p}result;
static PyObject *{p}fallback, *{p}kind_of, *{p}kinds;
static Py_ssize_t {p}at[{n_slots}];
{kind_table}
static PyObject *{p}fast(PyObject *self, PyObject *other) {{
    (void)other;
{body}
}}

static PyObject *{p}method(PyObject *self, PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) {{
    if (nargs == {nargs} && kwnames == NULL) {{
        PyObject *r = {p}fast(self, {"args[0]" if binary else "NULL"});
        if (r != NOT_MINE) return r;
    }}
    return hand_over({p}fallback, self, args, nargs, kwnames);
}}

static PyMethodDef {p}def = {{"{self.name}", (PyCFunction)(void (*)(void)){p}method, METH_FASTCALL | METH_KEYWORDS, {doc}}};

/* bind_{i}(cls, other, result, fallback, kind_of, kinds, *slot descriptors): the method descriptor */
static PyObject *bind_{i}(PyObject *module, PyObject *const *args, Py_ssize_t nargs) {{
    (void)module;
    if (nargs != 6 + {n_slots} || !PyType_Check(args[0]) || !PyType_Check(args[2]) || !PyTuple_Check(args[5])) {{
        PyErr_SetString(PyExc_TypeError, "bind_{i}(cls, other, result, fallback, kind_of, kinds, *slots)");
        return NULL;
    }}
    if (PyTuple_GET_SIZE(args[5]) != {len(self.kinds)}) {{
        PyErr_SetString(PyExc_TypeError, "bind_{i}: expected {len(self.kinds)} kinds");
        return NULL;
    }}
    for (Py_ssize_t j = 0; j < {n_slots}; j++)
        if (slot_offset(args[6 + j], &{p}at[j]) < 0) return NULL;
    for (int j = 0; j < 6; j++) Py_INCREF(args[j]);
    Py_XSETREF({p}cls, (PyTypeObject *)args[0]);
    Py_XSETREF({p}other, (PyTypeObject *)args[1]);  /* None for a method of self alone: never a type */
    Py_XSETREF({p}result, (PyTypeObject *)args[2]);
    Py_XSETREF({p}fallback, args[3]);
    Py_XSETREF({p}kind_of, args[4]);
    Py_XSETREF({p}kinds, args[5]);
    return PyDescr_NewMethod({p}cls, &{p}def);
}}
"""
        return code, f'{{"bind_{i}", (PyCFunction)(void (*)(void))bind_{i}, METH_FASTCALL, NULL}}, '

    def _doc(self) -> str:
        """The C string of the replaced method's docstring, with its signature first (for ``inspect``)."""
        import json  # JSON's string escapes are C's for this text (and json is not imported with xyzw)

        code = self.python.__code__
        params = "".join(f", {x}" for x in code.co_varnames[1 : code.co_argcount])
        text = f"{self.name}($self{params})\n--\n\n{self.python.__doc__ or ''}"
        return json.dumps(text, ensure_ascii=False)

    # --- binding -------------------------------------------------------------------------------
    def bind(self, module: Any, i: int) -> None:
        """Put the compiled method ``i`` of ``module`` (built with :meth:`glue`) in place of the current one."""
        if self.fallback is not None:
            return  # bound already (its fallback would be itself)
        fallback = _found(self.cls, self.name)
        roles = {"self": self.cls, "other": self.other, "result": self.result}
        slots = [getattr(roles[role], name) for role, name in self._slots()]
        descriptor = getattr(module, f"bind_{i}")(self.cls, self.other, self.result, fallback, self.kind_of, tuple(self.kinds), *slots)
        self.fallback, self.descriptor = fallback, descriptor
        type.__setattr__(self.cls, self.name, descriptor)

    def unbind(self) -> None:
        """The method replaced back in place (tests compare the two)."""
        if self.fallback is not None:
            type.__setattr__(self.cls, self.name, self.fallback)
            self.fallback = self.descriptor = None


class Maker:
    """One single ``result`` from the kernel's input floats, ``maker.fn(*floats)``: a new value whose ``_c`` is
    the kernel's tuple and whose slots ``untagged`` are None; None instead when a float is not finite (the
    caller's general path then decides, and raises). Compiled with the kernel, it builds the value in C
    (``Rotation.from_euler`` of one triple: 0.72 -> 0.50 µs); until then ``fn`` does the same in Python.
    ``traced`` (:class:`xyzw._value.Traced`) is the kernel's, which :func:`maker` attaches it to."""

    def __init__(self, traced: Any, result: type, untagged: tuple[str, ...]) -> None:
        from xyzw.backend.values import finite_floats, slot_setters

        self.result, self.untagged = result, untagged
        new, setters, width = object.__new__, slot_setters(result, "_c", *untagged), sum(traced.sig[1])

        def fn(*xs: float) -> Any:
            if finite_floats(xs, width) is None:
                return None
            obj: Any = new(result)
            setters[0](obj, traced.f(*xs))
            for put in setters[1:]:
                put(obj, None)
            return obj

        self.fn: Any = fn
        self.python = fn

    def glue(self, i: int, widths: tuple[int, ...]) -> tuple[str, str]:
        """The C function ``bind_<i>(result, *slot descriptors)`` returns: ``fn`` compiled (:meth:`Method.glue`)."""
        p, w, n_slots = f"m{i}_", sum(widths), 1 + len(self.untagged)
        code = f"""
static PyTypeObject *{p}result;
static Py_ssize_t {p}at[{n_slots}];

static PyObject *{p}make(PyObject *module, PyObject *const *args, Py_ssize_t nargs) {{
    (void)module;
    if (nargs != {w}) {{
        PyErr_Format(PyExc_TypeError, "expected {w} numbers, got %zd", nargs);
        return NULL;
    }}
    double x[{w}];
    if (read_args(args, {w}, x) < 0) return NULL;
    for (Py_ssize_t j = 0; j < {w}; j++)
        if (x[j] - x[j] != 0.0) Py_RETURN_NONE;  /* inf or NaN: the general path decides */
    PyObject *out = compute(x);
    if (out == NULL) return NULL;
    PyObject *obj = {p}result->tp_alloc({p}result, 0);
    if (obj == NULL) {{ Py_DECREF(out); return NULL; }}
    SLOT(obj, {p}at[0]) = out;
    for (int j = 1; j < {n_slots}; j++) {{ Py_INCREF(Py_None); SLOT(obj, {p}at[j]) = Py_None; }}
    return obj;
}}

static PyMethodDef {p}def = {{"make", (PyCFunction)(void (*)(void)){p}make, METH_FASTCALL, NULL}};

/* bind_{i}(result, *slot descriptors): the compiled maker */
static PyObject *bind_{i}(PyObject *module, PyObject *const *args, Py_ssize_t nargs) {{
    (void)module;
    if (nargs != 1 + {n_slots} || !PyType_Check(args[0])) {{
        PyErr_SetString(PyExc_TypeError, "bind_{i}(result, *slots)");
        return NULL;
    }}
    for (Py_ssize_t j = 0; j < {n_slots}; j++)
        if (slot_offset(args[1 + j], &{p}at[j]) < 0) return NULL;
    Py_INCREF(args[0]);
    Py_XSETREF({p}result, (PyTypeObject *)args[0]);
    return PyCFunction_New(&{p}def, NULL);
}}
"""
        return code, f'{{"bind_{i}", (PyCFunction)(void (*)(void))bind_{i}, METH_FASTCALL, NULL}}, '

    def bind(self, module: Any, i: int) -> None:
        slots = [getattr(self.result, name) for name in ("_c", *self.untagged)]
        self.fn = getattr(module, f"bind_{i}")(self.result, *slots)

    def unbind(self) -> None:
        self.fn = self.python


def maker(traced: Any, result: type, untagged: tuple[str, ...] = ()) -> Maker:
    """The :class:`Maker` of ``result`` by ``traced``'s kernel, compiled with it (one per pair)."""
    for m in traced.methods:
        if isinstance(m, Maker) and m.result is result and m.untagged == untagged:
            return m
    m = Maker(traced, result, untagged)
    traced.methods.append(m)
    return m


def _found(cls: type, name: str) -> Any:
    """``cls``'s attribute ``name`` as stored (a function, not a bound method), from its class or a base."""
    for klass in cls.__mro__:
        if name in vars(klass):
            return vars(klass)[name]
    raise AttributeError(f"{cls.__name__} has no method {name!r}")


def python_method(cls: type, name: str, methods: list[Method]) -> Any:
    """The Python method ``name`` of ``cls`` behind the compiled ones of ``methods`` bound over it."""
    current = _found(cls, name)
    by_descriptor = {id(m.descriptor): m for m in methods if isinstance(m, Method) and m.descriptor is not None}
    while id(current) in by_descriptor:
        current = by_descriptor[id(current)].fallback
    return current


def glue(methods: list[Method], widths: tuple[int, ...]) -> tuple[str, str]:
    """The C code and method-table entries of ``methods`` of one kernel (:func:`xyzw._compiled_scalar.source`)."""
    if not methods:
        return "", ""
    parts = [m.glue(i, widths) for i, m in enumerate(methods)]
    return _COMMON + "".join(c for c, _ in parts), "".join(e for _, e in parts)


def bind(methods: list[Method], module: Any) -> None:
    for i, m in enumerate(methods):
        m.bind(module, i)
