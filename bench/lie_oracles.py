"""Oracle errors of the Lie-group and scipy-parity operations, xyzw beside jaxlie and scipy on the same
inputs (10⁵ random twists plus a ladder of small and near-π angles).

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
    print("| quantity | worst |\n|---|---:|")
    for name, v in rows:
        print(f"| {name} | {v:.2e} |")


if __name__ == "__main__":
    main()
