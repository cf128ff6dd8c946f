"""The reference walk of this browser session, the picker that chooses it, and uploads.

Every page fits or compares against one :class:`walkfit.mocap.ReferenceWalk`, kept in
``st.session_state`` (so each browser session has its own). It is chosen by a *choice* string,
a clip name of :mod:`walkfit.mocap._clips` (the same names as ``python -m walkfit fit``), which also
goes into the page's link as ``?ref=...`` so a shared link opens the same walk: ``synthetic`` or
``synthetic:<seed>``, ``cmu:<trial>`` (from the local clip folder, the
download cache, else downloaded from CMU's site or ``$WALKFIT_CMU_URL``), ``file:<path>``. Files
and folders named by path can only be opened inside the clip folders
(:func:`walkfit.mocap.default_clip_folders`) or a folder chosen on the Home page in this session:
a link cannot make the server open any other file.

A session opens on :func:`default_choice`: the real CMU walk 07_01 from the sample clips the
package ships (:data:`walkfit.mocap.DEFAULT_CLIP`), found offline; the synthetic walk
only when that clip cannot be read.

An upload (BVH, or ASF + AMC) goes through :func:`accept_upload`, the same code path the page's
``st.file_uploader`` uses and tests can call with bytes (:func:`walkfit.mocap.classify_upload`
sorts the files). A bad file (wrong format, corrupt, too large) leaves the previous reference
walk in place and stores the reader's message, which :func:`show_error` displays.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import streamlit as st

from ui import loaders
from walkfit.errors import WalkfitError
from walkfit.mocap import (
    DEFAULT_CLIP,
    DEFAULT_STYLES,
    MAX_UPLOAD_MB,
    STYLE_OF_TRIAL,
    UPLOAD_TYPES,
    ReferenceWalk,
    classify_upload,
    default_clip_folders,
    list_local_clips,
    locate_clip,
    upload_warnings,
)

#: session_state keys (all prefixed, so they cannot clash with a page's widget keys).
REFERENCE_KEY = "_wf_reference"
CHOICE_KEY = "_wf_reference_choice"
ERROR_KEY = "_wf_reference_error"
WARNING_KEY = "_wf_reference_warnings"
UPLOAD_DONE_KEY = "_wf_upload_done"
FOLDERS_KEY = "_wf_clip_folders"

#: The query parameter that carries the choice in a shared link.
QUERY_KEY = "ref"
#: The walk a session falls back to when no clip can be opened (made by walkfit, no file needed).
SYNTHETIC_CHOICE = "synthetic"


def clip_folders() -> list[Path]:
    """The folders this session may open clips from: the clip folders and those chosen on Home."""
    return [*default_clip_folders(), *map(Path, st.session_state.get(FOLDERS_KEY, ()))]


def load_choice(choice: str, progress: Callable[[int, int | None], None] | None = None) -> ReferenceWalk:
    """The reference walk a choice string names (a clip name of :mod:`walkfit.mocap._clips`).

    Parameters
    ----------
    choice : str
        E.g. ``'synthetic'``, ``'synthetic:<seed>'``, ``'cmu:<trial>'`` or ``'file:<path>'``.
    progress : callable, optional
        ``progress(bytes_done, bytes_total_or_None)`` while a CMU trial downloads.

    Returns
    -------
    ReferenceWalk

    Raises
    ------
    walkfit.errors.WalkfitError
        A name that names nothing (or a file outside :func:`clip_folders`), a clip that cannot
        be read or downloaded.
    """
    location = locate_clip(choice, download=True, progress=progress,
                                 confine_to=clip_folders())
    return loaders.reference(location)


def default_choice() -> str:
    """The choice a session opens on: ``cmu:07_01`` (:data:`walkfit.mocap.DEFAULT_CLIP`,
    shipped with the package) when it can be located offline, else ``'synthetic'``."""
    choice = f"cmu:{DEFAULT_CLIP}"
    try:
        locate_clip(choice, download=False, confine_to=clip_folders())
    except WalkfitError:
        return SYNTHETIC_CHOICE
    return choice


def current_reference() -> ReferenceWalk:
    """This session's reference walk; on a session's first run, the link's ``?ref=`` or
    :func:`default_choice`.

    Returns
    -------
    ReferenceWalk
    """
    state = st.session_state
    if REFERENCE_KEY not in state:
        choice = st.query_params.get(QUERY_KEY)
        ref = None
        if choice:
            try:
                ref = load_choice(choice)
            except WalkfitError as err:
                state[ERROR_KEY] = (f"The link's reference walk could not be opened ({err}); using "
                                    "the default walk.")
        if ref is None:
            choice = default_choice()
            try:
                ref = load_choice(choice)
            except WalkfitError:           # the shipped clip is there but cannot be read
                choice = SYNTHETIC_CHOICE
                ref = load_choice(choice)
        state[REFERENCE_KEY] = ref
        state[CHOICE_KEY] = choice
    return state[REFERENCE_KEY]


def current_choice() -> str | None:
    """The choice string of the current walk (None for an upload, which a link cannot carry)."""
    current_reference()
    return st.session_state.get(CHOICE_KEY)


def set_reference(ref: ReferenceWalk, choice: str | None) -> None:
    """Make ``ref`` this session's reference walk and clear any earlier error or warning."""
    st.session_state[REFERENCE_KEY] = ref
    st.session_state[CHOICE_KEY] = choice
    st.session_state.pop(ERROR_KEY, None)
    st.session_state.pop(WARNING_KEY, None)


def choose(choice: str, progress=None) -> bool:
    """Load ``choice`` and make it the reference walk; on failure keep the old one and store why.

    Returns
    -------
    bool
        Whether the reference walk changed.
    """
    previous = current_reference()
    try:
        ref = load_choice(choice, progress=progress)
    except WalkfitError as err:
        st.session_state[ERROR_KEY] = f"{err} — the reference walk stays {previous.name!r}."
        return False
    set_reference(ref, choice)
    return True


def accept_upload(files: Sequence[tuple[str, bytes]]) -> bool:
    """Read an upload and make it the reference walk; a bad file keeps the previous one.

    This is what the Home page's uploader calls; tests call it with bytes directly.

    Parameters
    ----------
    files : sequence of (str, bytes)
        File name and content of each uploaded file.

    Returns
    -------
    bool
        Whether the reference walk changed. When False, the reason is in the session (see
        :func:`show_error`) and the previous reference walk is untouched.
    """
    previous = current_reference()
    try:
        upload = classify_upload(files)
        ref = loaders.clip_from_upload(*upload)
    except WalkfitError as err:
        st.session_state[ERROR_KEY] = (f"Upload refused: {err}. The reference walk stays "
                                       f"{previous.name!r}.")
        return False
    set_reference(ref, None)
    st.session_state[WARNING_KEY] = upload_warnings(upload[0], upload[2])
    return True


def handle_uploader(uploaded) -> None:
    """Pass newly uploaded files (``st.file_uploader`` with several files) to :func:`accept_upload` once."""
    if not uploaded:
        st.session_state.pop(UPLOAD_DONE_KEY, None)
        return
    ids = tuple(f.file_id for f in uploaded)
    if st.session_state.get(UPLOAD_DONE_KEY) == ids:
        return
    st.session_state[UPLOAD_DONE_KEY] = ids
    accept_upload([(f.name, f.getvalue()) for f in uploaded])


def show_error() -> None:
    """Show the last refusal (bad upload, failed download), if any, as ``st.error``, and the
    current upload's warnings (:func:`walkfit.mocap.upload_warnings`) as ``st.warning``."""
    message = st.session_state.get(ERROR_KEY)
    if message:
        st.error(message, icon=":material/error:")
    for warning in st.session_state.get(WARNING_KEY, ()):
        st.warning(warning, icon=":material/warning:")


def share_in_url() -> None:
    """Put the current choice into the page's link (``?ref=...``); uploads are not shareable."""
    choice = current_choice()
    if choice is None:
        if QUERY_KEY in st.query_params:
            del st.query_params[QUERY_KEY]
    elif st.query_params.get(QUERY_KEY) != choice:
        st.query_params[QUERY_KEY] = choice


def summary(ref: ReferenceWalk) -> str:
    """One line describing a reference walk, for captions."""
    n1, n2, n3 = ref.phase_frames
    return (f"**{ref.name}** ({ref.source}): one gait cycle of {ref.n_frames} frames at "
            f"{ref.frame_rate:g} fps ({ref.duration:.2f} s), phase frames n1 = {n1}, n2 = {n2}, n3 = {n3}")


def render_sidebar() -> None:
    """The current reference walk (for the sidebar), with a link to the picker on Home."""
    ref = current_reference()
    with st.container():
        st.markdown("**Reference walk**")
        st.caption(summary(ref))
        st.page_link("app_pages/home.py", label="Change the reference walk", icon=":material/swap_horiz:")


def _quick_label(choice) -> str:
    if choice is None:
        return f"{current_reference().name} (uploaded)"
    if choice.startswith("synthetic"):
        return "synthetic target" + ("" if choice == "synthetic" else f" (seed {choice.partition(':')[2]})")
    trial = choice.partition(":")[2]
    style = STYLE_OF_TRIAL.get(trial)
    return f"{trial} ({style})" if style else Path(trial).name


def _on_quick(key):
    choose(st.session_state[key])


def quick_picker(key: str = "quick_reference") -> None:
    """A one-line choice of the reference walk (synthetic target or a CMU style) for other pages.

    The full picker (folders, any trial, uploads) stays on Home; this one offers the synthetic
    target and the four styles, plus the current walk when it is something else.
    """
    current = current_choice()
    options = ["synthetic"] + [f"cmu:{t}" for t in DEFAULT_STYLES.values()]
    if current not in options:
        options = [current] + options
    st.session_state[key] = current
    st.selectbox("Reference walk", options, format_func=_quick_label, key=key, on_change=_on_quick,
                 args=(key,), help="The walk the search tries to reproduce; more choices on Home.")
    show_error()


def render_picker() -> None:
    """The full reference-walk picker (Home page): synthetic, CMU trial, local folder, upload."""
    current_reference()  # a link's bad ?ref= is reported on the first run
    st.subheader("Reference walk")
    slot = st.empty()
    tab_syn, tab_cmu, tab_local, tab_upload = st.tabs(
        ["Synthetic target", "CMU trial", "Local folder", "Upload"])
    with tab_syn:
        st.markdown("A walk made by walkfit's own generator from **hidden** attributes, with no "
                    "mocap file needed. A fit should find the hidden attributes again: a check "
                    "that the search works.")
        seed = st.number_input("Seed of the hidden attributes", min_value=0, max_value=10**6,
                               value=0, step=1, key="picker_synthetic_seed")
        if st.button("Use the synthetic target", key="picker_use_synthetic"):
            choose(f"synthetic:{int(seed)}" if seed else "synthetic")
    with tab_cmu:
        _render_cmu_tab()
    with tab_local:
        _render_local_tab()
    with tab_upload:
        uploaded = st.file_uploader(
            "A BVH file, or an ASF skeleton together with its AMC motion", type=list(UPLOAD_TYPES),
            accept_multiple_files=True, max_upload_size=MAX_UPLOAD_MB, key="picker_upload")
        handle_uploader(uploaded)
    with slot.container():
        show_error()
        st.markdown("Every page compares against this walk: " + summary(current_reference()))


def _render_cmu_tab() -> None:
    st.markdown("The four walking styles walkfit fits, one click each. A trial is taken from the "
                "local clip folder when it is there, else from the download cache, else "
                "downloaded from mocap.cs.cmu.edu.")
    cols = st.columns(len(DEFAULT_STYLES))
    for col, (style, trial) in zip(cols, DEFAULT_STYLES.items()):
        if col.button(f"{trial} · {style}", key=f"picker_style_{trial}", width="stretch"):
            _choose_with_progress(f"cmu:{trial}")
    with st.form("picker_cmu_form", border=False):
        trial = st.text_input("Any CMU trial id (subject_take)", value="", placeholder="e.g. 35_01",
                              key="picker_trial")
        submitted = st.form_submit_button("Load trial")
    if submitted and trial.strip():
        _choose_with_progress(f"cmu:{trial.strip()}")


def _choose_with_progress(choice: str) -> None:
    bar = st.progress(0.0, text=f"Loading {choice}…")

    def progress(done, total):
        frac = 0.0 if not total else min(done / total, 1.0)
        bar.progress(frac, text=f"Downloading {choice}: {done / 1e3:.0f} kB")

    choose(choice, progress=progress)
    bar.empty()


def _render_local_tab() -> None:
    default = next((f for f in default_clip_folders() if f.is_dir()), None)
    folder = st.text_input("Folder of BVH or ASF + AMC files", value="" if default is None else str(default),
                           key="picker_folder")
    if not folder.strip():
        st.info("Set a folder (or the environment variable WALKFIT_MOCAP_DIR).")
        return
    try:
        found = list_local_clips(folder.strip())
    except WalkfitError as err:
        st.warning(str(err))
        return
    if not found:
        st.info(f"No BVH or AMC + ASF clips in {folder}.")
        return
    pick = st.selectbox("Clip", range(len(found)), format_func=lambda i: found[i].label, key="picker_clip")
    if st.button("Use this clip", key="picker_use_local"):
        folders = st.session_state.setdefault(FOLDERS_KEY, [])
        if folder.strip() not in folders:
            folders.append(folder.strip())
        choose(f"file:{found[pick].path}")
