"""Run scipy's own rotation tests (test_rotation.py, test_rotation_groups.py, test_rotation_spline.py, from
the installed scipy) against xyzw through the names-only adapter beside this file, and print the count.

    python tools/scipy_suite/run.py [pytest options]

The test files are copied to a temporary folder with one change: `from scipy.spatial.transform import ...`
imports the adapter instead, and scipy's array-API test markers become no-ops (NumPy only).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import scipy

FILES = ("test_rotation.py", "test_rotation_groups.py", "test_rotation_spline.py")
SHIM = "\nmake_xp_pytest_marks = lambda *a, **k: []  # noqa: E731\nmake_xp_test_case = lambda *a, **k: (lambda f: f)  # noqa: E731\n"
CONFTEST = '''import numpy as np
import pytest


def pytest_configure(config):
    for m in ("skip_xp_backends", "xfail_xp_backends", "array_api_backends", "thread_unsafe", "fail_slow", "slow",
              "parallel_threads", "iterations"):
        config.addinivalue_line("markers", f"{m}: scipy's marker")


@pytest.fixture
def xp():
    return np
'''


def patched(text: str) -> str:
    lines = [line.replace("from scipy.spatial.transform import", "from adapter import") for line in text.split("\n")]
    last = max(i for i, line in enumerate(lines) if line.startswith(("import ", "from ")))
    if "(" in lines[last] and ")" not in lines[last]:  # a parenthesised import: after its closing line
        last = next(i for i in range(last, len(lines)) if ")" in lines[i])
    return "\n".join([*lines[: last + 1], SHIM, *lines[last + 1 :]])


def main() -> int:
    source = Path(scipy.__file__).parent / "spatial" / "transform" / "tests"
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        for name in FILES:
            (d / name).write_text(patched((source / name).read_text()))
        shutil.copy(Path(__file__).with_name("adapter.py"), d / "adapter.py")
        (d / "conftest.py").write_text(CONFTEST)
        (d / "pytest.ini").write_text("[pytest]\naddopts = -p no:cacheprovider -p no:randomly\n")
        print(f"scipy {scipy.__version__}: its rotation tests against xyzw")
        return subprocess.call([sys.executable, "-m", "pytest", "-q", *sys.argv[1:], *FILES], cwd=d)


if __name__ == "__main__":
    raise SystemExit(main())
