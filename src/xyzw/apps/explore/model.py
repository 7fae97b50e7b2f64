"""What the explorer shows, computed by xyzw: each view is a function from the page's fields (strings,
as a form sends them) to its readouts, its drawing and the field values the page should take.

Nothing here knows HTTP or widgets: the web page and the notebook twin call the same functions. Bad
input never raises out of a view: it becomes a message for the field it came from, and the view keeps
the last good value (or the default) for that field.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from xyzw.types.euler import Euler
from xyzw.types.rotation import Rotation

AXES = "XYZ"
TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
SEQUENCES = TAIT_BRYAN + PROPER
FRAMES = ("intrinsic", "extrinsic")
ANGLE_FIELDS = ("heading", "pitch", "bank")


@dataclass
class Result:
    """One view's answer: ``text`` readouts by element id, ``values`` for input fields by id, ``errors``
    by field id (a message for each bad field), and whatever else the view draws."""

    text: dict[str, str] = field(default_factory=dict)
    values: dict[str, str] = field(default_factory=dict)
    errors: dict[str, str] = field(default_factory=dict)
    shown: dict[str, bool] = field(default_factory=dict)
    data: dict[str, Any] = field(default_factory=dict)


class FieldError(ValueError):
    """A field's text that is not what the field takes."""


# --- reading fields -------------------------------------------------------------------------------


def number(text: str, what: str) -> float:
    """A finite number typed into a field."""
    s = text.strip()
    if not s:
        raise FieldError(f"{what}: expected a number, got an empty field")
    try:
        x = float(s)
    except ValueError:
        raise FieldError(f"{what}: expected a number, got {text.strip()[:40]!r}") from None
    if not math.isfinite(x):
        raise FieldError(f"{what}: expected a finite number, got {s!r}")
    return x


def numbers(text: str, n: int, what: str) -> list[float]:
    """``n`` finite numbers separated by spaces or commas."""
    parts = text.replace(",", " ").split()
    if len(parts) != n:
        raise FieldError(f"{what}: expected {n} numbers separated by spaces, got {len(parts)} in {text.strip()[:60]!r}")
    return [number(p, what) for p in parts]


def choice(text: str | None, options: tuple[str, ...], what: str) -> str:
    s = (text or options[0]).strip()
    for o in options:
        if s.lower() == o.lower():
            return o
    raise FieldError(f"{what}: expected one of {', '.join(options)}, got {s[:40]!r}")


def read(form: Mapping[str, str], errors: dict[str, str], key: str, parse: Callable[[str], Any], default: Any) -> Any:
    """``parse(form[key])``; ``default`` where the form lacks ``key``, or where its text is bad, with the
    message filed under ``key``."""
    if key not in form:
        return default
    try:
        return parse(form.get(key, ""))
    except ValueError as exc:  # FieldError and every XyzwError are ValueErrors
        errors[key] = str(exc)
        return default


def mirrored(form: Mapping[str, str], trigger: str | None) -> tuple[Mapping[str, str], str | None]:
    """A range slider ``NAME-range`` drives the number field ``NAME``: the form as if ``NAME`` had changed."""
    if trigger and trigger.endswith("-range"):
        name = trigger[: -len("-range")]
        return {**form, name: form.get(trigger, "")}, name
    return form, trigger


# --- formatting -----------------------------------------------------------------------------------


def fmt(x: Any, decimals: int = 4) -> str:
    s = f"{float(x):.{decimals}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s  # no "-0.0000"


def row(v: Any, decimals: int = 4) -> str:
    return " ".join(fmt(x, decimals) for x in np.ravel(v))


def matrix(m: Any, decimals: int = 4) -> str:
    """Rows on lines, numbers separated by one space."""
    return "\n".join(row(r, decimals) for r in np.asarray(m))


def short(x: Any) -> str:
    """A number for an input field: 4 decimals at most, no trailing zeros."""
    s = fmt(x, 4).rstrip("0").rstrip(".")
    return "0" if s in ("", "-0") else s


def exact(v: Any) -> str:
    """Numbers that read back to the same floats (the page's hidden state)."""
    return " ".join(repr(float(x)) for x in np.ravel(v))


# --- orientation ----------------------------------------------------------------------------------

DEFAULT_ANGLES = (30.0, 20.0, 10.0)


def lock_explanation(seq: str, frame: str, angles_deg: Any) -> str:
    """Which axes have lined up, and what is lost, for a sequence at its lock."""
    first, middle, third = seq[0], seq[1], seq[2]
    turns = "intrinsic (body) axes" if frame == "intrinsic" else "extrinsic (fixed) axes"
    if seq in TAIT_BRYAN:
        where = f"the middle angle is {fmt(angles_deg[1], 1)}°, at ±90°"
    else:
        where = f"the middle angle is {fmt(angles_deg[1], 1)}°, at 0° or 180°"
    return (
        f"Gimbal lock: {where}. The turn about {middle} has laid the first axis ({first}) onto the third "
        f"({third}), so the first and third angles turn about one line and only their sum or difference "
        f"matters: one degree of freedom is lost ({seq}, {turns}). Read back from the matrix, xyzw puts the whole "
        "coupled turn in the first angle and 0 in the third."
    )


def orientation(form: Mapping[str, str], trigger: str | None = None) -> Result:
    """The orientation view.

    Inputs, each driving the others: ``heading``, ``pitch``, ``bank`` (the three angles of ``sequence``
    in ``frame``, degrees; the names are those of the default sequence, intrinsic ``YXZ``),
    ``quaternion`` (w x y z), ``axis`` and ``angle`` (degrees). ``trigger`` names the field
    that changed: the rotation comes from it, and every other field is rewritten from the rotation.
    ``state`` is the last good rotation (w x y z, exact), which a change of sequence or frame keeps.
    """
    r = Result()
    errors = r.errors
    seq = read(form, errors, "sequence", lambda s: choice(s, SEQUENCES, "sequence"), "YXZ")
    frame = read(form, errors, "frame", lambda s: choice(s, FRAMES, "frame"), "intrinsic")
    state = None
    if form.get("state"):
        state = read(form, {}, "state", lambda s: Rotation.from_quat_wxyz(numbers(s, 4, "state")), None)
    form, source = mirrored(form, trigger)

    rotation: Rotation | None = None
    angles: np.ndarray | None = None
    if source == "quaternion":
        rotation = read(form, errors, source, lambda s: Rotation.from_quat_wxyz(numbers(s, 4, "quaternion (w x y z)")), None)
    elif source in ("axis", "angle"):
        axis = read(form, errors, "axis", lambda s: numbers(s, 3, "axis (x y z)"), None)
        angle = read(form, errors, "angle", lambda s: number(s, "angle (degrees)"), None)
        if axis is not None and angle is not None:
            rotation = read(form, errors, "axis", lambda _: Rotation.from_axis_angle(axis, math.radians(angle)), None)
    elif source in ("sequence", "frame") and state is not None:
        rotation = state
    else:
        got = [read(form, errors, k, partial(number, what=f"{k} (degrees)"), None) for k in ANGLE_FIELDS]
        if all(a is not None for a in got):
            angles = np.array(got, float)
            rotation = Euler(np.radians(angles), seq, frame=frame).to_rotation()
    if rotation is None:  # a bad field: keep the last good rotation
        rotation = state if state is not None else Euler(np.radians(DEFAULT_ANGLES), "YXZ", frame="intrinsic").to_rotation()
    canonical = Euler.from_rotation(rotation, seq, frame=frame, degrees=True)
    if angles is None:
        angles = np.asarray(canonical.angles, float)
    euler = Euler(np.radians(angles), seq, frame=frame)
    locked = bool(euler.gimbal_locked())

    m = rotation.as_matrix()
    wxyz = np.asarray(rotation.as_quat_wxyz(), float)
    axis, theta = rotation.as_axis_angle()
    r.text = {
        "matrix": matrix(m),
        "quaternion-wxyz": row(wxyz),
        "quaternion-xyzw": row(np.roll(wxyz, -1)),
        "rotvec": row(rotation.as_rotvec()),
        "euler-angles": row(canonical.angles, 2),
        "euler-angles-caption": f"Euler angles: {seq} {frame}, canonical ranges (°)",
        "basis": "\n".join(f"{name} = {row(m[:, i])}" for i, name in enumerate(("x'", "y'", "z'"))),
        "gimbal-lock": lock_explanation(seq, frame, angles) if locked else "",
    }
    r.shown = {"gimbal-lock": locked}
    values = {
        "quaternion": row(wxyz, 6),
        "axis": row(axis, 6),
        "angle": fmt(math.degrees(float(theta)), 4),
        "state": exact(wxyz),
        "sequence": seq,
        "frame": frame,
    }
    for i, k in enumerate(ANGLE_FIELDS):
        values[k] = short(angles[i])
        values[f"{k}-range"] = values[k]
    for k in ANGLE_FIELDS:
        r.text[f"{k}-label"] = f"{k} — about {seq[ANGLE_FIELDS.index(k)]} (°)"
    # the field that changed keeps what the user typed; bad fields too, so the message stays next to the text
    skip = {trigger} | set(errors)
    if source in ANGLE_FIELDS:  # the angles drove: their fields stay as typed (only the sliders follow)
        skip |= set(ANGLE_FIELDS) - {source if trigger != source else ""}
    r.values = {k: v for k, v in values.items() if k not in skip}
    r.data = {"rotation": rotation, "euler": euler, "locked": locked, "seq": seq, "frame": frame}
    return r


# --- interpolation --------------------------------------------------------------------------------

INTERP_DEFAULTS = {"a": (-60.0, 10.0, 0.0), "b": (120.0, 70.0, 90.0)}
PATH_SAMPLES = 48


def interpolation(form: Mapping[str, str], trigger: str | None = None) -> Result:
    """Euler-angle lerp beside slerp between orientations ``a`` and ``b`` (heading-pitch-bank, degrees)
    at ``t`` in [0, 1], with the paths both take."""
    r = Result()
    form, _ = mirrored(form, trigger)
    ends = {}
    for end in "ab":
        got = [
            read(form, r.errors, f"{end}-{k}", partial(number, what=f"{end}: {k} (degrees)"), INTERP_DEFAULTS[end][i])
            for i, k in enumerate(ANGLE_FIELDS)
        ]
        ends[end] = Euler.heading_pitch_bank(*np.radians(got))
        for k, value in zip(ANGLE_FIELDS, got, strict=True):  # a number field and its slider show one value
            r.values[f"{end}-{k}"] = r.values[f"{end}-{k}-range"] = short(value)

    def unit(s: str) -> float:
        t = number(s, "t")
        if not 0 <= t <= 1:
            raise FieldError(f"t: expected a number in [0, 1], got {s.strip()}")
        return t

    t = read(form, r.errors, "t", unit, 0.5)
    r.values["t"] = r.values["t-range"] = short(t)
    for typed in (trigger or "", *r.errors):  # what the user is typing, or typed wrong, stays as typed
        r.values.pop(typed, None)
    a, b = ends["a"], ends["b"]
    ts = np.linspace(0.0, 1.0, PATH_SAMPLES)
    lerp_path = a.lerp(b, ts).to_rotation()
    slerp_path = a.to_rotation().slerp(b.to_rotation(), ts)
    lerp_now = a.lerp(b, t)
    slerp_now = a.to_rotation().slerp(b.to_rotation(), t)
    hpb_slerp = Euler.from_rotation(slerp_now, "YXZ", frame="intrinsic", degrees=True)

    def travelled(path: Rotation) -> float:
        return math.degrees(float(np.sum(path[1:].angle_to(path[:-1]))))

    r.text = {
        "lerp-hpb": row(np.degrees(lerp_now.angles), 2),
        "slerp-hpb": row(hpb_slerp.angles, 2),
        "lerp-quaternion": row(lerp_now.to_rotation().as_quat_wxyz()),
        "slerp-quaternion": row(slerp_now.as_quat_wxyz()),
        "interp-gap": f"{fmt(math.degrees(float(lerp_now.to_rotation().angle_to(slerp_now))), 2)}°",
        "lerp-travel": f"{fmt(travelled(lerp_path), 1)}°",
        "slerp-travel": f"{fmt(travelled(slerp_path), 1)}°",
    }
    r.data = {"a": a.to_rotation(), "b": b.to_rotation(), "lerp_path": lerp_path, "slerp_path": slerp_path,
              "lerp_now": lerp_now.to_rotation(), "slerp_now": slerp_now}  # fmt: skip
    return r
