"""Driving the explorer in headless Chromium (Debian's ``chromium`` and ``chromium-driver``) with Selenium:
the browser tests and ``tools/make_explorer_images.py`` share these helpers."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"


def missing() -> str | None:
    """Why the browser tests cannot run here, or None."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install selenium)"
    for path, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.access(path, os.X_OK):
            return f"{path} not found (apt-get install {package})"
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextlib.contextmanager
def running_explorer(timeout: float = 60.0) -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    """``xyzw explore --no-browser`` on a free port, as a user starts it; its URL and process."""
    port = free_port()
    log = tempfile.TemporaryFile()  # noqa: SIM115  # closed when the server stops, below
    proc = subprocess.Popen([sys.executable, "-m", "xyzw", "explore", "--no-browser", "--port", str(port)], stdout=log, stderr=log)
    proc.log = log  # type: ignore[attr-defined]  # what the server printed: server_log() reads it
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + timeout
        while True:
            try:
                with urllib.request.urlopen(url, timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"xyzw explore did not start: {server_log(proc)[-2000:]}") from None
                time.sleep(0.1)
        yield url, proc
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()


def server_log(proc: Any) -> str:
    """Everything the explorer's process has printed so far."""
    proc.log.flush()
    proc.log.seek(0)
    return str(proc.log.read().decode("utf-8", "replace"))


@contextlib.contextmanager
def chromium(width: int = 1500, height: int = 3200) -> Iterator[Any]:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", f"--window-size={width},{height}"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()


def updates(driver: Any) -> int:
    """How many updates the page has applied (its glue counts them on ``<body data-updates>``)."""
    return int(driver.execute_script("return Number(document.body.dataset.updates || 0)"))


def set_field(driver: Any, element_id: str, value: str, timeout: float = 10.0) -> None:
    """Set an input or select as a script would (``value``, then input and change events) and wait for the
    page to apply the server's answer."""
    before = updates(driver)
    driver.execute_script(
        "const el = document.querySelector('#' + arguments[0]); el.value = arguments[1];"
        "el.dispatchEvent(new Event('input', {bubbles: true})); el.dispatchEvent(new Event('change', {bubbles: true}));",
        element_id,
        value,
    )
    wait_for_update(driver, before, timeout)


def wait_for_update(driver: Any, before: int, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while updates(driver) <= before:
        if time.monotonic() > deadline:
            raise TimeoutError(f"the page applied no update within {timeout} s")
        time.sleep(0.01)
    time.sleep(0.05)  # let a queued request behind it land too
    settled = updates(driver)
    while driver.execute_script("return document.querySelectorAll('.htmx-request').length") and time.monotonic() < deadline:
        time.sleep(0.01)
    if updates(driver) != settled:
        time.sleep(0.05)


def text(driver: Any, element_id: str) -> str:
    return str(driver.execute_script("return document.querySelector('#' + arguments[0]).textContent", element_id))


# the time from a slider's input event to the page showing the server's readouts and drawing (the glue's
# update event fires after htmx has swapped them in), then to the next frame painted
LATENCY_SCRIPT = """
const [id, value, done] = arguments;
const el = document.querySelector('#' + id);
const t0 = performance.now();
document.body.addEventListener('xyzw-update', function once() {
  document.body.removeEventListener('xyzw-update', once);
  const swapped = performance.now();
  requestAnimationFrame(() => done([swapped - t0, performance.now() - t0]));
});
el.value = value;
el.dispatchEvent(new Event('input', {bubbles: true}));
"""


def rss_mib(pid: int) -> float:
    """Resident memory of a process in MiB (Linux)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")
