"""Flat-shaded render of a 100k-triangle mesh at 640x480 (target: under 2 s on one core).

.venv/bin/python bench/render_bench.py
"""

from __future__ import annotations

import time

import numpy as np

import xyzw as xw
from xyzw.apps import render


def main() -> None:
    mesh = render.uv_sphere(1.0, n_lat=158, n_lon=320)
    cam = xw.Camera.look_at([0.5, 0.8, 2.6], [0, 0, 0], [0, 1, 0], forward="-z")
    proj = xw.Projection.perspective(0.9, 640 / 480, 0.1, 100, forward="-z", depth_range=(-1, 1))
    scene = render.Scene(cam, proj, xw.Viewport(640, 480))
    scene.add(mesh)
    scene.render()  # warm-up
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        img = scene.render()
        times.append(time.perf_counter() - t0)
    covered = float(np.mean(np.any(img != 255, axis=-1)))
    print(
        f"{len(mesh.faces)} triangles at 640x480 flat-shaded: best {min(times):.3f} s, median {np.median(times):.3f} s; {covered:.0%} of pixels covered"
    )


if __name__ == "__main__":
    main()
