"""The explorer's HTML: the page, and each view's update as fragments keyed by element id.

A view is its fields (the inputs, with stable ids), its readouts (text elements) and its drawings; the
server and the notebook twin both render from :func:`update`, so there is one copy of what each view shows.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from xyzw.apps.explore import drawing, model, spaces
from xyzw.apps.explore.model import Result


@dataclass(frozen=True)
class Field:
    id: str
    label: str
    kind: str = "number"  # number, text, select, hidden
    default: str = ""
    options: tuple[str, ...] = ()
    range: tuple[float, float, float] | None = None  # a slider beside the number: (min, max, step)


@dataclass(frozen=True)
class View:
    name: str
    title: str
    intro: str
    fields: tuple[Field, ...]
    readouts: tuple[tuple[str, str], ...]  # (element id, caption)
    compute: Callable[[Mapping[str, str], str | None], Result]
    draw: Callable[[Result], dict[str, str]]  # element id -> SVG markup


def _angle(field_id: str, label: str, default: float, lo: float = -180, hi: float = 180) -> Field:
    return Field(field_id, label, "number", f"{default:g}", range=(lo, hi, 1))


ORIENTATION = View(
    "orientation",
    "Orientation",
    "Turn the aeroplane with the three Euler angles of any sequence, a quaternion or an axis and angle: each input "
    "drives the others. Its basis vectors x', y', z' are the matrix's columns.",
    (
        Field("sequence", "sequence", "select", "YXZ", model.SEQUENCES),
        Field("frame", "frame", "select", "intrinsic", model.FRAMES),
        *(_angle(k, f"{k} — about {'YXZ'[i]} (°)", model.DEFAULT_ANGLES[i]) for i, k in enumerate(model.ANGLE_FIELDS)),
        Field("quaternion", "quaternion (w x y z)", "text"),
        Field("axis", "axis (x y z)", "text"),
        Field("angle", "angle (°)", "number"),
        Field("state", "", "hidden"),
    ),
    (
        ("matrix", "matrix R (rows)"),
        ("basis", "basis vectors (columns of R)"),
        ("quaternion-wxyz", "quaternion (w x y z)"),
        ("quaternion-xyzw", "quaternion (x y z w)"),
        ("rotvec", "rotation vector (rad)"),
        ("euler-angles", "Euler angles"),
    ),
    model.orientation,
    lambda r: {"view": drawing.orientation_svg(r.data["rotation"])},
)


def _interpolation_drawings(r: Result) -> dict[str, str]:
    d = r.data
    return {
        "interp-view": drawing.interpolation_svg(
            d["lerp_now"], d["lerp_path"], d["slerp_path"], d["a"], d["b"], "Euler-angle lerp", "#c0392b"
        )
        + drawing.interpolation_svg(d["slerp_now"], d["slerp_path"], d["lerp_path"], d["a"], d["b"], "slerp", "#1f6fb2")
    }


INTERPOLATION = View(
    "interpolation",
    "Interpolation",
    "From orientation A to B (heading-pitch-bank, degrees): lerp of the Euler angles beside slerp of the "
    "quaternions. Each panel traces its nose's path (solid) and the other method's (dashed): slerp turns about one "
    "axis at a steady rate, on the shortest path.",
    (
        *(_angle(f"a-{k}", f"A {k} (°)", model.INTERP_DEFAULTS["a"][i]) for i, k in enumerate(model.ANGLE_FIELDS)),
        *(_angle(f"b-{k}", f"B {k} (°)", model.INTERP_DEFAULTS["b"][i]) for i, k in enumerate(model.ANGLE_FIELDS)),
        Field("t", "t", "number", "0.5", range=(0, 1, 0.01)),
    ),
    (
        ("lerp-hpb", "lerp: heading pitch bank (°)"),
        ("slerp-hpb", "slerp: heading pitch bank (°)"),
        ("lerp-quaternion", "lerp: quaternion (w x y z)"),
        ("slerp-quaternion", "slerp: quaternion (w x y z)"),
        ("interp-gap", "angle between them at t"),
        ("lerp-travel", "lerp: angle travelled A→B"),
        ("slerp-travel", "slerp: angle travelled A→B"),
    ),
    model.interpolation,
    _interpolation_drawings,
)

CAMERA = View(
    "camera",
    "Camera",
    "The course's generalised camera (view reference point, view-plane normal, view-up vector) or look-at, "
    "a perspective projection in an engine's convention, and one point of the aeroplane followed through every space.",
    (
        Field("camera-mode", "camera", "select", "look-at", spaces.CAMERA_MODES),
        *(Field(k, k, "text", spaces.CAMERA_DEFAULTS[k]) for k in ("eye", "target", "up", "vrp", "vpn", "vuv")),
        Field("fov", "fov y (°)", "number", "45", range=(5, 150, 1)),
        Field("near", "near", "number", "0.1"),
        Field("far", "far", "number", "100"),
        Field("convention", "convention", "select", "OpenGL", tuple(spaces.CONVENTIONS)),
        Field("point", "point p in the aeroplane's frame", "text", "0 0 2"),
    ),
    (
        ("camera-note", "view space"),
        ("camera-u", "u (first row of R)"),
        ("camera-v", "v (second row of R)"),
        ("camera-n", "n (third row of R)"),
        ("view-matrix", "view matrix [R, −Rq]"),
        ("projection-matrix", "projection matrix"),
        *((f"space-{s}", f"p in {s} space") for s in spaces.SPACES),
    ),
    spaces.camera,
    lambda r: {"camera-view": drawing.camera_svg(r.data["scene"], r.data["point_world"])},
)

HIERARCHY = View(
    "hierarchy",
    "Hierarchy",
    "A robot arm as a FrameGraph: world → base → upper-arm → fore-arm → hand. Move the joints and read any "
    "frame's pose in any other frame.",
    (
        *(_angle(key, f"{key}: {frame} about {axis} (°)", default) for key, frame, axis, default in spaces.JOINTS),
        Field("from-frame", "pose in frame", "select", "world", spaces.ARM_FRAMES),
        Field("to-frame", "of frame", "select", "hand", spaces.ARM_FRAMES),
    ),
    (
        ("hierarchy-label", ""),
        ("hierarchy-matrix", "T (4x4)"),
        ("hierarchy-path", "path through the graph"),
        ("hierarchy-origin", "its origin, in the first frame"),
    ),
    spaces.hierarchy,
    lambda r: {"hierarchy-view": drawing.arm_svg(r.data["graph"], r.data["from"], r.data["to"])},
)

VIEWS = {v.name: v for v in (ORIENTATION, INTERPOLATION, CAMERA, HIERARCHY)}


@dataclass
class Update:
    """What changes on the page after one input: inner HTML by element id, input values by id, and which
    elements are shown (the rest of the page stays as it is)."""

    inner: dict[str, str]
    values: dict[str, str]
    shown: dict[str, bool]
    invalid: dict[str, bool]


def update(view: View, form: Mapping[str, str], trigger: str | None) -> Update:
    """Run ``view`` on ``form`` after ``trigger`` changed, and say what changes on the page."""
    r = view.compute(form, trigger)
    inner = {k: html.escape(v) for k, v in r.text.items()}
    inner.update(view.draw(r))
    fields = [f.id for f in view.fields if f.kind != "hidden"]
    for f in fields:
        inner[f"{f}-error"] = html.escape(r.errors.get(f, ""))
    return Update(inner, r.values, r.shown, {f: f in r.errors for f in fields})


# --- the page ---------------------------------------------------------------------------------------

STYLE = """
body { font-family: system-ui, sans-serif; margin: 0; color: #222; background: #f6f6f9; }
header { padding: 10px 20px; background: #223; color: #fff; }
header a { color: #cde; margin-right: 14px; }
section { margin: 14px 20px; padding: 12px 16px; background: #fff; border-radius: 6px; box-shadow: 0 1px 3px #0002; }
.cols { display: flex; gap: 24px; flex-wrap: wrap; align-items: flex-start; }
.controls { min-width: 300px; }
.field { margin: 6px 0; }
.field label { display: block; font-size: 13px; color: #555; }
.field input[type=text] { width: 240px; }
.field input[type=number] { width: 90px; }
.field input[type=range] { width: 180px; vertical-align: middle; }
.error { display: block; color: #b00020; font-size: 12px; min-height: 0; }
input[aria-invalid=true] { outline: 2px solid #b00020; }
pre { margin: 2px 0 8px; font-size: 14px; }
.readout h4 { margin: 6px 0 0; font-size: 12px; color: #666; font-weight: normal; }
.lock { background: #fff3cd; border: 1px solid #e0b000; padding: 8px; max-width: 440px; font-size: 13px; }
.pictures svg { display: inline-block; margin-right: 8px; }
.intro { color: #555; max-width: 900px; }
"""


def _input(view: View, f: Field, value: str) -> str:
    common = (
        f'hx-post="/{view.name}" hx-trigger="input changed, change" hx-include="closest form" '
        f'hx-swap="none" hx-sync="closest form:queue last"'
    )
    v = html.escape(value, quote=True)
    if f.kind == "hidden":
        return f'<input type="hidden" id="{f.id}" name="{f.id}" value="{v}">'
    if f.kind == "select":
        opts = "".join(f'<option value="{html.escape(o)}"{" selected" if o == value else ""}>{html.escape(o)}</option>' for o in f.options)
        control = f'<select id="{f.id}" name="{f.id}" {common}>{opts}</select>'
    elif f.kind == "text":
        control = f'<input type="text" id="{f.id}" name="{f.id}" value="{v}" autocomplete="off" {common}>'
    else:
        control = f'<input type="number" id="{f.id}" name="{f.id}" value="{v}" step="any" {common}>'
    if f.range:
        lo, hi, step = f.range
        control += (
            f' <input type="range" id="{f.id}-range" name="{f.id}-range" min="{lo:g}" max="{hi:g}" step="{step:g}" '
            f'value="{v}" aria-label="{html.escape(f.label)}" {common}>'
        )
    return (
        f'<div class="field"><label id="{f.id}-label" for="{f.id}">{html.escape(f.label)}</label>{control}'
        f'<span class="error" id="{f.id}-error" role="alert"></span></div>'
    )


def section(view: View) -> str:
    """One view's section of the page, in its initial state."""
    u = update(view, {}, None)
    values = {f.id: f.default for f in view.fields}
    values.update(u.values)
    controls = "".join(_input(view, f, values.get(f.id, "")) for f in view.fields)
    return (
        f'<section id="{view.name}-section"><h2>{html.escape(view.title)}</h2><p class="intro">{html.escape(view.intro)}</p>'
        f'<div class="cols"><form id="{view.name}-form" class="controls" onsubmit="return false">{controls}</form>'
        f"{outputs(view, u)}</div></section>"
    )


def outputs(view: View, u: Update) -> str:
    """The view's drawings and readouts as they stand after ``u`` (the page's and the notebook's)."""
    pictures = "".join(
        f'<div id="{k}" class="pictures" role="img" aria-label="{html.escape(view.title)} view">{u.inner[k]}</div>'
        for k in u.inner
        if k.endswith("view")
    )
    if view is ORIENTATION:
        hidden = "" if u.shown.get("gimbal-lock") else " hidden"
        pictures += f'<div id="gimbal-lock" class="lock" role="status"{hidden}>{u.inner.get("gimbal-lock", "")}</div>'
    readouts = "".join(
        f'<div class="readout"><h4 id="{rid}-caption">{u.inner.get(f"{rid}-caption", html.escape(caption))}</h4>'
        f'<pre id="{rid}">{u.inner.get(rid, "")}</pre></div>'
        for rid, caption in view.readouts
    )
    return f"<div>{pictures}</div><div>{readouts}</div>"


# the basis vectors, red, green and blue, as the tab's icon (inline: nothing else to fetch)
ICON = (
    "data:image/svg+xml,%3Csvg xmlns='http://www.w3.org/2000/svg' viewBox='0 0 16 16'%3E"
    "%3Cpath d='M3 13H15' stroke='%23c81e1e' stroke-width='2'/%3E%3Cpath d='M3 13V1' stroke='%23149614' stroke-width='2'/%3E"
    "%3Cpath d='M3 13L9 7' stroke='%231e3cd2' stroke-width='2'/%3E%3C/svg%3E"
)


def page() -> str:
    """The whole page: every view in its initial state."""
    nav = "".join(f'<a href="#{v.name}-section">{html.escape(v.title)}</a>' for v in VIEWS.values())
    body = "".join(section(v) for v in VIEWS.values())
    return (
        '<!doctype html><html lang="en"><head><meta charset="utf-8"><title>xyzw explorer</title>'
        f'<meta name="viewport" content="width=device-width"><link rel="icon" href="{ICON}"><style>{STYLE}</style>'
        '<script src="/static/htmx.min.js"></script></head>'
        f"<body><header><strong>xyzw explorer</strong> — every number and pixel computed by xyzw · {nav}"
        '<span id="explorer-status" class="error" role="alert"></span></header>'
        f'{body}<script src="/static/explore.js"></script></body></html>'
    )


def fragments(u: Update) -> str:
    """The out-of-band fragments that put ``u``'s inner HTML in place (htmx swaps each by id)."""
    return "".join(f'<div id="{k}" hx-swap-oob="innerHTML">{v}</div>' for k, v in u.inner.items())


def payload(u: Update) -> dict[str, Any]:
    """What the page's glue script sets after the swap: input values, visibility, invalid marks."""
    return {"values": u.values, "shown": u.shown, "invalid": u.invalid}
