"""Write the pictures of docs/plot.md (docs/images/plot-*.png) from the same calls the page shows.

    python tools/make_plot_images.py
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import xyzw as xw
from xyzw import plot as xp

OUT = Path(__file__).resolve().parents[1] / "docs" / "images"


def main() -> None:
    T = xw.Transform.from_rotation_z(np.radians(30)) @ xw.Transform.from_scaling([1.5, 1.0, 1.0])
    plt.figure(figsize=(4, 4))
    xp.basis(T)
    plt.savefig(OUT / "plot-basis.png", dpi=80)
    plt.close("all")

    g = xw.FrameGraph()
    g.add("base", parent="world", T_parent_child=xw.Transform.from_translation([1, 0, 0]))
    g.add("arm", parent="base", T_parent_child=xw.Transform.from_translation([0, 0, 1]) @ xw.Transform.from_rotation_y(np.radians(45)))
    fig = plt.figure(figsize=(4, 4))
    ax = fig.add_subplot(projection="3d")
    xp.frames(g, ax=ax, length=0.5)
    fig.savefig(OUT / "plot-frames.png", dpi=80)
    plt.close("all")

    cam = xw.Camera.look_at([3, 2, 4], [0, 0, 0], [0, 1, 0], forward="-z")
    proj = xw.Projection.perspective(np.radians(40), 4 / 3, 0.5, 4.0, forward="-z", depth_range=(-1, 1))
    plt.figure(figsize=(4, 4))
    xp.camera(cam, proj)
    plt.savefig(OUT / "plot-camera.png", dpi=80)
    plt.close("all")

    a = xw.Rotation.identity()
    b = xw.Rotation.from_euler([150, 60, 30], "ZYX", frame="intrinsic", degrees=True)
    plt.figure(figsize=(4, 4))
    xp.trajectory(a.slerp(b, np.linspace(0, 1, 50)))
    plt.savefig(OUT / "plot-trajectory.png", dpi=80)
    plt.close("all")


if __name__ == "__main__":
    main()
