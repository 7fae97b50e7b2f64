/* Part of xyzw._ext, pasted into the module by tools/generate_extension.py where extension_main.c says
 * VALUE_TYPES: the value types' storage and the C functions that make one value. */

/* ---- value storage: the base of every value type, where one value's floats live in the object ----
 *
 * xyzw.backend.values.Lazy, the base of the value types, derives from Storage where the extension is built.
 * Storage holds the slots `_a` (the array, made when asked) and `_c` (one value's floats as a tuple, None for
 * a batch), and beside them, for one value of exact Python floats, those floats as doubles. Setting `_c`
 * copies its floats in; a value made here holds only the doubles, and its `_c` tuple is made on first read
 * (and kept). The fast operations below read and write the doubles; the Python path sees `_c` as always. */
#define MAX_FLOATS 16
#define SLOT_AT(obj, off) (*(PyObject **)((char *)(obj) + (off))) /* a slot of a value, at its member's offset */

typedef struct {
    PyObject_HEAD
    PyObject *a;      /* `_a`: the read-only array, or NULL until asked for */
    PyObject *c;      /* `_c`: the floats' tuple, None for a batch; NULL while only the doubles are held */
    int n;            /* how many doubles f holds: one value's floats, 0 when `_c` holds anything else */
    double f[MAX_FLOATS];
} storage_t;

static PyTypeObject StorageType;

static int storage_traverse(storage_t *s, visitproc visit, void *arg) {
    Py_VISIT(s->a);
    Py_VISIT(s->c);
    return 0;
}

static int storage_clear(storage_t *s) {
    Py_CLEAR(s->a);
    Py_CLEAR(s->c);
    return 0;
}

static void storage_dealloc(storage_t *s) {
    PyObject_GC_UnTrack(s);
    storage_clear(s);
    Py_TYPE(s)->tp_free((PyObject *)s);
}

/* the tuple of n doubles, left to the cycle collector's care no more than CPython leaves a tuple of floats */
static PyObject *float_tuple(const double *f, int n) {
    PyObject *t = PyTuple_New(n);
    for (int j = 0; t != NULL && j < n; j++) {
        PyObject *v = PyFloat_FromDouble(f[j]);
        if (v == NULL) Py_CLEAR(t);
        else PyTuple_SET_ITEM(t, j, v);
    }
    if (t != NULL) PyObject_GC_UnTrack(t);
    return t;
}

static PyObject *storage_get_c(storage_t *s, void *closure) {
    (void)closure;
    if (s->c == NULL && s->n > 0) s->c = float_tuple(s->f, s->n);
    if (s->c == NULL) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_AttributeError, "_c");
        return NULL;
    }
    Py_INCREF(s->c);
    return s->c;
}

static int storage_set_c(storage_t *s, PyObject *value, void *closure) {
    (void)closure;
    Py_XINCREF(value);
    Py_XSETREF(s->c, value);
    s->n = 0;
    if (value != NULL && PyTuple_CheckExact(value) && PyTuple_GET_SIZE(value) <= MAX_FLOATS) {
        const int n = (int)PyTuple_GET_SIZE(value);
        for (int j = 0; j < n; j++) {
            PyObject *v = PyTuple_GET_ITEM(value, j);
            if (!PyFloat_CheckExact(v)) return 0;
            s->f[j] = PyFloat_AS_DOUBLE(v);
        }
        s->n = n;
    }
    return 0;
}

static PyGetSetDef storage_getset[] = {
    {"_c", (getter)storage_get_c, (setter)storage_set_c, "one value's floats (row-major), None for a batch", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyMemberDef storage_members[] = {
    {"_a", T_OBJECT_EX, offsetof(storage_t, a), 0, "the read-only array, made when first asked for"},
    {NULL, 0, 0, 0, NULL},
};

static PyTypeObject StorageType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "xyzw._ext.Storage",
    .tp_basicsize = sizeof(storage_t),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE | Py_TPFLAGS_HAVE_GC,
    .tp_doc = "The slots `_a` and `_c` of a value, with one value's floats held as doubles beside them.",
    .tp_traverse = (traverseproc)storage_traverse,
    .tp_clear = (inquiry)storage_clear,
    .tp_dealloc = (destructor)storage_dealloc,
    .tp_getset = storage_getset,
    .tp_members = storage_members,
};

/* A value made here holds doubles, None and an enum member: it can be part of no reference cycle, so the
 * cycle collector is told not to visit it (as CPython does for a tuple of floats). */
static void untrack(PyObject *obj) {
    if (PyObject_IS_GC(obj) && PyObject_GC_IsTracked(obj)) PyObject_GC_UnTrack(obj);
}

/* a new exact instance of a value type (a heap type deriving from Storage, with no `__dict__`), not yet
 * tracked by the cycle collector: every slot NULL and no doubles held, as tp_alloc would leave it (the
 * doubles themselves are not zeroed: n says how many are held) */
static int plain_value_type(PyTypeObject *t) {
    return PyType_IsSubtype(t, &StorageType) && t->tp_dictoffset == 0 && t->tp_weaklistoffset == 0 && t->tp_itemsize == 0 &&
           (t->tp_flags & Py_TPFLAGS_HAVE_GC) && t->tp_basicsize >= (Py_ssize_t)sizeof(storage_t);
}

/* The deallocator of the value types that fast operations make (set once, when the operation is made): what
 * CPython's deallocator of a class with `__slots__` does for a class with no `__dict__`, `__weakref__` or
 * `__del__` (the slots cleared, the object freed, the class released), without its general steps. It also
 * serves as the base step of a subclass's own deallocator, which has cleared the subclass's slots by then. */
static void value_dealloc(PyObject *o) {
    PyTypeObject *t = Py_TYPE(o), *base = t;
    while (base->tp_dealloc != value_dealloc) base = base->tp_base; /* the value type; t itself for its instances */
    PyObject_GC_UnTrack(o);
    for (Py_ssize_t off = (Py_ssize_t)sizeof(storage_t); off + (Py_ssize_t)sizeof(PyObject *) <= base->tp_basicsize; off += (Py_ssize_t)sizeof(PyObject *))
        Py_CLEAR(SLOT_AT(o, off));
    storage_clear((storage_t *)o);
    t->tp_free(o);
    Py_DECREF(t);
}

static void adopt_dealloc(PyTypeObject *t) {
    if ((t->tp_flags & Py_TPFLAGS_HEAPTYPE) && t->tp_finalize == NULL && t->tp_del == NULL && t->tp_free == PyObject_GC_Del)
        t->tp_dealloc = value_dealloc;
}

static storage_t *new_value(PyTypeObject *t) {
    storage_t *r = (storage_t *)_PyObject_GC_New(t);
    if (r == NULL) return NULL;
    r->a = r->c = NULL;
    r->n = 0;
    memset((char *)r + sizeof(storage_t), 0, (size_t)(t->tp_basicsize - (Py_ssize_t)sizeof(storage_t)));
    return r;
}

/* the offset of a type's slot `name`, from the member descriptor that `type.name` is for a slot of `__slots__` */
static Py_ssize_t slot_offset(PyTypeObject *type, PyObject *name) {
    PyObject *d = PyObject_GetAttr((PyObject *)type, name);
    if (d == NULL) return -1;
    Py_ssize_t off = -1;
    if (Py_IS_TYPE(d, &PyMemberDescr_Type)) {
        PyMemberDef *m = ((PyMemberDescrObject *)d)->d_member;
        if (m->type == T_OBJECT_EX && !(m->flags & READONLY) && PyType_IsSubtype(type, PyDescr_TYPE(d)) &&
            m->offset >= (Py_ssize_t)sizeof(storage_t))
            off = m->offset;
    }
    Py_DECREF(d);
    if (off < 0) PyErr_Format(PyExc_TypeError, "a fast operation's types keep `%U` in a slot of `__slots__`", name);
    return off;
}

/* ---- finite_floats(x, n): the n floats of one value, as xyzw.backend.values.finite_floats_python says ----
 * x is an exact float64 NumPy vector of shape (n,) (read through NumPy's C API) or a list or tuple of n
 * Python floats or ints; the result is the tuple of their floats when all are finite and their sum, taken
 * left to right, does not overflow; else None (the general path checks and converts x, or says why not). */
/* the n floats of x (an exact float64 NumPy vector of shape (n,), or a list or tuple of n Python floats or
 * ints) into v: 1, or 0 (no error set) when x is anything else; *all_floats says whether x is a tuple of
 * exact floats (it can stand for itself) */
static int vector_floats(PyObject *x, Py_ssize_t n, double *v, int *all_floats) {
    *all_floats = 0;
    if (PyArray_CheckExact(x)) { /* read through NumPy's own accessors: no buffer export per call */
        PyArrayObject *a = (PyArrayObject *)x;
        if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n || PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISNOTSWAPPED(a)) return 0;
        const char *p = PyArray_BYTES(a);
        const npy_intp stride = PyArray_STRIDE(a, 0);
        for (Py_ssize_t i = 0; i < n; i++) memcpy(&v[i], p + i * stride, sizeof(double));
        return 1;
    }
    if (!(PyList_CheckExact(x) || PyTuple_CheckExact(x)) || PySequence_Fast_GET_SIZE(x) != n) return 0;
    PyObject **items = PySequence_Fast_ITEMS(x);
    int floats = PyTuple_CheckExact(x);
    for (Py_ssize_t i = 0; i < n; i++) {
        if (PyFloat_CheckExact(items[i])) v[i] = PyFloat_AS_DOUBLE(items[i]);
        else if (PyLong_CheckExact(items[i])) { /* [1, 0, 0, 0]: ints as floats, as NumPy converts them */
            floats = 0;
            v[i] = PyLong_AsDouble(items[i]);
            if (v[i] == -1.0 && PyErr_Occurred()) { /* an int beyond the float range: the general path names it */
                PyErr_Clear();
                return 0;
            }
        } else return 0;
    }
    *all_floats = floats;
    return 1;
}

static PyObject *finite_floats(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 2 || !PyLong_CheckExact(args[1])) {
        PyErr_SetString(PyExc_TypeError, "finite_floats(x, n)");
        return NULL;
    }
    const Py_ssize_t n = PyLong_AsSsize_t(args[1]);
    if (n < 0 || n > 64) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "finite_floats: n is 0 to 64");
        return NULL;
    }
    PyObject *x = args[0];
    double v[64];
    int all_floats; /* a tuple of n floats, returned as it is when they are finite */
    if (!vector_floats(x, n, v, &all_floats)) Py_RETURN_NONE;
    double s = 0.0; /* finite unless one is NaN or inf (or the sum overflows: the general path takes those) */
    for (Py_ssize_t i = 0; i < n; i++) s += v[i];
    if (!(s - s == 0.0)) Py_RETURN_NONE;
    if (all_floats) {
        Py_INCREF(x);
        return x;
    }
    return float_tuple(v, (int)n);
}

static PyObject *packed_doubles(const double *f, int nd, npy_intp *dims);
static PyObject *array_over(PyObject *buf, int nd, npy_intp *dims);

/* ---- packed(values, shape): a read-only float64 array over an immutable bytes buffer ----
 * values is a tuple of Python floats or a value holding its doubles (Storage); shape's sizes multiply to
 * their count. As xyzw.backend.values.packed_python makes it: the bytes are the array's base, so its
 * WRITEABLE flag cannot be set again. */
static PyObject *packed(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 2 || !PyTuple_CheckExact(args[1]) || PyTuple_GET_SIZE(args[1]) > 4) {
        PyErr_SetString(PyExc_TypeError, "packed(values, shape)");
        return NULL;
    }
    npy_intp dims[4], count = 1;
    const int nd = (int)PyTuple_GET_SIZE(args[1]);
    for (int i = 0; i < nd; i++) {
        dims[i] = PyLong_AsSsize_t(PyTuple_GET_ITEM(args[1], i));
        if (dims[i] < 0) {
            if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "packed: negative size");
            return NULL;
        }
        count *= dims[i];
    }
    PyObject *v = args[0];
    const int held = PyObject_TypeCheck(v, &StorageType) && ((storage_t *)v)->n > 0;
    if (!held && PyObject_TypeCheck(v, &StorageType)) v = ((storage_t *)v)->c != NULL ? ((storage_t *)v)->c : Py_None; /* its `_c` */
    const Py_ssize_t n = held ? ((storage_t *)v)->n : PyTuple_CheckExact(v) ? PyTuple_GET_SIZE(v) : -1;
    if (n != count) {
        PyErr_Format(PyExc_TypeError, "packed: %zd floats for shape of %zd", n, (Py_ssize_t)count);
        return NULL;
    }
    if (held) return packed_doubles(((storage_t *)v)->f, nd, dims);
    PyObject *buf = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)(sizeof(double) * (size_t)n));
    if (buf == NULL) return NULL;
    double *d = (double *)PyBytes_AS_STRING(buf);
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *x = PyTuple_GET_ITEM(v, i);
        if (PyFloat_CheckExact(x)) d[i] = PyFloat_AS_DOUBLE(x);
        else if ((d[i] = PyFloat_AsDouble(x)) == -1.0 && PyErr_Occurred()) {
            Py_DECREF(buf);
            return NULL;
        }
    }
    return array_over(buf, nd, dims);
}

/* the read-only array of the doubles `f` in the shape `dims` (as packed makes it) */
static PyObject *packed_doubles(const double *f, int nd, npy_intp *dims) {
    npy_intp n = 1;
    for (int i = 0; i < nd; i++) n *= dims[i];
    PyObject *buf = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)(sizeof(double) * (size_t)n));
    if (buf == NULL) return NULL;
    memcpy(PyBytes_AS_STRING(buf), f, sizeof(double) * (size_t)n);
    return array_over(buf, nd, dims);
}

/* the array over the doubles of `buf`, which it takes (its base) */
static PyObject *array_over(PyObject *buf, int nd, npy_intp *dims) {
    double *d = (double *)PyBytes_AS_STRING(buf);
    PyObject *a = PyArray_NewFromDescr(&PyArray_Type, PyArray_DescrFromType(NPY_DOUBLE), nd, dims, NULL, d, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED, NULL);
    if (a == NULL) {
        Py_DECREF(buf);
        return NULL;
    }
    if (PyArray_SetBaseObject((PyArrayObject *)a, buf) < 0) { /* steals buf */
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

/* ---- kernel makers: one value from a kernel of one value's inputs, in one call ----
 * kernel_maker(entry, type, names, values, atoms, guarded, takes) gives f(*inputs): each of the entry's
 * inputs is a value of one of the types `takes` (its floats held in Storage), an exact float64 NumPy vector, or a list or tuple of floats or ints,
 * and each number a float or an int. When every input is one of those and finite, and every output is finite
 * (with `guarded`, the kernel's last output is a condition, and it must hold too: it is not stored), f
 * returns an exact instance of `type` holding the outputs, its slots `names` set to `values` (strings,
 * None, members of `atoms`). Otherwise it returns None, and the caller takes its general path, which checks
 * and names what is wrong; the numbers are the kernel's either way. */
#define MAX_MAKERS 64
#define MAX_MADE_SLOTS 4

typedef struct {
    int entry, guarded, n_slots, atomic;
    PyObject *takes; /* the value types whose instances an input may be (a tuple) */
    PyTypeObject *type;
    Py_ssize_t offs[MAX_MADE_SLOTS];
    PyObject *values[MAX_MADE_SLOTS];
} maker_t;

static maker_t MAKERS[MAX_MAKERS];
static int n_makers = 0;

static PyObject *run_maker(PyObject *spec, PyObject *const *args, Py_ssize_t nargs) {
    const maker_t *m = &MAKERS[PyLong_AsLong(spec)];
    const entry_t *e = &ENTRIES[m->entry];
    const compute_t *k = &COMPUTES[m->entry];
    if (nargs != e->n_in) {
        PyErr_Format(PyExc_TypeError, "this kernel maker takes %d inputs, got %zd", e->n_in, nargs);
        return NULL;
    }
    double x[4 * MAX_FLOATS], out[MAX_FLOATS + 1];
    int at = 0, floats;
    for (int j = 0; j < e->n_in; j++) {
        PyObject *a = args[j];
        if (j >= e->n_arrays) { /* a number */
            if (PyFloat_CheckExact(a)) x[at++] = PyFloat_AS_DOUBLE(a);
            else Py_RETURN_NONE;
            continue;
        }
        const int w = e->widths[j];
        if (PyObject_TypeCheck(a, &StorageType)) {
            int taken = 0;
            for (Py_ssize_t t = 0; !taken && t < PyTuple_GET_SIZE(m->takes); t++) taken = (PyObject *)Py_TYPE(a) == PyTuple_GET_ITEM(m->takes, t);
            const storage_t *st = (const storage_t *)a;
            if (!taken) Py_RETURN_NONE;
            if (st->n != w) Py_RETURN_NONE;
            memcpy(x + at, st->f, sizeof(double) * (size_t)w);
        } else if (!vector_floats(a, w, x + at, &floats)) Py_RETURN_NONE;
        at += w;
    }
    double spread = 0.0; /* NaN exactly when an input or an output is inf or NaN */
    for (int j = 0; j < at; j++) spread += x[j] - x[j];
    if (spread != 0.0) Py_RETURN_NONE;
    k->fn(x, out);
    for (int j = 0; j < k->n_out; j++) spread += out[j] - out[j];
    const int n = k->n_out - m->guarded;
    if (spread != 0.0 || (m->guarded && out[n] == 0.0)) Py_RETURN_NONE;
    storage_t *r = new_value(m->type);
    if (r == NULL) return NULL;
    memcpy(r->f, out, sizeof(double) * (size_t)n);
    r->n = n;
    for (int j = 0; j < m->n_slots; j++) {
        Py_INCREF(m->values[j]);
        Py_XSETREF(SLOT_AT(r, m->offs[j]), m->values[j]);
    }
    if (!m->atomic) PyObject_GC_Track(r);
    return (PyObject *)r;
}

static PyMethodDef MAKER_DEF = {"kernel_maker", (PyCFunction)(void (*)(void))run_maker, METH_FASTCALL, "one value from a kernel of one value's inputs, or None"};

static PyObject *kernel_maker(PyObject *self, PyObject *args) {
    (void)self;
    int entry, guarded;
    PyTypeObject *type;
    PyObject *names, *values, *atoms, *takes;
    if (!PyArg_ParseTuple(args, "iO!O!O!O!pO!", &entry, &PyType_Type, &type, &PyTuple_Type, &names, &PyTuple_Type, &values, &PyTuple_Type, &atoms,
                          &guarded, &PyTuple_Type, &takes))
        return NULL;
    if (entry < 0 || entry >= N_ENTRIES || n_makers >= MAX_MAKERS || PyTuple_GET_SIZE(names) != PyTuple_GET_SIZE(values) ||
        PyTuple_GET_SIZE(names) > MAX_MADE_SLOTS || !plain_value_type(type)) {
        PyErr_SetString(PyExc_ValueError, "kernel_maker(entry, type, names, values, atoms, guarded, takes): no such entry, no room, or not a value type");
        return NULL;
    }
    const entry_t *e = &ENTRIES[entry];
    int width = 0;
    for (int j = 0; j < e->n_in; j++) width += j < e->n_arrays ? e->widths[j] : 1;
    if (width > 4 * MAX_FLOATS || COMPUTES[entry].n_out - guarded > MAX_FLOATS || COMPUTES[entry].n_out - guarded < 1) {
        PyErr_Format(PyExc_ValueError, "kernel_maker: compiled kernel %d (%s) does not fit a value", entry, LOOP_SIGNATURES[entry]);
        return NULL;
    }
    maker_t m;
    memset(&m, 0, sizeof m);
    m.entry = entry;
    m.guarded = guarded;
    m.atomic = 1;
    m.n_slots = (int)PyTuple_GET_SIZE(names);
    for (int j = 0; j < m.n_slots; j++) {
        PyObject *name = PyTuple_GET_ITEM(names, j), *v = PyTuple_GET_ITEM(values, j);
        if (!PyUnicode_Check(name) || (m.offs[j] = slot_offset(type, name)) < 0) {
            if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "a kernel maker's slots are named by strings");
            for (int i = 0; i < j; i++) Py_DECREF(m.values[i]);
            return NULL;
        }
        int atom = v == Py_None || PyUnicode_CheckExact(v);
        for (Py_ssize_t i = 0; !atom && i < PyTuple_GET_SIZE(atoms); i++) atom = PyTuple_GET_ITEM(atoms, i) == v;
        m.atomic &= atom;
        Py_INCREF(v);
        m.values[j] = v;
    }
    Py_INCREF(type);
    adopt_dealloc(type);
    m.type = type;
    Py_INCREF(takes);
    m.takes = takes;
    const int i = n_makers++;
    MAKERS[i] = m;
    PyObject *index = PyLong_FromLong(i);
    if (index == NULL) return NULL;
    PyObject *f = PyCFunction_New(&MAKER_DEF, index);
    Py_DECREF(index);
    return f;
}

/* ---- value makers: one value of a type from its slots' values, as the type's trusted constructor makes it ----
 * value_maker(type, names, atoms) gives a function f(*values) that allocates an exact instance of `type` and
 * sets its slots `names` to `values`, through the type's data descriptors found here, once. The value is
 * left to the cycle collector unless each of its slots holds an object that can reach no other (a string,
 * a float, None), a tuple of those, a value the collector already skips, or one of `atoms`. */
static int slot_set(PyObject *descr, PyObject *obj, PyObject *value) {
    return Py_TYPE(descr)->tp_descr_set(descr, obj, value);
}

/* a type's data descriptor of slot `name` (what `type.name` is for a slot: of `__slots__`, or Storage's) */
static PyObject *data_descriptor(PyObject *type, PyObject *name) {
    PyObject *d = PyObject_GetAttr(type, name);
    if (d != NULL && (Py_TYPE(d)->tp_descr_get == NULL || Py_TYPE(d)->tp_descr_set == NULL)) {
        PyErr_Format(PyExc_TypeError, "a value maker's types keep `%U` in a slot (a data descriptor)", name);
        Py_CLEAR(d);
    }
    return d;
}

static int atomic(PyObject *v, PyObject *atoms) {
    if (!PyObject_IS_GC(v) || !PyObject_GC_IsTracked(v)) return 1;
    if (PyTuple_CheckExact(v)) {
        for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(v); i++)
            if (PyObject_IS_GC(PyTuple_GET_ITEM(v, i))) return 0;
        return 1;
    }
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(atoms); i++)
        if (PyTuple_GET_ITEM(atoms, i) == v) return 1;
    return 0;
}

static PyObject *make_value(PyObject *spec, PyObject *const *args, Py_ssize_t nargs) {
    const Py_ssize_t n = PyTuple_GET_SIZE(spec) - 2;
    if (nargs != n) {
        PyErr_Format(PyExc_TypeError, "a value maker takes %zd values, got %zd", n, nargs);
        return NULL;
    }
    PyTypeObject *type = (PyTypeObject *)PyTuple_GET_ITEM(spec, 0);
    PyObject *atoms = PyTuple_GET_ITEM(spec, 1);
    PyObject *obj = type->tp_alloc(type, 0);
    if (obj == NULL) return NULL;
    int all_atomic = 1;
    for (Py_ssize_t i = 0; i < n; i++) {
        if (slot_set(PyTuple_GET_ITEM(spec, 2 + i), obj, args[i]) < 0) {
            Py_DECREF(obj);
            return NULL;
        }
        all_atomic &= atomic(args[i], atoms);
    }
    if (all_atomic) untrack(obj);
    return obj;
}

static PyMethodDef MAKE_DEF = {"make_value", (PyCFunction)(void (*)(void))make_value, METH_FASTCALL, "one value from its slots' values"};

static PyObject *value_maker(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *type, *names, *atoms;
    if (!PyArg_ParseTuple(args, "O!O!O!", &PyType_Type, &type, &PyTuple_Type, &names, &PyTuple_Type, &atoms)) return NULL;
    PyObject *spec = PyTuple_New(2 + PyTuple_GET_SIZE(names));
    if (spec == NULL) return NULL;
    Py_INCREF(type);
    PyTuple_SET_ITEM(spec, 0, type);
    Py_INCREF(atoms);
    PyTuple_SET_ITEM(spec, 1, atoms);
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(names); i++) {
        PyObject *name = PyTuple_GET_ITEM(names, i);
        PyObject *d = PyUnicode_Check(name) ? data_descriptor(type, name) : NULL;
        if (d == NULL) {
            if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "a value maker's slots are named by strings");
            Py_DECREF(spec);
            return NULL;
        }
        PyTuple_SET_ITEM(spec, 2 + i, d);
    }
    PyObject *f = PyCFunction_New(&MAKE_DEF, spec);
    Py_DECREF(spec);
    return f;
}
