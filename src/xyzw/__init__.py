"""xyzw: batched 3D math for graphics, games and robotics.

>>> import xyzw as xw
>>> T = xw.Transform.from_translation([0, 0, 5])
>>> T @ xw.Point(1, 2, 3)
Point([1., 2., 8.])
"""

from __future__ import annotations

import gc as _gc
import importlib
import importlib.machinery
import sys
from types import ModuleType
from typing import TYPE_CHECKING, Any, cast

# The modules below make thousands of objects that live as long as the process (classes, functions, the
# tables of the compiled kernels). Run as they are made, the cyclic garbage collector finds none of them to
# free, so it waits until they are made; it is left as it was found.
_collecting = _gc.isenabled()
_gc.disable()
try:
    from xyzw.arrays import linalg, vec
    from xyzw.backend.dispatch import set_fused
    from xyzw.errors import (
        ArgumentTypeError,
        DegenerateInputError,
        FrameMismatchError,
        NonFiniteError,
        NotARotationError,
        NotSubscriptableError,
        PointAtInfinityError,
        ResourceLimitError,
        ShapeError,
        SingularMatrixError,
        XyzwError,
    )
    from xyzw.types import euler
    from xyzw.types.euler import Euler, wrap_angle
    from xyzw.types.quaternion import Quaternion
    from xyzw.types.rotation import Rotation
    from xyzw.types.transform import Decomposition, Transform
    from xyzw.types.transform_kind import TransformKind
    from xyzw.types.vector import Homogeneous, Normal, Point, Vector
finally:
    if _collecting:
        _gc.enable()

if TYPE_CHECKING:
    from xyzw.interop.frames import FrameGraph, UnknownFrameError
    from xyzw.types.camera import Camera, Frustum, Projection, Viewport, project, unproject
    from xyzw.types.interpolation import RotationSpline, Slerp

# Names whose modules load on first use: a script that never makes a camera, a spline or a frame graph does
# not pay for reading them at ``import xyzw``. (Rotation, Transform, Euler and Quaternion load at once:
# each conversion between them is registered by the module of the type above.)
_LAZY_NAMES = {
    **dict.fromkeys(("Camera", "Frustum", "Projection", "Viewport", "project", "unproject"), "xyzw.types.camera"),
    **dict.fromkeys(("RotationSpline", "Slerp"), "xyzw.types.interpolation"),
    **dict.fromkeys(("FrameGraph", "UnknownFrameError"), "xyzw.interop.frames"),
}

# The public modules keep their names (``xyzw.linalg``, ``xyzw.render``, ...) while the code lives in the
# layer folders: each name is the layer's module itself, not a copy. The apps, and the modules that the core
# types do not import (basis, display, lie, ...), load on first use.
_PUBLIC_MODULES = {
    "basis": "xyzw.arrays.basis",
    "linalg": "xyzw.arrays.linalg",
    "lie": "xyzw.arrays.lie",
    "vec": "xyzw.arrays.vec",
    "euler": "xyzw.types.euler",
    "conventions": "xyzw.interop.conventions",
    "display": "xyzw.interop.display",
    "expr": "xyzw.interop.expr",
    "frames": "xyzw.interop.frames",
    "symbolic": "xyzw.interop.symbolic",
    "testing": "xyzw.interop.testing",
    "chunked": "xyzw.apps.chunked",
    "cli": "xyzw.apps.cli",
    "demo": "xyzw.apps.demo",
    "io": "xyzw.apps.io",
    "plot": "xyzw.apps.plot",
    "render": "xyzw.apps.render",
}


class _Alias:  # a meta path finder and its loader (duck-typed: importlib.abc costs an import of pathlib)
    """``import xyzw.render`` gives the module ``xyzw.apps.render`` (one module under two names)."""

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        prefix, _, name = fullname.rpartition(".")
        if prefix != __name__ or name not in _PUBLIC_MODULES:
            return None
        return importlib.machinery.ModuleSpec(fullname, cast(Any, self))  # a loader by its methods

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        module = importlib.import_module(_PUBLIC_MODULES[spec.name.rpartition(".")[2]])
        spec.loader_state = module.__spec__  # the import system sets the alias's spec: put the module's back
        return module

    def exec_module(self, module: ModuleType) -> None:
        if module.__spec__ is not None:  # already run, under its own name
            module.__spec__ = module.__spec__.loader_state

    def load_module(self, fullname: str) -> ModuleType:  # the legacy loader protocol: the same module
        return importlib.import_module(_PUBLIC_MODULES[fullname.rpartition(".")[2]])


sys.meta_path.append(_Alias())
for _name, _target in _PUBLIC_MODULES.items():
    if _target in sys.modules:
        sys.modules.setdefault(f"{__name__}.{_name}", sys.modules[_target])


def __getattr__(name: str) -> Any:
    if name in _LAZY_NAMES:
        value = getattr(importlib.import_module(_LAZY_NAMES[name]), name)
        globals()[name] = value
        return value
    if name in _PUBLIC_MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name == "explore":  # the explorer's notebook twin, loaded on first use (ipywidgets only then)
        return importlib.import_module("xyzw.apps.explore").explore
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY_NAMES, *_PUBLIC_MODULES})


__version__ = "0.1.0"

if "jax" in __import__("sys").modules:  # values as pytrees from the start (otherwise on the first JAX array)
    from xyzw.backend.pytree import register_jax as _register_jax

    _register_jax()

__all__ = [
    "ArgumentTypeError",
    "Camera",
    "Decomposition",
    "DegenerateInputError",
    "Euler",
    "FrameGraph",
    "FrameMismatchError",
    "Frustum",
    "Homogeneous",
    "NonFiniteError",
    "Normal",
    "NotARotationError",
    "NotSubscriptableError",
    "Point",
    "PointAtInfinityError",
    "Projection",
    "Quaternion",
    "ResourceLimitError",
    "Rotation",
    "RotationSpline",
    "ShapeError",
    "SingularMatrixError",
    "Slerp",
    "Transform",
    "TransformKind",
    "UnknownFrameError",
    "Vector",
    "Viewport",
    "XyzwError",
    "basis",
    "conventions",
    "display",
    "euler",
    "expr",
    "frames",
    "linalg",
    "project",
    "set_fused",
    "testing",
    "unproject",
    "vec",
    "wrap_angle",
]
