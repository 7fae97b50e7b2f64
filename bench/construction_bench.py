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

# each peer: the modules its statements use (namespace name -> module) and its statement per row
PEERS = {
    "scipy": ({"SR": "scipy.spatial.transform"}, {"quat_xyzw": "SR.Rotation.from_quat(xyzw)", "rotvec": "SR.Rotation.from_rotvec(v)",
                                                 "rot_z": "SR.Rotation.from_euler('z', theta)"}),
    "pytransform3d": ({"pt": "pytransform3d.transformations", "pr": "pytransform3d.rotations"}, {
        "quat_wxyz": "pr.check_quaternion(q)", "rotvec": "pr.quaternion_from_compact_axis_angle(v)",
        "translation": "pt.transform_from(np.eye(3), v)", "rot_z": "pr.active_matrix_from_angle(2, theta)", "matrix": "pt.check_transform(m)"}),
    "pyrr": ({"pyrr": "pyrr"}, {"vector": "pyrr.Vector3(v)", "quat_xyzw": "pyrr.Quaternion(xyzw)", "translation": "pyrr.Matrix44.from_translation(v)",
                                "rot_z": "pyrr.Matrix44.from_z_rotation(theta)", "matrix": "pyrr.Matrix44(m)"}),
    "transforms3d": ({"t3q": "transforms3d.quaternions", "t3a": "transforms3d.affines"}, {
        "rotvec": "t3q.axangle2quat(v, np.linalg.norm(v))", "translation": "t3a.compose(v, np.eye(3), np.ones(3))"}),
    "PyGLM": ({"glm": "glm"}, {
        "vector": "glm.dvec3(*v)", "vector_floats": "glm.dvec3(1.0, 2.0, 3.0)", "quat_wxyz": "glm.dquat(*q)",
        "translation": "glm.translate(glm.dvec3(*v))", "rot_z": "glm.rotate(theta, glm.dvec3(0.0, 0.0, 1.0))", "matrix": "glm.dmat4(*m.T.ravel())"}),
}  # fmt: skip


def cases():
    rng = np.random.default_rng(0)
    v = rng.standard_normal(3)
    q = rng.standard_normal(4)
    q /= np.linalg.norm(q)
    xyzw = np.roll(q, -1)
    R = xw.Rotation.from_quat_wxyz(q).as_matrix().copy()
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = R, v
    ns = {"xw": xw, "np": np, "v": v, "q": q, "xyzw": xyzw, "theta": 0.3, "m": m, "qlist": [float(x) for x in q]}
    peers = {}
    for name, (modules, table) in PEERS.items():
        try:
            ns.update({alias: importlib.import_module(module) for alias, module in modules.items()})
        except ImportError:  # a peer not installed is left out
            continue
        peers[name] = table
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
    eval(code, ns)  # a traced function is looked up on its first call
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
