"""The three targets of the performance issue that are not ratios: import time, first fused call, peak memory.

    .venv/bin/python bench/startup_memory.py [--runs 8]

- ``import xyzw``: wall time of the import in a fresh interpreter, best of ``runs``
  (the interpreter's own start-up subtracted), and NumPy's share of it.
- First fused call with a warm cache: in a fresh interpreter that has imported
  xyzw, the first ``Rotation.apply`` on 10⁵ vectors (a fused loop), best of
  ``runs`` after one run to warm the cache, and whether that call imported numba
  (it does not when the loop's native library is in the cache).
- Peak memory: resident set of a fresh interpreter that applies a transform to
  10⁷ points (input 240 MB, output 240 MB), with and without the fused loops.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

_IMPORT = """
import time
t0 = time.perf_counter()
import numpy
t1 = time.perf_counter()
import xyzw
t2 = time.perf_counter()
print(t1 - t0, t2 - t0)
"""

_FIRST = """
import time, numpy as np, xyzw as xw
r = xw.Rotation.from_quat_wxyz([0.9, 0.1, 0.2, 0.3])
v = np.random.default_rng(0).standard_normal((100_000, 3))
import sys
t0 = time.perf_counter()
r.apply(v)
t2 = time.perf_counter()
r.apply(v)
t3 = time.perf_counter()
print(float("numba" in sys.modules), t2 - t0, t3 - t2)
"""

_MEMORY = """
import resource, numpy as np, xyzw as xw
xw.set_fused({fused})
p = np.random.default_rng(0).standard_normal((10_000_000, 3))
T = xw.Transform.from_translation([1.0, 2.0, 3.0]) @ xw.Transform.from_rotation(xw.Rotation.random(rng=1))
out = T.apply_points(p)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024, p.nbytes, out.nbytes)
"""


def _run(code: str) -> list[float]:
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env={**os.environ})
    return [float(x) for x in res.stdout.split()]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    args = ap.parse_args()
    imports = [_run(_IMPORT) for _ in range(args.runs)]
    numpy_s, total_s = min(imports, key=lambda r: r[1])
    _run(_FIRST)  # warms the cache
    firsts = [_run(_FIRST) for _ in range(args.runs)]
    numba_imported, first_s, second_s = min(firsts, key=lambda r: r[1])
    peak_fused, nin, nout = _run(_MEMORY.format(fused=True))
    peak_plain, _, _ = _run(_MEMORY.format(fused=False))
    report = {
        "import_ms": round(total_s * 1e3, 1),
        "import_numpy_ms": round(numpy_s * 1e3, 1),
        "first_fused_call_ms": round(first_s * 1e3, 1),
        "first_call_imported_numba": bool(numba_imported),
        "second_call_ms": round(second_s * 1e3, 2),
        "peak_rss_MB_fused": round(peak_fused / 1e6),
        "peak_rss_MB_numpy": round(peak_plain / 1e6),
        "input_MB": round(nin / 1e6),
        "output_MB": round(nout / 1e6),
        "limit_MB": round(2 * (nin + nout) / 1e6),
    }
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
