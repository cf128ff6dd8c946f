"""Peak memory on junk: what a file that is not a motion file costs before it is refused.

Writes 50 MB of random printable text (seed 0) as ``junk.txt``, ``junk.bvh`` and ``junk.amc``, and a
50 MB file whose first 4 KB are 07_01.bvh's real hierarchy followed by the same junk; runs
``/usr/bin/time -v python3 -m walkfit inspect FILE`` on each (and on a missing file: the
interpreter with walkfit imported, the baseline) and prints the peak resident set size. Then, in
process, the upload path of the app (:func:`walkfit.mocap.classify_upload` and
:func:`walkfit.mocap.reference_from_upload`) on 19 MB of the same junk, with ``tracemalloc``'s
peak of what it allocates beyond the upload's bytes (the walkfit this interpreter imports: set
``PYTHONPATH`` to measure another checkout's).

``python3 benchmarks/bench_junk_memory.py [--mb 50] [--repo CHECKOUT]`` (Debian's ``time`` package provides
``/usr/bin/time``); docs/INPUTS.md quotes its output.
"""
from __future__ import annotations

import argparse
import os
import re
import string
import subprocess
import sys
import tempfile
import tracemalloc
from pathlib import Path

import numpy as np

from walkfit.mocap import SHARED_CLIP_FOLDER

REPO = Path(__file__).resolve().parents[1]
CMU = SHARED_CLIP_FOLDER


def junk(size: int, seed: int = 0) -> bytes:
    """``size`` bytes drawn uniformly from ``string.printable``."""
    alphabet = np.frombuffer(string.printable.encode(), dtype=np.uint8)
    return np.random.default_rng(seed).choice(alphabet, size).tobytes()


def peak_rss_mb(repo, *args) -> tuple[float, str]:
    """Peak RSS (MB) of ``python3 -m walkfit inspect ARGS`` with ``repo``'s walkfit, and its
    first stderr line."""
    env = dict(os.environ, PYTHONPATH=str(repo))
    run = subprocess.run(["/usr/bin/time", "-v", sys.executable, "-m", "walkfit", "inspect",
                          *map(str, args)], capture_output=True, text=True, env=env, cwd=repo)
    kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr).group(1))
    first = next((line for line in run.stderr.splitlines() if line.startswith("walkfit")), "")
    return kb / 1000, first


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mb", type=float, default=50.0, help="size of the junk files (MB)")
    parser.add_argument("--repo", type=Path, default=REPO,
                        help="the checkout whose 'walkfit inspect' is measured (default: this one); "
                             "the upload path runs the walkfit this interpreter imports")
    args = parser.parse_args(argv)
    size = int(args.mb * 1e6)
    data = junk(size)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name in ("junk.txt", "junk.bvh", "junk.amc"):
            (folder / name).write_bytes(data)
        head = (CMU / "07_01.bvh").read_text().split("MOTION")[0].encode()
        header = head + b"MOTION\nFrames: 100000\nFrame Time: 0.0083333\n"
        (folder / "header_then_junk.bvh").write_bytes(header + data[:size - len(header)])
        cases = [("missing file (baseline)", [folder / "missing.bvh"]),
                 ("junk.txt", [folder / "junk.txt"]), ("junk.bvh", [folder / "junk.bvh"]),
                 ("junk.amc --asf 07.asf", [folder / "junk.amc", "--asf", CMU / "07.asf"]),
                 ("07_01 hierarchy, then junk (.bvh)", [folder / "header_then_junk.bvh"])]
        print(f"python3 -m walkfit inspect FILE, FILE {size / 1e6:.0f} MB (3x = {3 * size / 1e6:.0f} MB):")
        baseline = None
        for label, cli_args in cases:
            mb, message = peak_rss_mb(args.repo, *cli_args)
            baseline = mb if baseline is None else baseline
            print(f"  {label:<34} peak RSS {mb:7.1f} MB  (+{mb - baseline:6.1f} MB over the "
                  f"baseline)  {message.replace(str(folder) + os.sep, '')[:90]}")

    import walkfit.mocap  # noqa: F401  (imported first: tracemalloc counts the upload only)
    from walkfit.errors import WalkfitError
    from walkfit.mocap import classify_upload, reference_from_upload

    upload = junk(19_000_000)
    tracemalloc.start()
    try:
        reference_from_upload(*classify_upload([("junk.bvh", upload)]))
    except WalkfitError as exc:
        refusal = str(exc)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(f"app upload path, 19 MB junk.bvh: peak allocations {peak / 1e6:.1f} MB beyond the "
          f"upload's bytes; {refusal[:90]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
