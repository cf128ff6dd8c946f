"""The reference-walk picker: uploads (good and bad), the CMU one-click styles, the local folder.

A bad upload must show the reader's message and keep the previous reference walk. Uploads go
through ``st.file_uploader`` in AppTest, the same code path the page uses
(:func:`walkfit.mocap._uploads.classify_upload`, tested in ``test_clips.py``, sorts the files).
"""
from __future__ import annotations

import numpy as np
import pytest
from streamlit.testing.v1 import AppTest

from test_app_pages import APP, TIMEOUT, chart_elements, open_page
from test_clips import cmu_mirror  # noqa: F401 (the fixture of a local CMU mirror)
from test_mocap_clips import available
from ui import reference
from walkfit.mocap import MAX_UPLOAD_MB
from walkfit.mocap import _samples as samples

REF, CHOICE = reference.REFERENCE_KEY, reference.CHOICE_KEY


def upload(at: AppTest, *files):
    """Put files (name, bytes) into the Home page's uploader and rerun."""
    at.file_uploader(key="picker_upload").set_value([(name, data, "application/octet-stream")
                                                     for name, data in files])
    return at.run()


@pytest.fixture()
def local_clips(cmu_dir, monkeypatch):
    """Point the app's local clip folder at the CMU test clips."""
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    return cmu_dir


# ---------------------------------------------------------------------------------------------
# uploads in the app


def test_corrupt_upload_shows_the_reader_error_and_keeps_the_walk():
    at = open_page()
    before = at.session_state[REF]
    upload(at, ("broken.bvh", b"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n"))
    assert not at.exception
    message = " ".join(e.value for e in at.error)
    assert "broken.bvh" in message and "line" in message and "stays 'synthetic'" in message
    assert at.session_state[REF].name == before.name
    np.testing.assert_array_equal(at.session_state[REF].positions, before.positions)
    assert at.session_state[CHOICE] == "synthetic"
    # the rest of the page is still there
    assert chart_elements(at) and at.get("graphviz_chart")


def test_wrong_format_and_too_large_uploads_are_refused():
    at = open_page()
    # the uploader itself only takes .bvh/.asf/.amc names; a picture renamed .bvh reaches the reader
    upload(at, ("photo.bvh", b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4))
    assert any("photo.bvh" in e.value and "stays 'synthetic'" in e.value for e in at.error)
    upload(at, ("huge.bvh", b" " * (MAX_UPLOAD_MB * 1_000_000 + 10)))
    assert any("limited to" in e.value for e in at.error)
    assert at.session_state[CHOICE] == "synthetic"


@pytest.mark.data
def test_good_upload_then_bad_upload_keeps_the_uploaded_clip(cmu_dir):
    at = open_page()
    upload(at, ("07_01.bvh", (cmu_dir / "07_01.bvh").read_bytes()))
    assert not at.error, [e.value for e in at.error]
    ref = at.session_state[REF]
    assert ref.name == "07_01" and ref.source == "upload:07_01.bvh" and ref.motion is not None
    assert at.session_state[CHOICE] is None  # an upload cannot travel in a link
    assert "ref" not in at.query_params
    text = (cmu_dir / "07_01.bvh").read_text()
    upload(at, ("07_01_cut.bvh", text[: len(text) // 3].encode()))
    assert any("07_01_cut.bvh" in e.value and "stays '07_01'" in e.value for e in at.error)
    assert at.session_state[REF].name == "07_01"
    np.testing.assert_array_equal(at.session_state[REF].positions, ref.positions)


@pytest.mark.data
def test_asf_and_amc_upload_together(cmu_dir):
    at = open_page()
    upload(at, ("07.asf", (cmu_dir / "07.asf").read_bytes()),
           ("07_05.amc", (cmu_dir / "07_05.amc").read_bytes()))
    assert not at.error, [e.value for e in at.error]
    assert at.session_state[REF].name == "07_05"
    upload(at, ("07_05.amc", (cmu_dir / "07_05.amc").read_bytes()))
    assert any("needs its ASF" in e.value for e in at.error)
    assert at.session_state[REF].name == "07_05"


# ---------------------------------------------------------------------------------------------
# CMU trials and the local folder


@pytest.mark.data
def test_style_button_loads_the_trial_from_the_local_folder_and_shares_it(local_clips):
    at = open_page()
    at.button(key="picker_style_07_12").click().run()
    assert not at.exception and not at.error, [e.value for e in at.error]
    ref = at.session_state[REF]
    assert ref.name == "07_12" and ref.source == "cmu:07_12"
    assert at.query_params.get("ref") == "cmu:07_12"
    # a new session opened from that link gets the same walk
    other = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    other.query_params["ref"] = "cmu:07_12"
    other.run()
    np.testing.assert_allclose(other.session_state[REF].positions, ref.positions)


@pytest.mark.data
def test_local_folder_lists_clips_and_loads_one(local_clips):
    at = open_page()
    options = at.selectbox(key="picker_clip").options
    trial = available("08_01.amc", "08_07.amc")[:-4]
    assert any(o.startswith(trial) and "[amc]" in o for o in options)
    index = next(i for i, o in enumerate(options) if o.startswith(trial) and "[amc]" in o)
    at.selectbox(key="picker_clip").set_value(index)
    at.button(key="picker_use_local").click().run()
    assert not at.error, [e.value for e in at.error]
    assert at.session_state[REF].name == trial
    assert at.session_state[CHOICE].startswith("file:")


def test_bad_trial_id_is_refused_and_the_walk_kept():
    at = open_page()
    at.text_input(key="picker_trial").set_value("walk please")
    next(b for b in at.button if b.label == "Load trial").click().run()
    assert not at.exception
    assert any("walk please" in e.value for e in at.error)
    assert at.session_state[CHOICE] == "synthetic"


@pytest.mark.data
def test_trial_not_at_hand_is_downloaded_with_progress(cmu_dir, tmp_path, monkeypatch, request):
    """A trial in neither the folder nor the cache is fetched (from a local mirror of CMU's site)."""
    mirror = request.getfixturevalue("cmu_mirror")
    empty = tmp_path / "no_clips"
    empty.mkdir()
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(empty))
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("WALKFIT_CMU_URL", mirror)
    from walkfit.mocap import _clips as clips
    monkeypatch.setattr(clips, "default_clip_folders", lambda: (empty,))   # 07_05 ships: hide the package's
    at = open_page()
    # nor among the clips shipped in the package (07_05.bvh is one)
    monkeypatch.setattr(samples, "shipped_clip_folder", lambda: empty)
    at.text_input(key="picker_trial").set_value("07_05")
    next(b for b in at.button if b.label == "Load trial").click().run()
    assert not at.exception and not at.error, [e.value for e in at.error]
    assert at.session_state[REF].name == "07_05" and at.session_state[REF].source == "cmu:07_05"
    assert (tmp_path / "cache" / "cmu" / "07_05.amc").read_bytes() == (cmu_dir / "07_05.amc").read_bytes()
    # a trial the site does not have: the download error is shown and the walk kept
    at.text_input(key="picker_trial").set_value("07_99")
    next(b for b in at.button if b.label == "Load trial").click().run()
    assert any("07_99" in e.value and "stays '07_05'" in e.value for e in at.error)


def test_bad_upload_loses_nothing_else():
    """A fit result and the page settings survive a refused upload."""
    at = open_page("app_pages/fit.py", iterations="20", seed="4")
    at.button[0].click().run()
    record = at.session_state["_wf_fit_result"]
    at.switch_page("app_pages/home.py").run()
    upload(at, ("broken.bvh", b"HIERARCHY\nROOT Hips\n{\n"))
    assert any("Upload refused" in e.value for e in at.error)
    at.switch_page("app_pages/fit.py").run()
    assert not at.exception
    assert at.session_state["_wf_fit_result"] is record
    assert chart_elements(at), "the fit result is no longer shown"
    assert "20 iterations" in at.success[0].value


def test_a_link_cannot_open_files_outside_the_clip_folders(tmp_path):
    secret = tmp_path / "secret.bvh"
    secret.write_text("HIERARCHY\nnot for you\n")
    for ref in (f"file:{secret}", "file:/etc/passwd"):
        at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
        at.query_params["ref"] = ref
        at.run()
        assert not at.exception
        assert at.session_state[CHOICE] == f"cmu:{samples.DEFAULT_CLIP}"   # the default walk
        message = " ".join(e.value for e in at.error)
        assert "could not be opened" in message and "not for you" not in message
