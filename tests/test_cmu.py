"""CMU catalogue: trial ids, the index of descriptions, the cache folder and local clip folders."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from walkfit.errors import MocapFormatError
from walkfit.mocap import _cmu as cmu

SMALL_INDEX = (
    "Carnegie-Mellon Graphics Lab Motion Capture Database\r\n"
    "  a header line with 01_01 inside it\r\n\r\n"
    "Subject #7 (walk)\r\n\r\n07_01\twalk\r\n07_12\tbrisk walk\r\n\r\n\r\n"
    "Subject #131 (Michael Jackson Styled Motions)\r\n\r\n131_01\tStart Walk Stop\r\n"
)


# --- trial and subject ids -------------------------------------------------------------------

@pytest.mark.parametrize("trial, subject, take", [("07_01", "07", "01"), ("131_02", "131", "02"),
                                                  (" 08_07 ", "08", "07")])
def test_parse_trial_id(trial, subject, take):
    tid = cmu.parse_trial_id(trial)
    assert (tid.subject, tid.take) == (subject, take)
    assert tid.name == f"{subject}_{take}"


@pytest.mark.parametrize("bad", ["7_1", "07-01", "07_1", "0701", "07_01.amc", "ab_cd", "",
                                 "1234_01", "00_01", "07_00"])
def test_bad_trial_ids_raise_value_error_naming_the_value(bad):
    with pytest.raises(ValueError, match=re.escape(f"trial={bad!r}")):
        cmu.parse_trial_id(bad)


@pytest.mark.parametrize("bad", [701, None])
def test_trial_ids_that_are_not_strings_raise_type_error_naming_the_value(bad):
    with pytest.raises(TypeError, match=re.escape(f"trial={bad!r}")):
        cmu.parse_trial_id(bad)


def test_subject_id():
    assert cmu.subject_id(7) == cmu.subject_id("7") == cmu.subject_id("07") == "07"
    assert cmu.subject_id("131_01") == "131"
    for bad in (0, 1000, "x", "-3"):
        with pytest.raises(ValueError, match="subject="):
            cmu.subject_id(bad)
    for bad in (True, 7.0):
        with pytest.raises(TypeError, match="subject="):
            cmu.subject_id(bad)


def test_trial_urls_follow_cmu_layout():
    asf, amc = cmu.trial_urls("131_02", base_url="http://example.org/subjects/")
    assert asf == "http://example.org/subjects/131/131.asf"
    assert amc == "http://example.org/subjects/131/131_02.amc"


def test_default_styles_are_valid_trials_named_as_in_the_readme():
    assert dict(cmu.DEFAULT_STYLES) == {"normal": "07_01", "slow": "07_05", "brisk": "07_12",
                                        "exaggerated stride": "08_07"}
    for trial in cmu.DEFAULT_STYLES.values():
        cmu.parse_trial_id(trial)


# --- the index -------------------------------------------------------------------------------

def test_small_index_written_by_the_test(tmp_path):
    path = tmp_path / cmu.INDEX_FILENAME
    path.write_bytes(SMALL_INDEX.encode("utf-8"))
    index = cmu.read_index(path)
    assert index.trials == {"07_01": "walk", "07_12": "brisk walk", "131_01": "Start Walk Stop"}
    assert index.subjects == {"07": "walk", "131": "Michael Jackson Styled Motions"}
    assert index.describe("07_12") == "brisk walk"
    assert index.describe("07_02") is None
    assert index.trials_of(7) == ("07_01", "07_12")
    assert index.search("walk") == ("07_01", "07_12", "131_01")
    assert len(index) == 3 and index.source == str(path)


@pytest.mark.parametrize("text, line, what", [
    ("just some text\nno trials here\n", None, "no trial lines"),
    ("Subject #7 (walk)\n07_01\twalk\n07_01\twalk again\n", 3, "listed twice"),
    ("Subject #7 (walk)\n08_01\twalk\n", 2, "under subject 07"),
])
def test_bad_index_raises_with_line(tmp_path, text, line, what):
    path = tmp_path / "index.txt"
    path.write_text(text)
    with pytest.raises(MocapFormatError, match=what) as info:
        cmu.read_index(path)
    assert info.value.line == line and info.value.path == str(path)


def test_binary_or_missing_index_raises(tmp_path):
    path = tmp_path / "index.txt"
    path.write_bytes(b"\x00\x01\x02garbage" * 10)
    with pytest.raises(MocapFormatError, match="binary"):
        cmu.read_index(path)
    with pytest.raises(MocapFormatError, match="cannot read"):
        cmu.read_index(tmp_path / "absent.txt")


def test_real_index(shared_cmu_dir):
    path = shared_cmu_dir / cmu.INDEX_FILENAME
    index = cmu.read_index(path)
    lines = path.read_text(encoding="utf-8").splitlines()
    trial_lines = [ln for ln in lines if re.match(r"\d+_\d+\t", ln)]
    subject_lines = [ln for ln in lines if ln.startswith("Subject #")]
    assert len(index.trials) == len(trial_lines)
    assert len(index.subjects) == len(subject_lines)
    # every trial line's text is the description of its id
    for ln in trial_lines:
        trial, text = ln.split("\t", 1)
        assert index.trials[trial] == text.strip()
    # the README's table of clips gives these descriptions
    readme = (shared_cmu_dir.parent / "README.md").read_text(encoding="utf-8")
    for trial in cmu.DEFAULT_STYLES.values():
        row = next(r for r in readme.splitlines() if r.startswith(f"| `{trial}."))
        assert index.describe(trial) == row.split("|")[3].strip()
    assert index.subjects["07"] == "walk"
    assert set(index.trials_of("08")) >= {"08_01", "08_04", "08_07"}


# --- cache and index locations ---------------------------------------------------------------

def test_default_cache_dir_precedence(monkeypatch, tmp_path):
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "a"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "b"))
    assert cmu.default_cache_dir() == tmp_path / "a"
    assert cmu.cmu_cache_dir() == tmp_path / "a" / "cmu"
    monkeypatch.delenv("WALKFIT_CACHE_DIR")
    assert cmu.default_cache_dir() == tmp_path / "b" / "walkfit"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cmu.default_cache_dir() == tmp_path / "home" / ".cache" / "walkfit"
    assert not (tmp_path / "home").exists()          # nothing is created


def test_find_index_order(monkeypatch, tmp_path):
    cache, clips, extra = tmp_path / "cache", tmp_path / "clips", tmp_path / "extra"
    for folder in (cache / "cmu", clips, extra):
        folder.mkdir(parents=True)
        (folder / cmu.INDEX_FILENAME).write_text(f"Subject #7 (walk)\n07_01\t{folder.name}\n")
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(clips))
    assert cmu.find_index(folders=[extra], cache_dir=cache) == extra / cmu.INDEX_FILENAME
    assert cmu.load_index(cache_dir=cache).describe("07_01") == "clips"
    monkeypatch.delenv("WALKFIT_MOCAP_DIR")
    assert cmu.load_index(cache_dir=cache).describe("07_01") == "cmu"
    (cache / "cmu" / cmu.INDEX_FILENAME).unlink()
    assert cmu.load_index(cache_dir=cache) is None
    with pytest.raises(ValueError, match="index="):
        cmu.find_index(index=tmp_path / "nope.txt")


# --- local folders of clips ------------------------------------------------------------------

def test_local_folder_written_by_the_test(monkeypatch, tmp_path):
    for name in ("07_01.bvh", "07.asf", "07_05.amc", "08_01.amc", "notes.txt", "mine.BVH"):
        (tmp_path / name).write_text("x")
    (tmp_path / cmu.INDEX_FILENAME).write_text(SMALL_INDEX)
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(tmp_path))
    clips = cmu.list_local_clips()
    assert [(c.name, c.format) for c in clips] == [("07_01", "bvh"), ("07_05", "amc"),
                                                   ("08_01", "amc"), ("mine", "bvh")]
    by_name = {c.name: c for c in clips}
    assert by_name["07_05"].asf == tmp_path / "07.asf"
    assert by_name["08_01"].asf == tmp_path / "07.asf"       # the only ASF there
    assert by_name["07_01"].description == "walk" and by_name["07_01"].trial == "07_01"
    assert by_name["mine"].trial is None and by_name["mine"].description is None
    assert by_name["07_01"].label == "07_01 (walk) [bvh]"
    # with a second ASF, 08_01.amc has no skeleton of its own and is left out
    (tmp_path / "02.asf").write_text("x")
    assert "08_01" not in {c.name for c in cmu.list_local_clips(tmp_path)}


def test_local_folder_absent_or_unset(monkeypatch, tmp_path):
    monkeypatch.delenv("WALKFIT_MOCAP_DIR", raising=False)
    assert cmu.list_local_clips() == []
    with pytest.raises(ValueError, match="folder="):
        cmu.list_local_clips(tmp_path / "missing")


def test_real_clip_folder(shared_cmu_dir):
    clips = cmu.list_local_clips(shared_cmu_dir)
    files = {p.name for p in Path(shared_cmu_dir).iterdir()}
    expected = {n.rsplit(".", 1)[0] + "/" + n.rsplit(".", 1)[1] for n in files
                if n.endswith((".bvh", ".amc"))}
    assert {f"{c.name}/{c.format}" for c in clips} == expected
    for clip in clips:
        if clip.format == "amc":
            assert clip.asf.name == cmu.parse_trial_id(clip.name).subject + ".asf"
        assert clip.description, clip            # every clip there is in the index
    assert {c.name: c.description for c in clips}["08_07"] == "walk, exaggerated stride"
