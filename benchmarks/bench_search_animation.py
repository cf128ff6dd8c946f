"""Frames per second of the Fit page's search animation, in the app and in a bare Plotly page.

    python benchmarks/bench_search_animation.py [--clip 07_01] [--seconds 4] [--repeats 3]

The run: the Fit page's default annealing (1000 iterations, seed 0) on the clip, its search
animation (:func:`walkfit.plotting.search_animation`) as the page draws it. Headless Chromium
(Debian's ``/usr/bin/chromium``, software WebGL, a 1400 x 1000 window, ``tests/browser_app.py``):

* **app**: the Fit page (``/fit?ref=cmu:CLIP&seed=0``) runs the fit, then Play is pressed on the
  search chart and the frames drawn (``plotly_animatingframe`` events) are counted for
  ``--seconds``;
* **bare**: the same figure, built here with the same code, is drawn by ``Plotly.newPlot`` in an
  empty page of the same width with the plotly.js of the plotly package, and played the same way.

The two are played alternately, each in its own tab brought to the front while it plays (a tab
behind another is throttled).

Printed: frames per second of each (median of ``--repeats`` plays), the frame rate the
animation asks for (1000 / ``SNAPSHOT_MS``), and the app's share of the bare page's rate.
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
from pathlib import Path

from browser_app import (
    CHART_3D,
    CHROMIUM,
    CHROMIUM_ARGS,
    VIEWPORT,
    heading,
    play_and_count,
    running_app,
    wait_idle,
)

REPO = Path(__file__).resolve().parents[1]

COUNT = """async ([seconds]) => { const el = document.getElementById('plot'); let frames = 0;
  el.on('plotly_animatingframe', () => { frames += 1; });
  Plotly.animate(el, null, {frame: {duration: %d, redraw: true}, transition: {duration: 0},
                            mode: 'immediate', fromcurrent: false});
  await new Promise(r => setTimeout(r, seconds * 1000));
  Plotly.animate(el, [null], {frame: {duration: 0, redraw: false}, mode: 'immediate'}).catch(() => {});
  await new Promise(r => setTimeout(r, 300));
  return frames; }"""


def bare_page(browser, figure_json: str, width: float):
    """An empty page with plotly.js drawing the figure (in its own tab)."""
    import plotly

    tab = browser.new_page(viewport=VIEWPORT)
    tab.set_content("<html><body style='margin:0'>"
                    f"<div id='plot' style='width:{width}px'></div></body></html>")
    tab.add_script_tag(path=str(Path(plotly.__file__).parent / "package_data" / "plotly.min.js"))
    tab.evaluate("async fig => { const f = JSON.parse(fig); await Plotly.newPlot('plot', f.data, f.layout); "
                 "await Plotly.addFrames('plot', f.frames); }", figure_json)
    tab.wait_for_timeout(500)
    return tab


def bare_fps(tab, seconds: float, frame_ms: int) -> float:
    """Frames drawn per second while the bare page plays from the first frame."""
    tab.bring_to_front()
    return tab.evaluate(COUNT % frame_ms, [seconds]) / seconds


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clip", default="07_01")
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    from walkfit.fitting import WalkObjective, anneal, calibrate_c
    from walkfit.mocap import SHARED_CLIP_FOLDER, resolve_clip
    from walkfit.plotting import SNAPSHOT_MS, search_animation

    clips = SHARED_CLIP_FOLDER if (SHARED_CLIP_FOLDER / f"{args.clip}.bvh").is_file() else None
    env = dict(os.environ, PYTHONPATH=str(REPO))
    if clips is not None:
        env["WALKFIT_MOCAP_DIR"] = str(clips)
    ref = resolve_clip(f"cmu:{args.clip}", folders=None if clips is None else [clips])
    objective = WalkObjective(ref)
    x0 = objective.default_vector()
    result = anneal(objective, x0, seed=0, c=calibrate_c(objective, x0, t0=400.0, target_acceptance=0.05))
    # the Fit page's figure (ui.fit_views.search_figure draws the same with its title)
    figure_json = search_animation(result, ref).to_json()
    app, bare = [], []
    with tempfile.TemporaryDirectory() as tmp, running_app(REPO, env, Path(tmp) / "log") as url, \
            sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        tab = browser.new_page(viewport=VIEWPORT)
        tab.goto(f"{url}/fit?ref=cmu:{args.clip}&seed=0")
        heading(tab, "Fit the procedural walk").wait_for(timeout=60000)
        wait_idle(tab)
        tab.get_by_role("button", name="Run the fit").click()
        tab.get_by_text("iterations/s").first.wait_for(timeout=120000)
        wait_idle(tab)
        chart = tab.locator(CHART_3D).first
        chart.scroll_into_view_if_needed()
        chart.locator("canvas").first.wait_for(state="visible")
        width = chart.evaluate("el => el.getBoundingClientRect().width")
        plain = bare_page(browser, figure_json, width)
        for _ in range(args.repeats):           # alternated, each tab in front while it plays
            tab.bring_to_front()
            chart.evaluate("el => Plotly.animate(el, ['0'], {frame: {duration: 0, redraw: true}, "
                           "mode: 'immediate'})")
            tab.wait_for_timeout(500)
            app.append(play_and_count(tab, chart, args.seconds) / args.seconds)
            chart.get_by_text("Pause").first.click()
            tab.wait_for_timeout(500)
            bare.append(bare_fps(plain, args.seconds, SNAPSHOT_MS))
        browser.close()
    load = os.getloadavg()[0]
    app_fps, bare_rate = statistics.median(app), statistics.median(bare)
    print(f"search animation of {args.clip} ({len(result.trace)} iterations, "
          f"{len(figure_json) / 1e3:.0f} kB), load average {load:.1f}")
    print(f"{'':8}{'frames/s':>10}")
    print(f"{'asked':8}{1000 / SNAPSHOT_MS:>10.1f}")
    print(f"{'app':8}{app_fps:>10.1f}   plays: {', '.join(f'{v:.1f}' for v in app)}")
    print(f"{'bare':8}{bare_rate:>10.1f}   plays: {', '.join(f'{v:.1f}' for v in bare)}")
    print(f"app / bare = {app_fps / bare_rate:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
