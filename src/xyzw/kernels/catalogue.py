"""The closed catalogue of kernel signatures that the compiled extension holds.

A signature is a kernel (its dotted name), the widths of its inputs, its fixed
parameters (Euler axes and frames, matrix sizes) and the names of the
parameters given as numbers (a tolerance, an interpolation parameter), which
come after the inputs. ``tools/generate_extension.py`` traces each one into C
when the package is built; at run time :mod:`xyzw.backend.extension` finds
them by :func:`xyzw.backend.extension.signature`. A signature not listed here
runs on NumPy and Python floats, with the same numbers;
``tests/test_extension.py`` checks that the operations of the public API find
theirs.

Nothing here imports a kernel: the entries are names, resolved by the generator.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations, product
from typing import Any


@dataclass(frozen=True)
class Entry:
    kernel: str  # module.qualname
    widths: tuple[int, ...]
    static: tuple[tuple[str, Any], ...] = ()
    dyn: tuple[str, ...] = ()


def _e(kernel: str, *widths: int, dyn: tuple[str, ...] = (), **static: Any) -> Entry:
    return Entry(f"xyzw.{kernel}", tuple(widths), tuple(sorted(static.items())), dyn)


# the 12 Euler sequences as axis indices: 6 Tait-Bryan (three different axes), 6 proper (first == last)
SEQUENCES = tuple(p for p in permutations(range(3))) + tuple((a, b, a) for a, b in product(range(3), repeat=2) if a != b)


_QUAT_UNARY = ("conj", "neg", "norm", "normalize", "inverse", "canonical", "angle", "exp", "log", "to_matrix", "to_rotvec",
               "renormalize", "from_xyzw", "to_xyzw")  # fmt: skip


def entries() -> list[Entry]:
    """Every signature, in a fixed order (the extension's tables follow it)."""
    out = [
        # vectors
        *(_e(f"kernels.vec.{k}", 3, 3) for k in ("add", "sub", "dot", "cross", "angle", "project_onto", "distance")),
        *(_e(f"kernels.vec.{k}", 3) for k in ("neg", "norm", "normalize")),
        _e("kernels.vec.lerp", 3, 3, dyn=("t",)),
        _e("kernels.vec.scale", 3, dyn=("s",)),
        # quaternions and rotations
        *(_e(f"kernels.quat.{k}", 4, 4) for k in ("mul", "add", "sub", "dot", "angle_between", "compose_renormalized")),
        *(_e(f"kernels.quat.{k}", 4) for k in _QUAT_UNARY),
        *(_e(f"kernels.quat.{k}", 4, 4, dyn=("t",)) for k in ("slerp", "nlerp")),
        *(_e(f"kernels.quat.{k}", 4, dyn=("t",)) for k in ("power", "power_rotation")),
        *(_e(f"kernels.quat.{k}", 4, dyn=("tol",)) for k in ("normalize_rotation", "normalize_rotation_xyzw")),
        _e("kernels.quat.rotate", 4, 3),
        _e("kernels.quat.sandwich", 4, 3),
        _e("kernels.quat.sandwich_quaternion", 4, 4),
        _e("kernels.quat.from_rotvec", 3),
        _e("kernels.quat.from_matrix", 9),
        _e("kernels.quat.from_matrix_checked", 9, dyn=("tol",)),
        _e("kernels.quat.from_two_vectors", 3, 3, dyn=("tol",)),
        _e("kernels.quat.from_axis_angle", 3, dyn=("theta",)),
        _e("kernels.quat.from_any_axis_angle", 3, dyn=("theta",)),
        _e("kernels.quat.from_mrp", 3),
        _e("kernels.quat.to_mrp", 4),
        _e("kernels.quat.to_axis_angle_packed", 4),
        *(_e("kernels.quat.about_axis", 1, axis=axis) for axis in range(3)),
        _e("kernels.vec.lerp_angles", 3, 3, dyn=("t",)),
        # every Euler sequence, intrinsic and extrinsic
        *(
            e
            for axes, intrinsic in product(SEQUENCES, (True, False))
            for e in (
                _e("kernels.quat.from_euler_angles", 3, axes=axes, intrinsic=intrinsic),
                _e("kernels.quat.euler_to_matrix", 3, axes=axes, intrinsic=intrinsic),
                _e("kernels.quat.to_euler_angles", 4, axes=axes, intrinsic=intrinsic, dyn=("lock_tol",)),
            )
        ),
        # matrices, n = 2, 3, 4
        *(
            e
            for n in (2, 3, 4)
            for e in (
                _e("kernels.mat.inverse_checked", n * n, n=n),
                _e("kernels.mat.inverse_and_condition", n * n, n=n),
                _e("kernels.mat.det", n * n, n=n),
                _e("kernels.mat.transpose", n * n, n=n),
                _e("kernels.mat.matmul", n * n, n * n, n=n),
                _e("kernels.mat.matvec", n * n, n, n=n),
            )
        ),
        _e("kernels.mat.rotation_check", 9),
        _e("kernels.mat.matvec3", 9, 3),
        _e("kernels.mat.matmul4", 16, 16),
        # affine transforms
        *(_e(f"kernels.affine.{k}", 16, 16) for k in ("compose",)),
        *(_e(f"kernels.affine.{k}", 16, 3) for k in ("apply_point", "apply_vector", "apply_normal")),
        _e("kernels.affine.apply_homogeneous", 16, 4),
        *(
            _e(f"kernels.affine.{k}", 16)
            for k in ("inverse_orthogonal", "inverse_similarity", "inverse_translation", "inverse_scale", "normal_matrix")
        ),
        _e("kernels.affine.translation", 3),
        _e("kernels.affine.scaling", 3),
        _e("kernels.affine.from_linear", 9),
        _e("kernels.affine.from_quaternion", 4),
        _e("kernels.affine.from_trs", 3, 4, 3),
        _e("kernels.affine.from_linear_translation", 9, 3),
        *(_e("kernels.affine.elementary_rotation", 1, axis=axis) for axis in range(3)),
        _e("kernels.affine.shear", 6),
        _e("kernels.affine.from_basis", 3, 3, 3, 3),
        _e("kernels.affine.decompose", 16),
        _e("kernels.affine.kind_measures", 9),
        _e("kernels.affine.from_inverse_linear", 9, 3),
        # Lie groups: SO(3) and SE(3) (tangent (v, ω))
        _e("kernels.lie.skew", 3),
        *(_e(f"kernels.lie.so3_{k}", 3) for k in ("left_jacobian", "right_jacobian", "left_jacobian_inverse", "right_jacobian_inverse")),
        *(_e(f"kernels.lie.se3_{k}", 6) for k in ("left_jacobian", "right_jacobian", "left_jacobian_inverse", "right_jacobian_inverse")),
        _e("kernels.lie.se3_exp", 6),
        _e("kernels.lie.se3_log", 16),
        _e("kernels.lie.se3_adjoint", 16),
        # camera and projection
        *(_e(f"kernels.camera.{k}", 3, 3, 3) for k in ("from_vrp", "look_at_rh", "look_at_rh_stored", "look_at_rh_checked")),
        _e("kernels.camera.sin_between", 3, 3),
        _e("kernels.projection.project_point", 16, 3, 2),
        _e("kernels.projection.ndc_to_pixels", 2, 2),
        _e("kernels.projection.pixels_to_ndc", 2, 2),
        _e("kernels.projection.unproject_pixel", 16, 2, 2, dyn=("depth",)),
    ]
    return out


def source_files() -> tuple[str, ...]:
    """The files (below the package) whose source the extension is built from: the kernels'."""
    return tuple(f"kernels/{m}.py" for m in ("num", "vec", "quat", "mat", "affine", "lie", "camera", "projection", "catalogue"))
