"""walkfit's Streamlit app: ``streamlit run app.py``.

Eight pages: one per part of the paper (Liang & Li, "Enhancing Procedural Animation with Motion
Capture Data") and one past it, on what its walk model misses. Each page is a short script in
``app_pages/`` that calls into :mod:`walkfit`; the
pieces they share (the reference-walk picker, cached loaders, link settings) are in :mod:`ui`.

The folder is deliberately not called ``pages/``: Streamlit (1.68) still switches to its old
folder-based navigation when a ``pages/`` folder sits beside the main script, until the first run
that calls ``st.navigation``. On a freshly started server, a first visit to a shared link such as
``/fit`` would then run the page without this script (no sidebar, old navigation) and keep doing
so; ``AppTest`` runs every rerun that way.
"""
import streamlit as st

from ui import presentation, reference

st.set_page_config(page_title="walkfit", page_icon=":material/directions_walk:", layout="wide")

PAGES = [
    st.Page("app_pages/home.py", title="Home", icon=":material/home:", default=True),
    st.Page("app_pages/attributes.py", title="Walk attributes", icon=":material/tune:",
            url_path="attributes"),
    st.Page("app_pages/ankle_path.py", title="Ankle path", icon=":material/gesture:", url_path="ankle-path"),
    st.Page("app_pages/mocap.py", title="Mocap and key frames", icon=":material/accessibility_new:",
            url_path="mocap"),
    st.Page("app_pages/schedules.py", title="Cooling schedules", icon=":material/thermostat:",
            url_path="schedules"),
    st.Page("app_pages/fit.py", title="Fit", icon=":material/model_training:", url_path="fit"),
    st.Page("app_pages/direct.py", title="Direct the walk", icon=":material/directions_run:",
            url_path="direct"),
    st.Page("app_pages/misses.py", title="What the model misses", icon=":material/troubleshoot:",
            url_path="misses"),
    st.Page("app_pages/experiments.py", title="Experiments", icon=":material/science:",
            url_path="experiments"),
]

page = st.navigation(PAGES)
presentation.toggle()   # before the page, so the page is laid out in this run's mode
presentation.style()
sidebar = st.sidebar.empty()
with sidebar.container():   # shown while the page runs (a fit can take a while) ...
    reference.render_sidebar()
shown = reference.current_reference()
reference.share_in_url()   # early: a page's own link settings, set while it runs, are not overwritten
page.run()
if reference.current_reference() is not shown:   # ... and again when the page chose another walk
    with sidebar.container():
        reference.render_sidebar()
reference.share_in_url()
