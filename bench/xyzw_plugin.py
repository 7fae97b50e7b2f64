"""xyzw's entries for bench/peers_bench.py: every batch and scalar operation through the public API.

Conversion of the inputs into xyzw values happens in setup and is not timed,
as for every peer. ``xyzw`` runs the compiled extension built with the
package; ``xyzw-numpy`` the NumPy component path that runs where it is not
built (``XYZW_PURE=1``; the same numbers).
"""

from __future__ import annotations

import numpy as np

import xyzw as xw
from xyzw.backend import extension


def _q(r):
    return np.asarray(r.wxyz)


MODES = {"xyzw": True, "xyzw-numpy": False}
if not extension.available():
    raise SystemExit(f"bench: the compiled extension is {extension.status()}")


def _mode(impl):
    enabled = MODES[impl]

    def wrap(make):
        def setup(d):
            out = make(d)
            fn, canon = out if isinstance(out, tuple) else (out, None)

            def run():
                xw.set_fused(enabled)
                try:
                    return fn()
                finally:
                    xw.set_fused(True)

            return (run, canon) if canon else run

        return setup

    return wrap


BATCH = {
    "quat_mul": lambda d: (lambda a, b: (lambda: a @ b, _q))(xw.Rotation.from_quat_wxyz(d.q1), xw.Rotation.from_quat_wxyz(d.q2)),
    "quat_to_mat3": lambda d: (lambda r: lambda: r.as_matrix())(xw.Rotation.from_quat_wxyz(d.q1)),
    "mat3_to_quat": lambda d: (lambda: xw.Rotation.from_matrix(d.R), _q),
    "euler_to_mat3": lambda d: lambda: xw.Euler(d.euler, "ZYX", frame="intrinsic").to_matrix(),
    "euler_to_quat": lambda d: (lambda: xw.Euler(d.euler, "ZYX", frame="intrinsic").to_rotation(), _q),
    "mat3_to_euler": lambda d: lambda: xw.Rotation.from_matrix(d.R).as_euler("ZYX", frame="intrinsic").angles,
    "quat_rotate_vec": lambda d: (lambda r: lambda: r.apply(d.v))(xw.Rotation.from_quat_wxyz(d.q1)),
    "rotate_vec_one": lambda d: (lambda r: lambda: r.apply(d.v))(xw.Rotation.from_quat_wxyz(d.q0)),
    "affine_points": lambda d: (lambda T: lambda: T.apply_points(d.p))(xw.Transform.from_matrix(d.T0)),
    "mat4_compose": lambda d: (lambda a, b: lambda: (a @ b).matrix)(xw.Transform.from_matrix(d.T1), xw.Transform.from_matrix(d.T2)),
    "rigid_inverse": lambda d: (lambda T: lambda: T.inverse().matrix)(xw.Transform.from_matrix(d.T1)),
    "mat4_inverse": lambda d: lambda: xw.linalg.inverse(d.M),
    "slerp": lambda d: (lambda a, b: (lambda: a.slerp(b, d.t), _q))(xw.Rotation.from_quat_wxyz(d.q1), xw.Rotation.from_quat_wxyz(d.q2)),
    "rotvec_to_quat": lambda d: (lambda: xw.Rotation.from_rotvec(d.rotvec), _q),
    "quat_to_rotvec": lambda d: (lambda r: lambda: r.as_rotvec())(xw.Rotation.from_quat_wxyz(d.q1)),
    "quat_normalize": lambda d: (lambda: xw.Rotation.from_quat_wxyz(d.qn), _q),
}


def _scalar(s):
    ns = {
        "a": xw.Vector(*s.a), "b": xw.Vector(*s.b), "A": xw.Transform.from_matrix(s.T1), "B": xw.Transform.from_matrix(s.T2),
        "h": xw.Homogeneous(*s.v4), "M": s.M, "inv": xw.linalg.inverse,
        "q1": xw.Rotation.from_quat_wxyz(s.q1), "q2": xw.Rotation.from_quat_wxyz(s.q2), "v": xw.Vector(*s.v), "t": s.t,
        "e": np.array(s.euler), "Euler": xw.Euler, "Rotation": xw.Rotation, "Camera": xw.Camera, "Projection": xw.Projection,
        "eye": s.eye, "center": s.center, "up": s.up, "fovy": s.fovy, "aspect": s.aspect, "near": s.near, "far": s.far,
    }  # fmt: skip
    arr = lambda r: np.asarray(r.array if hasattr(r, "array") else r, dtype=float)  # noqa: E731
    table = {
        "vec3_add": ("a + b", arr),
        "vec3_dot": ("a.dot(b)", lambda r: np.asarray(r, dtype=float)),
        "vec3_cross": ("a.cross(b)", arr),
        "vec3_normalize": ("a.normalized()", arr),
        "mat4_mul": ("A @ B", lambda r: np.asarray(r.matrix)),
        "mat4_vec4": ("A @ h", arr),
        "mat4_inverse": ("inv(M)", lambda r: np.asarray(r)),
        "rigid_inverse": ("A.inverse()", lambda r: np.asarray(r.matrix)),
        "quat_mul": ("q1 @ q2", _q),
        "quat_rotate_vec": ("q1 @ v", arr),
        "quat_slerp": ("q1.slerp(q2, t)", _q),
        "quat_to_mat3": ("q1.as_matrix()", lambda r: np.asarray(r)),
        # the one-call form, as for every peer (scipy's R.from_euler('ZYX', e)); xw.Euler(e, 'ZYX',
        # frame='intrinsic').to_rotation() builds an Euler value on the way (docs/performance.md times both)
        "euler_to_quat": ("Rotation.from_euler(e, 'ZYX', frame='intrinsic')", _q),
        "look_at": ("Camera.look_at(eye, center, up, forward='-z').view", lambda r: np.asarray(r.matrix)),
        "perspective": (
            "Projection.perspective(fovy, aspect, near, far, forward='-z', depth_range=(-1, 1))",
            lambda r: np.asarray(r.matrix),
        ),
    }
    return table, ns


def register_impls(pb):
    for impl in MODES:
        for op, make in BATCH.items():
            pb.register("batch", op, impl)(_mode(impl)(make))
        unchecked = lambda d: (lambda: xw.Rotation.from_matrix(d.R, assume_valid=True), _q)  # noqa: E731
        pb.register("batch", "mat3_to_quat", f"{impl}(assume_valid)")(_mode(impl)(unchecked))
    for op in pb.OPS["scalar"]:

        def setup(s, op=op):
            table, ns = _scalar(s)
            stmt, canon = table[op]
            code = compile(stmt, "<scalar>", "eval")
            eval(code, ns)  # a traced function is looked up on its first call
            return stmt, ns, canon

        pb.register("scalar", op, "xyzw")(setup)
