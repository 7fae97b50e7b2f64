"""Screenshots of each explorer view for docs/explore.md (headless Chromium, as the browser tests drive it).

    python tools/make_explorer_images.py [docs/images]
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests import explorer_browser as eb

SHOTS = {
    "explore-orientation.png": ("orientation-section", [("heading", "35"), ("pitch", "-20"), ("bank", "25")]),
    "explore-gimbal-lock.png": ("orientation-section", [("heading", "35"), ("pitch", "90"), ("bank", "25")]),
    "explore-interpolation.png": ("interpolation-section", [("t", "0.35")]),
    "explore-camera.png": ("camera-section", [("fov", "50"), ("point", "2.4 0 -0.4")]),
    "explore-hierarchy.png": ("hierarchy-section", [("joint-2", "-50"), ("from-frame", "upper-arm")]),
}


def main(out: Path) -> None:
    reason = eb.missing()
    if reason:
        raise SystemExit(f"cannot take screenshots: {reason}")
    out.mkdir(parents=True, exist_ok=True)
    with eb.running_explorer() as (url, _), eb.chromium(1500, 3200) as driver:
        for name, (section, moves) in SHOTS.items():
            driver.get(url)
            for field, value in moves:
                eb.set_field(driver, field, value)
            driver.find_element("id", section).screenshot(str(out / name))
            print(out / name)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "docs" / "images")
