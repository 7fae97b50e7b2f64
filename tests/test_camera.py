import numpy as np
import pytest

import xyzw as xw

glm = pytest.importorskip("glm")

P = xw.Projection


def test_from_vrp_follows_the_course():
    vrp, vpn, vuv = np.array([1.0, 2.0, 3.0]), np.array([0.0, 0.0, 2.0]), np.array([0.0, 5.0, 0.0])
    cam = xw.Camera.from_vrp(vrp, vpn, vuv)
    n = vpn / np.linalg.norm(vpn)
    u = np.cross(n, vuv) / np.linalg.norm(np.cross(n, vuv))
    v = np.cross(u, n)
    expected = np.eye(4)
    expected[:3, :3] = [u, v, n]
    expected[:3, 3] = [-u @ vrp, -v @ vrp, -n @ vrp]
    np.testing.assert_allclose(cam.view.matrix, expected, atol=1e-15)
    np.testing.assert_allclose(cam.pose.matrix[:3, :3], expected[:3, :3].T, atol=1e-15)
    np.testing.assert_allclose(cam.pose.matrix[:3, 3], vrp, atol=1e-15)
    assert cam.view.kind is xw.TransformKind.ORTHOGONAL
    assert bool(cam.view.classify().reflection)


def test_view_maps_vrp_to_origin_and_uvn_to_ijk():
    rng = np.random.default_rng(0)
    for _ in range(20):
        vrp, vpn, vuv = rng.normal(size=(3, 3))
        cam = xw.Camera.from_vrp(vrp, vpn, vuv)
        np.testing.assert_allclose((cam.view @ xw.Point(vrp)).array, 0, atol=1e-14)
        R = cam.view
        for axis, e in zip((cam.right, cam.up, cam.forward), np.eye(3), strict=True):
            np.testing.assert_allclose(R.apply_vectors(axis.array), e, atol=1e-14)
        np.testing.assert_allclose(cam.position.array, vrp, atol=1e-14)


def test_look_at_minus_z_agrees_with_glm_lookAtRH():
    rng = np.random.default_rng(1)
    for _ in range(20):
        eye, target = rng.normal(size=(2, 3)) * 5
        up = np.array([0.0, 1.0, 0.0])
        ours = xw.Camera.look_at(eye, target, up, forward="-z").view.matrix
        ref = np.array(glm.lookAtRH(glm.dvec3(*eye), glm.dvec3(*target), glm.dvec3(*up)))
        np.testing.assert_allclose(ours, ref, atol=1e-12)


def test_look_at_plus_z_is_from_vrp_and_mirrors_glm_lookAtLH():
    eye, target, up = np.array([1.0, 2.0, 3.0]), np.array([-1.0, 0.5, 0.0]), np.array([0.0, 1.0, 0.0])
    a = xw.Camera.look_at(eye, target, up, forward="+z").view.matrix
    b = xw.Camera.from_vrp(eye, target - eye, up).view.matrix
    np.testing.assert_allclose(a, b, atol=1e-15)
    lh = np.array(glm.lookAtLH(glm.dvec3(*eye), glm.dvec3(*target), glm.dvec3(*up)))
    mirror = np.diag([-1.0, 1, 1, 1])
    np.testing.assert_allclose(a, mirror @ lh, atol=1e-12)


@pytest.mark.parametrize(
    ("forward", "depth", "ref"),
    [
        ("-z", (-1, 1), "perspectiveRH_NO"),
        ("-z", (0, 1), "perspectiveRH_ZO"),
        ("+z", (-1, 1), "perspectiveLH_NO"),
        ("+z", (0, 1), "perspectiveLH_ZO"),
    ],
)
def test_perspective_agrees_with_glm(forward, depth, ref):
    ours = P.perspective(0.9, 16 / 9, 0.1, 250.0, forward=forward, depth_range=depth).matrix
    theirs = np.array(getattr(glm, ref)(0.9, 16 / 9, 0.1, 250.0))
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize(
    ("forward", "depth", "ref"), [("-z", (-1, 1), "RH_NO"), ("+z", (0, 1), "LH_ZO"), ("-z", (0, 1), "RH_ZO"), ("+z", (-1, 1), "LH_NO")]
)
def test_orthographic_and_frustum_agree_with_glm(forward, depth, ref):
    args = (-2.0, 3.0, -1.0, 4.0, 0.5, 50.0)
    np.testing.assert_allclose(
        P.orthographic(*args, forward=forward, depth_range=depth).matrix, np.array(getattr(glm, "ortho" + ref)(*args)), atol=1e-6
    )
    np.testing.assert_allclose(
        P.frustum(*args, forward=forward, depth_range=depth).matrix, np.array(getattr(glm, "frustum" + ref)(*args)), atol=1e-6
    )


@pytest.mark.parametrize("depth", [(-1, 1), (0, 1), (1, 0)])
@pytest.mark.parametrize("forward", ["-z", "+z"])
@pytest.mark.parametrize("far", [100.0, np.inf])
def test_near_and_far_land_at_the_ends_of_the_depth_range(depth, forward, far):
    proj = P.perspective(1.0, 1.0, 0.5, far, forward=forward, depth_range=depth)
    s = -1 if forward == "-z" else 1
    for d, expected in ((0.5, depth[0]), (far, depth[1])):
        if np.isinf(d):
            h = proj.matrix @ np.array([0, 0, s * 1e300, 1.0])
            assert h[2] / h[3] == pytest.approx(expected, abs=1e-12)
        else:
            h = proj.matrix @ np.array([0, 0, s * d, 1.0])
            assert h[2] / h[3] == pytest.approx(expected, abs=1e-12)
    assert np.all(np.isfinite(proj.matrix))


@pytest.mark.parametrize("forward", ["-z", "+z"])
@pytest.mark.parametrize("depth", [(-1, 1), (0, 1), (1, 0)])
def test_project_unproject_round_trip(forward, depth):
    rng = np.random.default_rng(3)
    cam = xw.Camera.look_at([3.0, 2.0, 5.0], [0, 0, 0], [0, 1, 0], forward=forward)
    proj = P.perspective(0.8, 4 / 3, 0.1, 100.0, forward=forward, depth_range=depth)
    vp = xw.Viewport(640, 480)
    px = rng.uniform([0, 0], [640, 480], (500, 2))
    lo, hi = sorted(depth)
    dz = rng.uniform(lo, hi, 500) * 0.999 + 0.0005 * (hi - lo)
    world = xw.unproject(px, dz, cam, proj, vp)
    px2, dz2, visible = xw.project(world, cam, proj, vp)
    np.testing.assert_allclose(px2, px, atol=1e-7)
    np.testing.assert_allclose(dz2, dz, atol=1e-9)
    assert np.all(visible)


def test_behind_the_camera_is_not_mirrored():
    cam = xw.Camera.look_at([0, 0, 5.0], [0, 0, 0], [0, 1, 0], forward="-z")
    proj = P.perspective(1.0, 1.0, 0.1, 100, forward="-z", depth_range=(-1, 1))
    px, _depth, vis = xw.project([[0, 0, 10.0], [0, 0, 0]], cam, proj, xw.Viewport(100, 100))
    assert not vis[0] and np.all(np.isnan(px[0]))
    assert vis[1]
    np.testing.assert_allclose(px[1], [50, 50])


def test_viewport_is_top_left_y_down():
    vp = xw.Viewport(200, 100)
    np.testing.assert_allclose(vp.to_pixels([[-1, 1], [1, -1], [0, 0]]), [[0, 0], [200, 100], [100, 50]])


def test_reversed_and_infinite_depth_keep_precision():
    # RELIABILITY row 46: float32 depth with near 0.01, far 1e4 cannot tell z = -1000 from -1001
    std = P.perspective(1.0, 1.0, 0.01, 1e4, forward="-z", depth_range=(-1, 1)).matrix.astype(np.float32)
    rev = P.perspective(1.0, 1.0, 0.01, np.inf, forward="-z", depth_range=(1, 0)).matrix.astype(np.float32)

    def ndc(m, z):
        h = m @ np.array([0, 0, z, 1], dtype=np.float32)
        return np.float32(h[2] / h[3])

    assert ndc(std, -1000) == ndc(std, -1001)
    assert ndc(rev, -1000) != ndc(rev, -1001)
    assert ndc(rev, -1e7) > 0


def test_ray_through_the_centre_is_the_forward_axis():
    for forward in ("-z", "+z"):
        cam = xw.Camera.look_at([1.0, 2.0, 3.0], [4.0, 2.0, -1.0], [0, 1, 0], forward=forward)
        proj = P.perspective(1.0, 1.0, 0.1, 100, forward=forward, depth_range=(0, 1))
        origins, dirs = cam.ray([[50, 50]], proj, xw.Viewport(100, 100))
        np.testing.assert_allclose(dirs[0], cam.forward.array, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(origins[0] - cam.position.array), 0.1, rtol=1e-9)


def test_frustum_contains_and_culls_spheres():
    cam = xw.Camera.look_at([0, 0, 0.0], [0, 0, -1], [0, 1, 0], forward="-z")
    proj = P.perspective(np.pi / 2, 1.0, 1.0, 10.0, forward="-z", depth_range=(-1, 1))
    fr = proj.frustum_planes(cam)
    np.testing.assert_array_equal(
        fr.contains([[0, 0, -5], [0, 0, 5], [0, 0, -11], [4.9, 0, -5], [5.1, 0, -5]]), [True, False, False, True, False]
    )
    np.testing.assert_array_equal(fr.cull_spheres([[0, 0, 5], [0, 0, -0.5], [0, 0, 12]], [1.0, 1.0, 1.5]), [False, True, False])


def test_degenerate_cameras_and_projections_raise():
    with pytest.raises(xw.DegenerateInputError, match="coincide"):
        xw.Camera.look_at([1, 2, 3], [1, 2, 3], [0, 1, 0], forward="-z")
    with pytest.raises(xw.DegenerateInputError, match=r"parallel.*angle"):
        xw.Camera.look_at([0, 30, 0], [0, 0, 0], [0, 1, 0], forward="-z")
    with pytest.raises(xw.DegenerateInputError, match="parallel"):
        xw.Camera.from_vrp([0, 0, 0], [0, 0, 1], [0, 0, 2])
    with pytest.raises(ValueError, match="forward"):
        xw.Camera.look_at([1, 0, 0], [0, 0, 0], [0, 1, 0], forward="z")
    for kwargs, msg in (
        ({"near": 0.0}, "`near` must be > 0"),
        ({"near": -1.0}, "`near` must be > 0"),
        ({"near": 1.0, "far": 1.0}, "must differ"),
        ({"fov_y": 0.0}, "fov_y"),
        ({"fov_y": np.pi}, "fov_y"),
        ({"aspect": 0.0}, "aspect"),
        ({"aspect": np.nan}, "aspect"),
        ({"depth_range": (0, 2)}, "depth_range"),
    ):
        args = {"fov_y": 1.0, "aspect": 1.0, "near": 0.1, "far": 10.0, "depth_range": (-1, 1)} | kwargs
        with pytest.raises(ValueError, match=msg):
            P.perspective(args["fov_y"], args["aspect"], args["near"], args["far"], forward="-z", depth_range=args["depth_range"])
    # reversed Z (far < near) and far = inf are allowed; near = 0 is fine for orthographic
    assert np.all(np.isfinite(P.perspective(1.0, 1.0, 10.0, 0.1, forward="-z", depth_range=(0, 1)).matrix))
    assert np.all(np.isfinite(P.orthographic(-1, 1, -1, 1, 0.0, 10.0, forward="-z", depth_range=(-1, 1)).matrix))
    with pytest.raises(xw.XyzwError, match="forward"):
        xw.project(
            [[0, 0, 0]],
            xw.Camera.from_vrp([0, 0, -5], [0, 0, 1], [0, 1, 0]),
            P.perspective(1.0, 1, 0.1, 10, forward="-z", depth_range=(-1, 1)),
            xw.Viewport(10, 10),
        )


def test_a_forward_that_is_not_one_string_is_refused_by_name():
    with pytest.raises(ValueError, match="`forward` must be '-z'"):
        xw.Camera.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward=np.array(["-z", "+z"]))
    view = xw.Camera.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward=np.str_("-z")).view
    assert view == xw.Camera.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward="-z").view
