"""Oracle errors of the Lie-group and scipy-parity operations, xyzw beside jaxlie and scipy on the same
inputs (10⁵ random twists plus a ladder of small and near-π angles), SE(3) exp against the definition (expm), and the scipy-parity
operations (Davenport and Euler angles, Slerp, RotationSpline, reduce) beside scipy on the same inputs.

    python bench/lie_oracles.py [--n 100000]

Round trips compare with the exact input (log(exp(ξ)) = ξ below θ = π), so both libraries are measured
against the same truth; "vs" rows give the largest difference between the two.
"""

from __future__ import annotations

import argparse

import numpy as np

import xyzw as xw


def twists(n: int, rng: np.random.Generator) -> np.ndarray:
    xi = rng.normal(size=(n, 6))
    w = xi[:, 3:] / np.linalg.norm(xi[:, 3:], axis=1, keepdims=True)
    theta = np.concatenate([rng.uniform(0, np.pi * 0.999, n - 24), [0, 1e-12, 1e-9, 1e-6, 1e-4, 0.01, 0.0999, 0.1001] * 2,
                            np.pi - np.logspace(-3, -10, 8)])  # fmt: skip
    xi[:, 3:] = w * theta[:, None]
    return xi


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    n = ap.parse_args().n
    rng = np.random.default_rng(0)
    xi = twists(n, rng)
    T = xw.Transform.exp(xi)
    rows = [("SE(3) log(exp(ξ)) − ξ, xyzw", float(np.abs(T.log() - xi).max()))]
    try:
        import jax
        import jaxlie

        jax.config.update("jax_enable_x64", True)
        J = jax.vmap(jaxlie.SE3.exp)(xi)
        rows += [
            ("SE(3) log(exp(ξ)) − ξ, jaxlie", float(np.abs(np.asarray(jax.vmap(jaxlie.SE3.log)(J)) - xi).max())),
            ("SE(3) exp: xyzw vs jaxlie", float(np.abs(np.asarray(jax.vmap(jaxlie.SE3.as_matrix)(J)) - np.asarray(T.matrix)).max())),
            ("SE(3) adjoint: xyzw vs jaxlie", float(np.abs(np.asarray(jax.vmap(jaxlie.SE3.adjoint)(J)) - T.adjoint()).max())),
        ]
    except ImportError:
        rows.append(("jaxlie", float("nan")))
    w = xi[:, 3:]
    jr, jri = xw.lie.so3_right_jacobian(w), xw.lie.so3_right_jacobian_inverse(w)
    rows.append(("SO(3) Jr⁻¹ Jr − I", float(np.abs(jri @ jr - np.eye(3)).max())))
    sj, sji = xw.lie.se3_left_jacobian(xi), xw.lie.se3_left_jacobian_inverse(xi)
    rows.append(("SE(3) Jl⁻¹ Jl − I", float(np.abs(sji @ sj - np.eye(6)).max())))
    from scipy.spatial.transform import Rotation as S

    p = rng.normal(size=(n, 3))
    rows.append(("MRP: xyzw vs scipy (angle)", float(np.max(np.asarray(xw.Rotation.from_mrp(p).angle_to(xw.Rotation.from_scipy(S.from_mrp(p))))))))
    q = xw.Rotation.random(n, rng=rng)
    rows.append(("as_mrp: xyzw vs scipy", float(np.abs(q.as_mrp() - q.to_scipy().as_mrp()).max())))
    worst = 0.0
    for _ in range(2000):
        b = rng.normal(size=(6, 3))
        a = S.random(rng=rng).apply(b) + 0.01 * rng.normal(size=(6, 3))
        r, _ = xw.Rotation.align_vectors(a, b)
        s, _ = S.align_vectors(a, b)
        worst = max(worst, float(r.angle_to(xw.Rotation.from_scipy(s))))
    rows.append(("align_vectors: xyzw vs scipy (angle, 2000 problems)", worst))
    rows += _against_truth(xi)
    rows += _scipy_parity(n, rng, S)
    print("| quantity | worst |\n|---|---:|")
    for name, v in rows:
        print(f"| {name} | {v:.2e} |")


def _hat(x: np.ndarray) -> np.ndarray:
    v, w = x[:3], x[3:]
    m = np.zeros((4, 4))
    m[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    m[:3, 3] = v
    return m


def _against_truth(xi: np.ndarray) -> list[tuple[str, float]]:
    """SE(3) exp against scipy.linalg.expm of the twist's 4x4 matrix (the definition), on the singular ladder
    (the last 24 twists) and 476 random ones: which library is off where they disagree."""
    from scipy.linalg import expm

    pick = np.concatenate([np.arange(476), np.arange(len(xi) - 24, len(xi))])
    truth = np.stack([expm(_hat(x)) for x in xi[pick]])
    rows = [("SE(3) exp vs expm (500 twists with the ladder), xyzw", float(np.abs(np.asarray(xw.Transform.exp(xi[pick]).matrix) - truth).max()))]
    try:
        import jax
        import jaxlie

        J = np.asarray(jax.vmap(lambda x: jaxlie.SE3.exp(x).as_matrix())(xi[pick]))
        rows.append(("SE(3) exp vs expm (500 twists with the ladder), jaxlie", float(np.abs(J - truth).max())))
    except ImportError:
        pass
    return rows


def _scipy_parity(n: int, rng: np.random.Generator, S: object) -> list[tuple[str, float]]:
    """Davenport angles, Euler angles, Slerp, RotationSpline and reduce beside scipy on the same inputs."""
    from scipy.spatial.transform import RotationSpline, Slerp

    rows = []
    q = xw.Rotation.random(n, rng=rng)
    sq = q.to_scipy()
    sets = [S.random(rng=rng).as_matrix().T for _ in range(n // 1000)]  # type: ignore[attr-defined]  # rows n1, n2, n3
    axes = np.repeat(np.stack(sets), 1000, axis=0)  # one axis set per rotation: a batch of (3, 3) sets
    worst_from = worst_as = 0.0
    for frame in ("intrinsic", "extrinsic"):
        a = q.as_davenport(axes, frame=frame)
        b = np.concatenate([sq[i * 1000 : (i + 1) * 1000].as_davenport(ax, frame) for i, ax in enumerate(sets)])
        worst_as = max(worst_as, float(np.abs(np.angle(np.exp(1j * (a - b)))).max()))
        r = xw.Rotation.from_davenport(axes, b, frame=frame)
        back = S.concatenate([S.from_davenport(ax, frame, b[i * 1000 : (i + 1) * 1000]) for i, ax in enumerate(sets)])  # type: ignore[attr-defined]
        worst_from = max(worst_from, float(np.max(r.angle_to(xw.Rotation.from_scipy(back)))))
    rows += [("as_davenport: xyzw vs scipy (batched axes)", worst_as), ("from_davenport: xyzw vs scipy (angle)", worst_from)]
    worst = 0.0
    for seq in ("XYZ", "ZYX", "YXZ", "ZXZ", "XYX"):
        for frame, s_seq in (("intrinsic", seq), ("extrinsic", seq.lower())):
            e = np.asarray(q.as_euler(seq, frame=frame).angles)
            se = sq.as_euler(s_seq)
            ok = np.abs(np.cos(e[:, 1]) if seq[0] != seq[2] else np.sin(e[:, 1])) > 1e-3  # away from gimbal lock
            worst = max(worst, float(np.abs(np.angle(np.exp(1j * (e - se))))[ok].max()))
    rows.append(("as_euler: xyzw vs scipy (10 conventions, away from lock)", worst))
    times = np.sort(rng.uniform(0, 100, 1000))
    times[0], times[-1] = 0.0, 100.0
    keys = xw.Rotation.random(1000, rng=rng)
    t = rng.uniform(0, 100, n)
    rows.append(("Slerp: xyzw vs scipy (1000 keyframes, angle)",
                 float(np.max(xw.Slerp(times, keys)(t).angle_to(xw.Rotation.from_scipy(Slerp(times, keys.to_scipy())(t)))))))  # fmt: skip
    k = 50
    kt = np.cumsum(rng.uniform(0.5, 1.5, k))
    kr = xw.Rotation.random(k, rng=rng)
    ts = rng.uniform(kt[0], kt[-1], n // 10)
    mine, theirs = xw.RotationSpline(kt, kr), RotationSpline(kt, kr.to_scipy())
    rows.append(("RotationSpline: xyzw vs scipy (angle)", float(np.max(mine(ts).angle_to(xw.Rotation.from_scipy(theirs(ts)))))))
    for order in (1, 2):
        scale = float(np.abs(theirs(ts, order)).max())
        rows.append((f"RotationSpline order {order}: xyzw vs scipy (relative)", float(np.abs(mine(ts, order) - theirs(ts, order)).max()) / scale))
    G = xw.Rotation.create_group("O")
    red = q[: n // 10].reduce(G)
    sred = sq[: n // 10].reduce(G.to_scipy())
    rows.append(("reduce by O: xyzw vs scipy (magnitude)", float(np.abs(np.asarray(red.angle) - sred.magnitude()).max())))
    return rows


if __name__ == "__main__":
    main()
