"""The Fit page in a real browser at a laptop's 1280 x 720: one screen per idea, runs side by side.

Debian's Chromium driven by Playwright against ``streamlit run app.py`` (``benchmarks/browser_app.py``):
the Run button and the objective chart it fills share the first screen; the sidebar's reference
walk stays while a fit runs; after "Compare the four schedules" the chart draws four labelled
curves; the search animation's Play / Pause buttons leave the slider's label readable.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from browser_app import CHART_3D, heading, wait_idle

from test_browser import app_url, browser  # noqa: F401  (fixtures: one app and one Chromium per module)

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[1]
ARTIFACTS = REPO / "artifacts"
#: A laptop's screen, the issue's small window.
LAPTOP = {"width": 1280, "height": 720}
SCHEDULES = ["linear", "cos", "power", "tanh"]
#: The Fit page's objective chart: the first plotly chart of the main block.
RUNS_CHART = '[data-testid="stMain"] .js-plotly-plot'


@pytest.fixture()
def laptop(browser):  # noqa: F811
    """A tab of test_browser's Chromium at 1280 x 720, with its page errors collected."""
    context = browser.new_context(viewport=LAPTOP)
    tab = context.new_page()
    errors = []
    tab.on("pageerror", lambda exc: errors.append(str(exc)))
    tab.js_errors = errors
    yield tab
    context.close()


def _open_fit(tab, url, query):
    tab.goto(f"{url}/fit?{query}")
    heading(tab, "Fit the procedural walk").wait_for(timeout=60000)
    tab.locator(RUNS_CHART).first.wait_for(state="visible", timeout=60000)
    wait_idle(tab)


def _on_first_screen(tab, locator, name):
    """The element lies inside the window without scrolling the page."""
    scrolled = tab.evaluate("() => document.querySelector('[data-testid=\"stMain\"]').scrollTop")
    box = locator.bounding_box()
    assert scrolled == 0, f"the page was scrolled by {scrolled} px"
    assert box is not None, f"{name} is not drawn"
    assert box["y"] >= 0 and box["y"] + box["height"] <= LAPTOP["height"], \
        f"{name} spans {box['y']:.0f}-{box['y'] + box['height']:.0f} px of a {LAPTOP['height']} px screen"
    assert box["x"] >= 0 and box["x"] + box["width"] <= LAPTOP["width"], f"{name} is off the side: {box}"


def test_fit_page_run_button_and_objective_chart_share_the_first_screen(app_url, laptop):  # noqa: F811
    _open_fit(laptop, app_url, "ref=cmu:07_01&iterations=2000&seed=1")
    run = laptop.get_by_role("button", name="Run the fit")
    chart = laptop.locator(RUNS_CHART).first
    _on_first_screen(laptop, run, "the Run button")
    _on_first_screen(laptop, chart, "the objective chart")
    run.click()
    # while the fit runs, the sidebar still shows the reference walk
    laptop.locator('[data-testid="stProgress"]').first.wait_for(timeout=30000)
    sidebar = laptop.locator('[data-testid="stSidebar"]')
    assert "Reference walk" in sidebar.inner_text() and "07_01" in sidebar.inner_text()
    laptop.get_by_text("iterations/s").first.wait_for(timeout=120000)
    wait_idle(laptop)
    # the result is where the eye is: the chart beside the button now holds the run's curve
    ARTIFACTS.mkdir(exist_ok=True)
    laptop.screenshot(path=str(ARTIFACTS / "fit_1280x720_after_run.png"))
    names = chart.evaluate("el => el._fullData.map(t => t.name)")
    assert len(names) == 1 and names[0].startswith("#1 annealing"), names
    _on_first_screen(laptop, chart, "the objective chart after the run")
    _on_first_screen(laptop, run, "the Run button after the run")
    assert not laptop.js_errors, laptop.js_errors


def test_compare_the_four_schedules_draws_four_labelled_curves(app_url, laptop):  # noqa: F811
    _open_fit(laptop, app_url, "ref=cmu:08_07&iterations=600&seed=2")
    compare = laptop.get_by_role("button", name="Compare the four schedules")
    _on_first_screen(laptop, compare, "the Compare button")
    compare.click()
    laptop.get_by_text("iterations/s").first.wait_for(timeout=120000)
    wait_idle(laptop)
    chart = laptop.locator(RUNS_CHART).first
    drawn = chart.evaluate("""el => el._fullData.filter(t => t.visible === true && t.mode === 'lines'
                                                            && t.yaxis === 'y')
                                                   .map(t => [t.name, t.x.length])""")
    assert [name for name, _ in drawn] == SCHEDULES, drawn
    assert all(points == 600 for _, points in drawn), drawn
    legend = chart.evaluate("el => Array.from(el.querySelectorAll('.legendtext')).map(t => t.textContent)")
    assert legend == SCHEDULES, legend
    lines = chart.locator(".scatterlayer .trace path.js-line").count()
    assert lines >= 8, f"{lines} lines drawn (four objective curves and four temperatures expected)"
    _on_first_screen(laptop, chart, "the comparison chart")
    ARTIFACTS.mkdir(exist_ok=True)
    laptop.screenshot(path=str(ARTIFACTS / "fit_1280x720_four_schedules.png"))
    table = laptop.locator('[data-testid="stDataFrame"]').first
    table.wait_for(timeout=30000)
    assert not laptop.js_errors, laptop.js_errors


def test_play_buttons_leave_the_search_sliders_label_readable(app_url, laptop):  # noqa: F811
    _open_fit(laptop, app_url, "ref=cmu:07_01&iterations=200&seed=3")
    laptop.get_by_role("button", name="Run the fit").click()
    laptop.get_by_text("iterations/s").first.wait_for(timeout=120000)
    wait_idle(laptop)
    search = laptop.locator(CHART_3D).first
    search.scroll_into_view_if_needed()
    search.locator(".slider-group > .slider-label").first.wait_for(state="attached", timeout=30000)
    laptop.wait_for_timeout(500)
    boxes = search.evaluate("""el => {
        const box = e => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
        return {buttons: Array.from(el.querySelectorAll('.updatemenu-button')).map(box),
                label: box(el.querySelector('.slider-group > .slider-label')),
                text: el.querySelector('.slider-group > .slider-label').textContent}; }""")
    assert "best f" in boxes["text"] and len(boxes["buttons"]) == 2, boxes
    x0, y0, x1, y1 = boxes["label"]
    for bx0, by0, bx1, by1 in boxes["buttons"]:
        overlap = min(x1, bx1) > max(x0, bx0) and min(y1, by1) > max(y0, by0)
        assert not overlap, f"Play/Pause {boxes['buttons']} cover the slider's label {boxes['label']}"
    assert x1 <= LAPTOP["width"], f"the slider's label runs off the screen: {boxes['label']}"
