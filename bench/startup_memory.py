"""The targets of the ahead-of-time issue that are not ratios: import time, the first call of each operation in
a new process, files written by computing, and peak memory.

    .venv/bin/python bench/startup_memory.py [--runs 8]

- ``import xyzw``: wall time of the import in a fresh interpreter, best of ``runs``, and NumPy's share, as an
  installed package imports: from bytecode (``PYTHONDONTWRITEBYTECODE`` is dropped and one import runs first
  to write it; a wheel's install writes it too).
- First calls: in a fresh interpreter with an empty ``HOME`` (and no cache folder), each of eight batch
  operations on 10⁶ elements timed on its first and its second call; the extra time of the first call, and
  the script of all eight cold against the same script run again in the same process (warm). Each is the
  best of three fresh interpreters (``--processes``): one cold run is one sample of the machine's noise.
- Files: what the cold script wrote under its ``HOME`` (nothing, as nothing is compiled or cached).
- Peak memory: resident set of a fresh interpreter that applies a transform to 10⁷ points (input 240 MB,
  output 240 MB), with and without the compiled loops.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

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
rng = np.random.default_rng(0)
n = 1_000_000
q1, q2 = rng.standard_normal((n, 4)), rng.standard_normal((n, 4))
v = rng.standard_normal((n, 3))
R1, R2 = xw.Rotation.from_quat_wxyz(q1), xw.Rotation.from_quat_wxyz(q2)
M = R1.as_matrix()
T = xw.Transform.from_translation(v) @ R1.as_transform()
ops = [
    lambda: R1 @ R2, lambda: R1.apply(v), lambda: R1.as_matrix(), lambda: xw.Rotation.from_matrix(M),
    lambda: R1.as_euler("ZYX", frame="intrinsic"), lambda: R1.slerp(R2, 0.3), lambda: T.inverse(), lambda: T.apply_points(v),
]
def script():
    t = time.perf_counter()
    for op in ops:
        op()
    return time.perf_counter() - t
firsts, seconds = [], []
t0 = time.perf_counter()
for op in ops:
    a = time.perf_counter(); op(); b = time.perf_counter(); op(); c = time.perf_counter()
    firsts.append(b - a); seconds.append(c - b)
print(*firsts, *seconds)
"""

_SCRIPT = _FIRST.split("firsts, seconds")[0] + "print(script(), min(script() for _ in range(3)))\n"

_MEMORY = """
import resource, numpy as np, xyzw as xw
xw.set_fused({fused})
p = np.random.default_rng(0).standard_normal((10_000_000, 3))
T = xw.Transform.from_translation([1.0, 2.0, 3.0]) @ xw.Transform.from_rotation(xw.Rotation.random(rng=1))
out = T.apply_points(p)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024, p.nbytes, out.nbytes)
"""


def _run(code: str, env: dict[str, str] | None = None) -> list[float]:
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env or {**os.environ})
    return [float(x) for x in res.stdout.split()]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--processes", type=int, default=3)
    args = ap.parse_args()
    with_bytecode = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    _run(_IMPORT, with_bytecode)  # writes the bytecode of any module that has none yet
    imports = [_run(_IMPORT, with_bytecode) for _ in range(args.runs)]
    numpy_s, total_s = min(imports, key=lambda r: r[1])
    with tempfile.TemporaryDirectory() as home:
        env = {**os.environ, "HOME": home, "XDG_CACHE_HOME": os.path.join(home, ".cache")}
        samples = [_run(_FIRST, env) for _ in range(args.processes)]
        timings = [min(column) for column in zip(*samples, strict=True)]
        scripts = [_run(_SCRIPT, env) for _ in range(args.processes)]
        cold, warm = min(c for c, _ in scripts), min(w for _, w in scripts)
        written = sorted(str(p.relative_to(home)) for p in Path(home).rglob("*"))
    k = len(timings) // 2
    extra = [round((f - s) * 1e3, 2) for f, s in zip(timings[:k], timings[k:], strict=True)]
    peak_ext, nin, nout = _run(_MEMORY.format(fused=True))
    peak_plain, _, _ = _run(_MEMORY.format(fused=False))
    report = {
        "import_ms": round(total_s * 1e3, 1),
        "import_numpy_ms": round(numpy_s * 1e3, 1),
        "first_call_extra_ms_per_op": extra,
        "first_call_extra_ms_max": max(extra),
        "script_of_8_cold_ms": round(cold * 1e3, 1),
        "script_of_8_warm_ms": round(warm * 1e3, 1),
        "cold_over_warm": round(cold / warm, 2),
        "files_written_under_home": written,
        "peak_rss_MB_extension": round(peak_ext / 1e6),
        "peak_rss_MB_numpy": round(peak_plain / 1e6),
        "input_MB": round(nin / 1e6),
        "output_MB": round(nout / 1e6),
    }
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
