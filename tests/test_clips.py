"""Clip names (walkfit.mocap._clips): one grammar, one place that finds clips, one error per bad name,
whether the command line, Table 2 or the app is asked; and uploads (walkfit.mocap._uploads)."""
from __future__ import annotations

import functools
import http.server
import shutil
import threading

import numpy as np
import pytest

from walkfit.errors import DownloadError, InputError, MocapFormatError, WalkfitError
from walkfit.mocap import MAX_UPLOAD_MB, classify_upload, load_reference, synthetic_reference
from walkfit.mocap import _clips as clips
from walkfit.mocap import _samples as samples
from walkfit.mocap._clips import (
    ClipLocation,
    default_clip_folders,
    locate_clip,
    locate_clips,
    resolve_clip,
    resolve_clips,
)


@pytest.fixture()
def clip_folder(cmu_dir, tmp_path):
    """A clip folder of the test's own: 07_01.bvh, 07_05.bvh and .amc with 07.asf, walk.bvh."""
    folder = tmp_path / "clips"
    folder.mkdir()
    for name in ("07_01.bvh", "07_05.bvh", "07_05.amc", "07.asf"):
        shutil.copy(cmu_dir / name, folder / name)
    shutil.copy(cmu_dir / "08_07.bvh", folder / "walk.bvh")
    return folder


@pytest.fixture()
def no_downloads(tmp_path, monkeypatch):
    """An empty cache and a CMU mirror that refuses connections."""
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("WALKFIT_CMU_URL", "http://127.0.0.1:9")
    return tmp_path / "cache"


def same_walk(a, b):
    np.testing.assert_array_equal(a.positions, b.positions)
    assert a.phase_frames == b.phase_frames and a.frame_rate == b.frame_rate


# ---------------------------------------------------------------------------------------------
# The grammar: each kind of name and the walk it names


@pytest.mark.parametrize("name, seed, walk_name", [("synthetic", 0, "synthetic"),
                                                   ("synthetic:0", 0, "synthetic"),
                                                   ("synthetic:3", 3, "synthetic:3")])
def test_synthetic_names_give_the_synthetic_target_of_their_seed(name, seed, walk_name):
    ref = resolve_clip(name)
    same_walk(ref, synthetic_reference(seed=seed))
    assert ref.name == walk_name and ref.source == "synthetic"


def test_noise_and_sway_reach_the_synthetic_walk_and_nothing_else(clip_folder):
    ref = resolve_clip("synthetic:2", noise=0.01, sway=5.0)
    same_walk(ref, synthetic_reference(seed=2, noise=0.01, sway=5.0))
    with pytest.raises(InputError, match="synthetic walks only"):
        resolve_clip("07_01", folders=[clip_folder], noise=0.01)
    with pytest.raises(InputError, match="noise"):
        resolve_clip("synthetic", noise=-1.0)


@pytest.mark.parametrize("name", ["07_01", "cmu:07_01"])
def test_a_trial_id_is_found_in_the_clip_folders(clip_folder, name):
    ref = resolve_clip(name, folders=[clip_folder])
    same_walk(ref, load_reference(clip_folder / "07_01.bvh"))
    assert ref.name == "07_01" and ref.source == "cmu:07_01" and ref.motion is not None


def test_the_bvh_is_read_before_the_amc_of_the_same_name(clip_folder):
    location = locate_clip("cmu:07_05", folders=[clip_folder])
    assert location.path == clip_folder / "07_05.bvh"
    (clip_folder / "07_05.bvh").unlink()
    location = locate_clip("cmu:07_05", folders=[clip_folder])
    assert (location.path, location.asf) == (clip_folder / "07_05.amc", clip_folder / "07.asf")


def test_a_name_that_is_no_trial_is_looked_up_in_the_clip_folders(clip_folder, tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    ref = resolve_clip("walk", folders=[other, clip_folder])
    same_walk(ref, load_reference(clip_folder / "walk.bvh"))
    assert ref.name == "walk" and ref.source == f"file:{clip_folder / 'walk.bvh'}"


@pytest.mark.parametrize("prefix", ["", "file:"])
def test_a_path_names_its_file(clip_folder, prefix):
    amc = clip_folder / "07_05.amc"
    ref = resolve_clip(f"{prefix}{amc}", folders=[])
    same_walk(ref, load_reference(amc))
    assert ref.name == "07_05" and ref.source == f"file:{amc}"


def test_an_amc_takes_the_asf_it_is_given(clip_folder, tmp_path):
    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(clip_folder / "07_05.amc", alone / "07_05.amc")
    with pytest.raises(MocapFormatError, match="ASF"):
        resolve_clip(alone / "07_05.amc")
    ref = resolve_clip(alone / "07_05.amc", asf=clip_folder / "07.asf")
    same_walk(ref, load_reference(clip_folder / "07_05.amc"))
    with pytest.raises(InputError, match="asf="):
        locate_clip("synthetic", asf=clip_folder / "07.asf")


def test_a_folder_stands_for_its_clips_where_several_are_wanted(clip_folder):
    walks = resolve_clips([clip_folder])
    assert [w.name for w in walks] == ["07_01", "07_05", "walk"]
    assert [loc.path.name for loc in locate_clips(clip_folder)] == ["07_01.bvh", "07_05.bvh", "walk.bvh"]
    with pytest.raises(InputError, match=r"folder of 3 clips \(07_01, 07_05, walk\): name one"):
        resolve_clip(clip_folder)


def test_walks_are_named_once(clip_folder):
    with pytest.raises(InputError, match="unique"):
        resolve_clips(["synthetic", "synthetic:0"])
    with pytest.raises(InputError, match=r"\['07_01'\]"):
        resolve_clips(["07_01", clip_folder], folders=[clip_folder])
    ready = synthetic_reference(seed=5, name="mine")
    assert resolve_clips([ready, "synthetic"])[0] is ready


def test_default_clip_folders_are_the_environment_or_the_shared_folder_then_the_shipped_clips(
        monkeypatch, tmp_path):
    shipped = samples.shipped_clip_folder()
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(tmp_path / "mine"))
    assert default_clip_folders() == (tmp_path / "mine", shipped)
    monkeypatch.delenv("WALKFIT_MOCAP_DIR")
    monkeypatch.setattr(clips, "SHARED_CLIP_FOLDER", tmp_path)
    assert default_clip_folders() == (tmp_path, shipped)
    monkeypatch.setattr(clips, "SHARED_CLIP_FOLDER", tmp_path / "absent")
    assert default_clip_folders() == (shipped,)


def test_the_paper_styles_are_found_offline_in_the_shipped_clips(monkeypatch, tmp_path):
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("WALKFIT_MOCAP_DIR", raising=False)
    monkeypatch.setattr(clips, "SHARED_CLIP_FOLDER", tmp_path / "absent")
    for trial in ("07_01", "07_05", "07_12", "08_07"):
        location = locate_clip(trial)          # download=False: found without the network
        assert location.path == samples.shipped_clip_folder() / f"{trial}.bvh"
    with pytest.raises(InputError, match="downloading is not allowed"):
        locate_clip("08_01")


# ---------------------------------------------------------------------------------------------
# CMU trials: the cache, downloads


def test_a_trial_in_the_cache_is_read_from_there(cmu_dir, tmp_path):
    cache = tmp_path / "cache"
    (cache / "cmu").mkdir(parents=True)
    for name in ("07.asf", "07_05.amc"):
        shutil.copy(cmu_dir / name, cache / "cmu" / name)
    location = locate_clip("07_05", folders=[], cache_dir=cache)
    assert location == ClipLocation("07_05", "cmu:07_05", cache / "cmu" / "07_05.amc",
                                    cache / "cmu" / "07.asf")


@pytest.fixture()
def cmu_mirror(cmu_dir, tmp_path):
    """A local HTTP server laid out like CMU's site, holding subject 07's ASF and 07_05.amc."""
    site = tmp_path / "site" / "07"
    site.mkdir(parents=True)
    shutil.copy(cmu_dir / "07.asf", site / "07.asf")
    shutil.copy(cmu_dir / "07_05.amc", site / "07_05.amc")
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(tmp_path / "site"))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def test_a_trial_at_hand_nowhere_is_downloaded_only_when_allowed(cmu_dir, cmu_mirror, tmp_path,
                                                                  monkeypatch):
    monkeypatch.setenv("WALKFIT_CMU_URL", cmu_mirror)
    cache = tmp_path / "cache"
    with pytest.raises(InputError, match="downloading is not allowed"):
        locate_clip("cmu:07_05", folders=[], cache_dir=cache)
    assert not (cache / "cmu" / "07_05.amc").exists()
    calls = []
    ref = resolve_clip("cmu:07_05", folders=[], cache_dir=cache, download=True,
                       progress=lambda done, total: calls.append((done, total)))
    assert (cache / "cmu" / "07_05.amc").read_bytes() == (cmu_dir / "07_05.amc").read_bytes()
    assert ref.source == "cmu:07_05" and calls and calls[-1][0] == calls[-1][1]
    same_walk(ref, load_reference(cmu_dir / "07_05.amc"))
    with pytest.raises(DownloadError, match="07_99"):
        locate_clip("07_99", folders=[], cache_dir=cache, download=True)


# ---------------------------------------------------------------------------------------------
# Bad names: one error each, naming the clip


@pytest.fixture()
def bad_folder(tmp_path):
    """A clip folder holding what is not a clip: notes.txt, a skeleton, a corrupt BVH, an empty
    folder."""
    folder = tmp_path / "bad"
    (folder / "empty").mkdir(parents=True)
    (folder / "notes.txt").write_text("not a clip\n")
    (folder / "07.asf").write_text(":root\n")
    (folder / "broken.bvh").write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    return folder


def bad_names(folder):
    return ["no_such_clip", "synthetic:x", "synthetic:-1", "synthetic:", "cmu:7_1", "cmu:",
            "cmu:walk please", "file:", "", f"{folder}/missing.bvh", f"file:{folder}/missing.bvh",
            f"{folder}/notes.txt", f"{folder}/07.asf", f"{folder}/empty", f"{folder}/broken.bvh"]


def test_every_bad_name_gets_an_error_naming_it(bad_folder, no_downloads):
    for name in bad_names(bad_folder):
        with pytest.raises(WalkfitError) as info:
            resolve_clip(name, folders=[bad_folder], download=True)
        assert isinstance(info.value, InputError)
        shown = name if not name.endswith("broken.bvh") else "broken.bvh"
        assert shown in str(info.value), (name, str(info.value))


def test_a_name_that_is_not_text_or_a_path_is_a_type_error():
    with pytest.raises(TypeError, match="clip must be a clip name"):
        locate_clip(7)


def test_the_same_bad_name_gives_the_same_error_in_the_cli_table2_and_the_app(bad_folder, no_downloads,
                                                                              monkeypatch):
    from ui import reference
    from walkfit.cli._fit import load_target
    from walkfit.experiments import resolve_references

    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(bad_folder))
    callers = {"cli": load_target, "table2": lambda name: resolve_references([name]),
               "app": reference.load_choice}
    for name in bad_names(bad_folder):
        errors = {}
        for caller, call in callers.items():
            with pytest.raises(WalkfitError) as info:
                call(name)
            errors[caller] = (type(info.value), str(info.value))
        assert errors["cli"] == errors["table2"] == errors["app"], (name, errors)


def test_the_app_shows_the_resolvers_message_for_a_bad_link(bad_folder, no_downloads, monkeypatch):
    from streamlit.testing.v1 import AppTest

    from test_app_pages import APP, TIMEOUT

    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(bad_folder))
    for name in ("synthetic:x", f"{bad_folder}/notes.txt"):
        with pytest.raises(InputError) as info:
            resolve_clip(name)
        at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
        at.query_params["ref"] = name
        at.run()
        assert not at.exception
        assert any(str(info.value) in e.value for e in at.error), [e.value for e in at.error]


def test_confined_names_cannot_reach_files_outside_the_folders(clip_folder, tmp_path):
    secret = tmp_path / "secret.bvh"
    secret.write_text("HIERARCHY\nnot for you\n")
    for name in (str(secret), f"file:{secret}", f"file:{clip_folder}/../secret.bvh", str(tmp_path)):
        with pytest.raises(InputError, match="only clips in these folders") as info:
            locate_clip(name, confine_to=[clip_folder])
        assert "not for you" not in str(info.value)
    assert locate_clip(f"file:{clip_folder / 'walk.bvh'}", confine_to=[clip_folder]).name == "walk"
    assert locate_clip("07_01", folders=[clip_folder], confine_to=[]).name == "07_01"


# ---------------------------------------------------------------------------------------------
# Uploads: what counts as one clip


@pytest.mark.parametrize("files, match", [
    ([], "no file"),
    ([("walk.txt", b"hello")], "wrong format"),
    ([("walk", b"hello")], "no extension"),
    ([("07_05.amc", b"x")], "needs its ASF"),
    ([("a.bvh", b"x"), ("b.bvh", b"y")], "upload one clip"),
    ([("07.asf", b"x")], "upload one clip"),
    ([("big.bvh", b"0" * (MAX_UPLOAD_MB * 1_000_000 + 1))], "limited to"),
])
def test_classify_upload_refuses_what_is_not_one_clip(files, match):
    with pytest.raises(MocapFormatError, match=match):
        classify_upload(files)


def test_classify_upload_sorts_amc_and_asf():
    name, data, asf_name, asf_data = classify_upload([("07.ASF", b"s"), ("07_05.amc", b"m")])
    assert (name, data, asf_name, asf_data) == ("07_05.amc", b"m", "07.ASF", b"s")


def test_an_upload_reads_as_the_same_walk_as_its_file(cmu_dir):
    from walkfit.mocap import reference_from_upload

    ref = reference_from_upload(*classify_upload([("07.asf", (cmu_dir / "07.asf").read_bytes()),
                                                  ("07_05.amc", (cmu_dir / "07_05.amc").read_bytes())]))
    same_walk(ref, load_reference(cmu_dir / "07_05.amc"))
    assert ref.name == "07_05" and ref.source == "upload:07_05.amc"


def test_clip_locations_are_values():
    assert locate_clip("synthetic:4") == locate_clip("synthetic:4")
    assert hash(locate_clip("synthetic:4")) == hash(ClipLocation("synthetic:4", "synthetic", seed=4))


@pytest.mark.parametrize("name", ["a" * 5000, "x\x00y", "file:" + "b" * 5000 + ".bvh", "/d" * 3000,
                                  "cmu:\x00"])
def test_names_the_file_system_cannot_look_up_are_input_errors(name, tmp_path):
    for confine_to in (None, [tmp_path]):
        with pytest.raises(InputError) as info:
            locate_clip(name, folders=[tmp_path], confine_to=confine_to)
        assert len(str(info.value)) < 800
