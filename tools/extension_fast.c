/* Part of xyzw._ext, pasted into the module by tools/generate_extension.py after extension_values.c:
 * the fast operations (methods, operators, keyed constructors) of one value. */

/* ---- fast operations: the common operations of one value in C, the Python method for everything else ----
 *
 * Called on operands of the exact types of one of its cases, single float64 values (their doubles held in
 * Storage) with no frame tags and, for transforms, a kind its table knows, a fast operation runs the kernel's
 * compute function and makes the result through the type's allocator. The tag and kind slots are read and
 * written at the offsets that the types' own member descriptors give, found once when the operation is made,
 * for exact instances of those types only. Anything else goes to the Python method, whose numbers, errors and
 * frame checks it shares. A method (`cross`, `inverse`) is a method descriptor; an operator (`+`, `-`, `@`,
 * unary `-`) is the type's number slot, so that `a + b` calls C with no method lookup. */
#define MAX_CASES 4
#define MAX_TAGS 4

typedef struct {
    PyTypeObject *type;     /* the exact type */
    Py_ssize_t tags[MAX_TAGS]; /* the offsets of its tag slots (its `_TAGS`) */
    int n_tags;
    Py_ssize_t kind;        /* the offset of its `kind`, or -1 where no kind is read or written */
} tinfo_t;

typedef struct {
    tinfo_t other;   /* other.type NULL for an operation of one operand */
    tinfo_t result;
    PyObject *kinds; /* NULL, or (members, table): table[self.kind] or table[self.kind][other.kind], the result's kind or None */
    tinfo_t self;
    int entry, nonzero;
    int number;      /* the result (result.type unused): 1 the kernel's one number as NumPy's float64 scalar, */
    int nd;          /* 2 its numbers as a read-only float64 array of shape dims[:nd] (as `packed` makes it) */
    npy_intp dims[2];
} fcase_t;

typedef struct {
    PyTypeObject *owner; /* the class: only its exact instances take the C path (a subclass has its own rules) */
    PyObject *fallback;  /* the Python method (for a method; an operator's Python methods are found on the type) */
    PyObject *doc;       /* a method's docstring, with the Python method's signature first (bytes, kept alive here) */
    int n_cases;
    fcase_t cases[MAX_CASES];
} fast_t;

#define MAX_FAST 32
static fast_t FAST[MAX_FAST];
static PyMethodDef FAST_DEFS[MAX_FAST];
static int n_fast = 0;

static PyObject *S_kind, *S_TAGS;

static int tags_clear(PyObject *obj, const tinfo_t *t) {
    for (int i = 0; i < t->n_tags; i++)
        if (SLOT_AT(obj, t->tags[i]) != Py_None) return 0;
    return 1;
}

/* the position of obj's kind among the members (by identity), or -1 */
static Py_ssize_t kind_at(PyObject *obj, Py_ssize_t off, PyObject *members) {
    PyObject *k_obj = SLOT_AT(obj, off);
    for (Py_ssize_t m = 0; k_obj != NULL && m < PyTuple_GET_SIZE(members); m++)
        if (PyTuple_GET_ITEM(members, m) == k_obj) return m;
    return -1;
}

/* the result, or NULL: with an error set, it is raised; without one, the Python method takes the call */
static PyObject *fast_try(fast_t *f, PyObject *const *args, Py_ssize_t nargs) {
    if (Py_TYPE(args[0]) != f->owner) return NULL;
    for (int i = 0; i < f->n_cases; i++) {
        const fcase_t *c = &f->cases[i];
        const int two = c->other.type != NULL;
        if (two ? (nargs != 2 || Py_TYPE(args[1]) != c->other.type) : nargs != 1) continue;
        const entry_t *e = &ENTRIES[c->entry];
        const compute_t *k = &COMPUTES[c->entry];
        const storage_t *s0 = (const storage_t *)args[0], *s1 = two ? (const storage_t *)args[1] : NULL;
        if (s0->n != e->widths[0] || (two && s1->n != e->widths[1])) return NULL;
        if (!tags_clear(args[0], &c->self) || (two && !tags_clear(args[1], &c->other))) return NULL;
        double x[2 * MAX_FLOATS], out[MAX_FLOATS];
        memcpy(x, s0->f, sizeof(double) * (size_t)s0->n);
        if (two) memcpy(x + s0->n, s1->f, sizeof(double) * (size_t)s1->n);
        PyObject *kind = NULL;
        if (c->kinds != NULL) { /* (members, table): the kinds by identity, the result's kind by their positions */
            PyObject *members = PyTuple_GET_ITEM(c->kinds, 0), *row = PyTuple_GET_ITEM(c->kinds, 1);
            for (int side = 0; side < 1 + two; side++) {
                const Py_ssize_t at = kind_at(args[side], side ? c->other.kind : c->self.kind, members);
                if (at < 0 || !PyTuple_Check(row) || at >= PyTuple_GET_SIZE(row)) return NULL;
                row = PyTuple_GET_ITEM(row, at);
            }
            if (row == Py_None) return NULL; /* a kind the table does not decide: the Python method does */
            kind = row; /* borrowed from the table, which lives as long as the operation */
        }
        if (c->nonzero) {
            int any = 0;
            for (int j = 0; j < e->widths[0]; j++) any |= x[j] != 0.0;
            if (!any) return NULL; /* the Python method raises, naming the argument */
        }
        k->fn(x, out);
        double spread = 0.0; /* NaN exactly when an output is inf or NaN: the Python method raises the overflow */
        for (int j = 0; j < k->n_out; j++) spread += out[j] - out[j];
        if (spread != 0.0) return NULL;
        if (c->number == 1) {
            PyObject *number = PyArrayScalar_New(Double);
            if (number != NULL) PyArrayScalar_ASSIGN(number, Double, out[0]);
            return number;
        }
        if (c->number == 2) return packed_doubles(out, c->nd, (npy_intp *)c->dims);
        storage_t *r = new_value(c->result.type);
        if (r == NULL) return NULL;
        memcpy(r->f, out, sizeof(double) * (size_t)k->n_out);
        r->n = k->n_out;
        for (int j = 0; j < c->result.n_tags; j++) {
            Py_INCREF(Py_None);
            Py_XSETREF(SLOT_AT(r, c->result.tags[j]), Py_None);
        }
        if (kind != NULL) {
            Py_INCREF(kind);
            Py_XSETREF(SLOT_AT(r, c->result.kind), kind);
        }
        return (PyObject *)r;
    }
    return NULL;
}

/* a method descriptor's C function: (self, *args) through fast_try, else the Python method */
static PyObject *fast_entry(fast_t *f, PyObject *self, PyObject *const *args, size_t nargsf, PyObject *kwnames) {
    const Py_ssize_t nargs = PyVectorcall_NARGS(nargsf);
    const Py_ssize_t nkw = kwnames == NULL ? 0 : PyTuple_GET_SIZE(kwnames);
    PyObject *argv[8];
    if (nargs + nkw + 1 > 8) {
        PyErr_SetString(PyExc_TypeError, "too many arguments");
        return NULL;
    }
    argv[0] = self;
    for (Py_ssize_t i = 0; i < nargs + nkw; i++) argv[1 + i] = args[i];
    if (nkw == 0 && nargs <= 1) {
        PyObject *res = fast_try(f, argv, nargs + 1);
        if (res != NULL || PyErr_Occurred()) return res;
    }
    return PyObject_Vectorcall(f->fallback, argv, (size_t)(nargs + 1), kwnames);
}

#define FAST_ENTRY(i) \
    static PyObject *fast_##i(PyObject *self, PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) { \
        return fast_entry(&FAST[i], self, args, (size_t)nargs, kwnames); \
    }
FAST_ENTRY(0) FAST_ENTRY(1) FAST_ENTRY(2) FAST_ENTRY(3) FAST_ENTRY(4) FAST_ENTRY(5) FAST_ENTRY(6) FAST_ENTRY(7)
FAST_ENTRY(8) FAST_ENTRY(9) FAST_ENTRY(10) FAST_ENTRY(11) FAST_ENTRY(12) FAST_ENTRY(13) FAST_ENTRY(14) FAST_ENTRY(15)
FAST_ENTRY(16) FAST_ENTRY(17) FAST_ENTRY(18) FAST_ENTRY(19) FAST_ENTRY(20) FAST_ENTRY(21) FAST_ENTRY(22) FAST_ENTRY(23)
FAST_ENTRY(24) FAST_ENTRY(25) FAST_ENTRY(26) FAST_ENTRY(27) FAST_ENTRY(28) FAST_ENTRY(29) FAST_ENTRY(30) FAST_ENTRY(31)
#define FAST_NOARGS(i) \
    static PyObject *fast_noargs_##i(PyObject *self, PyObject *unused) { \
        (void)unused; \
        PyObject *res = fast_try(&FAST[i], &self, 1); \
        return res != NULL || PyErr_Occurred() ? res : PyObject_CallOneArg(FAST[i].fallback, self); \
    }
FAST_NOARGS(0) FAST_NOARGS(1) FAST_NOARGS(2) FAST_NOARGS(3) FAST_NOARGS(4) FAST_NOARGS(5) FAST_NOARGS(6) FAST_NOARGS(7)
FAST_NOARGS(8) FAST_NOARGS(9) FAST_NOARGS(10) FAST_NOARGS(11) FAST_NOARGS(12) FAST_NOARGS(13) FAST_NOARGS(14) FAST_NOARGS(15)
FAST_NOARGS(16) FAST_NOARGS(17) FAST_NOARGS(18) FAST_NOARGS(19) FAST_NOARGS(20) FAST_NOARGS(21) FAST_NOARGS(22) FAST_NOARGS(23)
FAST_NOARGS(24) FAST_NOARGS(25) FAST_NOARGS(26) FAST_NOARGS(27) FAST_NOARGS(28) FAST_NOARGS(29) FAST_NOARGS(30) FAST_NOARGS(31)
static const PyCFunction FAST_NOARGS_FNS[MAX_FAST] = {fast_noargs_0, fast_noargs_1, fast_noargs_2, fast_noargs_3, fast_noargs_4,
    fast_noargs_5, fast_noargs_6, fast_noargs_7, fast_noargs_8, fast_noargs_9, fast_noargs_10, fast_noargs_11, fast_noargs_12,
    fast_noargs_13, fast_noargs_14, fast_noargs_15, fast_noargs_16, fast_noargs_17, fast_noargs_18, fast_noargs_19, fast_noargs_20,
    fast_noargs_21, fast_noargs_22, fast_noargs_23, fast_noargs_24, fast_noargs_25, fast_noargs_26, fast_noargs_27, fast_noargs_28,
    fast_noargs_29, fast_noargs_30, fast_noargs_31};
typedef PyObject *(*fast_fn)(PyObject *, PyObject *const *, Py_ssize_t, PyObject *);
static const fast_fn FAST_FNS[MAX_FAST] = {fast_0, fast_1, fast_2, fast_3, fast_4, fast_5, fast_6, fast_7, fast_8, fast_9,
    fast_10, fast_11, fast_12, fast_13, fast_14, fast_15, fast_16, fast_17, fast_18, fast_19, fast_20, fast_21, fast_22, fast_23,
    fast_24, fast_25, fast_26, fast_27, fast_28, fast_29, fast_30, fast_31};

/* ---- operators: the number slots of the value types that have fast cases ----
 * An operator's slot runs the fast cases of the left operand's exact type, then does what CPython's slot
 * for a Python-defined operator does (typeobject.c, SLOT1BINFULL): the left operand's `__op__`, the right
 * one's `__rop__` (first when its type is a subtype that overrides it), NotImplemented when neither takes it.
 * Every value type whose slot is this one is seen as a Python-defined operator; any other type's slot is
 * called by CPython itself. */
enum { OP_ADD, OP_SUB, OP_MATMUL, OP_NEG, N_OPS };
static const char *OP_NAMES[N_OPS] = {"__add__", "__sub__", "__matmul__", "__neg__"};
static const char *OP_RNAMES[N_OPS] = {"__radd__", "__rsub__", "__rmatmul__", NULL};
static PyObject *S_OP[N_OPS], *S_ROP[N_OPS];

#define MAX_OWNERS 16
static fast_t *OP_FAST[N_OPS][MAX_OWNERS]; /* per operator, the fast operation of each type whose slot is ours */
static int n_op_fast[N_OPS];

static fast_t *op_fast(int op, PyTypeObject *t) {
    for (int i = 0; i < n_op_fast[op]; i++)
        if (OP_FAST[op][i]->owner == t) return OP_FAST[op][i];
    return NULL;
}

/* obj's special method `name` (looked up on its type, as CPython looks up operators) called with arg; a
 * type without one gives NotImplemented */
static PyObject *call_special(PyObject *obj, PyObject *name, PyObject *arg) {
    PyObject *f = _PyType_Lookup(Py_TYPE(obj), name);
    if (f == NULL) Py_RETURN_NOTIMPLEMENTED;
    Py_INCREF(f);
    PyObject *res;
    PyObject *argv[2] = {obj, arg};
    descrgetfunc get = Py_TYPE(f)->tp_descr_get;
    if (PyFunction_Check(f) || get == NULL) {
        res = get == NULL ? PyObject_Vectorcall(f, argv + 1, arg != NULL, NULL) : PyObject_Vectorcall(f, argv, 1 + (arg != NULL), NULL);
    } else {
        PyObject *bound = get(f, obj, (PyObject *)Py_TYPE(obj));
        res = bound == NULL ? NULL : PyObject_Vectorcall(bound, argv + 1, arg != NULL, NULL);
        Py_XDECREF(bound);
    }
    Py_DECREF(f);
    return res;
}

static int is_ours(PyTypeObject *t, int op);

static PyObject *binary(int op, PyObject *v, PyObject *w) {
    if (is_ours(Py_TYPE(v), op)) {
        fast_t *f = op_fast(op, Py_TYPE(v));
        if (f != NULL) {
            PyObject *argv[2] = {v, w};
            PyObject *res = fast_try(f, argv, 2);
            if (res != NULL || PyErr_Occurred()) return res;
        }
    }
    const int same = Py_TYPE(v) == Py_TYPE(w);
    int do_other = !same && is_ours(Py_TYPE(w), op);
    if (is_ours(Py_TYPE(v), op)) {
        if (do_other && PyType_IsSubtype(Py_TYPE(w), Py_TYPE(v))) {
            /* the subtype's reflected method first, when it overrides its base's */
            PyObject *mine = _PyType_Lookup(Py_TYPE(v), S_ROP[op]), *theirs = _PyType_Lookup(Py_TYPE(w), S_ROP[op]);
            if (theirs != NULL && theirs != mine) {
                PyObject *res = call_special(w, S_ROP[op], v);
                if (res != Py_NotImplemented) return res;
                Py_DECREF(res);
                do_other = 0;
            }
        }
        PyObject *res = call_special(v, S_OP[op], w);
        if (res != Py_NotImplemented || same) return res;
        Py_DECREF(res);
    }
    if (do_other) return call_special(w, S_ROP[op], v);
    Py_RETURN_NOTIMPLEMENTED;
}

static PyObject *slot_add(PyObject *v, PyObject *w) { return binary(OP_ADD, v, w); }
static PyObject *slot_sub(PyObject *v, PyObject *w) { return binary(OP_SUB, v, w); }
static PyObject *slot_matmul(PyObject *v, PyObject *w) { return binary(OP_MATMUL, v, w); }

static PyObject *slot_neg(PyObject *v) {
    fast_t *f = op_fast(OP_NEG, Py_TYPE(v));
    if (f != NULL) {
        PyObject *res = fast_try(f, &v, 1);
        if (res != NULL || PyErr_Occurred()) return res;
    }
    return call_special(v, S_OP[OP_NEG], NULL);
}

static binaryfunc *binary_slot(PyTypeObject *t, int op) {
    PyNumberMethods *nm = t->tp_as_number;
    return op == OP_ADD ? &nm->nb_add : op == OP_SUB ? &nm->nb_subtract : &nm->nb_matrix_multiply;
}

static int is_ours(PyTypeObject *t, int op) {
    if (t->tp_as_number == NULL) return 0;
    if (op == OP_NEG) return t->tp_as_number->nb_negative == slot_neg;
    static const binaryfunc OURS[3] = {slot_add, slot_sub, slot_matmul};
    return *binary_slot(t, op) == OURS[op];
}

/* ---- making a fast operation ---- */

/* a type's tag slots (named by its `_TAGS`) and, with want_kind, its `kind` */
static int tinfo_make(tinfo_t *t, PyTypeObject *type, int want_kind) {
    if (!plain_value_type(type)) {
        PyErr_Format(PyExc_TypeError, "a fast operation's types derive from xyzw._ext.Storage, with slots and no __dict__; %s does not", type->tp_name);
        return -1;
    }
    t->type = type;
    t->kind = -1;
    PyObject *names = PyObject_GetAttr((PyObject *)type, S_TAGS);
    if (names == NULL) return -1;
    if (!PyTuple_Check(names) || PyTuple_GET_SIZE(names) > MAX_TAGS) {
        Py_DECREF(names);
        PyErr_Format(PyExc_TypeError, "a fast operation's types name at most %d tag slots in a tuple `_TAGS`", MAX_TAGS);
        return -1;
    }
    t->n_tags = (int)PyTuple_GET_SIZE(names);
    int ok = 1;
    for (int i = 0; ok && i < t->n_tags; i++) ok = (t->tags[i] = slot_offset(type, PyTuple_GET_ITEM(names, i))) >= 0;
    Py_DECREF(names);
    if (ok && want_kind) ok = (t->kind = slot_offset(type, S_kind)) >= 0;
    if (ok) {
        Py_INCREF(type);
        adopt_dealloc(type);
    } else t->type = NULL;
    return ok ? 0 : -1;
}

static void fast_clear(fast_t *f) {
    for (int i = 0; i < MAX_CASES; i++) {
        fcase_t *c = &f->cases[i];
        Py_CLEAR(c->self.type);
        Py_CLEAR(c->other.type);
        Py_CLEAR(c->result.type);
        Py_CLEAR(c->kinds);
    }
}

/* the cases of a fast operation of `owner`; each is (other type, False for none, None for the owner;
 * compiled entry; result type, None for the owner, numpy.float64 for the kernel's one number, a shape for
 * its numbers as a read-only array; (kind members, table) or None; nonzero) */
static int fast_make(fast_t *f, PyTypeObject *owner, PyObject *cases) {
    const Py_ssize_t n = PyTuple_GET_SIZE(cases);
    if (n > MAX_CASES) {
        PyErr_Format(PyExc_ValueError, "a fast operation has at most %d cases", MAX_CASES);
        return -1;
    }
    memset(f, 0, sizeof *f);
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *other, *result, *kinds;
        int entry, nonzero;
        fcase_t *c = &f->cases[i];
        if (!PyArg_ParseTuple(PyTuple_GET_ITEM(cases, i), "OiOOp", &other, &entry, &result, &kinds, &nonzero)) goto fail;
        if (entry < 0 || entry >= N_ENTRIES) {
            PyErr_Format(PyExc_IndexError, "no compiled kernel %d", entry);
            goto fail;
        }
        c->entry = entry;
        c->nonzero = nonzero;
        PyObject *other_type = other == Py_False ? NULL : other == Py_None ? (PyObject *)owner : other;
        PyObject *result_type = result == Py_None ? (PyObject *)owner : result;
        c->number = result_type == (PyObject *)&PyDoubleArrType_Type;
        if (PyTuple_Check(result) && PyTuple_GET_SIZE(result) >= 1 && PyTuple_GET_SIZE(result) <= 2) { /* an array's shape */
            npy_intp size = 1;
            c->number = 2;
            c->nd = (int)PyTuple_GET_SIZE(result);
            for (int d = 0; d < c->nd; d++) size *= (c->dims[d] = PyLong_AsSsize_t(PyTuple_GET_ITEM(result, d)));
            if (PyErr_Occurred()) goto fail;
            if (size != COMPUTES[entry].n_out) {
                PyErr_Format(PyExc_TypeError, "fast operation case %zd: an array of shape %R for %d numbers", i, result, COMPUTES[entry].n_out);
                goto fail;
            }
            result_type = (PyObject *)&PyArray_Type;
        }
        const entry_t *e = &ENTRIES[entry];
        if ((other_type != NULL) + 1 != e->n_in || !PyType_Check(result_type) || (other_type != NULL && !PyType_Check(other_type)) ||
            e->widths[0] > MAX_FLOATS || (e->n_in > 1 && e->widths[1] > MAX_FLOATS) || COMPUTES[entry].n_out > MAX_FLOATS ||
            (c->number == 1 && COMPUTES[entry].n_out != 1)) {
            PyErr_Format(PyExc_TypeError, "fast operation case %zd does not fit compiled kernel %d (%s)", i, entry, LOOP_SIGNATURES[entry]);
            goto fail;
        }
        if (kinds != Py_None) {
            if (!PyTuple_Check(kinds) || PyTuple_GET_SIZE(kinds) != 2) {
                PyErr_SetString(PyExc_TypeError, "a fast operation's kinds are (members, table)");
                goto fail;
            }
            c->kinds = kinds;
            Py_INCREF(kinds);
        }
        const int with_kind = kinds != Py_None;
        if (tinfo_make(&c->self, owner, with_kind) < 0 || (!c->number && tinfo_make(&c->result, (PyTypeObject *)result_type, with_kind) < 0) ||
            (other_type != NULL && tinfo_make(&c->other, (PyTypeObject *)other_type, with_kind) < 0))
            goto fail;
    }
    f->n_cases = (int)n;
    Py_INCREF(owner);
    f->owner = owner;
    return 0;
fail:
    fast_clear(f);
    return -1;
}

/* a method's name and docstring as UTF-8 bytes, which its PyMethodDef points into (kept alive with it) */
static int name_and_doc(PyObject *name, PyObject *doc, PyObject **name_bytes, PyObject **doc_bytes) {
    *name_bytes = PyUnicode_AsUTF8String(name);
    *doc_bytes = *name_bytes ? PyUnicode_AsUTF8String(doc) : NULL;
    if (*doc_bytes == NULL) {
        Py_CLEAR(*name_bytes);
        return -1;
    }
    return 0;
}

/* fast_method(owner, name, doc, fallback, cases, noargs): the method descriptor of `owner` named `name`, made
 * once per method, when its module is imported; with noargs, a method that takes no argument but self (as
 * its Python method), called as CPython calls such methods fastest */
static PyObject *fast_method(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *owner, *name, *doc, *fallback, *cases;
    int noargs;
    if (!PyArg_ParseTuple(args, "O!UUOO!p", &PyType_Type, &owner, &name, &doc, &fallback, &PyTuple_Type, &cases, &noargs)) return NULL;
    if (n_fast >= MAX_FAST) {
        PyErr_SetString(PyExc_RuntimeError, "no room for another fast method");
        return NULL;
    }
    PyObject *name_bytes, *doc_bytes;
    fast_t f;
    if (name_and_doc(name, doc, &name_bytes, &doc_bytes) < 0) return NULL;
    if (fast_make(&f, (PyTypeObject *)owner, cases) < 0) {
        Py_DECREF(name_bytes);
        Py_DECREF(doc_bytes);
        return NULL;
    }
    const int i = n_fast++;
    Py_INCREF(fallback);
    f.fallback = fallback;
    f.doc = doc_bytes; /* name_bytes lives as long: both are referenced by the method's definition forever */
    FAST[i] = f;
    FAST_DEFS[i] = noargs ? (PyMethodDef){PyBytes_AS_STRING(name_bytes), FAST_NOARGS_FNS[i], METH_NOARGS, PyBytes_AS_STRING(doc_bytes)}
                          : (PyMethodDef){PyBytes_AS_STRING(name_bytes), (PyCFunction)(void (*)(void))FAST_FNS[i], METH_FASTCALL | METH_KEYWORDS,
                                          PyBytes_AS_STRING(doc_bytes)};
    return PyDescr_NewMethod((PyTypeObject *)owner, &FAST_DEFS[i]);
}

/* fast_operator(owner, name, cases): `owner`'s number slot for the operator `name` (`__add__`, `__sub__`,
 * `__matmul__`, `__neg__`) becomes the one above, with these fast cases (none: the slot alone, for a subtype
 * whose operands meet its base's in one slot). `owner` is a class whose Python methods define the operator,
 * which its slot calls for every other operand; made once, when its module is imported. */
static PyObject *fast_operator(PyObject *self, PyObject *args) {
    (void)self;
    PyTypeObject *owner;
    PyObject *name, *cases;
    if (!PyArg_ParseTuple(args, "O!UO!", &PyType_Type, &owner, &name, &PyTuple_Type, &cases)) return NULL;
    int op = -1;
    for (int i = 0; i < N_OPS; i++)
        if (PyUnicode_Compare(name, S_OP[i]) == 0) op = i;
    if (op < 0 || !(owner->tp_flags & Py_TPFLAGS_HEAPTYPE) || owner->tp_as_number == NULL || !PyType_IsSubtype(owner, &StorageType) ||
        PyDict_GetItemWithError(owner->tp_dict, name) == NULL) {
        if (!PyErr_Occurred())
            PyErr_Format(PyExc_TypeError, "fast_operator: %U of %s is not an operator its class defines in Python", name, owner->tp_name);
        return NULL;
    }
    if (n_fast >= MAX_FAST || n_op_fast[op] >= MAX_OWNERS) {
        PyErr_SetString(PyExc_RuntimeError, "no room for another fast operator");
        return NULL;
    }
    if (op_fast(op, owner) != NULL) {
        PyErr_Format(PyExc_ValueError, "fast_operator: %U of %s is made already", name, owner->tp_name);
        return NULL;
    }
    fast_t *f = &FAST[n_fast];
    if (fast_make(f, owner, cases) < 0) return NULL;
    n_fast++;
    OP_FAST[op][n_op_fast[op]++] = f;
    if (op == OP_NEG) owner->tp_as_number->nb_negative = slot_neg;
    else *binary_slot(owner, op) = op == OP_ADD ? slot_add : op == OP_SUB ? slot_sub : slot_matmul;
    Py_RETURN_NONE;
}

/* ---- keyed constructors: a classmethod whose plain calls find a kernel maker by two strings ----
 * keyed_constructor(owner, name, doc, fallback, table, keyword) gives a classmethod descriptor of `owner`:
 * a call owner.name(x, key, <keyword>=first), with exact strings key and first, and no other argument, runs
 * table[first][key](x) (a kernel maker; the table is a dict of dicts, filled by the Python method as it
 * meets valid conventions) and returns its value when it makes one. Every other call, a subclass's
 * included, goes to the Python classmethod `fallback`, unchanged: it checks, names what is wrong, and fills
 * the table. (Rotation.from_euler(angles, seq, frame=...) of one triple.) */
#define MAX_KEYED 4
typedef struct {
    PyTypeObject *owner;
    PyObject *fallback; /* the Python function (cls, *args, **kwargs) */
    PyObject *table;    /* dict: first -> dict: key -> maker */
    PyObject *keyword;  /* the keyword's name, interned */
} keyed_t;
static keyed_t KEYED[MAX_KEYED];
static PyMethodDef KEYED_DEFS[MAX_KEYED];
static int n_keyed = 0;

static PyObject *keyed_entry(keyed_t *k, PyObject *cls, PyObject *const *args, Py_ssize_t nargsf, PyObject *kwnames) {
    const Py_ssize_t nargs = PyVectorcall_NARGS(nargsf);
    if (cls == (PyObject *)k->owner && nargs == 2 && kwnames != NULL && PyTuple_GET_SIZE(kwnames) == 1 &&
        PyTuple_GET_ITEM(kwnames, 0) == k->keyword && PyUnicode_CheckExact(args[1]) && PyUnicode_CheckExact(args[2])) {
        PyObject *row = PyDict_GetItemWithError(k->table, args[2]); /* borrowed */
        PyObject *make = row != NULL && PyDict_CheckExact(row) ? PyDict_GetItemWithError(row, args[1]) : NULL;
        if (make != NULL) {
            Py_INCREF(make);
            PyObject *res = PyObject_CallOneArg(make, args[0]);
            Py_DECREF(make);
            if (res == NULL || res != Py_None) return res;
            Py_DECREF(res);
        }
        if (PyErr_Occurred()) return NULL;
    }
    PyObject *argv[8];
    const Py_ssize_t nkw = kwnames == NULL ? 0 : PyTuple_GET_SIZE(kwnames);
    if (nargs + nkw + 1 > 8) { /* more arguments than the Python method takes: let it say so */
        PyObject *bound = PyMethod_New(k->fallback, cls);
        if (bound == NULL) return NULL;
        PyObject *res = PyObject_Vectorcall(bound, args, (size_t)nargs, kwnames);
        Py_DECREF(bound);
        return res;
    }
    argv[0] = cls;
    for (Py_ssize_t i = 0; i < nargs + nkw; i++) argv[1 + i] = args[i];
    return PyObject_Vectorcall(k->fallback, argv, (size_t)(nargs + 1), kwnames);
}

#define KEYED_ENTRY(i) \
    static PyObject *keyed_##i(PyObject *cls, PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) { \
        return keyed_entry(&KEYED[i], cls, args, nargs, kwnames); \
    }
KEYED_ENTRY(0) KEYED_ENTRY(1) KEYED_ENTRY(2) KEYED_ENTRY(3)
static const fast_fn KEYED_FNS[MAX_KEYED] = {keyed_0, keyed_1, keyed_2, keyed_3};

static PyObject *keyed_constructor(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *owner, *name, *doc, *fallback, *table, *keyword;
    if (!PyArg_ParseTuple(args, "O!UUOO!U", &PyType_Type, &owner, &name, &doc, &fallback, &PyDict_Type, &table, &keyword)) return NULL;
    if (n_keyed >= MAX_KEYED) {
        PyErr_SetString(PyExc_RuntimeError, "no room for another keyed constructor");
        return NULL;
    }
    PyObject *name_bytes, *doc_bytes;
    if (name_and_doc(name, doc, &name_bytes, &doc_bytes) < 0) return NULL;
    Py_INCREF(keyword);
    PyUnicode_InternInPlace(&keyword);
    Py_INCREF(owner);
    Py_INCREF(fallback);
    Py_INCREF(table);
    const int i = n_keyed++;
    KEYED[i] = (keyed_t){(PyTypeObject *)owner, fallback, table, keyword};
    /* name_bytes and doc_bytes live as long as the definition that points into them: forever */
    KEYED_DEFS[i] = (PyMethodDef){PyBytes_AS_STRING(name_bytes), (PyCFunction)(void (*)(void))KEYED_FNS[i], METH_FASTCALL | METH_KEYWORDS | METH_CLASS,
                                  PyBytes_AS_STRING(doc_bytes)};
    return PyDescr_NewClassMethod((PyTypeObject *)owner, &KEYED_DEFS[i]);
}

/* fast_operators(cls): the names of cls's operators that run through the slots above */
static PyObject *fast_operators(PyObject *self, PyObject *cls) {
    (void)self;
    if (!PyType_Check(cls)) {
        PyErr_SetString(PyExc_TypeError, "fast_operators(cls)");
        return NULL;
    }
    PyObject *out = PyList_New(0);
    for (int op = 0; out != NULL && op < N_OPS; op++)
        if (op_fast(op, (PyTypeObject *)cls) != NULL && is_ours((PyTypeObject *)cls, op) && PyList_Append(out, S_OP[op]) < 0) Py_CLEAR(out);
    return out;
}
