"""Peak memory of ``xyzw transform`` on a large point file (streams in chunks).

    .venv/bin/python bench/transform_memory.py --gigabytes 2

Writes a float64 (N, 3) .npy of the given size to a temporary folder, runs the
command as a subprocess and reports its peak resident memory and throughput.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

_MAKE = """
import numpy as np
mm = np.lib.format.open_memmap({path!r}, mode="w+", dtype=np.float64, shape=({rows}, 3))
rng = np.random.default_rng(0)
for s in range(0, {rows}, 5_000_000):
    mm[s : s + 5_000_000] = rng.standard_normal((min(5_000_000, {rows} - s), 3))
mm.flush()
"""


_RUN = """
import resource, sys
from xyzw.apps.cli import main
rc = main({argv!r})
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
sys.exit(rc)
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--gigabytes", type=float, default=2.0)
    ap.add_argument("--chunk", type=int, default=1_000_000)
    ap.add_argument("--format", default=".npy", choices=(".npy", ".csv"))
    a = ap.parse_args()
    rows = int(a.gigabytes * 1e9 / 24)
    with tempfile.TemporaryDirectory(dir=".") as d:
        src = Path(d) / "in.npy"
        # written by a child process: a fork of a process that holds the data would count it in the peak RSS
        subprocess.run([sys.executable, "-c", _MAKE.format(path=str(src), rows=rows)], check=True)
        dst = Path(d) / f"out{a.format}"
        t0 = time.perf_counter()
        argv = [
            "transform",
            str(src),
            str(dst),
            "--rotate-y",
            "30deg",
            "--translate",
            "1",
            "2",
            "3",
            "--chunk",
            str(a.chunk),
            "--no-progress",
        ]
        out = subprocess.run([sys.executable, "-c", _RUN.format(argv=argv)], check=True, capture_output=True, text=True)
        dt = time.perf_counter() - t0
        peak_mb = float(out.stdout.split()[-1]) / 1024
        check = np.load(dst, mmap_mode="r")[-5:] if a.format == ".npy" else None
        print(f"input {src.stat().st_size / 1e9:.2f} GB ({rows:,} points), chunk {a.chunk:,} rows")
        print(f"time {dt:.1f} s ({rows / dt / 1e6:.1f} M points/s), peak RSS of the command {peak_mb:.0f} MB")
        if check is not None:
            print(f"last rows finite: {bool(np.isfinite(check).all())}")


if __name__ == "__main__":
    main()
