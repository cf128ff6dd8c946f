"""Driving the app in Debian's Chromium: start ``streamlit run app.py``, open pages, time them.

Shared by ``tests/test_browser.py`` and ``benchmarks/bench_pages.py --browser``, so the test and
the benchmark time a page the same way: from the sidebar click until the page's title, its
first plotly chart and (for a 3-D page) its WebGL canvas are shown and Streamlit has stopped
running the script.
"""
from __future__ import annotations

import contextlib
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
#: The window of the issue's checks (a teacher's browser on a projector).
VIEWPORT = {"width": 1400, "height": 1000}

#: url path -> (title text on the page, sidebar link, what it shows on opening: '3d' a 3-D
#: skeleton chart, '2d' plotly charts only, None no chart until something is run)
PAGES = {
    "": ("walkfit: fitting a procedural walk", "Home", "3d"),
    "attributes": ("Walk attributes", "Walk attributes", "3d"),
    "ankle-path": ("Ankle path", "Ankle path", "2d"),
    "mocap": ("Mocap and key frames", "Mocap and key frames", "3d"),
    "schedules": ("Cooling schedules", "Cooling schedules", "2d"),
    "fit": ("Fit the procedural walk", "Fit", None),
    "misses": ("What the model misses", "What the model misses", "3d"),
    "experiments": ("Experiments", "Experiments", None),
}
#: A plotly chart holding a 3-D (gl3d) scene.
CHART_3D = '.js-plotly-plot:has(div[id^="scene"])'
#: Seconds without Streamlit's running indicator after which a page counts as drawn.
QUIET_SECONDS = 0.5



def app_dir_option(parser, help_text: str = "the checkout whose app.py to run (default this one)"):
    """Add ``--app-dir DIR`` to a benchmark's parser: another checkout's app, run by the same
    driver, so that two versions can be timed in one sitting."""
    parser.add_argument("--app-dir", type=Path, default=Path(__file__).resolve().parents[1], help=help_text)


def checked_app_dir(parser, app_dir: Path) -> Path:
    """``app_dir`` resolved, or the parser's error when it holds no ``app.py``."""
    if not (app_dir / "app.py").is_file():
        parser.error(f"--app-dir: no app.py in {app_dir}")
    return app_dir.resolve()


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@contextlib.contextmanager
def running_app(repo: Path, env: dict, log_path: Path, timeout: float = 60.0):
    """``streamlit run app.py`` in `repo` on a free port; yields its URL, stops it on exit.

    Raises RuntimeError with the end of the log when the server does not become healthy.
    """
    port = free_port()
    with open(log_path, "w") as log:
        proc = subprocess.Popen(
            [sys.executable, "-m", "streamlit", "run", "app.py", "--server.headless", "true",
             "--server.port", str(port), "--server.address", "127.0.0.1",
             "--browser.gatherUsageStats", "false", "--server.fileWatcherType", "none"],
            cwd=repo, stdout=log, stderr=subprocess.STDOUT, env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + timeout
        while True:
            try:
                with urllib.request.urlopen(f"{url}/_stcore/health", timeout=2) as resp:
                    if resp.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"streamlit did not become healthy; log:\n{log_path.read_text()[-3000:]}")
            time.sleep(0.3)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


def wait_idle(tab, timeout_ms=30000):
    """Wait until Streamlit has finished running the script (no running indicator for QUIET_SECONDS)."""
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
        elif now - quiet_since > QUIET_SECONDS:
            return
        time.sleep(0.1)
    raise AssertionError("the app kept running for longer than the timeout")


def heading(tab, title):
    """The page's own title (an h1 in the main block; the sidebar holds the same words)."""
    return tab.locator('[data-testid="stMain"] h1', has_text=title).first


def wait_drawn(tab, path, timeout_ms=30000):
    """Wait until page `path` shows its title, its charts (by PAGES) and Streamlit is idle."""
    title, _, shows = PAGES[path]
    heading(tab, title).wait_for(timeout=timeout_ms)
    if shows is not None:
        tab.locator(".js-plotly-plot").first.wait_for(state="visible", timeout=timeout_ms)
    if shows == "3d":
        tab.locator(CHART_3D).first.locator("canvas").first.wait_for(state="visible", timeout=timeout_ms)
    wait_idle(tab)


def play_and_count(tab, chart, seconds: float) -> int:
    """Press Play on `chart` and count its animation frames ('plotly_animatingframe' events, one
    per frame drawn) for `seconds`; the animation keeps playing."""
    chart.evaluate("el => { el._wfFrames = 0; "
                   "el.on('plotly_animatingframe', () => { el._wfFrames += 1; }); }")
    chart.get_by_text("Play").first.click()
    tab.wait_for_timeout(seconds * 1000)
    return chart.evaluate("el => el._wfFrames")


def open_from_sidebar(tab, path) -> float:
    """Click the page's sidebar link, wait until it has run and drawn; returns the seconds taken."""
    start = time.monotonic()
    tab.locator('[data-testid="stSidebarNav"]').get_by_text(PAGES[path][1], exact=True).click()
    wait_drawn(tab, path)
    return time.monotonic() - start - QUIET_SECONDS
