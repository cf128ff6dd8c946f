"""``python -m walkfit inspect CLIP [--json]``."""
from __future__ import annotations

import argparse
import json
import re
import shutil

from test_mocap_clips import available
from walkfit.cli import _inspect as inspect_cli
from walkfit.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_registered_and_json(cmu_dir, capsys):
    code, out, _ = run(capsys, "inspect", str(cmu_dir / "07_01.bvh"), "--json")
    assert code == 0
    rep = json.loads(out)
    header = int(re.search(r"^Frames:\s*(\d+)", (cmu_dir / "07_01.bvh").read_text(), re.M).group(1))
    assert rep["frames"] == header - rep["skipped_reference_frames"]
    assert rep["frame_rate"] == 120.0 and rep["skipped_reference_frames"] == 1
    assert abs(rep["duration"] - rep["frames"] / 120.0) < 1e-9
    cyc = rep["cycle"]
    assert cyc["frames"] == cyc["stop"] - cyc["start"]
    assert cyc["key_frames_in_cycle"]["K1_left"] == 0
    assert set(cyc["key_frames"]) == {"K1_left", "K2_left", "K3_left", "K1_right", "K2_right", "K3_right"}
    for side in ("left", "right"):
        assert cyc["key_frames"][f"K1_{side}"] in rep["events"][side]["legs_cross"]
        assert cyc["key_frames"][f"K2_{side}"] in rep["events"][side]["heel_strikes"]
    assert cyc["key_frames"]["K3_left"] in rep["events"]["right"]["toe_offs"]
    pf = rep["phase_frames"]
    assert 2 * (pf["n1"] + pf["n2"] + pf["n3"]) - cyc["frames"] in (-2, -1, 0, 1, 2)
    assert 0.3 < rep["step_length"] < 1.2 and 0.5 < rep["walking_speed"] < 2.5
    assert 0 < rep["step_height"] < 0.5


def test_text_report_of_an_amc(cmu_dir, capsys):
    code, out, _ = run(capsys, "inspect", str(cmu_dir / available("35_01.amc", "07_05.amc")))
    assert code == 0
    for words in ("frames", "120 fps", "legs cross (K1)", "heel strike (K2)", "toe off", "cycle",
                  "n1 =", "step length", "step height", "walking speed"):
        assert words in out


def test_amc_needs_its_asf(cmu_dir, tmp_path, capsys):
    amc = available("08_01.amc", "08_07.amc")
    shutil.copy(cmu_dir / amc, tmp_path / amc)
    code, _, err = run(capsys, "inspect", str(tmp_path / amc))
    assert code == 2 and "ASF" in err and amc in err
    code, out, _ = run(capsys, "inspect", str(tmp_path / amc), "--asf", str(cmu_dir / "08.asf"))
    assert code == 0 and "walking speed" in out


def test_key_override_and_bad_input(cmu_dir, tmp_path, capsys):
    code, out, _ = run(capsys, "inspect", str(cmu_dir / "07_01.bvh"), "--json")
    k2 = json.loads(out)["cycle"]["key_frames"]["K2_left"]
    code, out, _ = run(capsys, "inspect", str(cmu_dir / "07_01.bvh"), "--json", "--key", f"K2_left={k2 + 2}")
    rep = json.loads(out)
    assert code == 0 and rep["cycle"]["key_frames"]["K2_left"] == k2 + 2
    assert rep["cycle"]["overridden"] == ["K2_left"]
    code, _, err = run(capsys, "inspect", str(cmu_dir / "07_01.bvh"), "--key", "K2_left")
    assert code == 2 and "NAME=FRAME" in err
    code, _, err = run(capsys, "inspect", str(cmu_dir / "07_01.bvh"), "--key", "K2_left=1")
    assert code == 2 and "out of order" in err
    bad = tmp_path / "bad.bvh"
    bad.write_bytes(b"\x00\x01garbage")
    code, _, err = run(capsys, "inspect", str(bad))
    assert code == 2 and "bad.bvh" in err
    code, _, err = run(capsys, "inspect", str(tmp_path / "missing.bvh"))
    assert code == 2 and "missing.bvh" in err


def test_register_on_a_parser_of_its_own(cmu_dir):
    parser = argparse.ArgumentParser()
    inspect_cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["inspect", str(cmu_dir / "07_12.bvh"), "--cycle", "0"])
    assert args.func is inspect_cli.run and args.cycle == 0 and not args.json
