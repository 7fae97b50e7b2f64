"""The explorer's views without a browser: every readout is xyzw's own number, each input drives the
others, bad input becomes a message for its field, and the web app and the notebook twin serve the same views."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

import xyzw as xw
from xyzw.apps.explore import model, spaces, views

HAS_SERVER = all(importlib.util.find_spec(m) for m in ("starlette", "uvicorn", "httpx2"))
HAS_WIDGETS = importlib.util.find_spec("ipywidgets") is not None


def nums(s: str) -> np.ndarray:
    return np.array([float(x) for x in s.split()])


def mat(s: str) -> np.ndarray:
    return np.array([nums(line) for line in s.splitlines()])


def orientation(trigger=None, **fields):
    form = {k.replace("_", "-"): v for k, v in fields.items()}
    return model.orientation(form, trigger)


@pytest.mark.parametrize("seq", model.SEQUENCES)
@pytest.mark.parametrize("frame", model.FRAMES)
def test_the_angles_of_any_sequence_give_xyzws_matrix_and_quaternion(seq, frame):
    r = orientation("bank", heading="40", pitch="-25", bank="15", sequence=seq, frame=frame)
    R = xw.Euler(np.radians([40, -25, 15]), seq, frame=frame).to_rotation()
    assert not r.errors
    np.testing.assert_allclose(mat(r.text["matrix"]), R.as_matrix(), atol=5e-5)
    np.testing.assert_allclose(nums(r.text["quaternion-wxyz"]), R.as_quat_wxyz(), atol=5e-5)
    np.testing.assert_allclose(nums(r.text["quaternion-xyzw"]), R.as_quat_xyzw(), atol=5e-5)
    np.testing.assert_allclose(nums(r.text["rotvec"]), R.as_rotvec(), atol=5e-5)
    np.testing.assert_allclose(nums(r.text["euler-angles"]), xw.Euler.from_rotation(R, seq, frame=frame, degrees=True).angles, atol=0.006)
    assert r.text["matrix"].count("\n") == 2 and all(len(x.split(".")[1]) == 4 for x in r.text["matrix"].split())
    assert "bank" not in r.values and "heading" not in r.values  # the angle fields keep what the user typed


def test_the_lock_shows_at_the_middle_angles_lock_and_only_there():
    assert orientation("pitch", heading="30", pitch="90", bank="0").shown["gimbal-lock"]
    assert orientation("pitch", heading="30", pitch="-90", bank="0").shown["gimbal-lock"]
    assert not orientation("pitch", heading="30", pitch="80", bank="0").shown["gimbal-lock"]
    assert orientation("pitch", heading="30", pitch="0", bank="0", sequence="ZXZ").shown["gimbal-lock"]
    assert not orientation("pitch", heading="30", pitch="90", bank="0", sequence="ZXZ").shown["gimbal-lock"]
    r = orientation("pitch", heading="30", pitch="90", bank="0")
    assert "degree of freedom" in r.text["gimbal-lock"] and "(Y)" in r.text["gimbal-lock"]
    assert orientation("pitch", heading="30", pitch="80", bank="0").text["gimbal-lock"] == ""


def test_a_quaternion_or_an_axis_angle_drives_the_angles():
    R = xw.Rotation.from_axis_angle([1, 2, 3], 0.7)
    r = orientation("quaternion", quaternion=" ".join(str(float(x)) for x in R.as_quat_wxyz()))
    back = xw.Euler.heading_pitch_bank(*np.radians([float(r.values[k]) for k in model.ANGLE_FIELDS])).to_rotation()
    assert float(back.angle_to(R)) < 1e-5
    assert "quaternion" not in r.values
    r = orientation("angle", axis="0 0 2", angle="90")
    np.testing.assert_allclose(nums(r.text["quaternion-wxyz"]), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=5e-5)
    np.testing.assert_allclose(nums(r.values["quaternion"]), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=1e-6)


def test_a_new_sequence_keeps_the_rotation():
    first = orientation("bank", heading="40", pitch="-25", bank="15")
    r = orientation("sequence", sequence="ZXZ", frame="extrinsic", state=first.values["state"])
    assert r.text["matrix"] == first.text["matrix"]
    R = xw.Euler(np.radians([float(r.values[k]) for k in model.ANGLE_FIELDS]), "ZXZ", frame="extrinsic").to_rotation()
    assert float(R.angle_to(first.data["rotation"])) < 1e-5
    assert r.text["heading-label"].endswith("about Z (°)")


@pytest.mark.parametrize(
    "field, text, words",
    [
        ("quaternion", "0 0 0 0", "zero norm"),
        ("quaternion", "1 2 3", "expected 4 numbers"),
        ("quaternion", "a b c d", "expected a number"),
        ("heading", "abc", "expected a number"),
        ("heading", "nan", "finite"),
        ("pitch", "inf", "finite"),
        ("axis", "0 0 0", "non-zero"),
        ("angle", "", "empty"),
        ("sequence", "XYQ", "expected one of"),
    ],
)
def test_bad_input_is_a_message_for_its_field_and_the_last_good_rotation_stays(field, text, words):
    good = orientation("bank", heading="40", pitch="-25", bank="15")
    form = {"heading": "40", "pitch": "-25", "bank": "15", "axis": "0 0 1", "angle": "10", "state": good.values["state"]}
    form[field] = text
    r = model.orientation(form, field)
    assert words in r.errors[field], r.errors
    assert field not in r.values  # what the user typed stays, next to its message
    if field != "sequence":
        assert r.text["matrix"] == good.text["matrix"]


def test_interpolation_is_xyzws_lerp_and_slerp():
    form = {"a-heading": "0", "a-pitch": "10", "a-bank": "0", "b-heading": "150", "b-pitch": "60", "b-bank": "80", "t": "0.3"}
    r = model.interpolation(form, "t")
    a, b = (xw.Euler.heading_pitch_bank(*np.radians(v)) for v in ([0, 10, 0], [150, 60, 80]))
    np.testing.assert_allclose(nums(r.text["slerp-quaternion"]), a.to_rotation().slerp(b.to_rotation(), 0.3).as_quat_wxyz(), atol=5e-5)
    np.testing.assert_allclose(nums(r.text["lerp-hpb"]), np.degrees(a.lerp(b, 0.3).angles), atol=0.006)
    assert float(r.text["slerp-travel"].rstrip("°")) <= float(r.text["lerp-travel"].rstrip("°")) + 0.1  # slerp's path is the geodesic
    assert model.interpolation({**form, "t": "1.5"}, "t").errors["t"].startswith("t: expected a number in [0, 1]")


@pytest.mark.parametrize("convention", spaces.CONVENTIONS)
def test_the_camera_view_follows_a_point_through_every_space(convention):
    r = spaces.camera({"convention": convention, "point": "0 0 2"}, "convention")
    assert not r.errors
    cam, proj = r.data["camera"], r.data["projection"]
    px, depth, visible = xw.project(r.data["point_world"], cam, proj, xw.Viewport(*spaces.CAMERA_SIZE))
    assert bool(visible)
    np.testing.assert_allclose(nums(r.text["space-screen"]), px, atol=5e-5)
    np.testing.assert_allclose(nums(r.text["space-ndc"])[2], depth, atol=5e-5)
    np.testing.assert_allclose(mat(r.text["view-matrix"]), cam.view.matrix, atol=5e-5)
    np.testing.assert_allclose(mat(r.text["projection-matrix"]), proj.matrix, atol=5e-5)
    np.testing.assert_allclose(nums(r.text["camera-u"]), np.asarray(cam.view.matrix)[0, :3], atol=5e-5)


def test_the_generalised_camera_is_the_courses():
    r = spaces.camera({"camera-mode": "vrp", "vrp": "6 4.2 6.5", "vpn": "-6 -3.2 -6.5", "vuv": "0 1 0"}, "camera-mode")
    cam = xw.Camera.from_vrp([6, 4.2, 6.5], [-6, -3.2, -6.5], [0, 1, 0])
    np.testing.assert_allclose(mat(r.text["view-matrix"]), cam.view.matrix, atol=5e-5)
    n = np.array([-6, -3.2, -6.5]) / np.linalg.norm([-6, -3.2, -6.5])
    np.testing.assert_allclose(nums(r.text["camera-n"]), n, atol=5e-5)
    bad = spaces.camera({"camera-mode": "vrp", "vpn": "0 1 0", "vuv": "0 2 0"}, "vuv")
    assert "vuv" in bad.errors and "parallel" in bad.errors["vuv"].lower()


def test_the_hierarchy_gives_any_frames_pose_in_any_other():
    r = spaces.hierarchy({"joint-1": "20", "joint-2": "-30", "joint-3": "45", "from-frame": "upper-arm", "to-frame": "hand"}, "joint-3")
    g = spaces.arm([20, -30, 45])
    np.testing.assert_allclose(mat(r.text["hierarchy-matrix"]), g.transform("upper-arm", "hand").matrix, atol=5e-5)
    assert r.text["hierarchy-path"] == "upper-arm → fore-arm → hand"
    assert "joint-3" not in r.values and r.values["joint-3-range"] == "45"


def test_the_page_carries_every_documented_id_once():
    html = views.page()
    for ident in ("heading", "pitch", "bank", "sequence", "frame", "matrix", "quaternion-wxyz", "gimbal-lock", "view"):
        assert html.count(f'id="{ident}"') == 1, ident
    assert 'id="gimbal-lock" class="lock" role="status" hidden' in html  # the default, 20° pitch, is not locked
    assert 'type="number" id="heading"' in html and 'id="sequence"' in html


@pytest.mark.skipif(not HAS_SERVER, reason="the explorer's server needs starlette, uvicorn and httpx: pip install 'xyzw[explore]' httpx2")
def test_the_app_answers_with_fragments_and_never_a_server_error():
    from starlette.testclient import TestClient

    client = TestClient(views_app())
    page = client.get("/")
    assert page.status_code == 200 and 'id="matrix"' in page.text
    assert client.get("/static/htmx.min.js").status_code == 200
    r = client.post("/orientation", data={"heading": "30", "pitch": "90", "bank": "0"}, headers={"HX-Trigger": "pitch"})
    assert r.status_code == 200 and 'id="matrix" hx-swap-oob="innerHTML"' in r.text
    update = json.loads(r.headers["HX-Trigger-After-Swap"])["xyzw-update"]
    assert update["shown"]["gimbal-lock"] is True
    for garbage in ({"quaternion": "0 0 0 0"}, {"heading": "\x00\xff"}, {}, {"sequence": "<script>"}):
        r = client.post("/orientation", data=garbage, headers={"HX-Trigger": next(iter(garbage), "heading")})
        assert r.status_code == 200
        assert "<script>" not in r.text
    assert client.post("/camera", content=b"%%%===&&&", headers={"HX-Trigger": "eye"}).status_code == 200


def views_app():
    from xyzw.apps.explore.server import create_app

    return create_app()


@pytest.mark.skipif(not HAS_WIDGETS, reason="the notebook twin needs ipywidgets: pip install 'xyzw[explore]'")
def test_the_notebook_twin_runs_the_same_views():
    ex = xw.explore()
    assert set(ex.controls) >= {"heading", "pitch", "bank", "sequence", "frame", "quaternion"}
    ex.set("pitch", 90.0)
    assert 'id="gimbal-lock" class="lock" role="status">' in ex.output.value
    R = xw.Euler.heading_pitch_bank(*np.radians([30, 90, 10])).to_rotation()
    assert views.update(views.ORIENTATION, {"heading": "30", "pitch": "90", "bank": "10"}, "pitch").inner["matrix"] in ex.output.value
    np.testing.assert_allclose(nums(model.row(R.as_quat_wxyz())), R.as_quat_wxyz(), atol=5e-5)
    ex.set("quaternion", "1 0 0 0")
    assert ex.controls["pitch"].value == 0.0
    ex.set("quaternion", "0 0 0 0")
    assert "zero norm" in ex.errors["quaternion"].value
    with pytest.raises(ValueError, match="`view` must be one of"):
        xw.explore("nope")
    for name in views.VIEWS:
        assert xw.explore(name).widget is not None


def test_explore_refuses_a_bad_port_in_one_line():
    r = subprocess.run(
        [sys.executable, "-m", "xyzw", "explore", "--port", "70000", "--no-browser"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and "expected a port number" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize(
    "code, message",
    [
        ("import sys; sys.modules['starlette'] = None\nfrom xyzw.apps.cli import main\nraise SystemExit(main(['explore', '--no-browser']))",
         "the explorer needs Starlette and uvicorn: pip install 'xyzw[explore]'"),
        ("import sys; sys.modules['ipywidgets'] = None\nimport xyzw as xw\nxw.explore()", "needs ipywidgets: pip install 'xyzw[explore]'"),
    ],
)  # fmt: skip
def test_a_missing_extra_is_named(code, message):
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and message in r.stderr


def test_a_slider_and_its_number_field_show_one_value():
    r = model.interpolation({"a-heading-range": "42", "a-heading": "-60"}, "a-heading-range")
    assert r.values["a-heading"] == "42" and "a-heading-range" not in r.values
    r = model.interpolation({"t": "0.25"}, "t")
    assert r.values["t-range"] == "0.25" and "t" not in r.values
    r = spaces.hierarchy({"joint-2-range": "15"}, "joint-2-range")
    assert r.values["joint-2"] == "15" and "joint-2-range" not in r.values
    r = model.orientation({"pitch-range": "33", "heading": "1", "bank": "2"}, "pitch-range")
    assert r.values["pitch"] == "33" and "pitch-range" not in r.values
