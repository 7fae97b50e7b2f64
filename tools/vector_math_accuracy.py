"""Accuracy and speed of the fused loops' atan2 (xyzw/_vector_math.py) beside libm's, compiled by numba.

    .venv/bin/python tools/vector_math_accuracy.py [--n 4000000]

Inputs: n pairs (y, x) with log-uniform magnitudes over e^±5 and random signs.
Reports how often the two results differ and by how many ulp at most, the
worst error against mpmath (120 bits) over the 200 inputs where they differ
most, for both, and ns per element of a loop over all cores (prange).
"""

from __future__ import annotations

import argparse
import inspect
import math
import time

import mpmath
import numba
import numpy as np

from xyzw.backend import vector_math as vm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=4_000_000)
    n = ap.parse_args().n
    ns: dict = {"numba": numba, "math": math}
    exec("".join(f'@numba.njit(inline="always")\n{inspect.getsource(f)}\n' for f in vm.SOURCES), ns)
    ours = ns["atan2"]

    @numba.njit(parallel=True, error_model="numpy")
    def loop_ours(y, x, out):  # type: ignore[no-untyped-def]
        for i in numba.prange(out.shape[0]):
            out[i] = ours(y[i], x[i])

    @numba.njit(parallel=True, error_model="numpy")
    def loop_libm(y, x, out):  # type: ignore[no-untyped-def]
        for i in numba.prange(out.shape[0]):
            out[i] = math.atan2(y[i], x[i])

    rng = np.random.default_rng(0)
    y = rng.standard_normal(n) * np.exp(rng.uniform(-5, 5, n))
    x = rng.standard_normal(n) * np.exp(rng.uniform(-5, 5, n))
    a, b = np.empty(n), np.empty(n)
    loop_ours(y, x, a)
    loop_libm(y, x, b)
    diff = np.abs(a - b) / np.spacing(np.abs(b))
    mpmath.mp.prec = 120
    worst = {"xyzw": 0.0, "libm": 0.0}
    for i in np.argsort(diff)[-200:]:
        ref = mpmath.atan2(mpmath.mpf(y[i]), mpmath.mpf(x[i]))
        ulp = float(np.spacing(abs(b[i])))
        worst["xyzw"] = max(worst["xyzw"], float(abs(mpmath.mpf(a[i]) - ref)) / ulp)
        worst["libm"] = max(worst["libm"], float(abs(mpmath.mpf(b[i]) - ref)) / ulp)
    times = {}
    for name, loop, out in (("xyzw", loop_ours, a), ("libm", loop_libm, b)):
        best = math.inf
        for _ in range(5):
            t0 = time.perf_counter()
            loop(y, x, out)
            best = min(best, time.perf_counter() - t0)
        times[name] = best / n * 1e9
    print(f"n = {n:,}: results differ on {np.mean(diff > 0):.2%}, by at most {diff.max():.1f} ulp")
    print(f"worst error against mpmath (the 200 inputs farthest apart): xyzw {worst['xyzw']:.3f} ulp, libm {worst['libm']:.3f} ulp")
    print(f"ns per element on {numba.get_num_threads()} threads: xyzw {times['xyzw']:.2f}, libm {times['libm']:.2f}")


if __name__ == "__main__":
    main()
