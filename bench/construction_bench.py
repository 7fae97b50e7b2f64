"""Making one value from plain numbers, xyzw against the peers' own constructors, in the same run.

    .venv/bin/python bench/construction_bench.py [--repeats 7]

Each row builds one checked value from a NumPy array or Python floats, as a
user does per object or per frame: xyzw's constructor against the peers'
nearest (scipy's ``Rotation.from_*``, pytransform3d's ``check_*`` and
``transform_from``, pyrr's ``Matrix44``/``Quaternion``, transforms3d's
functions, PyGLM's C++ types). Median ns per call (timeit, best of each
repeat's loop); the ratio is xyzw's time over the fastest peer's.
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import timeit

import numpy as np

import xyzw as xw
from xyzw import _compiled_scalar, _value


def _optional(name):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


def cases():
    rng = np.random.default_rng(0)
    v = rng.standard_normal(3)
    q = rng.standard_normal(4)
    q /= np.linalg.norm(q)
    xyzw = np.roll(q, -1)
    theta = 0.3
    R = xw.Rotation.from_quat_wxyz(q).as_matrix().copy()
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = R, v
    qlist = [float(x) for x in q]
    ns = {"xw": xw, "v": v, "q": q, "xyzw": xyzw, "theta": theta, "m": m, "qlist": qlist, "vlist": v.tolist()}
    peers = {}
    scipy_rot = _optional("scipy.spatial.transform")
    if scipy_rot is not None:
        ns["SR"] = scipy_rot.Rotation
        peers["scipy"] = {"quat_xyzw": "SR.from_quat(xyzw)", "rotvec": "SR.from_rotvec(v)", "rot_z": "SR.from_euler('z', theta)"}
    pt = _optional("pytransform3d.transformations")
    pr = _optional("pytransform3d.rotations")
    if pt is not None and pr is not None:
        ns["pt"], ns["pr"] = pt, pr
        peers["pytransform3d"] = {
            "quat_wxyz": "pr.check_quaternion(q)",
            "rotvec": "pr.quaternion_from_compact_axis_angle(v)",
            "translation": "pt.transform_from(np.eye(3), v)",
            "rot_z": "pr.active_matrix_from_angle(2, theta)",
            "matrix": "pt.check_transform(m)",
        }
        ns["np"] = np
    pyrr = _optional("pyrr")
    if pyrr is not None:
        ns["pyrr"] = pyrr
        peers["pyrr"] = {
            "vector": "pyrr.Vector3(v)",
            "quat_xyzw": "pyrr.Quaternion(xyzw)",
            "translation": "pyrr.Matrix44.from_translation(v)",
            "rot_z": "pyrr.Matrix44.from_z_rotation(theta)",
            "matrix": "pyrr.Matrix44(m)",
        }
    t3d = _optional("transforms3d")
    if t3d is not None:
        importlib.import_module("transforms3d.quaternions")
        importlib.import_module("transforms3d.affines")
        ns["t3d"] = t3d
        peers["transforms3d"] = {
            "rotvec": "t3d.quaternions.axangle2quat(v, np.linalg.norm(v))",
            "translation": "t3d.affines.compose(v, np.eye(3), np.ones(3))",
        }
        ns["np"] = np
    glm = _optional("glm")
    if glm is not None:
        ns["glm"] = glm
        peers["PyGLM"] = {
            "vector": "glm.dvec3(*v)",
            "vector_floats": "glm.dvec3(1.0, 2.0, 3.0)",
            "quat_wxyz": "glm.dquat(*q)",
            "translation": "glm.translate(glm.dvec3(*v))",
            "rot_z": "glm.rotate(theta, glm.dvec3(0.0, 0.0, 1.0))",
            "matrix": "glm.dmat4(*m.T.ravel())",
        }
    mine = {
        "vector_floats": "xw.Vector(1.0, 2.0, 3.0)",
        "vector": "xw.Vector(v)",
        "quat_wxyz": "xw.Rotation.from_quat_wxyz(q)",
        "quat_wxyz_list": "xw.Rotation.from_quat_wxyz(qlist)",
        "quat_xyzw": "xw.Rotation.from_quat_xyzw(xyzw)",
        "rotvec": "xw.Rotation.from_rotvec(v)",
        "translation": "xw.Transform.from_translation(v)",
        "rot_z": "xw.Transform.from_rotation_z(theta)",
        "matrix": "xw.Transform.from_matrix(m)",
    }
    return mine, peers, ns


def _time(stmt, ns, repeats):
    code = compile(stmt, "<construction>", "eval")
    for _ in range(_value.COMPILE_AFTER + 1):  # as bench/xyzw_plugin.py: compiled kernels built or loaded first
        eval(code, ns)
    _compiled_scalar.wait()
    t = timeit.Timer(stmt, globals=ns)
    number = max(1, int(0.02 / max(t.timeit(number=10) / 10, 1e-9)))
    return statistics.median(x / number for x in t.repeat(repeat=repeats, number=number)) * 1e9


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()
    mine, peers, ns = cases()
    print("| value made | xyzw | xyzw ns | PyGLM ns | fastest other peer | its ns | xyzw / it |")
    print("|---|---|---:|---:|---|---:|---:|")
    for op, stmt in mine.items():
        x = _time(stmt, ns, a.repeats)
        glm = peers.get("PyGLM", {}).get(op)
        glm_ns = f"{_time(glm, ns, a.repeats):.0f}" if glm else "–"
        others = [(name, _time(table[op], ns, a.repeats)) for name, table in peers.items() if name != "PyGLM" and op in table]
        if others:
            name, best = min(others, key=lambda nb: nb[1])
            print(f"| {op} | `{stmt}` | {x:.0f} | {glm_ns} | {name} | {best:.0f} | {x / best:.2f} |")
        else:
            print(f"| {op} | `{stmt}` | {x:.0f} | {glm_ns} | – | – | – |")


if __name__ == "__main__":
    main()
