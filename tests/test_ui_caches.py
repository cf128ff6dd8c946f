"""The app's cached loaders read a file again when it changes on disk: their keys hold the
modification time and size of every file they read (:func:`ui.loaders.file_stamp`)."""
from __future__ import annotations

import json
import os
import re
import shutil

import pytest

from ui import loaders, stored_results
from walkfit.mocap import ClipLocation, load_reference, reference_frame_count, save_motion
from walkfit.mocap._samples import shipped_clip_folder


def rewrite_keeping_time(path, text: str) -> None:
    """Write `text` to `path` and put its modification time back, as ``cp -p`` would."""
    info = path.stat()
    path.write_text(text, encoding="utf-8")
    os.utime(path, ns=(info.st_atime_ns, info.st_mtime_ns))
    assert path.stat().st_mtime_ns == info.st_mtime_ns


def test_a_clip_file_rewritten_with_its_time_put_back_is_read_again(tmp_path):
    clip = tmp_path / "walk.bvh"
    shutil.copy(shipped_clip_folder() / "07_01.bvh", clip)
    location = ClipLocation("walk", f"file:{clip}", clip)
    first = loaders.reference(location)
    assert first.fingerprint == load_reference(clip, name="walk").fingerprint
    assert loaders.reference(location).fingerprint == first.fingerprint   # unchanged: the cache
    rewrite_keeping_time(clip, (shipped_clip_folder() / "07_05.bvh").read_text())
    again = loaders.reference(location)
    assert again.fingerprint != first.fingerprint
    assert again.fingerprint == load_reference(clip, name="walk").fingerprint


def test_an_amcs_skeleton_beside_it_changed_is_read_again(tmp_path):
    from walkfit.mocap import load_bvh

    motion = load_bvh(shipped_clip_folder() / "07_01.bvh")
    save_motion(motion.frames(reference_frame_count(motion)), tmp_path / "walk.amc")
    location = ClipLocation("walk", f"file:{tmp_path / 'walk.amc'}", tmp_path / "walk.amc")
    first = loaders.reference(location)
    asf = tmp_path / "walk.asf"
    longer = re.sub(r"(?m)^(\s*length )([-\d.e]+)", lambda m: f"{m[1]}{float(m[2]) * 1.05:.6g}",
                    asf.read_text())
    assert longer != asf.read_text()
    asf.write_text(longer)
    again = loaders.reference(location)
    assert again.skeleton.offsets[1:].sum() != pytest.approx(first.skeleton.offsets[1:].sum())
    assert again.fingerprint == load_reference(tmp_path / "walk.amc", name="walk").fingerprint


def test_a_stored_table_rewritten_with_its_time_put_back_is_read_again(tmp_path):
    folder = tmp_path / "table2"
    shutil.copytree(stored_results.DATA / "table2", folder)
    first = stored_results.table2(folder)
    table = folder / "table.csv"
    lines = table.read_text().splitlines()
    rewrite_keeping_time(table, "\n".join(lines[:-1]) + "\n")   # one row fewer
    again = stored_results.table2(folder)
    assert len(again.table) == len(first.table) - 1


def test_the_race_curves_follow_an_edited_best_known_file(tmp_path):
    shutil.copytree(stored_results.RACE, tmp_path / "race")
    best_known = tmp_path / "best_known.json"
    shutil.copy(stored_results.BEST_KNOWN, best_known)
    first, _, _ = stored_results.race_curves(tmp_path / "race", best_known)
    data = json.loads(best_known.read_text())
    for entry in data["clips"].values():
        entry["best_objective"] *= 0.5     # a better value found: every gap to it grows
    best_known.write_text(json.dumps(data))
    again, _, _ = stored_results.race_curves(tmp_path / "race", best_known)
    assert not again.equals(first)
    assert again.equals(stored_results._race.__wrapped__(
        str(tmp_path / "race"), (), str(best_known), ())[0])


def test_the_stored_extended_fits_follow_an_edited_file(tmp_path, monkeypatch):
    from ui import misses

    stored = tmp_path / "extended_fits.json"
    monkeypatch.setattr(misses, "STORED_FITS", stored)
    assert misses.stored_fits() == {}
    stored.write_text(json.dumps({"clips": {"07_01": {"fingerprint": "a"}}}))
    assert misses.stored_fits() == {"07_01": {"fingerprint": "a"}}
    rewrite_keeping_time(stored, json.dumps({"clips": {"07_01": {"fingerprint": "a"},
                                                       "08_07": {"fingerprint": "b"}}}))
    assert set(misses.stored_fits()) == {"07_01", "08_07"}
