"""The single-value operations that the ahead-of-time issue lists, xyzw against PyGLM in one process.

    .venv/bin/python bench/listed_ops.py            # a table
    .venv/bin/python bench/listed_ops.py --json F   # the rows, for bench/run.py

``peers_bench.py``'s scalar regime has no ``T @ p`` or ``T @ v``; this times the
issue's list as written (``A @ B``, ``T @ p``, ``T @ v``, ``R @ v``, ``R @ S``,
``T.inverse()`` of a rigid transform, ``v.normalized()``, ``a + b``,
``a.cross(b)``, ``Rotation.from_euler`` of one triple, and ``look_at`` of one
camera) beside PyGLM's float64 equivalent, interleaved, the same statement
shape as the peers bench (timeit, inputs made in setup). PyGLM transforms a
point or a direction as a ``dvec4`` (``M * dvec4``), its cheapest form. Each
figure is the median over rounds of the per-call time; the two of an op are
taken in alternating rounds, so a change of the machine's speed reaches both.
"""

from __future__ import annotations

import argparse
import json
import statistics
import timeit

import numpy as np


def cases() -> list[tuple[str, str, dict, str, dict]]:
    import glm

    import xyzw as xw

    rng = np.random.default_rng(7)
    q1, q2 = (x / np.linalg.norm(x) for x in rng.normal(size=(2, 4)))
    e = np.array([0.3, -0.2, 0.1])
    R, S = xw.Rotation.from_quat_wxyz(q1), xw.Rotation.from_quat_wxyz(q2)
    A = xw.Transform.from_translation([1.0, 2.0, 3.0]) @ R.as_transform()
    B = xw.Transform.from_translation([-1.0, 0.5, 2.0]) @ S.as_transform()
    xs = {"a": xw.Vector(1.0, 2.0, 3.0), "b": xw.Vector(-2.0, 0.5, 4.0), "p": xw.Point(1.0, 2.0, 3.0), "v": xw.Vector(1.0, 2.0, 3.0),
          "A": A, "B": B, "R": R, "S": S, "e": e, "Rotation": xw.Rotation, "Camera": xw.Camera,
          "eye": [1.0, 2.0, 3.0], "center": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0]}  # fmt: skip
    M = lambda T: glm.dmat4(*np.asarray(T.matrix).T.ravel())  # noqa: E731
    gs = {"glm": glm, "a": glm.dvec3(1.0, 2.0, 3.0), "b": glm.dvec3(-2.0, 0.5, 4.0), "p4": glm.dvec4(1.0, 2.0, 3.0, 1.0),
          "v4": glm.dvec4(1.0, 2.0, 3.0, 0.0), "v": glm.dvec3(1.0, 2.0, 3.0), "A": M(A), "B": M(B), "R": glm.dquat(*q1),
          "S": glm.dquat(*q2), "e": glm.dvec3(e[2], e[1], e[0]), "Q": glm.dquat,
          "eye": glm.dvec3(1.0, 2.0, 3.0), "center": glm.dvec3(0.0), "up": glm.dvec3(0.0, 1.0, 0.0)}  # fmt: skip
    return [
        ("A @ B", "A @ B", xs, "A * B", gs),
        ("T @ p", "A @ p", xs, "A * p4", gs),
        ("T @ v", "A @ v", xs, "A * v4", gs),
        ("R @ v", "R @ v", xs, "R * v", gs),
        ("R @ S", "R @ S", xs, "R * S", gs),
        ("T.inverse() (rigid)", "A.inverse()", xs, "glm.affineInverse(A)", gs),
        ("v.normalized()", "a.normalized()", xs, "glm.normalize(a)", gs),
        ("a + b", "a + b", xs, "a + b", gs),
        ("a.cross(b)", "a.cross(b)", xs, "glm.cross(a, b)", gs),
        ("from_euler of one triple", "Rotation.from_euler(e, 'ZYX', frame='intrinsic')", xs, "Q(e)", gs),
        ("look_at of one camera", "Camera.look_at(eye, center, up, forward='-z').view", xs, "glm.lookAt(eye, center, up)", gs),
    ]


def measure(rounds: int = 15, number: int = 20000) -> list[dict]:
    rows = []
    for name, mine, xs, theirs, gs in cases():
        tx, tg = timeit.Timer(mine, globals=xs), timeit.Timer(theirs, globals=gs)
        tx.timeit(number // 10)
        tg.timeit(number // 10)
        ax, ag = [], []
        for _ in range(rounds):
            ax.append(tx.timeit(number) / number * 1e9)
            ag.append(tg.timeit(number) / number * 1e9)
        x, g = statistics.median(ax), statistics.median(ag)
        rows.append({"op": name, "xyzw_ns": round(x, 1), "pyglm_ns": round(g, 1), "ratio": round(x / g, 2)})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", default=None, help="write the rows to this file")
    a = ap.parse_args()
    rows = measure()
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)
    print("| op | xyzw ns | PyGLM ns | xyzw / PyGLM |\n|---|---:|---:|---:|")
    for r in rows:
        print(f"| {r['op']} | {r['xyzw_ns']:.0f} | {r['pyglm_ns']:.0f} | {r['ratio']:.2f} |")


if __name__ == "__main__":
    main()
