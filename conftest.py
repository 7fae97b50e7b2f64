"""Doctests of the docs that need an optional backend skip, saying which, where it is not installed (the
README's test command installs only the `test` extra; .ci/run adds torch, jax and dask)."""

import importlib.util
from pathlib import Path

import pytest

NEEDS = {"docs/backends.md": ("torch", "jax", "dask")}


def pytest_collection_modifyitems(config, items):
    root = Path(__file__).parent
    for item in items:
        try:
            rel = Path(str(item.path)).resolve().relative_to(root).as_posix()
        except ValueError:
            continue
        missing = [m for m in NEEDS.get(rel, ()) if importlib.util.find_spec(m) is None]
        if missing:
            item.add_marker(pytest.mark.skip(reason=f"{rel} needs {', '.join(missing)}: pip install -e '.[dev]' (or torch, jax, dask)"))
