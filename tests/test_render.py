import numpy as np
import pytest

import xyzw as xw
from xyzw.apps import render
from xyzw.apps.render import pipeline as pl

W, H = 80, 60


def ortho_scene(forward="-z", depth=(-1, 1)):
    cam = xw.Camera.look_at([0, 0, 5.0], [0, 0, 0], [0, 1, 0], forward=forward)
    if forward == "+z":
        cam = xw.Camera.from_vrp([0, 0, 5.0], [0, 0, -1.0], [0, 1, 0])
    proj = xw.Projection.orthographic(-4, 4, -3, 3, 0.1, 20, forward=forward, depth_range=depth)
    return render.Scene(cam, proj, xw.Viewport(W, H), background=(1, 1, 1))


def painted(img):
    return np.any(img != 255, axis=-1)


def tri_mesh(pts, color):
    return render.Mesh(np.array(pts, float), np.array([[0, 1, 2]]), color)


def test_cube_silhouette_covers_the_expected_region():
    s = ortho_scene()
    s.add(render.cube(2.0))
    m = painted(s.render())
    # the cube spans x, y in [-1, 1] of an 8 x 6 view: columns 30..50, rows 20..40
    assert m[22:38, 32:48].all()
    assert not m[:18].any() and not m[42:].any() and not m[:, :28].any() and not m[:, 52:].any()
    assert abs(m.sum() - 20 * 20) <= 2 * 20 * 2


def test_triangle_behind_the_camera_draws_nothing():
    cam = xw.Camera.look_at([0, 0, 0.0], [0, 0, -1], [0, 1, 0], forward="-z")
    proj = xw.Projection.perspective(1.2, W / H, 0.1, 50, forward="-z", depth_range=(-1, 1))
    s = render.Scene(cam, proj, xw.Viewport(W, H))
    s.add(tri_mesh([[-1, -1, 3], [1, -1, 3], [0, 1, 3]][::-1], (1, 0, 0)))
    assert not painted(s.render()).any()
    assert "<polygon" not in s.svg()


def test_triangle_crossing_the_near_plane_draws_only_its_front_part():
    cam = xw.Camera.look_at([0, 0, 0.0], [0, 0, -1], [0, 1, 0], forward="-z")
    proj = xw.Projection.perspective(1.2, W / H, 0.5, 50, forward="-z", depth_range=(-1, 1))
    # a floor triangle from behind the camera to far ahead, below eye level
    tri = np.array([[-2, -1, 5.0], [2, -1, 5.0], [0, -1, -20.0]])
    clip = pl.camera_to_clip(pl.world_to_camera(tri, cam), proj)[None]
    cut, src = pl.clip_triangles_near(clip, proj.depth_range)
    assert len(cut) == 1 and np.all(src == 0)
    ndc = pl.perspective_divide(cut)
    assert np.all(ndc[..., 2] >= -1 - 1e-12)
    s = render.Scene(cam, proj, xw.Viewport(W, H))
    s.add(tri_mesh(tri[::-1] if np.cross(tri[1] - tri[0], tri[2] - tri[0])[1] < 0 else tri, (0, 0.5, 0)))
    m = painted(s.render())
    assert m.any()
    assert not m[: H // 2].any()  # only the part below the horizon, never mirrored above it


@pytest.mark.parametrize("depth", [(-1, 1), (0, 1), (1, 0)])
def test_z_buffer_keeps_the_nearer_surface_whatever_the_order(depth):
    near = tri_mesh([[-2, -2, 1], [2, -2, 1], [0, 2, 1]], (1, 0, 0))
    far = tri_mesh([[-3, -3, -1], [3, -3, -1], [0, 3, -1]], (0, 0, 1))
    for order in ((near, far), (far, near)):
        s = ortho_scene(depth=depth)
        for m in order:
            s.add(m)
        img = s.render().astype(int)
        centre = img[H // 2, W // 2]
        assert centre[0] > centre[2], (depth, centre)


def _image(cam, fwd, mesh):
    proj = xw.Projection.perspective(0.9, W / H, 0.1, 50, forward=fwd, depth_range=(-1, 1))
    s = render.Scene(cam, proj, xw.Viewport(W, H))
    s.add(mesh)
    return painted(s.render())


def test_left_and_right_handed_cameras_give_mirror_images():
    """GLM's lookAtLH (a left-handed camera in this right-handed world) sees the mirror image of lookAtRH."""
    glm = pytest.importorskip("glm")
    eye, target, up = np.array([2.0, 1.5, 4.0]), np.zeros(3), np.array([0, 1.0, 0])
    mesh = render.aeroplane()
    rh = _image(xw.Camera.look_at(eye, target, up, forward="-z"), "-z", mesh)
    view_lh = xw.Transform.from_matrix(np.array(glm.lookAtLH(glm.dvec3(*eye), glm.dvec3(*target), glm.dvec3(*up))))
    lh = _image(xw.Camera(view_lh, forward="+z"), "+z", mesh)
    assert rh.sum() > 50
    assert np.mean(rh != lh[:, ::-1]) < 0.005
    assert np.mean(rh != lh) > 0.02


def test_the_course_camera_sees_what_the_opengl_camera_sees():
    """from_vrp is left-handed in view space (u, v, n with n forward) but not a mirror of the world."""
    eye, target, up = np.array([2.0, 1.5, 4.0]), np.zeros(3), np.array([0, 1.0, 0])
    mesh = render.aeroplane()
    a = _image(xw.Camera.look_at(eye, target, up, forward="-z"), "-z", mesh)
    b = _image(xw.Camera.from_vrp(eye, target - eye, up), "+z", mesh)
    assert np.mean(a != b) < 0.005


def test_gizmo_shows_the_basis_vectors_in_colour():
    s = ortho_scene()
    s.graph.add("obj", parent="world", T_parent_child=xw.Transform.from_rotation_z(np.pi / 2))
    s.add_gizmo("obj", length=2.0, width=1)
    img = s.render().astype(int)
    # the object's x axis now points up the screen (rotated 90 degrees): red pixels above the centre
    red = (img[..., 0] > 180) & (img[..., 1] < 80) & (img[..., 2] < 80)
    ys, xs = np.nonzero(red)
    assert len(ys) > 5 and np.all(ys <= H // 2 + 1) and np.all(np.abs(xs - W // 2) <= 1)


def test_wireframe_and_svg_outputs(tmp_path):
    s = ortho_scene()
    s.add(render.cube(2.0))
    wire = painted(s.render("wireframe"))
    flat = painted(s.render())
    assert 0 < wire.sum() < flat.sum()
    svg = s.svg()
    assert svg.startswith("<svg") and svg.count("<polygon") == 2 * 1  # only the face toward the camera
    p = s.save(tmp_path / "cube.svg")
    assert p.read_text().startswith("<svg")
    pytest.importorskip("PIL")
    png = s.save(tmp_path / "cube.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        s.save(tmp_path / "cube.jpg")


def test_built_in_models_are_closed_and_outward():
    for mesh in (render.cube(), render.uv_sphere(n_lat=8, n_lon=12), render.torus(n_major=12, n_minor=8)):
        tri = mesh.triangles()
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        # divergence theorem: the signed volume of a closed outward mesh is positive
        vol = np.sum(np.einsum("ij,ij->i", tri[:, 0], n)) / 6
        assert vol > 0
    plane = render.aeroplane()
    assert plane.vertices[plane.vertices[:, 2].argmax()].tolist() == [0, 0, 2.0]  # nose along +z


def test_mesh_validation():
    with pytest.raises(xw.ShapeError, match="faces"):
        render.Mesh(np.zeros((3, 3)), np.array([[0, 1, 5]]))
    with pytest.raises(xw.ShapeError):
        render.Mesh(np.zeros((3, 3)), np.array([[0.0, 1, 2]]))
