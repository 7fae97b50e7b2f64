"""The explorer's camera and hierarchy views: fields in, readouts and drawings out (see ``model``)."""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from functools import partial
from typing import Any

import numpy as np

from xyzw.apps.demo import build_scene
from xyzw.apps.explore import drawing
from xyzw.apps.explore.model import FieldError, Result, choice, matrix, mirrored, number, numbers, read, row
from xyzw.apps.render import pipeline as pl
from xyzw.apps.render.scene import Scene
from xyzw.errors import XyzwError
from xyzw.interop.frames import FrameGraph
from xyzw.types.camera import Camera, Projection, Viewport
from xyzw.types.transform import Transform

# Engine conventions of camera space and depth, (forward, (d_near, d_far)): a point at distance d in front of
# the camera has view-space z = −d for forward "-z" and z = +d for "+z"; its NDC depth is d_near at d = near
# and d_far at d = far (tests/test_conventions.py pins both for each entry).
CONVENTIONS: dict[str, tuple[str, tuple[float, float]]] = {
    "OpenGL": ("-z", (-1.0, 1.0)),
    "DirectX": ("+z", (0.0, 1.0)),  # left-handed view space, D3D's depth 0..1
    "Vulkan / WebGPU": ("-z", (0.0, 1.0)),
    "Unity": ("-z", (-1.0, 1.0)),  # Camera.worldToCameraMatrix / projectionMatrix follow OpenGL's convention
    "Unreal": ("+z", (1.0, 0.0)),  # left-handed view space, reversed-Z depth
    "Blender": ("-z", (-1.0, 1.0)),  # cameras look down their local -z
    "glTF": ("-z", (-1.0, 1.0)),  # cameras look down -z; the projection of the specification
    "Reversed-Z": ("-z", (1.0, 0.0)),
}
CAMERA_MODES = ("look-at", "vrp")
CAMERA_DEFAULTS = {
    "eye": "6 4.2 6.5",
    "target": "0 1 0",
    "up": "0 1 0",
    "vrp": "6 4.2 6.5",
    "vpn": "-6 -3.2 -6.5",
    "vuv": "0 1 0",
    "fov": "45",
    "near": "0.1",
    "far": "100",
    "point": "0 0 2",
}
CAMERA_SIZE = (440, 330)
SPACES = ("object", "world", "camera", "clip", "ndc", "screen")


def _vec(form: Mapping[str, str], errors: dict[str, str], key: str) -> Any:
    return read(form, errors, key, lambda s: numbers(s, 3, f"{key} (x y z)"), numbers(CAMERA_DEFAULTS[key], 3, key))


def _positive(s: str, what: str) -> float:
    x = number(s, what)
    if x <= 0:
        raise FieldError(f"{what}: expected a positive number, got {s.strip()}")
    return x


def camera(form: Mapping[str, str], trigger: str | None = None) -> Result:
    """The camera view: the generalised camera (VRP, VPN, VUV) or look-at (eye, target, up), a perspective
    projection in an engine's convention, the built-in scene as it sees it, and one point of the aeroplane
    (``point``, in the aeroplane's frame) in every space."""
    r = Result()
    e = r.errors
    mode = read(form, e, "camera-mode", lambda s: choice(s, CAMERA_MODES, "camera"), "look-at")
    convention = read(form, e, "convention", lambda s: choice(s, tuple(CONVENTIONS), "convention"), "OpenGL")
    forward, depth = CONVENTIONS[convention]
    fov = read(form, e, "fov", lambda s: _positive(s, "fov (degrees)"), 45.0)
    if not fov < 180:
        e["fov"], fov = f"fov (degrees): expected less than 180, got {fov:g}", 45.0
    near = read(form, e, "near", lambda s: _positive(s, "near"), 0.1)
    far = read(form, e, "far", lambda s: _positive(s, "far"), 100.0)
    if far <= near:
        e["far"], near, far = f"far: expected more than near ({near:g}), got {far:g}", 0.1, 100.0
    point = read(form, e, "point", lambda s: numbers(s, 3, "point (x y z)"), [0.0, 0.0, 2.0])

    def build() -> Camera:
        if mode == "vrp":
            return Camera.from_vrp(_vec(form, e, "vrp"), _vec(form, e, "vpn"), _vec(form, e, "vuv"))
        return Camera.look_at(_vec(form, e, "eye"), _vec(form, e, "target"), _vec(form, e, "up"), forward=forward)

    fields = ("vrp", "vpn", "vuv") if mode == "vrp" else ("eye", "target", "up")
    try:
        cam = build()
    except (XyzwError, ValueError) as exc:  # degenerate: up along the view direction, eye on the target
        for k in fields:
            e.setdefault(k, str(exc))
        cam = _default_camera(mode, forward)
    if mode == "vrp":
        forward = "+z"  # the seed's generalised camera looks along +n: left-handed viewing coordinates
        r.text["camera-note"] = "VRP / VPN / VUV: left-handed viewing coordinates looking along +n (view space forward is +z)."
    else:
        r.text["camera-note"] = f"{convention}: view space looks along {forward}, NDC depth from {depth[0]:g} (near) to {depth[1]:g} (far)."
    w, h = CAMERA_SIZE
    proj = Projection.perspective(math.radians(fov), w / h, near, far, forward=forward, depth_range=depth)
    vp = Viewport(w, h)

    base, graph = _built_in_scene()
    scene = Scene(cam, proj, vp, graph, background=base.background)
    scene.meshes, scene.lines = base.meshes, base.lines

    view = np.asarray(cam.view.matrix)
    p_object = np.asarray(point, float)
    p_world = np.asarray(graph.transform("world", "plane").apply_points(p_object))
    p_camera = np.asarray(pl.world_to_camera(p_world[None], cam))[0]
    p_clip = np.asarray(pl.camera_to_clip(p_camera[None], proj))[0]
    spaces: dict[str, Any] = {"object": p_object, "world": p_world, "camera": p_camera, "clip": p_clip}
    if p_clip[3] > 0:
        spaces["ndc"] = p_clip[:3] / p_clip[3]
        spaces["screen"] = np.asarray(vp.to_pixels(spaces["ndc"][:2]))
    r.text.update(
        {
            "camera-u": row(view[0, :3]),
            "camera-v": row(view[1, :3]),
            "camera-n": row(view[2, :3]),
            "view-matrix": matrix(view),
            "projection-matrix": matrix(np.asarray(proj.matrix)),
        }
    )
    for name in SPACES:
        r.text[f"space-{name}"] = row(spaces[name]) if name in spaces else "behind the camera (w ≤ 0): no NDC or pixel"
    r.data = {"scene": scene, "point_world": p_world, "camera": cam, "projection": proj}
    return r


@functools.cache
def _built_in_scene() -> tuple[Scene, FrameGraph]:
    """The demo's scene, built once: its meshes, lines and frames never change (only the camera does)."""
    return build_scene(width=CAMERA_SIZE[0], height=CAMERA_SIZE[1])


def _default_camera(mode: str, forward: str) -> Camera:
    d = {k: numbers(v, 3, k) for k, v in CAMERA_DEFAULTS.items() if k not in ("fov", "near", "far")}
    if mode == "vrp":
        return Camera.from_vrp(d["vrp"], d["vpn"], d["vuv"])
    return Camera.look_at(d["eye"], d["target"], d["up"], forward=forward)


# --- hierarchy ------------------------------------------------------------------------------------

JOINTS = (("joint-1", "base", "y", 30.0), ("joint-2", "upper-arm", "z", -35.0), ("joint-3", "fore-arm", "z", 70.0))
ARM_FRAMES = ("world", *(name for name, _ in drawing.ARM_LINKS))


def arm(angles_deg: Any) -> FrameGraph:
    """world → base (turns about y) → upper-arm (about z) → fore-arm (about z) → hand: a small robot arm."""
    g = FrameGraph()
    a = [math.radians(x) for x in angles_deg]
    g.add("base", parent="world", T_parent_child=Transform.from_rotation_y(a[0]))
    g.add("upper-arm", parent="base", T_parent_child=Transform.from_translation([0, 0.5, 0]) @ Transform.from_rotation_z(a[1]))
    g.add("fore-arm", parent="upper-arm", T_parent_child=Transform.from_translation([0, 1.6, 0]) @ Transform.from_rotation_z(a[2]))
    g.add("hand", parent="fore-arm", T_parent_child=Transform.from_translation([0, 1.3, 0]))
    return g


def hierarchy(form: Mapping[str, str], trigger: str | None = None) -> Result:
    """The hierarchy view: joint sliders (degrees) and the pose of frame ``to-frame`` in ``from-frame``."""
    r = Result()
    form, _ = mirrored(form, trigger)
    angles = [read(form, r.errors, key, partial(number, what=f"{key} (degrees)"), default) for key, _, _, default in JOINTS]
    frm = read(form, r.errors, "from-frame", lambda s: choice(s, ARM_FRAMES, "from"), "world")
    to = read(form, r.errors, "to-frame", lambda s: choice(s or "hand", ARM_FRAMES, "to"), "hand")
    g = arm(angles)
    T = g.transform(frm, to)
    r.text = {
        "hierarchy-matrix": matrix(np.asarray(T.matrix)),
        "hierarchy-path": " → ".join(g.path(frm, to)),
        "hierarchy-origin": row(T.apply_points([0.0, 0, 0])),
        "hierarchy-label": f"T_{frm}_{to}: the pose of {to} in {frm} (maps {to} coordinates to {frm} coordinates)",
    }
    for (key, _, _, _), a in zip(JOINTS, angles, strict=True):
        r.values[key] = r.values[f"{key}-range"] = f"{a:g}"
    for typed in (trigger or "", *r.errors):  # what the user is typing stays as typed
        r.values.pop(typed, None)
    r.data = {"graph": g, "from": frm, "to": to}
    return r
