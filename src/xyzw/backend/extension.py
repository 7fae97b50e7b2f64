"""The compiled extension's loader: the kernels of the catalogue as C, built when xyzw was installed.

``tools/generate_extension.py`` traces every kernel signature of
:mod:`xyzw.kernels.catalogue` into C when the package is built, and the build
backend compiles that C into one CPython extension, ``xyzw._ext``. Nothing is
generated, compiled, cached or loaded here at run time beyond importing it.

The extension holds, for each signature, a loop over a flat batch (float64 and
float32 arrays; each input either one value per element or one value for the
whole batch) and a function of one value's floats. :func:`run` and
:func:`scalar` find them by the signature's name (:func:`signature`); where
there is none, the caller runs the kernel itself, on NumPy component arrays or
Python floats, and gets the same numbers.

The extension is not used when ``XYZW_PURE=1`` is set, when it was not built
(an sdist installed where there is no C compiler), or when it was built from
other kernel sources than those installed (an editable install whose kernels
were edited since: ``pip install -e .`` builds it again). :func:`status` says which.
"""

from __future__ import annotations

import importlib
import os
from typing import Any

import numpy as np

_state: dict[str, Any] = {}


def signature(name: str, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> str:
    """The catalogue's name of a kernel signature: the kernel's dotted name, its inputs' widths, its fixed
    parameters and the names of the parameters given as numbers (after the inputs)."""
    fixed = ";".join(f"{k}={static[k]!r}" for k in sorted(static))
    return f"{name}|{','.join(map(str, widths))}|{fixed}|{','.join(dyn)}"


def kernel_name(kernel: Any) -> str | None:
    """``module.qualname`` of a module-level kernel (None for a lambda or a nested function)."""
    qual = getattr(kernel, "__qualname__", None)
    mod = getattr(kernel, "__module__", None)
    if not qual or not mod or "<" in qual:
        return None
    return f"{mod}.{qual}"


def source_hash(files: tuple[str, ...]) -> str:
    """The checksum of the kernel sources ``files`` (paths below the package) that the extension was built
    from: CRC-32 of each path and its bytes, chained (it tells an edited source from the one built; it is not
    a defence against anyone, and costs no import of hashlib at start-up)."""
    import zlib  # only where the sources' stamps differ from the build's (see _load)

    root = _package_root()
    crc = 0
    for rel in files:
        crc = zlib.crc32(rel.encode(), crc)
        try:
            with open(os.path.join(root, *rel.split("/")), "rb") as f:
                crc = zlib.crc32(f.read(), crc)
        except OSError:
            crc = zlib.crc32(b"missing", crc)
    return f"crc32:{crc:08x}:{len(files)}"


def source_stamps(files: tuple[str, ...]) -> str:
    """The size and modification time (ns) of each of the kernel sources ``files``: where they are the build's,
    the sources are the build's, found without reading them (an edit changes both, a checkout the time)."""
    root = _package_root()
    stamps = []
    for rel in files:
        try:
            st = os.stat(os.path.join(root, *rel.split("/")))
            stamps.append(f"{st.st_size}:{st.st_mtime_ns}")
        except OSError:
            stamps.append("missing")
    return ";".join(stamps)


def _package_root() -> str:
    return os.path.dirname(os.path.dirname(os.path.realpath(__file__)))


_YES, _NO = ("1", "true", "yes", "on"), ("", "0", "false", "no", "off")


def pure_requested() -> bool:
    """Whether ``XYZW_PURE`` asks for the NumPy and Python-float paths; a value that is neither yes nor no
    raises ``ValueError`` naming it (a typo must not silently pick a path)."""
    raw = os.environ.get("XYZW_PURE", "")
    value = raw.strip().lower()
    if value in _YES:
        return True
    if value in _NO:
        return False
    raise ValueError(f"XYZW_PURE must be 1 (use NumPy and Python floats, not the compiled extension) or 0, got {raw!r}")


def _load() -> Any:
    """The extension module, or None (the reason in ``_state["status"]``)."""
    if pure_requested():
        _state["status"] = "not used: XYZW_PURE is set"
        return None
    try:
        _ext: Any = importlib.import_module("xyzw._ext")
    except ImportError:
        _state["status"] = "not built: the kernels run on NumPy and Python floats"
        return None
    files = tuple(_ext.SOURCE_FILES)
    # the stamps match in the tree that was built (an editable install); elsewhere (a wheel's files are as new
    # as their install) the sources' checksum decides
    if source_stamps(files) != _ext.SOURCE_STAMPS and source_hash(files) != _ext.SOURCE_HASH:
        _state["status"] = "not used: built from other kernel sources than these (reinstall to rebuild it)"
        return None
    _state["status"] = "loaded"
    _state["loops"] = {sig: i for i, sig in enumerate(_ext.LOOP_SIGNATURES)}
    _state["widths"] = _ext.LOOP_WIDTHS
    _state["scalars"] = dict(zip(_ext.SCALAR_SIGNATURES, _ext.SCALAR_FUNCTIONS, strict=True))
    return _ext


_EXT = _load()


def status() -> str:
    """Whether the compiled extension is in use here, and if not, why."""
    return str(_state["status"])


def available() -> bool:
    return _EXT is not None


def scalar(name: str | None, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> Any:
    """The compiled function of one value's floats for a kernel signature, or None."""
    if _EXT is None or name is None:
        return None
    return _state["scalars"].get(signature(name, widths, static, dyn))


_indices: dict[Any, int | None] = {}


def loop_index(kernel: Any, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> int | None:
    """The extension's entry of a kernel signature (None: not in the catalogue), looked up once per signature
    (the batch path asks on every call)."""
    try:
        key = (kernel, widths, tuple(static.items()), dyn)
        return _indices[key]
    except KeyError:
        pass
    except TypeError:  # an unhashable parameter: no compiled loop
        return None
    name = kernel_name(kernel)
    index = None if name is None else _state["loops"].get(signature(name, widths, static, dyn))
    _indices[key] = index
    return index


_F64 = np.dtype(np.float64)
_F32 = np.dtype(np.float32)


def run(kernel: Any, flat: Any, threads: int) -> tuple[Any, bool, int, bool] | None:
    """The kernel over a flattened batch (:class:`xyzw.backend.lift.Flat`) by the extension: (the output
    ``(n, k)`` in the inputs' dtype, whether all of it is finite, k, whether the kernel gives one number),
    or None when the extension has no loop for this signature."""
    if _EXT is None:
        return None
    n_pos = len(flat.inputs) - len(flat.dyn)
    index = loop_index(kernel, tuple(flat.widths[:n_pos]), flat.static, tuple(flat.dyn))
    if index is None:
        return None
    width, single = _state["widths"][index]
    dtypes = {x.dtype for x in flat.inputs[:n_pos]}
    dtype = _F32 if dtypes == {_F32} else _F64
    args = [np.ascontiguousarray(x, dtype=dtype) for x in flat.inputs[:n_pos]]
    args += [np.ascontiguousarray(x, dtype=_F64) for x in flat.inputs[n_pos:]]  # numbers: always float64
    out = np.empty((flat.n, width), dtype=dtype)
    bad = _EXT.run(index, out, threads, *args)
    return out, not bad, width, single


def compiled_finite_floats() -> Any:
    """The extension's :func:`xyzw.backend.values.finite_floats` (the same answers, in C), or None."""
    return None if _EXT is None else _EXT.finite_floats


def compiled_packed() -> Any:
    """The extension's :func:`xyzw.backend.values.packed` (the same arrays, made in C), or None."""
    return None if _EXT is None else _EXT.packed


def storage_base() -> type | None:
    """The extension's ``Storage`` type (the slots ``_a`` and ``_c``, with one value's floats held as doubles
    beside them, where the fast operations read them), the base of :class:`xyzw.backend.values.Lazy` where
    the extension is in use; else None (then ``Lazy`` has the two slots itself)."""
    return None if _EXT is None else _EXT.Storage  # type: ignore[no-any-return]


def value_maker(cls: type, names: tuple[str, ...], atoms: tuple[Any, ...] = ()) -> Any:
    """``f(*values)``: one exact instance of ``cls`` with its slots ``names`` set to ``values``, made in C (one
    call instead of an allocation and a setter call per slot), where the extension is built; else None (the
    caller makes the value itself). For the types' trusted constructors: nothing is checked.

    A value whose slots hold only strings, floats, None, tuples of those, values made so, or members of
    ``atoms`` (objects that never refer to a value, such as an enum's members) is one that no reference
    cycle can pass through, and the cycle collector is told not to visit it."""
    return None if _EXT is None else _EXT.value_maker(cls, names, atoms)


def kernel_maker(
    kernel: Any, widths: tuple[int, ...], cls: type, slots: dict[str, Any], *, static: dict[str, Any] | None = None,
    dyn: tuple[str, ...] = (), atoms: tuple[Any, ...] = (), guarded: bool = False, takes: tuple[type, ...] = (),
) -> Any:
    """``f(*inputs)``: one value of ``cls`` from the compiled kernel of one value, in one C call, where the
    extension is built; else None (the caller runs its own path).

    Each input (of ``widths`` components, then the numbers ``dyn``) is a value of one of the types ``takes``,
    an exact float64 NumPy vector, or a list or tuple of floats or ints; each number a float. When all are
    that and finite, and every output is finite, ``f`` returns an exact instance of ``cls`` holding the
    outputs, its slots set as ``slots`` says (strings, None, members of ``atoms``); with ``guarded``, the
    kernel's last output is a condition that must hold too, and is not stored. Otherwise ``f`` returns None,
    and the caller takes its general path, which checks and names what is wrong."""
    if _EXT is None:
        return None
    index = loop_index(kernel, widths, static or {}, dyn)
    if index is None:
        return None
    return _EXT.kernel_maker(index, cls, tuple(slots), tuple(slots.values()), atoms, guarded, takes)


OWNER = None  # in a fast method's case: the class the method is defined in
ONE_OPERAND = False  # in a fast method's case: a method of ``self`` alone


_OPERATORS = ("__add__", "__sub__", "__matmul__", "__neg__")
_python_methods: dict[tuple[type, str], Any] = {}


def python_method(cls: type, name: str) -> Any:
    """The Python method behind ``cls.name`` (the fast method's, or the method itself)."""
    return _python_methods.get((cls, name), vars(cls)[name])


def fast_operators(cls: type) -> tuple[str, ...]:
    """The operators of ``cls`` (``__add__``, ``__sub__``, ``__matmul__``, ``__neg__``) whose number slot runs
    the extension's fast cases first."""
    return () if _EXT is None else tuple(_EXT.fast_operators(cls))


def _text_signature(name: str, fn: Any) -> str:
    """The docstring of a C method or classmethod over the Python function ``fn``: its signature first, as
    ``inspect.signature`` would read it (annotations left out, the first parameter marked ``$``), then
    ``fn``'s docstring. Read from the code object, which costs a fraction of ``inspect.signature`` at
    import (``tests/test_fast_methods.py`` pins the two to the same parameters)."""
    import inspect  # NumPy's import has loaded it already

    code = fn.__code__
    names = code.co_varnames
    n, pos_only, kw_only = code.co_argcount, code.co_posonlyargcount, code.co_kwonlyargcount
    defaults = fn.__defaults__ or ()
    kw_defaults = fn.__kwdefaults__ or {}
    parts = [a if i < n - len(defaults) else f"{a}={defaults[i - n + len(defaults)]!r}" for i, a in enumerate(names[:n])]
    if pos_only:
        parts.insert(pos_only, "/")
    star = n + kw_only
    if code.co_flags & 0x04:  # CO_VARARGS
        parts.append("*" + names[star])
        star += 1
    elif kw_only:
        parts.append("*")
    parts += [a if a not in kw_defaults else f"{a}={kw_defaults[a]!r}" for a in names[n : n + kw_only]]
    if code.co_flags & 0x08:  # CO_VARKEYWORDS
        parts.append("**" + names[star])
    return f"{name}(${', '.join(parts)})\n--\n\n{inspect.cleandoc(fn.__doc__ or '')}"


def install_keyed_constructor(cls: type, name: str, table: dict[str, dict[str, Any]], keyword: str) -> None:
    """Make the classmethod ``cls.name`` take its plainest calls in C, where the extension is built: a call
    ``cls.name(x, key, keyword=first)`` with strings ``key`` and ``first`` and no other argument returns
    ``table[first][key](x)`` (a :func:`kernel_maker`'s function) when that makes a value. Every other call,
    and every call of a subclass, goes to the Python classmethod unchanged; it fills ``table`` as it meets
    valid keys. Called by a type's module right after its classes are defined."""
    if _EXT is None:
        return
    fallback = vars(cls)[name].__func__
    _python_methods[(cls, name)] = fallback
    setattr(cls, name, _EXT.keyed_constructor(cls, name, _text_signature(name, fallback), fallback, table, keyword))


def _takes_self_alone(fn: Any) -> bool:
    code = fn.__code__
    return code.co_argcount + code.co_kwonlyargcount == 1 and not code.co_flags & 0x0C  # no *args, no **kwargs


def install_fast_methods(cls: type, **methods: tuple[tuple[Any, Any, tuple[int, ...], Any, Any, bool], ...]) -> None:
    """Each ``name=cases`` makes ``cls.name`` run in C for its plainest operands and call the Python method
    ``cls.name`` for everything else, where the extension is built.

    Each case is ``(other, kernel, widths, result, kinds, nonzero)``: the exact type of the second operand
    (:data:`ONE_OPERAND` for none, :data:`OWNER` for ``cls``), the kernel and the widths of its signature,
    the result's type (``numpy.float64``: the kernel's one number, as NumPy's scalar; a shape such as
    ``(3, 3)``: its numbers as a read-only array, as :func:`xyzw.backend.values.packed` makes it), and for
    transforms a dict from ``self.kind`` (or ``(self.kind, other.kind)``) to the result's kind. The C code takes a call when the operands are of exactly those types, single float64
    values with no frame tags (every slot their types name in ``_TAGS`` None), of a kind the dict holds,
    and (with ``nonzero``) ``self`` not all zeros; it runs the kernel's compiled function and makes the
    result, tags None. Every other call goes, unchanged, to the Python method, whose numbers, errors and
    frame checks are the same.

    A method becomes a method descriptor of ``cls``. An operator (``__add__``, ``__sub__``, ``__matmul__``,
    ``__neg__``) keeps its Python method in the class; the class's number slot becomes the extension's,
    which runs the cases and then calls the Python methods as CPython's own slot would (no cases: the slot
    alone, for a subclass whose operands meet its base's). Called by a type's module right after its classes
    are defined (a case may name a class defined after ``cls``); nothing changes a class after import.
    """
    if _EXT is None:
        return
    for name, cases in methods.items():
        fallback = vars(cls)[name]
        spec = []
        for other, kernel, widths, result, kinds, nonzero in cases:
            index = loop_index(kernel, widths, {}, ())
            if index is None:
                break
            table = None if kinds is None else _kind_table(kinds, other is not ONE_OPERAND)
            spec.append((other, index, result, table, bool(nonzero)))
        else:
            if name in _OPERATORS:
                _EXT.fast_operator(cls, name, tuple(spec))
                continue
            _python_methods[(cls, name)] = fallback
            noargs = _takes_self_alone(fallback)
            setattr(cls, name, _EXT.fast_method(cls, name, _text_signature(name, fallback), fallback, tuple(spec), noargs))


def _kind_table(kinds: dict[Any, Any], two: bool) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """A dict of kinds as (members, table) for the C method, which finds kinds by identity, not by hash."""
    members = tuple(dict.fromkeys(k for key in kinds for k in (key if two else (key,))))
    if two:
        return members, tuple(tuple(kinds.get((a, b)) for b in members) for a in members)
    return members, tuple(kinds.get(a) for a in members)
