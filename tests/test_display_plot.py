import numpy as np
import pytest

import xyzw as xw


def test_repr_latex_uses_pmatrix():
    t = xw.Transform.from_translation([1, 2, 3])
    s = t._repr_latex_()
    assert s.startswith("$$") and "\\begin{pmatrix}" in s and "translation" in s
    assert "1 & 0 & 0 & 1" in s
    assert "pmatrix" in xw.Rotation.about_z(0.3)._repr_latex_()
    assert "q = [" in xw.Quaternion(1, 0, 0, 0)._repr_latex_()
    assert "intrinsic YXZ" in xw.Euler.heading_pitch_bank(0.1, 0.2, 0.3)._repr_latex_()
    assert "\\begin{pmatrix}1\\\\2\\\\3\\end{pmatrix}" in xw.Vector(1, 2, 3)._repr_latex_().replace(" ", "")
    # the symbolic path prints exact values where the numbers are exact
    assert "\\frac{\\sqrt{3}}{2}" in xw.Transform.from_rotation_z(np.pi / 6)._repr_latex_()


def test_repr_html_for_batches():
    r = xw.Rotation.random(12, rng=0)
    html = r._repr_html_()
    assert "<table>" in html and "batch (12,)" in html and "7 more" in html
    assert r[0]._repr_html_() is None
    assert xw.Transform.identity(3)._repr_html_().count("<tr>") == 3


@pytest.fixture
def plt():
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_plots_return_axes_and_draw(plt, tmp_path):
    from xyzw.apps import plot

    T = xw.Transform.from_translation([1, 0, 0]) @ xw.Transform.from_rotation_z(0.5)
    ax = plot.frame(T, label="T")
    assert len(ax.collections) == 3
    g = xw.FrameGraph()
    g.add("a", parent="world", T_parent_child=T)
    g.add("b", parent="a", T_parent_child=T)
    plt.figure()  # each picture in its own figure: the functions draw into the current one
    ax2 = plot.frames(g)
    assert len(ax2.collections) == 9
    plt.figure()
    ax3 = plot.basis(xw.Transform.from_scaling([2, 1, 1]))
    assert len(ax3.collections) == 6
    cam = xw.Camera.look_at([3, 3, 3], [0, 0, 0], [0, 0, 1], forward="-z")
    proj = xw.Projection.perspective(0.8, 1.5, 0.5, 5, forward="-z", depth_range=(-1, 1))
    plt.figure()
    ax4 = plot.camera(cam, proj)
    assert len(ax4.lines) == 6
    plt.figure()
    ax5 = plot.trajectory(xw.Rotation.identity().slerp(xw.Rotation.about_x(2.0), np.linspace(0, 1, 20)))
    assert len(ax5.lines) >= 1
    ax5.figure.savefig(tmp_path / "t.png")
    assert (tmp_path / "t.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="single"):
        plot.frame(xw.Transform.identity(2))
