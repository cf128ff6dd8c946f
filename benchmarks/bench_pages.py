"""Time to open each page of the app: on the server (Streamlit's AppTest), or in a browser.

    python benchmarks/bench_pages.py [--runs 3]
    python benchmarks/bench_pages.py --browser [--runs 3] [--app-dir DIR]

Without ``--browser``: the server's share of opening a page, the median of N warm runs of each
page's script. With ``--browser``: what a user waits for, in headless Chromium (Debian's
``/usr/bin/chromium``, software WebGL) at a 1400 x 1000 window: the first load of the app, then
N rounds of clicking every page in the sidebar, each timed from the click until the page's title
and charts are drawn and Streamlit is idle (``benchmarks/browser_app.py``, as ``tests/test_browser.py``
times them); and the animation frames drawn per second while the Walk attributes page's 3-D walk
plays. ``--app-dir`` runs another checkout's app with the same driver, to compare two versions in
one sitting.
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from browser_app import app_dir_option, checked_app_dir  # beside this script (benchmarks/)

from walkfit.mocap import SHARED_CLIP_FOLDER

REPO = Path(__file__).resolve().parents[1]
PAGES = ("home", "attributes", "ankle_path", "mocap", "schedules", "fit", "misses", "experiments")
PLAY_SECONDS = 2.0


def server_times(runs: int) -> None:
    from streamlit.testing.v1 import AppTest

    start = time.perf_counter()
    at = AppTest.from_file(str(REPO / "app.py"), default_timeout=120).run()
    print(f"{'first run of app.py (imports)':32s} {time.perf_counter() - start:.2f} s")
    for page in PAGES:
        times = []
        for _ in range(runs):
            at.switch_page(f"app_pages/{page}.py")
            t = time.perf_counter()
            at.run()
            times.append(time.perf_counter() - t)
            if at.exception:
                raise SystemExit(f"{page}: {at.exception[0].message}")
        print(f"{page:32s} {statistics.median(times):.2f} s median "
              f"(runs {', '.join(f'{x:.2f}' for x in times)})")


def browser_times(runs: int, app_dir: Path) -> None:
    from browser_app import (
        CHART_3D,
        CHROMIUM,
        CHROMIUM_ARGS,
        VIEWPORT,
        open_from_sidebar,
        play_and_count,
        running_app,
        wait_drawn,
    )
    from browser_app import PAGES as URL_PAGES  # beside this script (benchmarks/)
    from playwright.sync_api import sync_playwright

    env = dict(os.environ, PYTHONPATH=str(app_dir))
    if (SHARED_CLIP_FOLDER / "07_01.bvh").is_file():   # the app of another checkout reads these too
        env["WALKFIT_MOCAP_DIR"] = str(SHARED_CLIP_FOLDER)
    order = list(URL_PAGES)[1:] + [""]
    times = {path: [] for path in order}
    fps = []
    with tempfile.TemporaryDirectory() as tmp, running_app(app_dir, env, Path(tmp) / "log") as url, \
            sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        tab = chromium.new_page(viewport=VIEWPORT)
        start = time.monotonic()
        tab.goto(url)
        wait_drawn(tab, "", timeout_ms=120000)
        print(f"{'first load of the app (home)':32s} {time.monotonic() - start - 0.5:.2f} s")
        for _ in range(runs):
            for path in order:
                times[path].append(open_from_sidebar(tab, path))
                if path == "attributes":
                    chart = tab.locator(CHART_3D).first
                    fps.append(play_and_count(tab, chart, PLAY_SECONDS) / PLAY_SECONDS)
                    chart.get_by_text("Pause").first.click()
        chromium.close()
    for path in order:
        print(f"{path or 'home':32s} {statistics.median(times[path]):.2f} s median "
              f"(runs {', '.join(f'{x:.2f}' for x in times[path])})")
    print(f"{'attributes: 3-D frames drawn/s':32s} {statistics.median(fps):.1f} median "
          f"(runs {', '.join(f'{x:.1f}' for x in fps)})")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per page (default 3)")
    parser.add_argument("--browser", action="store_true", help="time pages in headless Chromium")
    app_dir_option(parser, "with --browser: the checkout whose app.py to run (default this one)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    app_dir = checked_app_dir(parser, args.app_dir)
    if args.browser:
        browser_times(args.runs, app_dir)
    else:
        server_times(args.runs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
