"""The app in a real browser: Debian's Chromium driven by Playwright against ``streamlit run app.py``.

Opens every page, checks that it ran without an exception, that its plotly charts were drawn and
that the 3-D skeleton charts rendered into a WebGL canvas holding the skeleton's colours (not a
blank canvas), runs a short fit on the Fit page, and saves a screenshot of each page under
``artifacts/`` (ignored by git) to be looked at.
"""
from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request
from pathlib import Path

import pytest
from conftest import find_cmu_dir

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[1]
ARTIFACTS = REPO / "artifacts"
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

#: url path -> (title text on the page, sidebar link, what it shows on opening: '3d' a 3-D
#: skeleton chart, '2d' plotly charts only, None no chart until something is run)
PAGES = {
    "": ("walkfit: fitting a procedural walk", "Home", "3d"),
    "attributes": ("Walk attributes", "Walk attributes", "3d"),
    "ankle-path": ("Ankle path", "Ankle path", "2d"),
    "mocap": ("Mocap and key frames", "Mocap and key frames", "3d"),
    "schedules": ("Cooling schedules", "Cooling schedules", "2d"),
    "fit": ("Fit the procedural walk", "Fit", None),
    "experiments": ("Experiments", "Experiments", None),
}
#: A plotly chart holding a 3-D (gl3d) scene.
CHART_3D = '.js-plotly-plot:has(div[id^="scene"])'
#: Skeleton colours of walkfit.plotting.skeleton3d (procedural red, mocap blue), RGB.
SKELETON_RGB = ((0xD6, 0x27, 0x28), (0x1F, 0x77, 0xB4))


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="module")
def app_url(tmp_path_factory):
    if not CHROMIUM.is_file():
        pytest.skip("browser test needs Debian's Chromium at /usr/bin/chromium (apt-get install chromium)")
    port = _free_port()
    log_path = tmp_path_factory.mktemp("streamlit") / "streamlit.log"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    clips = find_cmu_dir()
    if clips is not None:
        env["WALKFIT_MOCAP_DIR"] = str(clips)  # the CMU styles load from the test clips
    with open(log_path, "w") as log:
        proc = subprocess.Popen(
            [sys.executable, "-m", "streamlit", "run", "app.py", "--server.headless", "true",
             "--server.port", str(port), "--server.address", "127.0.0.1",
             "--browser.gatherUsageStats", "false", "--server.fileWatcherType", "none"],
            cwd=REPO, stdout=log, stderr=subprocess.STDOUT, env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"{url}/_stcore/health", timeout=2) as resp:
                    if resp.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"streamlit did not become healthy; log:\n{log_path.read_text()[-3000:]}")
            time.sleep(0.3)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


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
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    tab = context.new_page()
    errors = []
    # the message alone can be just 'undefined' (a rejected promise without a reason, seen once
    # in a loaded CI run and not reproduced since): keep the error's name and stack too
    tab.on("pageerror", lambda exc: errors.append(f"{exc} ({exc.name}) {exc.stack or ''}"[:2000]))
    tab.js_errors = errors
    yield tab
    context.close()


def _wait_idle(tab, timeout_ms=30000):
    """Wait until Streamlit has finished running the script (no running indicator for 0.5 s)."""
    tab.wait_for_selector('[data-testid="stApp"]', timeout=timeout_ms)
    deadline = time.monotonic() + timeout_ms / 1000
    quiet_since = None
    while time.monotonic() < deadline:
        running = tab.locator('[data-testid="stStatusWidget"]').count() > 0
        now = time.monotonic()
        if running:
            quiet_since = None
        elif quiet_since is None:
            quiet_since = now
        elif now - quiet_since > 0.5:
            return
        time.sleep(0.1)
    raise AssertionError("the app kept running for longer than the timeout")


def _skeleton_pixels(png: bytes) -> int:
    """Pixels close to one of the skeleton colours in a PNG screenshot."""
    import io

    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    count = 0
    for rgb in SKELETON_RGB:
        count += int(np.sum(np.abs(img - np.array(rgb)).sum(axis=-1) < 60))
    return count


def _distinct_colours(png: bytes) -> int:
    import io

    from PIL import Image

    return len(Image.open(io.BytesIO(png)).convert("RGB").getcolors(maxcolors=1 << 20) or [])


def _check_3d_chart(tab, name, nth=0):
    chart = tab.locator(CHART_3D).nth(nth)
    chart.locator("canvas").first.wait_for(state="visible", timeout=30000)
    chart.scroll_into_view_if_needed()
    tab.wait_for_timeout(800)  # let WebGL draw the first frame
    shot = chart.screenshot(path=str(ARTIFACTS / f"chart3d_{name}.png"))
    colours = _distinct_colours(shot)
    skeleton = _skeleton_pixels(shot)
    assert colours > 50, f"{name}: the 3-D chart looks blank ({colours} distinct colours)"
    assert skeleton > 100, f"{name}: no skeleton drawn in the 3-D chart ({skeleton} skeleton pixels)"


def _check_animation_plays(tab, name):
    """Press Play on the first 3-D chart: the skeleton moves and the camera stays where it was."""
    chart = tab.locator(CHART_3D).first
    chart.scroll_into_view_if_needed()
    eye = "el => JSON.stringify(el._fullLayout.scene.camera.eye)"
    before_eye, before = chart.evaluate(eye), chart.screenshot()
    chart.get_by_text("Play").first.click()
    tab.wait_for_timeout(700)
    after_eye, after = chart.evaluate(eye), chart.screenshot(path=str(ARTIFACTS / f"chart3d_{name}_playing.png"))
    assert after != before, f"{name}: nothing moved after Play"
    assert after_eye == before_eye, f"{name}: the camera moved while playing ({before_eye} -> {after_eye})"
    chart.get_by_text("Pause").first.click()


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


def _heading(tab, title):
    """The page's own title (an h1 in the main block; the sidebar holds the same words)."""
    return tab.locator('[data-testid="stMain"] h1', has_text=title).first


def _open_from_sidebar(tab, path):
    """Click the page's sidebar link, wait until it has run and drawn; returns the seconds taken."""
    title, link, shows = PAGES[path]
    start = time.monotonic()
    tab.locator('[data-testid="stSidebarNav"]').get_by_text(link, exact=True).click()
    _heading(tab, title).wait_for(timeout=30000)
    if shows is not None:
        tab.locator(".js-plotly-plot").first.wait_for(state="visible", timeout=30000)
    if shows == "3d":
        tab.locator(CHART_3D).first.locator("canvas").first.wait_for(state="visible", timeout=30000)
    _wait_idle(tab)
    return time.monotonic() - start - 0.5  # less _wait_idle's quiet period


def test_every_page_renders(app_url, page):
    """Open Home from its link, then every page from the sidebar as a user does; check and shoot each;
    finally upload a corrupt file on Home."""
    ARTIFACTS.mkdir(exist_ok=True)
    start = time.monotonic()
    page.goto(app_url)
    _heading(page, PAGES[""][0]).wait_for(timeout=60000)
    page.locator(CHART_3D).first.locator("canvas").first.wait_for(state="visible", timeout=60000)
    _wait_idle(page)
    times = {"home (first load)": time.monotonic() - start - 0.5}
    for path in list(PAGES)[1:] + [""]:
        name = path or "home"
        times[name] = _open_from_sidebar(page, path)
        assert urllib.parse.urlparse(page.url).path.strip("/") == path, f"{page.url} is not the {name} page"
        _no_exception(page, name)
        if PAGES[path][2] == "3d":
            _check_3d_chart(page, name)
        if path == "attributes":
            _check_animation_plays(page, name)
        _screenshot_whole_page(page, ARTIFACTS / f"page_{name}.png")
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


def test_fit_page_runs_a_short_fit(app_url, page):
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(f"{app_url}/fit?iterations=60&seed=3")
    _heading(page, PAGES["fit"][0]).wait_for(timeout=60000)
    _wait_idle(page)
    page.get_by_role("button", name="Run the fit").click()
    page.get_by_text("iterations/s").first.wait_for(timeout=60000)
    _wait_idle(page)
    _no_exception(page, "fit")
    assert "60 iterations" in page.locator('[data-testid="stAlert"]').first.inner_text()
    query = urllib.parse.parse_qs(urllib.parse.urlparse(page.url).query)
    assert query.get("iterations") == ["60"] and query.get("seed") == ["3"], page.url  # a shareable link
    _check_3d_chart(page, "fit")
    _screenshot_whole_page(page, ARTIFACTS / "page_fit_result.png")
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"


def test_cmu_style_one_click_and_fig7(app_url, page, cmu_dir):
    """A CMU style is one click away; the Mocap page then overlays the recorded and LOA1 skeletons."""
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(app_url)
    _heading(page, PAGES[""][0]).wait_for(timeout=60000)
    _wait_idle(page)
    page.get_by_role("tab", name="CMU trial").click()
    page.get_by_role("button", name="07_01 · normal").click()
    page.locator('[data-testid="stSidebar"]', has_text="cmu:07_01").wait_for(timeout=60000)
    _wait_idle(page)
    _open_from_sidebar(page, "mocap")
    _no_exception(page, "mocap 07_01")
    assert page.get_by_text("recorded skeleton").count() > 0
    _check_3d_chart(page, "mocap_07_01")
    _screenshot_whole_page(page, ARTIFACTS / "page_mocap_07_01.png")
    assert not page.js_errors, f"JavaScript errors {page.js_errors}"


def test_a_long_run_does_not_block_another_session(app_url, browser):
    """While one session runs a Table 2 grid, another opens and draws a page before it ends."""
    first = browser.new_context(viewport={"width": 1400, "height": 1000}).new_page()
    second = browser.new_context(viewport={"width": 1400, "height": 1000}).new_page()
    try:
        first.goto(f"{app_url}/experiments?t2_runs=10&t2_iterations=1500&t2_schedules=cos"
                   "&t2_schedules=power&t2_schedules=linear&t2_schedules=tanh")
        _heading(first, PAGES["experiments"][0]).wait_for(timeout=60000)
        _wait_idle(first)
        second.goto(app_url)
        _heading(second, PAGES[""][0]).wait_for(timeout=60000)
        _wait_idle(second)
        first.get_by_role("button", name="Run Table 2").click()
        first.locator('[data-testid="stProgress"]').first.wait_for(timeout=30000)
        _open_from_sidebar(second, "schedules")
        assert first.locator('[data-testid="stProgress"]').count() > 0, \
            "the other session's run ended before this page was drawn: the check proves nothing"
        assert first.locator('[data-testid="stDataFrame"]').count() == 0
        first.locator('[data-testid="stDataFrame"]').first.wait_for(timeout=180000)
        _no_exception(first, "experiments")
        _no_exception(second, "schedules")
    finally:
        first.context.close()
        second.context.close()
