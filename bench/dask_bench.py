"""Throughput and per-worker peak memory of xyzw on Dask: 10⁸ points on a LocalCluster.

    .venv/bin/python bench/dask_bench.py                 # lazily generated points, in memory
    .venv/bin/python bench/dask_bench.py --file          # also a 2.4 GB .npy file in, one out

The cluster is processes on this machine (``--workers``, one thread each).
In memory, each run generates the points chunk by chunk, transforms them and
reduces them to a sum, so nothing is ever whole; the generation alone is timed
too, and the transform's own rate is what the transform adds to it. Peak memory
is each worker process's resident set, sampled every 50 ms (``xyzw.apps.chunked.PeakMemory``).
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np


def _machine() -> str:
    cpu = platform.processor() or "cpu"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, NumPy {np.__version__}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=10**8)
    ap.add_argument("--chunk", type=int, default=5_000_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--file", action="store_true", help="also transform an .npy file of --points rows")
    args = ap.parse_args()

    import dask
    import distributed

    print(f"machine: {_machine()}; dask {dask.__version__}, {args.workers} worker processes x 1 thread")
    print(f"{args.points:.0e} float64 points ({args.points * 24 / 1e9:.1f} GB in, as much out), chunks of {args.chunk:,} rows")
    with (
        distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        _measure(args, client, cluster.scheduler_address)
    print(f"one chunk is {args.chunk * 24 / 1e6:.0f} MB of points (and as much out)")


def _measure(args: argparse.Namespace, client: object, address: str) -> None:
    import dask.array as da

    import xyzw as xw
    from xyzw.apps import chunked

    T = xw.Transform.from_trs(translation=[1.0, 2.0, 3.0], rotation=xw.Rotation.from_rotvec([0.3, -0.2, 0.9]))
    n, chunk = args.points, args.chunk

    def points() -> da.Array:
        return da.random.default_rng(0).standard_normal((n, 3), chunks=(chunk, 3))

    # warm-up: every worker loads (or compiles) the fused loops once
    da.compute(T.apply_points(points()[: chunk * args.workers]).sum(axis=0), xw.Rotation.about_z(0.5).apply(points()[:chunk]).sum())
    rows = []
    with chunked.PeakMemory(client) as mem:
        for name, build in (
            ("generate + sum (baseline)", lambda p: p.sum(axis=0)),
            ("generate + Transform.apply_points + sum", lambda p: T.apply_points(p).sum(axis=0)),
            ("generate + Rotation.apply + sum", lambda p: xw.Rotation.about_z(0.5).apply(p).sum(axis=0)),
        ):
            t0 = time.perf_counter()
            build(points()).compute()
            rows.append((name, time.perf_counter() - t0, "-"))
        if args.file:
            with tempfile.TemporaryDirectory(dir=".") as d:
                src, dst = Path(d) / "in.npy", Path(d) / "out.npy"
                chunked.write_npy(points(), src)
                t0 = time.perf_counter()
                chunked.transform_npy(src, dst, T, chunk=chunk, scheduler=address)
                rows.append((".npy file -> .npy file (xyzw transform --scheduler)", time.perf_counter() - t0, "-"))
    base = rows[0][1]
    print("\n| run | wall s | points/s | the transform's own rate (points/s) |\n|---|---:|---:|---:|")
    for i, (name, t, _) in enumerate(rows):
        own = f"{n / (t - base):.3g}" if 0 < i < 3 and t > base else "-"
        print(f"| {name} | {t:.2f} | {n / t:.3g} | {own} |")
    print("\npeak resident memory per worker over these runs (MB): " + ", ".join(f"{v / 1e6:.0f}" for v in sorted(mem.peaks.values())))


if __name__ == "__main__":
    main()
