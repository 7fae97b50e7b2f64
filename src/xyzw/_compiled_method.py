"""The product of two single values as a compiled method: ``A @ B`` without Python in between.

For one pair of single transforms the arithmetic of ``A @ B`` (36 products)
is the smallest part of its cost: Python's call of ``__matmul__``, the frame
check, the kernel's call with 32 floats, the composed kind and a new
immutable value with its slots took 0.9 µs where ``np.dot`` of two 4x4
arrays takes 0.4. A :class:`Composition` is compiled into the module of the
kernel's compiled function (:mod:`xyzw._compiled_scalar`, whose ``compute``
it calls, so the formula is still the kernel's, traced once) as the type's
``__matmul__``: a C method that reads both values' floats from their slots,
checks that their frames chain, looks up the kind of the product, runs the
kernel and fills the slots of the new value (0.2 µs).

Anything else it hands, unchanged, to the Python ``__matmul__`` it replaces:
an operand of another type (a point, an array, a subclass), a batch, frames
that do not chain (which the Python method reports), a kind that a scale's
matrix decides. It is bound when the kernel's compiled function is put in
place, after :data:`xyzw._value.COMPILE_AFTER` products, and only there.
"""

from __future__ import annotations

from typing import Any

_GLUE = r"""
#include <structmember.h>

static PyTypeObject *cls;
static PyObject *fallback, *kind_of;
static Py_ssize_t at_c, at_to, at_frm, at_kind;
#define SLOT(o, at) (*(PyObject **)((char *)(o) + (at)))
#define NOT_MINE Py_NotImplemented  /* borrowed: "the Python method decides" (never a product) */
#define KINDS 128
static PyObject *kinds[KINDS][3];  /* (kind of a, kind of b, kind of a @ b), by identity */
static int n_kinds;

static PyObject *kind_of_product(PyObject *self, PyObject *other) {
    PyObject *ka = SLOT(self, at_kind), *kb = SLOT(other, at_kind);
    if (ka == NULL || kb == NULL) return NOT_MINE;
    for (int i = 0; i < n_kinds; i++)
        if (kinds[i][0] == ka && kinds[i][1] == kb) return kinds[i][2];
    PyObject *pair[2] = {ka, kb};
    PyObject *k = PyObject_Vectorcall(kind_of, pair, 2, NULL);
    if (k == NULL) return NULL;
    if (k == Py_None || n_kinds == KINDS) { Py_DECREF(k); return NOT_MINE; }  /* a scale's matrix decides */
    Py_INCREF(ka); Py_INCREF(kb);
    kinds[n_kinds][0] = ka; kinds[n_kinds][1] = kb; kinds[n_kinds][2] = k;  /* the table keeps k's reference */
    n_kinds++;
    return k;
}

static PyObject *composed(PyObject *self, PyObject *other) {
    if (Py_TYPE(self) != cls || Py_TYPE(other) != cls) return NOT_MINE;
    PyObject *c = SLOT(self, at_c), *d = SLOT(other, at_c);
    if (c == NULL || d == NULL || !PyTuple_CheckExact(c) || !PyTuple_CheckExact(d)) return NOT_MINE;  /* a batch */
    if (PyTuple_GET_SIZE(c) != WIDTH || PyTuple_GET_SIZE(d) != WIDTH) return NOT_MINE;
    PyObject *to = SLOT(self, at_to), *frm = SLOT(other, at_frm), *inner = SLOT(self, at_frm), *outer = SLOT(other, at_to);
    if (to == NULL || frm == NULL || inner == NULL || outer == NULL) return NOT_MINE;
    if (inner != outer && inner != Py_None && outer != Py_None) {
        int same = PyObject_RichCompareBool(inner, outer, Py_EQ);
        if (same < 0) PyErr_Clear();
        if (same != 1) return NOT_MINE;
    }
    PyObject *k = NULL;
    if (KIND) {
        k = kind_of_product(self, other);
        if (k == NULL || k == NOT_MINE) return k;
    }
    double x[2 * WIDTH];
    for (Py_ssize_t i = 0; i < WIDTH; i++) {
        PyObject *u = PyTuple_GET_ITEM(c, i), *v = PyTuple_GET_ITEM(d, i);
        if (!PyFloat_CheckExact(u) || !PyFloat_CheckExact(v)) return NOT_MINE;
        x[i] = PyFloat_AS_DOUBLE(u);
        x[WIDTH + i] = PyFloat_AS_DOUBLE(v);
    }
    PyObject *out = compute(x);
    if (out == NULL) return NULL;
    PyObject *obj = cls->tp_alloc(cls, 0);
    if (obj == NULL) { Py_DECREF(out); return NULL; }
    SLOT(obj, at_c) = out;
    Py_INCREF(to); SLOT(obj, at_to) = to;
    Py_INCREF(frm); SLOT(obj, at_frm) = frm;
    if (KIND) { Py_INCREF(k); SLOT(obj, at_kind) = k; }
    return obj;
}

static PyObject *matmul(PyObject *self, PyObject *other) {
    PyObject *r = composed(self, other);
    if (r != NOT_MINE) return r;
    PyObject *pair[2] = {self, other};
    return PyObject_Vectorcall(fallback, pair, 2, NULL);
}

static PyMethodDef matmul_method = {"__matmul__", (PyCFunction)matmul, METH_O, "Return self@value."};

static int offset(PyObject *descr, Py_ssize_t *at) {
    if (!Py_IS_TYPE(descr, &PyMemberDescr_Type) || ((PyMemberDescrObject *)descr)->d_member->type != T_OBJECT_EX) {
        PyErr_SetString(PyExc_TypeError, "expected the descriptor of a slot");
        return -1;
    }
    *at = ((PyMemberDescrObject *)descr)->d_member->offset;
    return 0;
}

/* bind(cls, fallback, kind_of, slot _c, slot to, slot frm, slot kind): the method descriptor for cls */
static PyObject *bind(PyObject *module, PyObject *const *args, Py_ssize_t nargs) {
    (void)module;
    if (nargs != 7 || !PyType_Check(args[0])) {
        PyErr_SetString(PyExc_TypeError, "bind(cls, fallback, kind_of, _c, to, frm, kind)");
        return NULL;
    }
    if (offset(args[3], &at_c) < 0 || offset(args[4], &at_to) < 0 || offset(args[5], &at_frm) < 0) return NULL;
    if (KIND && offset(args[6], &at_kind) < 0) return NULL;
    Py_INCREF(args[0]); Py_XSETREF(cls, (PyTypeObject *)args[0]);
    Py_INCREF(args[1]); Py_XSETREF(fallback, args[1]);
    Py_INCREF(args[2]); Py_XSETREF(kind_of, args[2]);
    return PyDescr_NewMethod(cls, &matmul_method);
}
"""


class Composition:
    """``__matmul__`` of ``cls`` (a :class:`xyzw._value.Lazy` type tagged ``to``/``frm``) compiled with the
    kernel of its product, whose operands and result are single values of ``width`` floats:
    ``(a @ b)._c = kernel(a._c, b._c)``, ``(a @ b).to = a.to``, ``(a @ b).frm = b.frm`` where
    ``a.frm`` and ``b.to`` chain (equal, or either None), and, where ``kind_of`` is given, ``(a @ b).kind
    = kind_of(a.kind, b.kind)`` (None: the Python method decides).

    The Python ``__matmul__`` of ``cls`` is kept as the fallback when this is made.
    """

    def __init__(self, cls: type, width: int, kind_of: Any = None) -> None:
        self.cls = cls
        self.width = width
        self.kind_of = kind_of
        self.fallback = vars(cls)["__matmul__"]

    def glue(self) -> tuple[str, str]:
        """The C code and the method-table entry that :func:`xyzw._compiled_scalar.source` adds."""
        code = f"#define WIDTH {self.width}\n#define KIND {int(self.kind_of is not None)}\n{_GLUE}"
        return code, '{"bind", (PyCFunction)(void (*)(void))bind, METH_FASTCALL, NULL}, '

    def bind(self, module: Any) -> None:
        """Put the compiled method of ``module`` (built from :meth:`glue`) in place of the Python one."""
        cls = self.cls
        slots = [getattr(cls, name) if name != "kind" or self.kind_of is not None else None for name in ("_c", "to", "frm", "kind")]
        type.__setattr__(cls, "__matmul__", module.bind(cls, self.fallback, self.kind_of, *slots))

    def unbind(self) -> None:
        """The Python method back in place (tests compare the two)."""
        type.__setattr__(self.cls, "__matmul__", self.fallback)
