"""The app in a real browser: Debian's Chromium driven by Playwright against ``streamlit run app.py``.

Opens every page, checks that it ran without an exception, that its plotly charts were drawn and
that the 3-D skeleton charts rendered into a WebGL canvas holding the skeleton's colours (not a
blank canvas) with the walkers standing at least :data:`MIN_WALKER_HEIGHT` of their chart's height
at a 1400 x 1000 window; runs a short fit on the Fit page, plays its search animation, opens the
fitted walk on Ankle path; and saves a screenshot of each page under ``artifacts/`` (ignored by
git) to be looked at. What it measures (seconds to open each page, walker heights, frames drawn per
second while playing) is printed (``pytest -s``) and written to ``artifacts/browser_measures.json``.
"""
from __future__ import annotations

import json
import os
import time
import urllib.parse
from pathlib import Path

import pytest
from browser_app import (
    CHART_3D,
    CHROMIUM,
    CHROMIUM_ARGS,
    PAGES,
    VIEWPORT,
    heading,
    open_from_sidebar,
    play_and_count,
    running_app,
    wait_idle,
)

from conftest import find_cmu_dir

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[1]
ARTIFACTS = REPO / "artifacts"

#: The walkers each page's first 3-D chart shows on opening, by colour (procedural red, mocap blue).
WALKERS = {"": ("blue",), "attributes": ("red",), "mocap": ("blue",), "misses": ("red", "blue")}
#: Skeleton colours of walkfit.plotting._colours (procedural red, mocap blue), RGB.
SKELETON_RGB = {"red": (0xD6, 0x27, 0x28), "blue": (0x1F, 0x77, 0xB4)}
#: Issue 15: at 1400 x 1000 the 3-D walkers stand at least this share of their chart's height.
MIN_WALKER_HEIGHT = 0.60
#: What the tests measured, written to artifacts/browser_measures.json at the end of the module.
MEASURES: dict = {}


@pytest.fixture(scope="module")
def app_url(tmp_path_factory):
    if not CHROMIUM.is_file():
        pytest.skip("browser test needs Debian's Chromium at /usr/bin/chromium (apt-get install chromium)")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    clips = find_cmu_dir()
    if clips is not None:
        env["WALKFIT_MOCAP_DIR"] = str(clips)  # the CMU styles load from the test clips
    try:
        with running_app(REPO, env, tmp_path_factory.mktemp("streamlit") / "streamlit.log") as url:
            yield url
    except RuntimeError as err:
        pytest.fail(str(err))


@pytest.fixture(scope="module", autouse=True)
def measures_file():
    yield
    if MEASURES:
        ARTIFACTS.mkdir(exist_ok=True)
        (ARTIFACTS / "browser_measures.json").write_text(json.dumps(MEASURES, indent=1))


@pytest.fixture(scope="module")
def browser(app_url):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture()
def page(browser):
    context = browser.new_context(viewport=VIEWPORT)
    tab = context.new_page()
    errors = []
    # the message alone can be just 'undefined' (a promise rejected without a reason, such as
    # BARE_REJECTION): keep the error's name and stack too
    tab.on("pageerror", lambda exc: errors.append(f"{exc} ({exc.name}) {exc.stack or ''}"[:2000]))
    tab.js_errors = errors
    yield tab
    context.close()


def _colour_mask(png: bytes, rgb, tolerance=60):
    """Pixels of a PNG screenshot within `tolerance` (sum of |dR| + |dG| + |dB|) of one colour."""
    import io

    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    return np.abs(img - np.array(rgb)).sum(axis=-1) < tolerance


def _skeleton_pixels(png: bytes) -> int:
    """Pixels close to one of the skeleton colours in a PNG screenshot."""
    return sum(int(_colour_mask(png, rgb).sum()) for rgb in SKELETON_RGB.values())


def walker_heights(png: bytes, columns=None, exclude=()) -> dict:
    """Each skeleton colour's height in a chart's screenshot, as a share of the screenshot's height.

    A walker's height is the span of the pixel rows holding at least two pixels of its exact colour
    (its bones and joints; the trails and footprints are lighter shades and do not count), within
    `columns` ``(x0, x1)`` (the 3-D scene) and outside the `exclude` boxes ``(x0, y0, x1, y1)``
    (the legend's colour swatches). Colours with fewer than 200 such pixels are left out.
    ``'together'`` is the span of both colours' rows: overlaid walkers hide parts of each other.
    """
    import numpy as np

    out = {}
    masks = {name: _colour_mask(png, rgb) for name, rgb in SKELETON_RGB.items()}
    masks["together"] = masks["red"] | masks["blue"]
    for name, mask in masks.items():
        if columns is not None:
            mask[:, :max(int(columns[0]), 0)] = False
            mask[:, int(np.ceil(columns[1])):] = False
        for x0, y0, x1, y1 in exclude:
            mask[max(int(y0), 0):int(np.ceil(y1)) + 1, max(int(x0), 0):int(np.ceil(x1)) + 1] = False
        if mask.sum() < 200:
            continue
        rows = np.flatnonzero(mask.sum(axis=1) >= 2)
        out[name] = float((rows[-1] - rows[0] + 1) / mask.shape[0])
    return out


_BOXES = """el => { const at = el.getBoundingClientRect();
    const box = e => { const r = e.getBoundingClientRect();
                       return [r.left - at.left, r.top - at.top, r.right - at.left, r.bottom - at.top]; };
    return {scene: box(el.querySelector('div[id^="scene"]')),
            legends: Array.from(el.querySelectorAll('.legend')).map(box)}; }"""


def _distinct_colours(png: bytes) -> int:
    import io

    from PIL import Image

    return len(Image.open(io.BytesIO(png)).convert("RGB").getcolors(maxcolors=1 << 20) or [])


def _check_3d_chart(tab, name, nth=0, walkers=("red", "blue")):
    """The nth 3-D chart is drawn, and each of the `walkers` in it stands at least
    MIN_WALKER_HEIGHT of the chart's height (the chart element's bounding box); `walkers` are
    colour names, or ``'together'`` for walkers overlaid on one another."""
    chart = tab.locator(CHART_3D).nth(nth)
    chart.locator("canvas").first.wait_for(state="visible", timeout=30000)
    chart.scroll_into_view_if_needed()
    tab.wait_for_timeout(800)  # let WebGL draw the first frame
    shot = chart.screenshot(path=str(ARTIFACTS / f"chart3d_{name}.png"))
    colours = _distinct_colours(shot)
    skeleton = _skeleton_pixels(shot)
    assert colours > 50, f"{name}: the 3-D chart looks blank ({colours} distinct colours)"
    assert skeleton > 100, f"{name}: no skeleton drawn in the 3-D chart ({skeleton} skeleton pixels)"
    boxes = chart.evaluate(_BOXES)
    heights = walker_heights(shot, columns=(boxes["scene"][0], boxes["scene"][2]), exclude=boxes["legends"])
    MEASURES.setdefault("walker height (share of the chart's height)", {})[name] = heights
    print(f"{name}: walkers stand " + ", ".join(f"{c} {h:.0%}" for c, h in heights.items())
          + " of the chart's height")
    for colour in walkers:
        assert colour in heights, f"{name}: no {colour} walker in the 3-D chart ({heights})"
        assert heights[colour] >= MIN_WALKER_HEIGHT, \
            f"{name}: the {colour} walker stands {heights[colour]:.0%} of its chart's height"


#: Seconds an animation plays while its frames are counted.
PLAY_SECONDS = 2.0
#: How the page fixture records a promise rejected without a reason. Pause interrupts Play:
#: plotly.js then rejects the promise of Play's ``Plotly.animate`` call (its last queued frame's
#: ``onInterrupt``) with no reason, and plotly's own buttons do not catch it.
BARE_REJECTION = "undefined () "


def _pause(tab, chart):
    """Press Pause; forget the rejection of the interrupted Play that plotly.js leaves uncaught."""
    known = len(tab.js_errors)
    chart.get_by_text("Pause").first.click()
    tab.wait_for_timeout(300)
    tab.js_errors[known:] = [e for e in tab.js_errors[known:] if e != BARE_REJECTION]


def _check_animation_plays(tab, name, nth=0):
    """Press Play on a 3-D chart: its frames advance (the slider moves, the picture changes), the
    camera stays where it was; the frames drawn per second are measured and returned."""
    chart = tab.locator(CHART_3D).nth(nth)
    chart.scroll_into_view_if_needed()
    state = "el => JSON.stringify([el._fullLayout.scene.camera.eye, el._fullLayout.sliders[0].active])"
    before_state, before = json.loads(chart.evaluate(state)), chart.screenshot()
    drawn = play_and_count(tab, chart, PLAY_SECONDS)
    fps = drawn / PLAY_SECONDS
    after = chart.screenshot(path=str(ARTIFACTS / f"chart3d_{name}_playing.png"))
    after_state = json.loads(chart.evaluate(state))
    _pause(tab, chart)
    MEASURES.setdefault("frames drawn per second while playing", {})[name] = round(fps, 1)
    print(f"{name}: {drawn} animation frames drawn in {PLAY_SECONDS:g} s of play ({fps:.1f} per second)")
    assert drawn >= 3 and after_state[1] != before_state[1], f"{name}: the frames did not advance ({drawn})"
    assert after != before, f"{name}: nothing moved after Play"
    assert after_state[0] == before_state[0], f"{name}: the camera moved while playing"
    return fps


def _screenshot_whole_page(tab, path):
    """Streamlit scrolls inside its main block: grow the viewport to the content, then shoot."""
    height = tab.evaluate("() => document.querySelector('[data-testid=\"stMain\"]').scrollHeight")
    size = tab.viewport_size
    tab.set_viewport_size({"width": size["width"], "height": min(int(height) + 50, 9000)})
    tab.wait_for_timeout(700)
    tab.screenshot(path=str(path))
    tab.set_viewport_size(size)


def _no_exception(tab, name):
    errors = tab.locator('[data-testid="stException"]')
    assert errors.count() == 0, f"{name}: {errors.first.inner_text()}"


def test_every_page_renders(app_url, page):
    """Open Home from its link, then every page from the sidebar as a user does; check and shoot each;
    finally upload a corrupt file on Home."""
    ARTIFACTS.mkdir(exist_ok=True)
    start = time.monotonic()
    page.goto(f"{app_url}/?ref=synthetic")
    heading(page, PAGES[""][0]).wait_for(timeout=60000)
    page.locator(CHART_3D).first.locator("canvas").first.wait_for(state="visible", timeout=60000)
    wait_idle(page)
    times = {"home (first load)": time.monotonic() - start - 0.5}
    for path in list(PAGES)[1:] + [""]:
        name = path or "home"
        times[name] = open_from_sidebar(page, path)
        assert urllib.parse.urlparse(page.url).path.strip("/") == path, f"{page.url} is not the {name} page"
        _no_exception(page, name)
        if PAGES[path][2] == "3d":
            _check_3d_chart(page, name, walkers=WALKERS[path])
        if path == "attributes":
            _check_animation_plays(page, name)
        _screenshot_whole_page(page, ARTIFACTS / f"page_{name}.png")
    MEASURES["seconds from a sidebar click to the drawn page"] = {k: round(v, 2) for k, v in times.items()}
    print("seconds to open each page: " + ", ".join(f"{name} {secs:.2f}" for name, secs in times.items()))

    # back on Home: a corrupt upload shows the reader's message and keeps the synthetic target
    page.get_by_role("tab", name="Upload").click()
    page.locator('[data-testid="stFileUploaderDropzoneInput"]').set_input_files(
        files=[{"name": "broken.bvh", "mimeType": "application/octet-stream",
                "buffer": b"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n"}])
    error = page.locator('[data-testid="stAlert"]', has_text="Upload refused")
    error.wait_for(timeout=30000)
    assert "broken.bvh" in error.inner_text() and "stays 'synthetic'" in error.inner_text()
    _no_exception(page, "home after a bad upload")
    page.locator(CHART_3D).first.wait_for(state="visible")  # the rest of the page is still there
    _screenshot_whole_page(page, ARTIFACTS / "page_home_bad_upload.png")
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"


def test_fit_page_runs_a_short_fit_plays_it_and_opens_the_fitted_walk(app_url, page):
    """A short fit: its search animation plays, the walks compared stand tall and play, and
    "Open the fitted walk in Ankle path" draws the fitted curves over the reference's ankles."""
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(f"{app_url}/fit?iterations=60&seed=3&ref=synthetic")
    heading(page, PAGES["fit"][0]).wait_for(timeout=60000)
    wait_idle(page)
    page.get_by_role("button", name="Run the fit").click()
    page.get_by_text("iterations/s").first.wait_for(timeout=60000)
    wait_idle(page)
    _no_exception(page, "fit")
    assert "60 iterations" in page.locator('[data-testid="stAlert"]').first.inner_text()
    query = urllib.parse.parse_qs(urllib.parse.urlparse(page.url).query)
    assert query.get("iterations") == ["60"] and query.get("seed") == ["3"], page.url  # a shareable link
    _check_3d_chart(page, "fit_search", nth=0, walkers=("together", "red"))   # overlaid at K2
    _check_search_plays(page)
    _check_3d_chart(page, "fit", nth=1)
    _check_animation_plays(page, "fit", nth=1)
    _screenshot_whole_page(page, ARTIFACTS / "page_fit_result.png")

    link = page.get_by_role("link", name="Open the fitted walk in Ankle path")
    linked = urllib.parse.parse_qs(urllib.parse.urlparse(link.get_attribute("href")).query)
    start = time.monotonic()
    link.click()
    heading(page, PAGES["ankle-path"][0]).wait_for(timeout=30000)
    page.locator(".js-plotly-plot").first.wait_for(state="visible", timeout=30000)
    wait_idle(page)
    MEASURES["seconds from 'Open the fitted walk in Ankle path' to the drawn page"] = \
        round(time.monotonic() - start - 0.5, 2)
    _no_exception(page, "ankle path of the fitted walk")
    opened = urllib.parse.parse_qs(urllib.parse.urlparse(page.url).query)
    assert all(opened.get(name) == linked[name] for name in linked), (page.url, linked)
    _check_fitted_curves(page, {name: float(values[0]) for name, values in opened.items() if name != "ref"})
    _screenshot_whole_page(page, ARTIFACTS / "page_ankle-path_fitted.png")
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"


def _check_search_plays(tab):
    """Play the search animation: the slider and the objective curve's marker advance together."""
    chart = tab.locator(CHART_3D).first
    chart.scroll_into_view_if_needed()
    marker = """el => { const t = el._fullData.findIndex(d => d.name === 'shown on the left');
                        return [el._fullLayout.sliders[0].active, el._fullData[t].x[0]]; }"""
    before = chart.evaluate(marker)
    chart.get_by_text("Play").first.click()
    tab.wait_for_timeout(2500)
    after = chart.evaluate(marker)
    _pause(tab, chart)
    chart.screenshot(path=str(ARTIFACTS / "chart3d_fit_search_playing.png"))
    assert before == [0, 0] and after[0] > 2, f"the search animation did not advance ({before} -> {after})"
    assert after[1] > 0, f"the objective's marker did not move ({before} -> {after})"


def _check_fitted_curves(tab, values):
    """The Ankle path chart draws the curves of the linked walk (computed here with walkfit.mocap._swing)."""
    import numpy as np

    from walkfit.mocap import compare_swings, synthetic_reference
    from walkfit.walk import VECTOR_NAMES, default_attributes

    ref = synthetic_reference(seed=0)                       # the session's walk: the link has no ref
    vector = np.array([values[name] for name in VECTOR_NAMES])
    expected = compare_swings(vector, ref)["left"].control_points
    default = compare_swings(default_attributes(ref.skeleton), ref)["left"].control_points
    drawn = tab.locator(".js-plotly-plot").first.evaluate(
        """el => [1, 2].map(k => { const t = el._fullData.find(d => d.name === 'control polygon ' + k);
                                  return [Array.from(t.x), Array.from(t.y)]; })""")
    for k, (xs, ys) in enumerate(drawn):
        assert np.allclose(np.c_[xs, ys], expected[k], atol=1e-9), f"control polygon {k + 1}"
    assert not np.allclose(expected, default, atol=1e-3), "the fitted walk is the default one"


def test_cmu_style_one_click_and_fig7(app_url, page, cmu_dir):
    """A CMU style is one click away; the Mocap page then overlays the recorded and LOA1 skeletons."""
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(app_url)
    heading(page, PAGES[""][0]).wait_for(timeout=60000)
    wait_idle(page)
    page.get_by_role("tab", name="CMU trial").click()
    page.get_by_role("button", name="07_01 · normal").click()
    page.locator('[data-testid="stSidebar"]', has_text="cmu:07_01").wait_for(timeout=60000)
    wait_idle(page)
    open_from_sidebar(page, "mocap")
    _no_exception(page, "mocap 07_01")
    assert page.get_by_text("recorded skeleton").count() > 0
    _check_3d_chart(page, "mocap_07_01", walkers=WALKERS["mocap"])   # the recorded skeleton is grey
    _screenshot_whole_page(page, ARTIFACTS / "page_mocap_07_01.png")
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"


def _long_table2_link(app_url) -> str:
    """The Experiments page set for a Table 2 run of a minute or more: the largest runs and
    iterations, every schedule, and, when the CMU clips are here, the four styles as well. The
    current reference walk is the synthetic one, so that it is none of the four styles (the app
    opens on 07_01, and Table 2 refuses a clip named twice)."""
    from walkfit.mocap import DEFAULT_STYLES

    clips = ["current reference walk"]
    if find_cmu_dir() is not None:
        clips += [f"{trial} ({style})" for style, trial in DEFAULT_STYLES.items()]
    query = {"ref": "synthetic", "t2_runs": 10, "t2_iterations": 1500,
             "t2_schedules": ["cos", "power", "linear", "tanh"], "t2_clips": clips}
    return f"{app_url}/experiments?{urllib.parse.urlencode(query, doseq=True)}"


def test_a_long_run_does_not_block_another_session(app_url, browser):
    """While one session runs a Table 2 grid, another opens and draws a page before it ends; the
    first then stops its run from the status widget, as a user can."""
    first = browser.new_context(viewport=VIEWPORT).new_page()
    second = browser.new_context(viewport=VIEWPORT).new_page()
    try:
        first.goto(_long_table2_link(app_url))
        heading(first, PAGES["experiments"][0]).wait_for(timeout=60000)
        wait_idle(first)
        # the stored Table 2 and optimiser comparison (one in a hidden tab): wait until both are there
        first.locator('[data-testid="stDataFrame"]').nth(1).wait_for(state="attached", timeout=60000)
        stored_tables = first.locator('[data-testid="stDataFrame"]').count()
        second.goto(app_url)
        heading(second, PAGES[""][0]).wait_for(timeout=60000)
        wait_idle(second)
        first.get_by_role("button", name="Run Table 2").click()
        first.locator('[data-testid="stProgress"]').first.wait_for(timeout=30000)
        open_from_sidebar(second, "schedules")
        _no_exception(second, "schedules")
        assert first.locator('[data-testid="stProgress"]').count() > 0, \
            "the other session's run ended before this page was drawn: the check proves nothing"
        assert first.locator('[data-testid="stDataFrame"]').count() == stored_tables
        first.locator('[data-testid="stStatusWidget"]').get_by_role("button", name="Stop").click()
        wait_idle(first)
        _no_exception(first, "experiments")
        assert first.locator('[data-testid="stDataFrame"]').count() == stored_tables, \
            "the stopped run finished"
        heading(first, PAGES["experiments"][0]).wait_for(timeout=10000)
    finally:
        first.context.close()
        second.context.close()


#: The window of a classroom laptop: a control and the picture it changes fit in its first screen.
SMALL_VIEWPORT = {"width": 1280, "height": 720}


def _inside_first_screen(box, height=SMALL_VIEWPORT["height"]) -> bool:
    return box is not None and box["y"] >= 0 and box["y"] + box["height"] <= height


def test_controls_and_their_pictures_share_the_first_screen(app_url, browser):
    """At 1280 x 720, Walk attributes shows its first attribute slider and the whole 3-D walker
    (its colour's pixels, head to feet, inside the window), and Ankle path its first slider and
    its chart's plotting area, without scrolling."""
    tab = browser.new_context(viewport=SMALL_VIEWPORT).new_page()
    try:
        tab.goto(f"{app_url}/attributes")
        heading(tab, PAGES["attributes"][0]).wait_for(timeout=60000)
        tab.locator(CHART_3D).first.locator("canvas").first.wait_for(state="visible", timeout=60000)
        wait_idle(tab)
        tab.wait_for_timeout(800)
        slider = tab.locator('[data-testid="stMain"] [data-testid="stSlider"]').first
        assert _inside_first_screen(slider.bounding_box()), slider.bounding_box()
        chart = tab.locator(CHART_3D).first
        scene = chart.locator('div[id^="scene"]').first.bounding_box()
        shot = tab.screenshot(path=str(ARTIFACTS / "first_screen_attributes.png"))
        heights = walker_heights(shot, columns=(scene["x"], scene["x"] + scene["width"]))
        assert heights.get("red", 0) >= 0.3, f"the walker is not on the first screen ({heights})"
        import numpy as np
        mask = _colour_mask(shot, SKELETON_RGB["red"])
        mask[:, :int(scene["x"])] = False
        rows = np.flatnonzero(mask.sum(axis=1) >= 2)
        assert rows[-1] < SMALL_VIEWPORT["height"] - 5, "the walker's feet are below the first screen"

        tab.goto(f"{app_url}/ankle-path")
        heading(tab, PAGES["ankle-path"][0]).wait_for(timeout=60000)
        tab.locator(".js-plotly-plot").first.wait_for(state="visible", timeout=60000)
        wait_idle(tab)
        slider = tab.locator('[data-testid="stMain"] [data-testid="stSlider"]').first
        plot_area = tab.locator(".js-plotly-plot").first.locator(".nsewdrag").first.bounding_box()
        assert _inside_first_screen(slider.bounding_box()), slider.bounding_box()
        assert _inside_first_screen(plot_area), plot_area
    finally:
        tab.context.close()


#: Text of Walk attributes' "In the code" note.
CODE_NOTE = "walkfit.walk.leg_ik"


def test_presentation_mode_hides_the_code_notes_and_stays_in_the_link(app_url, browser):
    tab = browser.new_context(viewport=SMALL_VIEWPORT).new_page()
    try:
        for present in (False, True):
            tab.goto(f"{app_url}/attributes" + ("?present=true" if present else ""))
            heading(tab, PAGES["attributes"][0]).wait_for(timeout=60000)
            tab.locator(CHART_3D).first.wait_for(state="visible", timeout=60000)
            wait_idle(tab)
            note = tab.locator('[data-testid="stMain"]').get_by_text(CODE_NOTE, exact=False)
            if present:   # folded: an "In the code" expander, its text not shown
                expander = tab.locator('[data-testid="stExpander"]', has_text="In the code")
                assert expander.count() >= 1, "no 'In the code' expander in presentation mode"
                assert note.count() == 0 or not note.first.is_visible(), "the code note is shown"
            else:
                assert note.count() >= 1 and note.first.is_visible(), "the code note is not shown"
            query = urllib.parse.parse_qs(urllib.parse.urlparse(tab.url).query)
            assert (query.get("present") == ["true"]) == present, tab.url
        # the toggle switches it off again, and the note shows
        tab.locator('[data-testid="stSidebar"]').get_by_text("Presentation mode").click()
        wait_idle(tab)
        assert tab.locator('[data-testid="stMain"]').get_by_text(CODE_NOTE, exact=False).first.is_visible()
        assert "present" not in urllib.parse.parse_qs(urllib.parse.urlparse(tab.url).query), tab.url
    finally:
        tab.context.close()


def test_screenshots_of_every_page_in_both_modes(app_url, browser):
    """Every page at 1280 x 720, normal and presentation mode, into artifacts/ (to be looked at);
    each runs without an exception."""
    ARTIFACTS.mkdir(exist_ok=True)
    tab = browser.new_context(viewport=SMALL_VIEWPORT).new_page()
    try:
        for present in (False, True):
            for path, (title, _, shows) in PAGES.items():
                tab.goto(f"{app_url}/{path}" + ("?present=true" if present else ""))
                heading(tab, title).wait_for(timeout=60000)
                if shows is not None:
                    tab.locator(".js-plotly-plot").first.wait_for(state="visible", timeout=60000)
                wait_idle(tab)
                tab.wait_for_timeout(500)
                name = path or "home"
                _no_exception(tab, f"{name} (presentation {present})")
                mode = "presentation" if present else "normal"
                tab.screenshot(path=str(ARTIFACTS / f"screen_{name}_{mode}.png"))
    finally:
        tab.context.close()


#: Fresh sessions the link test opens (the address bar kept the old link in 2 of 3 of them).
FRESH_SESSIONS = 3


def _link_query(tab) -> dict:
    return urllib.parse.parse_qs(urllib.parse.urlparse(tab.url).query)


def test_ticking_extensions_puts_them_in_the_link_in_every_fresh_session(app_url, browser):
    """Each session ticks one extension as soon as its box shows (the page may still be running),
    a second one once the page is idle, then unticks the first: the link follows every tick."""
    from walkfit.walk._extensions import EXTENSIONS

    first, second = EXTENSIONS[1], EXTENSIONS[2]
    for session in range(FRESH_SESSIONS):
        tab = browser.new_context(viewport=VIEWPORT).new_page()
        try:
            tab.goto(f"{app_url}/misses?ref=cmu:07_01")
            boxes = {ext.name: tab.locator('[data-testid="stMain"] [data-testid="stCheckbox"]',
                                           has_text=ext.label).first for ext in (first, second)}
            boxes[first.name].locator("label").first.click(timeout=60000)
            wait_idle(tab, timeout_ms=60000)
            boxes[second.name].locator("label").first.click()
            wait_idle(tab, timeout_ms=60000)
            for ext in (first, second):
                assert boxes[ext.name].get_by_role("checkbox").is_checked(), \
                    f"session {session}: {ext.label} not ticked"
                assert _link_query(tab).get(f"ext_{ext.name}") == ["true"], \
                    f"session {session}: {ext.label} ticked, but the link is {tab.url}"
            boxes[first.name].locator("label").first.click()
            wait_idle(tab, timeout_ms=60000)
            query = _link_query(tab)
            assert f"ext_{first.name}" not in query and query.get(f"ext_{second.name}") == ["true"], \
                f"session {session}: {first.label} unticked, but the link is {tab.url}"
        finally:
            tab.context.close()


def test_a_chart_stays_on_the_page_and_takes_the_new_figure(app_url, browser):
    """ui.charts' component: a slider press updates the same chart element (Plotly.react into the
    same div; the 3-D scene keeps its WebGL canvas) with the new walk, and a side view too."""
    tab = browser.new_context(viewport=VIEWPORT).new_page()
    try:
        tab.goto(f"{app_url}/attributes?ref=cmu:07_01")
        chart = tab.locator(CHART_3D).first
        chart.locator("canvas").first.wait_for(state="visible", timeout=60000)
        wait_idle(tab, timeout_ms=60000)
        side = tab.locator('[data-testid="stMain"] .js-plotly-plot', has_text="K2:").first
        before = [c.evaluate("el => { el._wfKept = true; el._wfCanvas = el.querySelector('canvas'); "
                             "return JSON.stringify(el.data); }") for c in (chart, side)]
        slider = tab.locator('[data-testid="stMain"] [data-testid="stSlider"]', has_text="Step Length")
        slider.get_by_role("slider").first.press("ArrowRight")
        wait_idle(tab, timeout_ms=60000)
        for c, old, name in zip((chart, side), before, ("the 3-D walk", "the K2 view")):
            kept, new = c.evaluate("el => [el._wfKept === true, JSON.stringify(el.data)]")
            assert kept, f"{name} was replaced by a new element"
            assert new != old, f"{name} still shows the old walk"
        assert chart.evaluate("el => el.querySelector('canvas') === el._wfCanvas"), "a new WebGL canvas"
    finally:
        tab.context.close()


def test_charts_fall_back_to_plotly_chart(browser, tmp_path):
    """With WALKFIT_CHARTS=plotly_chart the pages draw with st.plotly_chart, and a slider press
    still shows the new walk (in a new chart element)."""
    env = dict(os.environ, PYTHONPATH=str(REPO), WALKFIT_CHARTS="plotly_chart")
    with running_app(REPO, env, tmp_path / "streamlit.log") as url:
        tab = browser.new_context(viewport=VIEWPORT).new_page()
        try:
            tab.goto(f"{url}/attributes?ref=cmu:07_01")
            chart = tab.locator(f'[data-testid="stPlotlyChart"] {CHART_3D}').first
            chart.locator("canvas").first.wait_for(state="visible", timeout=60000)
            wait_idle(tab, timeout_ms=60000)
            assert tab.locator(".walkfit-chart").count() == 0, "the component drew a chart"
            old = chart.evaluate("el => JSON.stringify(el.data)")
            slider = tab.locator('[data-testid="stMain"] [data-testid="stSlider"]', has_text="Step Length")
            slider.get_by_role("slider").first.press("ArrowRight")
            wait_idle(tab, timeout_ms=60000)
            chart.locator("canvas").first.wait_for(state="visible", timeout=60000)
            assert chart.evaluate("el => JSON.stringify(el.data)") != old, "the 3-D walk did not change"
        finally:
            tab.context.close()
