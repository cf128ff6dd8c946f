"""The bad inputs of issue 22, run through the command line: each case's exit code and message.

Builds every case from the CMU clips (``../shared/mocap/cmu``) in a temporary folder: a channel
spiked to 1e30 and to 1e8 (a rotation and the root's height), an OFFSET of 1e308, the root's
height at 1e300 on every frame, an ASF with ``:units length`` 0.0045 and 1, AMCs read with other
subjects' ASF, files with a UTF-8 byte-order mark, ``--save-bvh`` into a missing folder and onto
a folder, and budgets and settings past their bounds. Runs ``python3 -m walkfit ...`` on each and
prints the exit code, the lines the command wrote to stderr (or the last line of its output when
there were none) and any file left in the temporary folder that was not there before.

``python3 scripts/input_cases.py`` (about a minute); docs/INPUTS.md quotes its output.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

from walkfit.mocap import SHARED_CLIP_FOLDER

REPO = Path(__file__).resolve().parents[1]
CMU = SHARED_CLIP_FOLDER
BOM = b"\xef\xbb\xbf"


def set_channel(lines, frame, column, value):
    """The lines of a BVH file with one channel value of one motion frame replaced (a copy):
    ``column`` of the ``frame``-th line after ``MOTION``'s ``Frames`` and ``Frame Time`` lines.
    ``tests/test_inputs.py`` builds its cases with it too."""
    lines = list(lines)
    k = lines.index("MOTION") + 3 + frame
    parts = lines[k].split()
    parts[column] = value
    lines[k] = " ".join(parts)
    return lines


def build(folder: Path) -> list[tuple[str, list[str]]]:
    """Write the case files into ``folder``; the (label, walkfit arguments) of every case."""
    lines = (CMU / "07_01.bvh").read_text().splitlines()

    def write(name, content):
        path = folder / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text("\n".join(content) + "\n")
        return str(path)

    frames = int(lines[lines.index("MOTION") + 1].split()[1])
    high = list(lines)
    for frame in range(frames):
        high = set_channel(high, frame, 1, "1e300")
    offset = list(lines)
    k = next(i for i, s in enumerate(offset) if "OFFSET" in s and i > 5)
    offset[k] = "OFFSET 0 1e308 0"
    asf = (CMU / "07.asf").read_text()
    (folder / "folder").mkdir()
    fit = ["fit", "synthetic", "--iterations", "200"]
    return [
        ("rotation channel spiked to 1e30",
         ["inspect", write("spike_1e30.bvh", set_channel(lines, 100, 10, "1e30"))]),
        ("rotation channel spiked to 1e8",
         ["inspect", write("spike_1e8.bvh", set_channel(lines, 100, 10, "1e8"))]),
        ("root height spiked to 1e8 on one frame",
         ["inspect", write("root_spike_1e8.bvh", set_channel(lines, 100, 1, "1e8"))]),
        ("OFFSET 1e308", ["inspect", write("offset_1e308.bvh", offset)]),
        ("root height 1e300 on every frame", ["inspect", write("root_1e300.bvh", high)]),
        ("ASF :units length 0.0045",
         ["inspect", str(CMU / "07_05.amc"), "--asf",
          write("07_0.0045.asf", [asf.replace("length 0.45", "length 0.0045", 1)])]),
        ("ASF :units length 1",
         ["inspect", str(CMU / "07_05.amc"), "--asf",
          write("07_1.asf", [asf.replace("length 0.45", "length 1", 1)])]),
        ("08_01.amc with 07.asf", ["inspect", str(CMU / "08_01.amc"), "--asf", str(CMU / "07.asf")]),
        ("08_01.amc with 35.asf", ["inspect", str(CMU / "08_01.amc"), "--asf", str(CMU / "35.asf")]),
        ("BVH with a BOM", ["inspect", write("07_01.bvh", BOM + (CMU / "07_01.bvh").read_bytes())]),
        ("AMC and ASF with a BOM",
         ["inspect", write("07_05.amc", BOM + (CMU / "07_05.amc").read_bytes()), "--asf",
          write("07.asf", BOM + (CMU / "07.asf").read_bytes())]),
        ("--save-bvh into a missing folder", fit + ["--save-bvh", str(folder / "missing" / "x.bvh")]),
        ("--save-bvh onto an existing folder", fit + ["--save-bvh", str(folder / "folder")]),
        ("--iterations 100000000", ["fit", "synthetic", "--iterations", "100000000"]),
        ("--iterations 1000000000", ["fit", "synthetic", "--iterations", "1000000000"]),
        ("bench --batch 1000000000", ["bench", "--batch", "1000000000"]),
        ("bench --seconds 1e9", ["bench", "--seconds", "1e9"]),
        ("--t0 1e308", ["fit", "synthetic", "--t0", "1e308"]),
        ("--c 1e-300", ["fit", "synthetic", "--c", "1e-300"]),
        ("--sampling-period 10000", fit + ["--sampling-period", "10000"]),
        ("--method least-squares --max-nfev 2",
         ["fit", "synthetic", "--method", "least-squares", "--max-nfev", "2"]),
    ]


def main() -> int:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        cases = build(folder)
        for label, args in cases:
            before = {p.relative_to(folder) for p in folder.rglob("*")}
            run = subprocess.run([sys.executable, "-m", "walkfit", *args], capture_output=True,
                                 text=True, env=env, cwd=REPO)
            after = {p.relative_to(folder) for p in folder.rglob("*")}
            err = [line for line in run.stderr.splitlines() if line.startswith("walkfit")]
            out = run.stdout.strip().splitlines()
            said = " / ".join(err) if err else (out[-1] if out else "")
            stray = sorted(str(p) for p in after - before)
            print(f"- {label}: exit {run.returncode}; {said.replace(str(folder) + os.sep, '')}"
                  + (f"; left behind: {stray}" if stray else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
