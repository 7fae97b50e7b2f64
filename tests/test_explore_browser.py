"""The explorer in a real browser: headless Chromium drives ``xyzw explore`` as a user would.

They skip where Selenium or Debian's chromium/chromium-driver are missing, unless XYZW_REQUIRE_BROWSER=1
(as in .ci/run), where that is a failure. Screenshots and the measured latency and memory are written to
XYZW_ARTIFACTS (default: pytest's temporary folder).
"""

from __future__ import annotations

import io
import json
import os
import statistics
from pathlib import Path

import numpy as np
import pytest

import xyzw as xw
from tests import explorer_browser as eb

REASON = eb.missing()
if REASON and os.environ.get("XYZW_REQUIRE_BROWSER") == "1":
    raise RuntimeError(f"XYZW_REQUIRE_BROWSER=1 but the browser tests cannot run: {REASON}")
pytestmark = [pytest.mark.skipif(REASON is not None, reason=f"browser tests: {REASON}"), pytest.mark.timeout(240)]


@pytest.fixture(scope="module")
def artifacts(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = Path(os.environ["XYZW_ARTIFACTS"]) if os.environ.get("XYZW_ARTIFACTS") else tmp_path_factory.mktemp("artifacts")
    d.mkdir(parents=True, exist_ok=True)
    return d


@pytest.fixture(scope="module")
def app():
    with eb.running_explorer() as (url, proc):
        yield url, proc
        log = eb.server_log(proc)
    assert "Traceback" not in log and "ERROR" not in log, log  # bad input never reaches the server's log as a failure


@pytest.fixture
def page(app):
    url, _ = app
    with eb.chromium() as driver:
        driver.get(url)
        yield driver
        logs = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        assert not logs, logs


def numbers(s: str) -> np.ndarray:
    return np.array([float(x) for x in s.split()])


def hpb(h: float, p: float, b: float) -> xw.Rotation:
    return xw.Euler.heading_pitch_bank(*np.radians([h, p, b])).to_rotation()


def test_the_readouts_are_xyzws_numbers(page, artifacts):
    for k, v in (("heading", "40"), ("pitch", "-25"), ("bank", "15")):
        eb.set_field(page, k, v)
    R = hpb(40, -25, 15)
    m = np.array([numbers(line) for line in eb.text(page, "matrix").splitlines()])
    assert m.shape == (3, 3)
    np.testing.assert_allclose(m, R.as_matrix(), atol=5e-5)
    assert all(len(x.split(".")[1]) == 4 for x in eb.text(page, "matrix").split())  # 4 decimals
    q = numbers(eb.text(page, "quaternion-wxyz"))
    np.testing.assert_allclose(q, R.as_quat_wxyz(), atol=5e-5)
    np.testing.assert_allclose(numbers(eb.text(page, "quaternion-xyzw")), R.as_quat_xyzw(), atol=5e-5)
    np.testing.assert_allclose(numbers(eb.text(page, "rotvec")), R.as_rotvec(), atol=5e-5)
    page.find_element("id", "orientation-section").screenshot(str(artifacts / "orientation.png"))


def test_each_input_drives_the_others(page):
    R = xw.Rotation.from_axis_angle([0, 0, 1], np.radians(60))
    eb.set_field(page, "quaternion", " ".join(map(str, R.as_quat_wxyz())))
    angles = [float(page.find_element("id", k).get_attribute("value")) for k in ("heading", "pitch", "bank")]
    back = xw.Euler.heading_pitch_bank(*np.radians(angles)).to_rotation()
    assert float(back.angle_to(R)) < 1e-4
    eb.set_field(page, "axis", "1 0 0")
    np.testing.assert_allclose(numbers(page.find_element("id", "quaternion").get_attribute("value")),
                               xw.Rotation.from_axis_angle([1, 0, 0], np.radians(60)).as_quat_wxyz(), atol=1e-5)  # fmt: skip
    # a new sequence keeps the rotation and reads it in that sequence
    before = eb.text(page, "matrix")
    eb.set_field(page, "sequence", "ZXZ")
    eb.set_field(page, "frame", "extrinsic")
    assert eb.text(page, "matrix") == before
    angles = [float(page.find_element("id", k).get_attribute("value")) for k in ("heading", "pitch", "bank")]
    R2 = xw.Euler(np.radians(angles), "ZXZ", frame="extrinsic").to_rotation()
    assert float(R2.angle_to(xw.Rotation.from_axis_angle([1, 0, 0], np.radians(60)))) < 1e-4
    assert "about Z" in page.find_element("id", "heading-label").text


def test_the_lock_indicator_shows_at_pitch_90_and_goes_at_80(page, artifacts):
    lock = page.find_element("id", "gimbal-lock")
    assert not lock.is_displayed()
    eb.set_field(page, "pitch", "90")
    assert page.find_element("id", "gimbal-lock").is_displayed()
    assert "degree of freedom" in page.find_element("id", "gimbal-lock").text
    page.find_element("id", "orientation-section").screenshot(str(artifacts / "orientation-gimbal-lock.png"))
    eb.set_field(page, "pitch", "80")
    assert not page.find_element("id", "gimbal-lock").is_displayed()


def _png(element) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(element.screenshot_as_png)).convert("RGB")).astype(int)


def test_the_view_changes_when_the_heading_does(page):
    before = _png(page.find_element("id", "view"))
    eb.set_field(page, "heading", "120")
    after = _png(page.find_element("id", "view"))
    assert before.shape == after.shape
    changed = np.any(before != after, axis=-1).mean()
    assert changed > 0.01, changed


def test_typing_with_the_keyboard_updates_the_page(page):
    from selenium.webdriver.common.keys import Keys

    el = page.find_element("id", "bank")
    before = eb.updates(page)
    el.send_keys(Keys.CONTROL, "a")
    el.send_keys("33")
    eb.wait_for_update(page, before)
    np.testing.assert_allclose(numbers(eb.text(page, "quaternion-wxyz")), hpb(30, 20, 33).as_quat_wxyz(), atol=5e-5)


@pytest.mark.parametrize("field, garbage", [("quaternion", "0 0 0 0"), ("quaternion", "one two"), ("axis", "nan 0 1"),
                                            ("axis", "0 0 0"), ("eye", "up"), ("fov", "-4"), ("t", "2")])  # fmt: skip
def test_garbage_gets_a_message_beside_the_field_and_the_page_keeps_working(page, app, field, garbage):
    _, proc = app
    before = eb.text(page, "matrix")
    eb.set_field(page, field, garbage)
    message = page.find_element("id", f"{field}-error").text
    assert message, f"no message beside #{field}"
    assert page.find_element("id", field).get_attribute("aria-invalid") == "true"
    assert eb.text(page, "matrix") == before
    eb.set_field(page, "heading", "50")
    assert eb.text(page, "matrix") != before
    assert proc.poll() is None


def test_every_view_responds(page, artifacts):
    eb.set_field(page, "t", "0.25")
    assert numbers(eb.text(page, "slerp-hpb")).shape == (3,)
    a, b = hpb(-60, 10, 0), hpb(120, 70, 90)
    slerp = xw.Euler.from_rotation(a.slerp(b, 0.25), "YXZ", frame="intrinsic", degrees=True).angles
    np.testing.assert_allclose(numbers(eb.text(page, "slerp-hpb")), slerp, atol=0.006)
    page.find_element("id", "interpolation-section").screenshot(str(artifacts / "interpolation.png"))
    eb.set_field(page, "convention", "DirectX")
    assert "+z" in eb.text(page, "camera-note")
    eb.set_field(page, "camera-mode", "vrp")
    page.find_element("id", "camera-section").screenshot(str(artifacts / "camera.png"))
    eb.set_field(page, "joint-2", "10")
    eb.set_field(page, "from-frame", "fore-arm")
    assert "T_fore-arm_hand" in eb.text(page, "hierarchy-label")
    m = np.array([numbers(line) for line in eb.text(page, "hierarchy-matrix").splitlines()])
    np.testing.assert_allclose(m[:3, 3], [0, 1.3, 0], atol=1e-4)
    page.find_element("id", "hierarchy-section").screenshot(str(artifacts / "hierarchy.png"))


def test_latency_and_memory_are_measured(page, app, artifacts):
    """Measured, not asserted (timings depend on the machine): written to explorer-measurements.json."""
    _, proc = app
    page.set_script_timeout(30)
    swapped, painted = [], []
    for i in range(40):
        s, p = page.execute_async_script(eb.LATENCY_SCRIPT, "heading-range", str(-170 + 8 * i))
        swapped.append(s)
        painted.append(p)
    result = {
        "slider_to_readouts_ms_median": statistics.median(swapped),
        "slider_to_readouts_ms_p90": sorted(swapped)[int(0.9 * len(swapped))],
        "slider_to_painted_ms_median": statistics.median(painted),
        "server_rss_mib": eb.rss_mib(proc.pid),
        "samples": len(swapped),
    }
    (artifacts / "explorer-measurements.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result))
    assert all(x > 0 for x in swapped)
