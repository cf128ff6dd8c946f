"""Presentation mode: the app set for a projector in front of a class.

A toggle in the sidebar (:func:`toggle`, kept in the link as ``?present=1``) switches it on. Then

* the "In the code" captions (:func:`in_the_code`) and the long explanations (:func:`explain`)
  fold into closed expanders, so the screen holds the controls and the pictures;
* the fonts grow (:func:`style`, the style sheet of every page) and so do the charts
  (:func:`scaled`: plotly figures' fonts and heights by :data:`SCALE`).

Pages write their text through these functions in both modes, so switching the mode never
changes what a page says, only how much of it is open. :func:`plain` turns a code name
(``step_length``) into the words shown on screen (``step length``).
"""
from __future__ import annotations

import streamlit as st

#: Widget key and query parameter of the toggle (``?present=1`` in a shared link).
QUERY_KEY = "present"
#: How much larger fonts and charts are in presentation mode.
SCALE = 1.3
#: Font size of plotly charts in presentation mode (pixels; plotly's default is 12).
CHART_FONT = 16
#: Label of the expanders the code notes fold into.
CODE_LABEL = "In the code"
#: Label of the expanders the long explanations fold into.
EXPLAIN_LABEL = "More about this"


def is_on() -> bool:
    """Whether presentation mode is on in this session (the toggle, else the link's ``?present=``)."""
    if QUERY_KEY in st.session_state:
        return bool(st.session_state[QUERY_KEY])
    return st.query_params.get(QUERY_KEY, "").lower() in ("1", "true", "on", "yes")


def toggle() -> bool:
    """The sidebar's "Presentation mode" toggle, kept in the link; returns whether it is on.

    Call it before the page runs (``app.py`` does), so every page sees the mode of this run.
    """
    on = st.sidebar.toggle("Presentation mode", value=False, key=QUERY_KEY, bind="query-params",
                           help="For a projector: larger walkers and fonts, the code notes and long "
                                "explanations folded away. The mode is kept in the page's link.")
    return bool(on)


#: Pixels above a page's title (Streamlit's own is 6rem): the first screen holds more of the page.
TOP_PADDING = 48


def style() -> None:
    """The page's style sheet: a smaller top margin; in presentation mode fonts :data:`SCALE` times larger."""
    css = f'[data-testid="stMainBlockContainer"] {{ padding-top: {TOP_PADDING}px !important; }}'
    if is_on():
        css += f" html {{ font-size: {16 * SCALE:.0f}px; }}"
    st.html(f"<style>{css}</style>")


def in_the_code(text: str) -> None:
    """A note on where the page's ideas live in ``walkfit`` (code names allowed).

    Shown as a caption beginning "In the code"; in presentation mode folded into a closed
    expander of that name.

    Parameters
    ----------
    text : str
        Markdown; "In the code: " is put in front unless it starts so already.
    """
    if not text.lower().startswith("in the code"):
        text = f"In the code: {text}"
    if is_on():
        with st.expander(CODE_LABEL, icon=":material/code:"):
            st.caption(text)
    else:
        st.caption(text)


def explain(text: str, label: str = EXPLAIN_LABEL) -> None:
    """A long explanation: open markdown, in presentation mode a closed expander named `label`."""
    if is_on():
        with st.expander(label, icon=":material/menu_book:"):
            st.markdown(text)
    else:
        st.markdown(text)


def plain(name: str) -> str:
    """The words shown on screen for a code name.

    Examples
    --------
    >>> plain("crossing_lead")
    'crossing lead'
    >>> plain("f current")
    'f current'
    """
    return name.replace("_", " ")


def scaled(fig):
    """A plotly figure (``go.Figure`` or dict) with fonts and height grown for a projector.

    Outside presentation mode the figure is returned untouched. The figure's own height (or
    plotly's 450 px) grows by :data:`SCALE`, its fonts to :data:`CHART_FONT` px.
    """
    if not is_on():
        return fig
    layout = fig.get("layout", {}) if isinstance(fig, dict) else fig.layout
    height = layout.get("height") if isinstance(layout, dict) else layout.height
    font = {"size": CHART_FONT}
    new_height = int(round((height or 450) * SCALE))
    if isinstance(fig, dict):
        fig = {**fig, "layout": {**layout, "height": new_height,
                                 "font": {**layout.get("font", {}), **font}}}
        return fig
    return fig.update_layout(height=new_height, font=font)
