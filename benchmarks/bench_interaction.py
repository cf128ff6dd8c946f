"""Control to picture: how long a page takes to redraw after a slider press or a click, in a browser.

    python benchmarks/bench_interaction.py [--presses 8] [--only attributes] [--app-dir DIR]

For every entry of :data:`ENTRIES`, headless Chromium (Debian's ``/usr/bin/chromium``, software
WebGL, a 1400 x 1000 window, ``tests/browser_app.py``) opens the entry's page and operates its
control ``--presses`` times (a slider: →, each press a value not drawn before; a click control:
its options in turn).
Each press is timed from the key press (or the mouse button going down) in the page until the
entry's chart shows new data and the app is idle: the last moment at which any plotly chart of the
page took new data or Streamlit's running indicator was shown, read from a monitor that checks
the page at every animation frame. The **floor** is what the browser alone needs for the same
pictures: the figures of every chart the last press changed are taken from the page, and a bare
page with plotly.js (the same major version, from the plotly package) alternates
``Plotly.react`` between the figures before and after the press, timed until the next frame is
painted. The table gives the median and largest latency, the floor's median, and their ratio.

To add a page's control, append an :class:`Entry` to :data:`ENTRIES`: the page's url (path and
link settings), which control to operate (:class:`Slider` by its label, or :class:`Click` with
two or more option texts to click in turn), and the index of the plotly chart (among the page's
charts, in page order) that must show new data.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from browser_app import (
    CHROMIUM,
    CHROMIUM_ARGS,
    VIEWPORT,
    app_dir_option,
    checked_app_dir,
    running_app,
    wait_idle,
)

from walkfit.mocap import SHARED_CLIP_FOLDER

REPO = Path(__file__).resolve().parents[1]

#: The aims of the issue: median and largest seconds from a control to its picture.
AIM_MEDIAN, AIM_MAX = 0.3, 0.6
#: Seconds without a chart change or the running indicator after which a press counts as answered.
SETTLE_SECONDS = 0.6


@dataclasses.dataclass(frozen=True)
class Slider:
    """A slider found by its label text (or the nth slider of the page); pressed with → (``key``:
    ← for a slider that starts at its right end), so every press asks for a value not drawn before
    (no cache of earlier values helps). ``key="bounce"``: →, turning to ← at the slider's end
    (and back at its start), for a slider with fewer steps than presses: values come again."""
    label: str | None = None
    nth: int = 0
    key: str = "ArrowRight"

    def locate(self, tab):
        sliders = tab.locator('[data-testid="stMain"] [data-testid="stSlider"]')
        if self.label is not None:
            sliders = sliders.filter(has_text=self.label)
        return sliders.nth(self.nth).get_by_role("slider")

    def operate(self, tab, k: int) -> None:
        slider = self.locate(tab)
        key = self.key
        if key == "bounce":
            value, low, high = slider.evaluate("el => [el.value, el.min, el.max].map(Number)")
            going_left = getattr(tab, "_wf_going_left", False)
            going_left = (going_left or value >= high) and value > low
            tab._wf_going_left = going_left
            key = "ArrowLeft" if going_left else "ArrowRight"
        slider.press(key)


@dataclasses.dataclass(frozen=True)
class Click:
    """Controls clicked in turn, each found by its visible text in the page's main block: the
    options of a segmented control or radio, a checkbox's label (one text: it toggles). The
    first text is clicked first, so it must not be the option already chosen."""
    texts: tuple[str, ...]

    def operate(self, tab, k: int) -> None:
        text = self.texts[k % len(self.texts)]
        tab.locator('[data-testid="stMain"]').get_by_text(text, exact=True).first.click()


@dataclasses.dataclass(frozen=True)
class Entry:
    """One row of the table: a control of a page and the chart it changes.

    url : the page's path with its link settings, e.g. ``"attributes?ref=cmu:07_01"``.
    control : a :class:`Slider` or :class:`Click`.
    chart : index of the plotly chart (in the page's main block, in page order) that must show
        new data after each press.
    name : the row's label (default: the url and the control).
    setup : clicks made once after the page opens, before the chart is waited for (e.g. a
        button's text, ``Click(("Run the fit",))``), each followed by waiting until the app is idle.
    """
    url: str
    control: Slider | Click
    chart: int = 0
    name: str | None = None
    setup: tuple[Click, ...] = ()

    @property
    def label(self) -> str:
        return self.name or f"{self.url} · {self.control}"


ENTRIES = [
    Entry("attributes?ref=cmu:07_01", Slider("Step length"), name="Walk attributes: step length"),
    Entry("attributes?ref=cmu:07_01", Click(("overlay", "procedural walk")),
          name="Walk attributes: show overlay"),
    Entry("ankle-path?ref=cmu:07_01", Slider("step length"), name="Ankle path: step length"),
    Entry("schedules?ref=cmu:07_01", Slider("Start temperature T0"), name="Schedules: T0"),
    Entry("misses?ref=cmu:07_01", Click(("overlay", "side by side")), chart=3,
          name="What the model misses: compare"),
    # Fit: after a run, the charts in page order are the runs chart (0), the search animation (1),
    # the objective with the replay's iteration (2), the walks compared (3), errors, attributes
    Entry("fit?ref=cmu:07_01&iterations=300&seed=0",
          Slider("The walk at iteration", key="ArrowLeft"), chart=2,
          name="Fit: replay slider", setup=(Click(("Run the fit",)),)),
    Entry("fit?ref=cmu:07_01&iterations=300&seed=0", Click(("overlay", "side by side")), chart=3,
          name="Fit: compare the walks", setup=(Click(("Run the fit",)),)),
    Entry("fit?ref=cmu:07_01&iterations=300&seed=0", Click(("every run", "the four schedules")), chart=0,
          name="Fit: every run / the four schedules", setup=(Click(("Compare the four schedules",)),)),
    # Direct the walk: the walk fitted on the spot (least squares), then directed
    Entry("direct?ref=cmu:07_01", Slider("Speed (m/s)"), name="Direct the walk: speed"),
    # 1 to 8 cycles: from 1, → to 8 then ← (the last two values were drawn before)
    Entry("direct?ref=cmu:07_01&direct_cycles=1", Slider("Gait cycles (two steps each)", key="bounce"),
          name="Direct the walk: cycles"),
]

#: The in-page monitor: the time of the last key press or mouse press, of every chart's last new
#: data (``el.data`` replaced, as Plotly.react does) and of the last frame with the running indicator.
MONITOR = """() => {
  if (window._wf) return;
  const wf = window._wf = {press: 0, busy: 0, changes: []};
  const press = () => { wf.press = performance.now(); wf.changes = []; };
  document.addEventListener('keydown', press, true);
  document.addEventListener('pointerdown', press, true);
  const tick = () => {
    const now = performance.now();
    document.querySelectorAll('[data-testid="stMain"] .js-plotly-plot').forEach((el, i) => {
      if (el.data && el._wfSeen !== el.data) { el._wfSeen = el.data; wf.changes.push([i, now]); }
    });
    if (document.querySelector('[data-testid="stStatusWidget"]')) wf.busy = now;
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}"""

#: Every chart's figure in the page's main block, as plotly.js holds it.
FIGURES = """() => Array.from(document.querySelectorAll('[data-testid="stMain"] .js-plotly-plot')).map(el =>
  JSON.stringify({data: el.data, layout: el.layout,
                  frames: (el._transitionData && el._transitionData._frames) || [],
                  width: el.getBoundingClientRect().width}))"""


def _answered(tab, chart: int, timeout: float = 30.0) -> float:
    """Seconds from the last press until `chart` took new data and the app settled."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        state = tab.evaluate("() => ({press: window._wf.press, busy: window._wf.busy, "
                             "changes: window._wf.changes, now: performance.now()})")
        changed = [t for i, t in state["changes"] if i == chart]
        if changed:
            last = max([state["busy"], *(t for _, t in state["changes"])])
            if state["now"] - last > SETTLE_SECONDS * 1000:
                return (last - state["press"]) / 1000
        time.sleep(0.05)
    raise AssertionError(f"chart {chart} showed no new data within {timeout:g} s of the press")


def _floor(browser, before: list[str], after: list[str], repeats: int) -> float:
    """Median seconds a bare page takes to ``Plotly.react`` the changed charts to their new figures."""
    import plotly

    changed = [k for k, (a, b) in enumerate(zip(before, after)) if a != b]
    if not changed:
        return float("nan")
    tab = browser.new_page(viewport=VIEWPORT)
    try:
        tab.set_content("<html><body style='margin:0'></body></html>")
        tab.add_script_tag(path=str(Path(plotly.__file__).parent / "package_data" / "plotly.min.js"))
        figs = [[before[k] for k in changed], [after[k] for k in changed]]
        times = tab.evaluate("""async ([figs, repeats]) => {
          const parse = s => JSON.parse(s);
          const sets = figs.map(set => set.map(parse));
          const divs = sets[0].map(f => { const d = document.createElement('div');
                                          d.style.width = f.width + 'px'; document.body.appendChild(d);
                                          return d; });
          const painted = () => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
          const show = async set => { for (let i = 0; i < divs.length; i++)
              await Plotly.react(divs[i], {data: set[i].data, layout: set[i].layout, frames: set[i].frames});
            await painted(); };
          await show(sets[0]);
          const times = [];
          for (let k = 0; k < repeats; k++) {
            const set = sets[(k + 1) % 2].map(f => ({...f, data: JSON.parse(JSON.stringify(f.data))}));
            const t0 = performance.now();
            await show(set);
            times.push(performance.now() - t0);
          }
          return times; }""", [figs, repeats])
    finally:
        tab.close()
    return statistics.median(times) / 1000


#: Seconds the walk plays while its frames are counted.
PLAY_SECONDS = 3.0
#: Bare plotly.js playing a figure's frames as its Play button does, counting the frames drawn.
BARE_PLAY = """async ([fig, seconds]) => {
  const div = document.createElement('div'); div.style.width = fig.width + 'px';
  document.body.appendChild(div);
  await Plotly.react(div, {data: fig.data, layout: fig.layout, frames: fig.frames});
  let drawn = 0; div.on('plotly_animatingframe', () => { drawn += 1; });
  const play = fig.layout.updatemenus[0].buttons[0].args[1];
  Plotly.animate(div, null, play);
  await new Promise(r => setTimeout(r, seconds * 1000));
  return drawn / seconds; }"""


def playback(browser, url: str) -> dict:
    """Frames drawn per second while Walk attributes' 3-D walk plays, and bare plotly.js's for the
    same figure in the same browser."""
    import plotly
    from browser_app import CHART_3D, play_and_count

    tab = browser.new_page(viewport=VIEWPORT)
    tab.goto(f"{url}/attributes?ref=cmu:07_01")
    chart = tab.locator(CHART_3D).first
    chart.locator("canvas").first.wait_for(state="visible", timeout=120000)
    wait_idle(tab, timeout_ms=120000)
    app_fps = play_and_count(tab, chart, PLAY_SECONDS) / PLAY_SECONDS
    chart.get_by_text("Pause").first.click()
    fig = tab.evaluate(FIGURES)[0]
    tab.close()
    bare = browser.new_page(viewport=VIEWPORT)
    bare.set_content("<html><body style='margin:0'></body></html>")
    bare.add_script_tag(path=str(Path(plotly.__file__).parent / "package_data" / "plotly.min.js"))
    import json
    bare_fps = bare.evaluate(BARE_PLAY, [json.loads(fig), PLAY_SECONDS])
    bare.close()
    return {"app": app_fps, "bare": bare_fps}


def measure(entries, presses: int, app_dir: Path) -> list[dict]:
    from playwright.sync_api import sync_playwright

    env = dict(os.environ, PYTHONPATH=str(app_dir))
    if (SHARED_CLIP_FOLDER / "07_01.bvh").is_file():   # the app of another checkout reads these too
        env["WALKFIT_MOCAP_DIR"] = str(SHARED_CLIP_FOLDER)
    rows = []
    with tempfile.TemporaryDirectory() as tmp, running_app(app_dir, env, Path(tmp) / "log") as url, \
            sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        for entry in entries:
            tab = browser.new_page(viewport=VIEWPORT)
            tab.goto(f"{url}/{entry.url}")
            for step in entry.setup:
                wait_idle(tab, timeout_ms=120000)
                step.operate(tab, 0)
            tab.locator('[data-testid="stMain"] .js-plotly-plot').nth(entry.chart).wait_for(timeout=120000)
            wait_idle(tab, timeout_ms=120000)
            tab.evaluate(MONITOR)
            entry.control.operate(tab, 0)   # a first, untimed press
            _answered(tab, entry.chart)
            times, before = [], None
            for k in range(1, presses + 1):
                before = tab.evaluate(FIGURES)
                entry.control.operate(tab, k)
                times.append(_answered(tab, entry.chart))
            after = tab.evaluate(FIGURES)
            tab.close()
            floor = _floor(browser, before, after, presses)
            rows.append({"entry": entry.label, "median": statistics.median(times), "max": max(times),
                         "floor": floor, "times": times})
            print(f"  {entry.label}: " + ", ".join(f"{t:.2f}" for t in times), file=sys.stderr)
        fps = playback(browser, url)
        browser.close()
    return rows, fps


def table(rows) -> str:
    width = max(len(r["entry"]) for r in rows)
    lines = [f"{'control':{width}s}  median   max  floor  median/floor  within aim",
             f"{'-' * width}  ------  ----  -----  ------------  ----------"]
    for r in rows:
        ratio = r["median"] / r["floor"] if r["floor"] == r["floor"] and r["floor"] > 0 else float("nan")
        ok = (r["median"] <= AIM_MEDIAN and r["max"] <= AIM_MAX) or ratio <= 1.5
        lines.append(f"{r['entry']:{width}s}  {r['median']:6.2f}  {r['max']:4.2f}  {r['floor']:5.2f}  "
                     f"{ratio:12.1f}  {'yes' if ok else 'NO'}")
    return "\n".join(lines)


def _load() -> str:
    """The 1, 5 and 15 minute load averages (``/proc/loadavg``), or '?' where there is none."""
    path = Path("/proc/loadavg")
    return " ".join(path.read_text().split()[:3]) if path.is_file() else "?"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presses", type=int, default=8, help="timed presses per control (default 8)")
    parser.add_argument("--only", action="append", default=[],
                        help="only the entries whose url starts with this (repeatable)")
    app_dir_option(parser)
    args = parser.parse_args(argv)
    if args.presses < 2:
        parser.error(f"--presses must be >= 2, got {args.presses}")
    app_dir = checked_app_dir(parser, args.app_dir)
    entries = [e for e in ENTRIES if not args.only or any(e.url.startswith(o) for o in args.only)]
    if not entries:
        parser.error(f"--only {args.only}: no entry's url starts so")
    if not CHROMIUM.is_file():
        parser.error(f"needs Debian's Chromium at {CHROMIUM}")
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {_load()} at the start, "
          f"{args.presses} presses per control, window {VIEWPORT['width']} x {VIEWPORT['height']}")
    rows, fps = measure(entries, args.presses, app_dir)
    print(table(rows))
    print(f"Walk attributes, the 3-D walk playing: {fps['app']:.1f} frames drawn per second; bare "
          f"plotly.js, the same figure: {fps['bare']:.1f} (ratio {fps['bare'] / max(fps['app'], 1e-9):.2f})")
    print(f"load average {_load()} at the end")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
