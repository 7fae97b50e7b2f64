"""The slow corners a new user hits, each beside its fast spelling in the same run (ratios; lower is better).

    python bench/corners.py [--n 1000000]
"""

from __future__ import annotations

import argparse
import timeit

import numpy as np

import xyzw as xw


def best(f, repeat: int = 7, number: int = 1) -> float:
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000)
    n = ap.parse_args().n
    rng = np.random.default_rng(0)
    R = xw.Rotation.random(n, rng=rng)
    t, s = rng.normal(size=(n, 3)), rng.uniform(0.5, 2, size=(n, 3))
    one = 20_000
    a = np.array([0.1, 0.2, 0.3])
    rows = [
        ("Transform.from_rotation(R), n", best(lambda: xw.Transform.from_rotation(R)), "R.as_matrix()", best(lambda: R.as_matrix())),
        ("R.as_transform(), n", best(lambda: R.as_transform()), "R.as_matrix()", best(lambda: R.as_matrix())),
        ("Transform.from_trs(t, R, s), n", best(lambda: xw.Transform.from_trs(translation=t, rotation=R, scale=s)),
         "R.as_matrix() * s + t by hand", best(lambda: np.concatenate([R.as_matrix() * s[:, None, :], t[:, :, None]], axis=2))),
        ("from_quat_wxyz([1, 0, 0, 0]) ints", best(lambda: xw.Rotation.from_quat_wxyz([1, 0, 0, 0]), number=one),
         "from_quat_wxyz([1.0, 0.0, 0.0, 0.0])", best(lambda: xw.Rotation.from_quat_wxyz([1.0, 0.0, 0.0, 0.0]), number=one)),
        ("from_euler([0.1, 0.2, 0.3]) list", best(lambda: xw.Rotation.from_euler([0.1, 0.2, 0.3], "ZYX", frame="intrinsic"), number=one),
         "from_euler(array)", best(lambda: xw.Rotation.from_euler(a, "ZYX", frame="intrinsic"), number=one)),
    ]  # fmt: skip
    print("| operation | time | fast spelling | time | ratio |\n|---|---:|---|---:|---:|")
    for name, t1, fast, t2 in rows:
        unit, k = ("ms", 1e3) if t1 > 1e-4 else ("µs", 1e6)
        print(f"| {name} | {t1 * k:.2f} {unit} | {fast} | {t2 * k:.2f} {unit} | {t1 / t2:.2f}× |")


if __name__ == "__main__":
    main()
