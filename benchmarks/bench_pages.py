"""Time to run each page of the app on the server (Streamlit's AppTest, warm), median of N runs.

    python benchmarks/bench_pages.py [--runs 3]

This is the server's share of opening a page; the browser's share (Streamlit's JavaScript and
plotly's WebGL drawing) comes on top. ``python -m pytest tests/test_browser.py -s -q`` prints the
seconds from a sidebar click to the drawn page in headless Chromium.
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from streamlit.testing.v1 import AppTest

REPO = Path(__file__).resolve().parents[1]
PAGES = ("home", "attributes", "ankle_path", "mocap", "schedules", "fit", "experiments")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per page (default 3)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    start = time.perf_counter()
    at = AppTest.from_file(str(REPO / "app.py"), default_timeout=120).run()
    print(f"{'first run of app.py (imports)':32s} {time.perf_counter() - start:.2f} s")
    for page in PAGES:
        times = []
        for _ in range(args.runs):
            at.switch_page(f"app_pages/{page}.py")
            t = time.perf_counter()
            at.run()
            times.append(time.perf_counter() - t)
            if at.exception:
                raise SystemExit(f"{page}: {at.exception[0].message}")
        print(f"{page:32s} {statistics.median(times):.2f} s median "
              f"(runs {', '.join(f'{x:.2f}' for x in times)})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
