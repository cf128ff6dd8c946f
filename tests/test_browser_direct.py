"""The "Direct the walk" page in Debian's Chromium: the directed walker and the recording stand
tall in the 3-D chart, the animation plays, and the speed slider redraws the walk. The seconds from
the slider press to the new picture are printed (``pytest -s``) and kept in
``artifacts/browser_measures.json``; they are measured, not asserted (a shared machine is noisy)."""
from __future__ import annotations

import time

import pytest
from browser_app import CHART_3D, heading, wait_idle

from test_browser import (  # noqa: F401  (fixtures)
    ARTIFACTS,
    MEASURES,
    _check_3d_chart,
    _check_animation_plays,
    _no_exception,
    app_url,
    browser,
    measures_file,
    page,
)

pytestmark = [pytest.mark.browser, pytest.mark.data]

#: The directed walker's legend name (it says the speed walked).
WALKER = "el => el.data.map(t => t.name).find(n => n && /^directed walk, [0-9.]+ m\\/s$/.test(n))"
#: Whether the 3-D chart's walker has a name other than the one given (the chart may be between draws).
NEW_WALKER = """([selector, old]) => { const el = document.querySelector(selector);
  if (!el || !el.data) return false;
  const name = el.data.map(t => t.name).find(n => n && /^directed walk, [0-9.]+ m\\/s$/.test(n));
  return Boolean(name && name !== old); }"""


def test_direct_page_walks_beside_the_recording_and_follows_the_speed(app_url, page, cmu_dir):  # noqa: F811
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(f"{app_url}/direct?ref=cmu:07_01")
    heading(page, "Direct the walk").wait_for(timeout=120000)
    chart = page.locator(CHART_3D).first
    chart.locator("canvas").first.wait_for(state="visible", timeout=120000)
    wait_idle(page, timeout_ms=120000)
    _no_exception(page, "direct")
    _check_3d_chart(page, "direct", walkers=("red", "blue"))
    _check_animation_plays(page, "direct")
    slider = page.locator('[data-testid="stMain"] [data-testid="stSlider"]').filter(
        has_text="Speed").get_by_role("slider")
    seconds = []
    for _ in range(3):
        before = chart.evaluate(WALKER)
        start = time.monotonic()
        slider.press("ArrowRight")
        page.wait_for_function(NEW_WALKER, arg=[CHART_3D, before], timeout=120000)
        seconds.append(time.monotonic() - start)
        wait_idle(page, timeout_ms=120000)
        after = chart.evaluate(WALKER)
        assert after != before and "m/s" in after
    _no_exception(page, "direct after the speed slider")
    MEASURES.setdefault("direct page: seconds from a speed press to the new picture", {})["07_01"] = [
        round(s, 2) for s in seconds]
    print("direct page: seconds from a speed press to the new picture: "
          + ", ".join(f"{s:.2f}" for s in seconds))
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"
