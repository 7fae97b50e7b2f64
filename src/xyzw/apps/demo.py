"""The course's worked examples with real numbers, as ``xyzw demo`` prints them."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.types.euler import Euler
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform
from xyzw.types.vector import Point, Vector


def _m(a: object) -> str:
    return np.array2string(np.asarray(a) + 0.0, precision=4, suppress_small=True, separator="  ")


def run(say: Callable[[str], None] = print) -> None:
    """Print the worked examples (each checked as it is printed)."""
    deg = np.pi / 180
    T = Transform.from_translation([2.0, 0.0, 0.0])
    R = Transform.from_rotation_z(90 * deg)
    p = Point(1.0, 0.0, 0.0)

    say("xyzw demo — the course's worked examples\n")
    say("1. Order of composition (A @ B applies B first)")
    say(f"   T = translate(2, 0, 0), R = rotate_z(90°), p = {p.array}")
    say(f"   rotate then translate: (T @ R) @ p = {(T @ R @ p).array.round(12) + 0.0}   kind {(T @ R).kind.value}")
    say(f"   translate then rotate: (R @ T) @ p = {(R @ T @ p).array.round(12) + 0.0}   kind {(R @ T).kind.value}")
    say(f"   T @ R =\n{_m((T @ R).matrix)}")

    say("\n2. Inverting a combined rotation and translation by the rules")
    M = T @ R
    by_rules = R.inverse() @ T.inverse()
    general = linalg.inverse(M.matrix)
    say("   (T R)⁻¹ = R⁻¹ T⁻¹ = Rᵀ · T(−t):")
    say(_m(by_rules.matrix))
    say(
        f"   M.inverse() uses the {M.kind.value} rule [Rᵀ, −Rᵀt]; max |difference| from the cofactor inverse: "
        f"{np.max(np.abs(M.inverse().matrix - general)):.1e}"
    )

    say("\n3. A point and a vector under the same transform")
    v = Vector(1.0, 0.0, 0.0)
    say(f"   point  (w = 1): M @ {p.array} = {(M @ p).array.round(12) + 0.0}   (translation applies)")
    say(f"   vector (w = 0): M @ {v.array} = {(M @ v).array.round(12) + 0.0}   (translation ignored)")

    say("\n4. The columns of a matrix are the transformed basis vectors")
    S = Transform.from_trs(translation=[0, 0, 1], rotation=Rotation.about_y(30 * deg), scale=[2, 1, 1])
    for name, b in zip("ijk", S.basis, strict=True):
        say(f"   M {name} = {b.array.round(4) + 0.0}")
    say(f"   kind: {S.kind.value}; decomposed scale {S.decompose().scale.round(4)}")

    say("\n5. Gimbal lock: heading 45°, pitch 90°, bank 0 equals heading 0, pitch 90°, bank −45°")
    e1 = Euler.heading_pitch_bank(45 * deg, 90 * deg, 0.0)
    e2 = Euler.heading_pitch_bank(0.0, 90 * deg, -45 * deg)
    say(f"   angle between them: {float(e1.to_rotation().angle_to(e2.to_rotation())):.1e} rad")
    back = Euler.from_rotation(e2.to_rotation(), "YXZ", frame="intrinsic")
    say(f"   from_rotation gives (deg) {np.degrees(back.angles).round(6) + 0.0}: all of the turn in heading, bank 0")


GIZMOS = (("world", 1.0, 2), ("turntable", 1.8, 1), ("plane", 1.2, 2))  # frame, axis length, line width


def build_scene(turn: float = -1.92, width: int = 640, height: int = 480) -> tuple[Any, Any]:
    """The built-in scene: an aeroplane on a turntable over a grid, with axes gizmos,
    seen through the course's generalised camera (VRP / VPN / VUV), from above and to the side, so
    that the aeroplane's wings, nose and fin read as such."""
    from xyzw.apps import render
    from xyzw.interop.frames import FrameGraph
    from xyzw.types.camera import Camera, Projection, Viewport
    from xyzw.types.transform import Transform

    g = FrameGraph()
    g.add("turntable", parent="world", T_parent_child=Transform.from_rotation_y(turn))
    hpb = Euler.heading_pitch_bank(np.radians(20), np.radians(-10), np.radians(15)).to_rotation()
    g.add("plane", parent="turntable", T_parent_child=Transform.from_translation([0, 1.6, 0]) @ Transform.from_rotation(hpb))
    vrp = np.array([6.0, 4.2, 6.5])
    cam = Camera.from_vrp(vrp, vpn=-vrp + [0, 1.0, 0], vuv=[0, 1, 0])
    proj = Projection.perspective(np.radians(45), width / height, 0.1, 100.0, forward="+z", depth_range=(0, 1))
    scene = render.Scene(cam, proj, Viewport(width, height), g, background=(0.97, 0.97, 1.0))
    scene.add(render.grid(8, 16), "world")
    disc = render.torus(1.6, 0.08, 48, 6, (0.5, 0.5, 0.55))
    scene.add(render.Mesh(disc.vertices @ np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]]).T, disc.faces, disc.colors), "turntable")
    scene.add(render.aeroplane(scale=1.0), "plane")
    for frame, length, width_px in GIZMOS:
        scene.add_gizmo(frame, length, width_px)
    return scene, g


def annotate_scene(image: Any, scene: Any, graph: Any) -> Any:
    """The scene's picture with each gizmo's frame named at its origin and its axes lettered, and a legend."""
    from xyzw.apps.render.scene import require_pillow
    from xyzw.types.camera import project

    Image = require_pillow()
    from PIL import ImageDraw

    img = Image.fromarray(np.asarray(image))
    d = ImageDraw.Draw(img)
    colors = ((200, 30, 30), (20, 150, 20), (30, 60, 210))
    for frame, length, _ in GIZMOS:
        T = graph.transform("world", frame)
        pts = np.array([[0.0, 0, 0], [length, 0, 0], [0, length, 0], [0, 0, length]])
        px, _, visible = project(T.apply_points(pts), scene.camera, scene.projection, scene.viewport)
        px, visible = np.asarray(px), np.asarray(visible)
        for k, letter in enumerate("xyz"):
            if visible[k + 1]:
                d.text((px[k + 1, 0] + 3, px[k + 1, 1] - 10), f"{letter}_{frame}", fill=colors[k])
    legend = [
        ("axes gizmos: x red, y green, z blue (right-handed)", (10, 10, 10)),
        ("world: the grid's frame; turntable: the long thin axes,", (10, 10, 10)),
        ("  turned about world y; plane: heading-pitch-bank on it", (10, 10, 10)),
    ]
    for i, (text, color) in enumerate(legend):
        d.text((8, 6 + 13 * i), text, fill=color)
    return np.asarray(img)


GIMBAL_HEIGHT = 2.6  # above the aeroplane's reach from its centre (the wing tips, 2.44): it never touches y = 0


def gimbal_frames(n: int = 36, size: tuple[int, int] = (280, 220)) -> list[Any]:
    """Frames of the gimbal animation: heading-pitch-bank lerp (left) beside slerp (right).

    Each panel shows its heading, pitch and bank in degrees and the path its nose has traced so far;
    the aeroplane flies above the grid (its wing span is smaller than its height), so it never goes
    through the ground."""
    from xyzw.apps import render
    from xyzw.apps.render.scene import require_pillow
    from xyzw.interop.frames import FrameGraph
    from xyzw.types.camera import Camera, Projection, Viewport
    from xyzw.types.transform import Transform

    Image = require_pillow()
    from PIL import ImageDraw

    deg = np.pi / 180
    a = np.array([-160.0, 80.0, 0.0]) * deg
    b = np.array([160.0, 80.0, 60.0]) * deg
    qa = Euler.heading_pitch_bank(*a).to_rotation()
    qb = Euler.heading_pitch_bank(*b).to_rotation()
    height = GIMBAL_HEIGHT
    lift = Transform.from_translation([0, height, 0])
    w, h = size
    cam = Camera.look_at([6.0, 5.5, 7.5], [0, height - 0.4, 0], [0, 1, 0], forward="-z")
    proj = Projection.perspective(np.radians(42), w / h, 0.1, 50.0, forward="-z", depth_range=(-1, 1))
    ts = np.linspace(0, 1, n)
    rotations = (
        Euler.heading_pitch_bank(*(a[:, None] + ts * (b - a)[:, None])).to_rotation(),  # the lerp of the angles
        qa.slerp(qb, ts),
    )
    nose = Vector(0.0, 0.0, 2.0)
    paths = [np.asarray((lift @ Transform.from_rotation(rs) @ Point(nose.array)).array) for rs in rotations]
    frames = []
    for i in range(n):
        panels = []
        for k, rs in enumerate(rotations):
            rot = rs[i]
            g = FrameGraph()
            g.add("plane", parent="world", T_parent_child=lift @ Transform.from_rotation(rot))
            s = render.Scene(cam, proj, Viewport(w, h), g, background=(0.97, 0.97, 1.0))
            s.add(render.grid(6, 6), "world")
            s.add(render.aeroplane(), "plane")
            s.add_gizmo("plane", 1.5, 2)
            if i > 0:
                trail = paths[k][: i + 1]
                s.add(render.Lines(np.stack([trail[:-1], trail[1:]], axis=1), (0.9, 0.45, 0.0)), "world", width=2)
            img = Image.fromarray(s.render())
            d = ImageDraw.Draw(img)
            hpb = np.degrees(np.asarray(rot.as_euler("YXZ", frame="intrinsic").angles)) if k else np.degrees(a + ts[i] * (b - a))
            d.text((8, h - 16), f"heading {hpb[0]:7.1f}  pitch {hpb[1]:6.1f}  bank {hpb[2]:7.1f}", fill=(20, 20, 20))
            panels.append(np.asarray(img))
        frame = np.concatenate([panels[0], np.full((h, 4, 3), 60, np.uint8), panels[1]], axis=1)
        frames.append(frame)
    return frames


def _label(frames: list[Any], texts: tuple[str, str]) -> list[Any]:
    from xyzw.apps.render.scene import require_pillow

    Image = require_pillow()
    from PIL import ImageDraw

    out = []
    for f in frames:
        img = Image.fromarray(np.asarray(f))
        d = ImageDraw.Draw(img)
        w = img.width
        d.text((8, 6), texts[0], fill=(20, 20, 20))
        d.text((w // 2 + 8, 6), texts[1], fill=(20, 20, 20))
        out.append(np.asarray(img))
    return out


def run_cli(out: Path, frames: int = 36, say: Callable[[str], None] = print) -> None:
    """``xyzw demo``: the worked examples, the rendered scene and the gimbal animation."""
    from xyzw.apps.render.scene import require_pillow, save_gif, save_png

    require_pillow()
    if frames < 2:
        raise ValueError(f"--frames must be at least 2, got {frames}")
    out.mkdir(parents=True, exist_ok=True)
    run(say)
    scene, g = build_scene()
    say("\n6. The pipeline of the built-in scene (object → world → camera → screen)")
    T_world_plane = g.transform("world", "plane")
    for name, M, kind in (
        ("object → world  T_world_plane", T_world_plane.matrix, T_world_plane.kind.value),
        ("world → camera  view (from VRP, VPN, VUV)", scene.camera.view.matrix, scene.camera.view.kind.value),
        ("camera → clip   projection", scene.projection.matrix, f"{scene.projection.kind}, depth range {scene.projection.depth_range}"),
    ):
        say(f"   {name}  [{kind}]")
        say("\n".join("     " + line for line in _m(M).splitlines()))
    png = out / "demo.png"
    save_png(annotate_scene(scene.render(), scene, g), png)
    gif = out / "gimbal.gif"
    save_gif(_label(gimbal_frames(frames), ("heading-pitch-bank lerp (nose path in orange)", "slerp")), gif, duration_ms=80)
    say(f"\nwrote {png} (the scene) and {gif} (Euler lerp beside slerp: the wobble near pitch 90° and the long way round)")
