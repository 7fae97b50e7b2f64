"""One rotation applied to 30,000 vectors in a fresh interpreter: how the fused loops' libraries are tested."""

from __future__ import annotations

import json
import os
import subprocess
import sys

SCRIPT = """
import json, sys
import numpy as np
import xyzw as xw
from xyzw.backend import fused as _fused
r = xw.Rotation.from_quat_wxyz([0.9, 0.1, 0.2, 0.3])
v = np.random.default_rng(0).standard_normal((30_000, 3))
v[7] = np.nan if len(sys.argv) > 1 else v[7]
try:
    got = r.apply(v)
    error = None
except xw.NonFiniteError as exc:
    got, error = None, str(exc)
xw.set_fused(False)
want = r.apply(np.nan_to_num(v))
print(json.dumps({
    "backend": _fused.backend(),
    "numba": "numba" in sys.modules,
    "native": [loop.native for loop, _, _ in _fused._programs.values()],
    "equal": bool(got is not None and np.allclose(got, want, rtol=1e-13, atol=1e-13)),  # BLAS rounds otherwise
    "error": error,
}))
"""


def env(cache, backend, **extra):
    """The environment of a run with its own cache folder and the fused backend ``backend``."""
    return {**os.environ, "XYZW_CACHE_DIR": str(cache), "XYZW_FUSED_MIN": "20000", "XYZW_FUSED_BACKEND": backend, **extra}


def run(cache, backend, *args, **extra):
    """The script's report (``args``: "nan" puts a NaN at index 7)."""
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, *args], capture_output=True, text=True, timeout=300, env=env(cache, backend, **extra)
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)
