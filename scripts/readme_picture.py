"""The README's picture: the Fit page after a run on 07_01, at 1280 x 1750, in headless Chromium.

    python scripts/readme_picture.py [--out docs/images/fit.png]

Starts ``streamlit run app.py`` on a free port, opens ``/fit?ref=cmu:07_01``, presses *Run the
fit*, waits until the run is drawn and the app is idle, and saves a screenshot of the window: the
settings, the objective curve and the walks compared. Needs the test extra (Playwright) and
Debian's Chromium (``/usr/bin/chromium``), as the browser tests do.
"""
from __future__ import annotations

import argparse
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_healthy(url: str, proc: subprocess.Popen, timeout: float = 90.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SystemExit("streamlit stopped before it answered")
        try:
            with urllib.request.urlopen(f"{url}/_stcore/health", timeout=2) as response:
                if response.status == 200:
                    return
        except OSError:
            time.sleep(0.3)
    raise SystemExit(f"streamlit did not answer at {url} within {timeout:.0f} s")


def wait_idle(tab, seconds: float = 1.0, timeout: float = 120.0) -> None:
    """Until Streamlit's running indicator has been gone for `seconds`."""
    deadline, quiet_since = time.monotonic() + timeout, None
    while time.monotonic() < deadline:
        if tab.locator('[data-testid="stStatusWidget"]').count():
            quiet_since = None
        elif quiet_since is None:
            quiet_since = time.monotonic()
        elif time.monotonic() - quiet_since > seconds:
            return
        time.sleep(0.1)
    raise SystemExit("the app kept running")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "images" / "fit.png")
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "streamlit", "run", "app.py", "--server.headless", "true",
                             "--server.port", str(port), "--browser.gatherUsageStats", "false"],
                            cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        wait_healthy(url, proc)
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            tab = browser.new_page(viewport={"width": 1280, "height": 1750})
            tab.goto(f"{url}/fit?ref=cmu:07_01")
            wait_idle(tab)
            tab.get_by_role("button", name="Run the fit", exact=True).first.click()
            wait_idle(tab, seconds=2.0)
            args.out.parent.mkdir(parents=True, exist_ok=True)
            tab.screenshot(path=str(args.out))
            browser.close()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
