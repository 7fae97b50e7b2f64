"""Single values through compiled kernels: a traced kernel as one C function that Python calls directly.

The scalar path runs long kernels (the 4x4 inverse, with its Newton step and
condition estimate: some 500 operations) as one traced plain-Python function
of floats (:func:`xyzw._fused.scalar_function`). Python pays 20-30 ns for each
of those operations. Where the C loops can be built (Linux and a C compiler,
:mod:`xyzw._native`), a traced function that has been called
:data:`xyzw._value.COMPILE_AFTER` times is also compiled, on a background thread, into a
CPython extension module of one function with the same arguments and result;
from then on the calls go to it. The function is compiled without
floating-point contraction or fast-math, so each ``+ - * /`` and ``sqrt``
rounds as it does on Python floats; ``sin``, ``cos``, ``atan2`` and the other
functions are libm's, which Python's ``math`` module calls too (``hypot`` is
Python's own, within an ulp of libm's).

Unlike the Python function, the C one raises nothing: a division by zero or
``sqrt`` of a negative number gives inf or NaN, as on NumPy arrays. Both sides
of a select are computed, so this happens on the side a kernel does not
choose (the traced Python function raises there); the public operations check
their input before the kernel runs.

The modules live beside the C loops, in a folder per CPU, compiler and
Python (its headers and ABI); a later process loads one when its traced
function reaches the threshold, and nothing is looked up before then.
``XYZW_COMPILED_SCALAR=0`` turns this off.
"""

from __future__ import annotations

import atexit
import hashlib
import importlib.machinery
import importlib.util
import os
import sys
import sysconfig
import threading
from pathlib import Path
from typing import Any

from xyzw.backend import native as _native

_lock = threading.Lock()
_pending: dict[str, threading.Thread] = {}


def enabled() -> bool:
    return os.environ.get("XYZW_COMPILED_SCALAR", "1") != "0" and _native.enabled() and _native.compiler() is not None


def source(
    module: str,
    lines: list[str],
    booleans: list[bool],
    args: list[str],
    refs: list[tuple[str, bool]],
    single: bool,
    extra: tuple[str, str] = ("", ""),
) -> str:
    """A CPython extension module ``module`` whose function ``f(*args)`` returns ``refs`` (a tuple, or the one
    value when ``single``): the traced kernel's assignments as C. ``refs`` pairs each output with whether
    it is a boolean.

    The kernel is the C function ``compute(x)`` of the arguments' doubles, which ``f`` calls; ``extra``
    (C code, and entries of the module's method table) may call it too
    (:mod:`xyzw._compiled_method`)."""
    body = "".join(f"    const double {a} = x[{i}];\n" for i, a in enumerate(args))
    for line, boolean in zip(lines, booleans, strict=True):
        name, expr = line.split(" = ", 1)
        body += f"    const {'int' if boolean else 'double'} {name} = {_native._c_expr(expr)};\n"

    def box(ref: str, boolean: bool) -> str:
        return f"PyBool_FromLong({_native._c_expr(ref)})" if boolean else f"PyFloat_FromDouble({_native._c_expr(ref)})"

    if single:
        body += f"    return {box(*refs[0])};\n"
    else:
        body += f"    PyObject *out = PyTuple_New({len(refs)});\n    if (out == NULL) return NULL;\n"
        for j, (ref, boolean) in enumerate(refs):
            body += f"    PyObject *o{j} = {box(ref, boolean)};\n    if (o{j} == NULL) {{ Py_DECREF(out); return NULL; }}\n"
            body += f"    PyTuple_SET_ITEM(out, {j}, o{j});\n"
        body += "    return out;\n"
    n = len(args)
    code, entries = extra
    return (
        "#define PY_SSIZE_T_CLEAN\n#include <Python.h>\n#include <math.h>\n\n"
        f"static PyObject *compute(const double *x) {{\n    (void)x;\n{body}}}\n\n"
        # the arguments' doubles: an exact float is read without a call; anything else (an int, a NumPy
        # scalar) converts or raises (-1)
        "static int read_args(PyObject *const *args, Py_ssize_t n, double *x) {\n"
        "    for (Py_ssize_t i = 0; i < n; i++) {\n"
        "        if (PyFloat_CheckExact(args[i])) x[i] = PyFloat_AS_DOUBLE(args[i]);\n"
        "        else if ((x[i] = PyFloat_AsDouble(args[i])) == -1.0 && PyErr_Occurred()) return -1;\n"
        "    }\n    return 0;\n}\n\n"
        "static PyObject *f(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {\n"
        f"    if (nargs != {n}) {{\n"
        f'        PyErr_Format(PyExc_TypeError, "a compiled kernel takes {n} numbers, got %zd", nargs);\n'
        "        return NULL;\n    }\n"
        f"    double x[{max(n, 1)}];\n"
        f"    if (read_args(args, {n}, x) < 0) return NULL;\n"
        "    return compute(x);\n}\n\n"
        f"{code}"
        'static PyMethodDef methods[] = {{"f", (PyCFunction)(void (*)(void))f, METH_FASTCALL, NULL}, '
        f"{entries}{{NULL, NULL, 0, NULL}}}};\n"
        f'static struct PyModuleDef definition = {{PyModuleDef_HEAD_INIT, "{module}", NULL, -1, methods}};\n'
        f"PyMODINIT_FUNC PyInit_{module}(void) {{ return PyModule_Create(&definition); }}\n"
    )


def named_source(
    lines: list[str], booleans: list[bool], args: list[str], refs: list[tuple[str, bool]], single: bool, extra: tuple[str, str] = ("", "")
) -> tuple[str, str]:
    """(module name, :func:`source`) of a traced program (what :func:`xyzw._fused.scalar_function` keeps as
    its function's ``xyzw_program``): named after its source, so a module built from other code (an older
    xyzw's) is never loaded."""
    src = source("MODULE", lines, booleans, args, refs, single, extra)
    module = f"xyzw_kernel_{hashlib.sha256(src.encode()).hexdigest()[:20]}"
    return module, src.replace("MODULE", module)


_folder: list[Path | None] = []


def folder() -> Path | None:
    """This machine's and this Python's folder of compiled kernels (beside the C loops)."""
    if not _folder:
        from xyzw.backend.fused import cache_dir

        try:
            c = _native.c_folder(cache_dir())
        except OSError:  # no cache folder can be made (a read-only home): nothing is compiled
            c = None
        python = repr((sys.version, sysconfig.get_paths()["include"], _suffix()))
        _folder.append(None if c is None else c / f"scalar-{hashlib.sha256(python.encode()).hexdigest()[:12]}")
    return _folder[0]


def _suffix() -> str:
    return str(sysconfig.get_config_var("EXT_SUFFIX") or ".so")  # e.g. .cpython-311-x86_64-linux-gnu.so


def _load(path: Path, module: str) -> Any:
    loader = importlib.machinery.ExtensionFileLoader(module, str(path))
    spec = importlib.util.spec_from_file_location(module, path, loader=loader)
    if spec is None:
        raise ImportError(f"cannot load {path}")
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def _build(where: Path, module: str, src: str) -> Any:
    include = sysconfig.get_paths()["include"]
    flags = (*_native.C_FLAGS, f"-I{include}")
    files = lambda _folder: ({"kernel.c": src.encode()}, list(flags))  # noqa: E731
    return _native.link(where, module, files, lambda path: _load(path, module), suffix=_suffix())


def loaded(module: str) -> Any:
    """The compiled module ``module`` (its function is ``f``) when it was built before (in this process or another), else None."""
    where = folder()
    if where is None:
        return None
    path = where / (module + _suffix())
    if path.exists():
        try:
            return _load(path, module)
        except (ImportError, OSError):
            return None
    return None


def build_later(module: str, src: str, done: Any) -> None:
    """Compile ``module`` on a background thread and hand it to ``done`` (not when the build fails)."""
    where = folder()
    if where is None or module in _native._failed or (where / f"{module}.failed").exists():
        return
    with _lock:
        if module in _pending:
            return

        def work() -> None:
            mod = _build(where, module, src)
            if mod is not None:
                done(mod)

        t = _pending[module] = threading.Thread(target=work, name=f"xyzw-build-{module}", daemon=True)
    t.start()


def wait() -> None:
    """Wait for the builds under way (tests and benchmarks, which time the compiled functions)."""
    for t in list(_pending.values()):
        t.join()


def promote(py: Any, install: Any, glue: Any = None) -> None:
    """The traced function ``py`` has run :data:`xyzw._value.COMPILE_AFTER` times: ``install`` its compiled module
    when one was built before (in this process or another), else start the build, whose module ``install``
    puts in place when it is ready. ``glue()`` (or None) gives the C code and method-table entries of the
    compiled methods that run the kernel too (:mod:`xyzw._compiled_method`). Nothing happens where nothing
    can be compiled."""
    if not enabled():
        return
    try:
        lines, booleans, args, refs, single = py.xyzw_program
        module, src = named_source(lines, booleans, args, refs, single, glue() if glue is not None else ("", ""))
        mod = loaded(module)
    except Exception:  # code this layer cannot write as C: the traced function serves (it gives the same numbers)
        return
    if mod is not None:
        install(mod)
    else:
        build_later(module, src, install)


atexit.register(wait)  # a build under way when the program ends finishes (its module is there next time)
