"""How the pages put plotly charts on the screen.

:func:`show` draws a plotly figure at the width of its column with a stable key, grown for a
projector in presentation mode (:func:`ui.presentation.scaled`). A figure may be a ``go.Figure``
or the plain dict of :mod:`walkfit.plotting`'s ``as_dict=True`` builders (tested against their
``go.Figure`` twins), which is sent as it is, without a second validation.

The chart is a Streamlit component (``st.components.v2``, drawn in the page, no iframe) that
keeps one plotly.js chart on the page across reruns and hands it each new figure with
``Plotly.react`` (``ui/plotly_react.js``): plotly.js redraws only what changed, and a 3-D scene
keeps its WebGL context. ``st.plotly_chart`` puts a new chart in place of the old one whenever
the figure changes (the figure is part of its element's identity), and the browser builds it
from scratch. plotly.js itself is the copy the plotly package ships, served by Streamlit as a
component folder and loaded once per browser tab. Where Streamlit has no ``components.v2``, or
the environment variable :data:`ENV` is ``"plotly_chart"``, :func:`show` uses
``st.plotly_chart``.

:func:`skeleton_chart` shows a 3-D skeleton figure (its height and camera are the figure's own:
:mod:`walkfit.plotting._scene3d` sizes the scene so the walkers fill it).
"""
from __future__ import annotations

import functools
import os
from pathlib import Path

import plotly
import plotly.graph_objects as go
import plotly.io as pio
import streamlit as st
from plotly.io.json import to_json_plotly

from ui import presentation

#: Plotly's tool bar options of every chart.
CONFIG = {"displaylogo": False}
#: The environment variable that chooses how charts are drawn: ``"react"`` (the default, the
#: component) or ``"plotly_chart"`` (``st.plotly_chart``).
ENV = "WALKFIT_CHARTS"
#: The folder holding ``plotly.min.js`` in the plotly package.
PLOTLY_JS_DIR = Path(plotly.__file__).parent / "package_data"
#: The component's script.
REACT_JS = Path(__file__).with_name("plotly_react.js")
#: The Streamlit theme's plotly template (``st.plotly_chart``'s default look), given to a
#: figure dict that has none.
TEMPLATE = "streamlit"


class _Checked(go.Figure):
    """A figure dict that ``st.plotly_chart`` takes as a ``go.Figure`` (already validated): it only
    calls ``to_dict``, which returns the dict itself."""

    def __init__(self, spec: dict):   # no go.Figure state: nothing but to_dict is ever read
        self._spec = spec

    def to_dict(self) -> dict:
        return self._spec


def uses_react() -> bool:
    """Whether :func:`show` draws with the updating component (else ``st.plotly_chart``)."""
    choice = os.environ.get(ENV, "react")
    if choice not in ("react", "plotly_chart"):
        raise ValueError(f"environment variable {ENV}={choice!r}: expected 'react' or 'plotly_chart'")
    return (choice == "react" and hasattr(st, "components") and hasattr(st.components, "v2")
            and (PLOTLY_JS_DIR / "plotly.min.js").is_file())


@functools.cache
def _component():
    """The component's mounting function (registered once per process)."""
    return st.components.v2.component("walkfit_plotly_react", js=REACT_JS.read_text(),
                                      isolate_styles=False)


def _plotly_js_url() -> str:
    """The address, relative to the app's pages, at which Streamlit serves ``plotly.min.js``."""
    from streamlit.components import v1
    folder = v1.declare_component("plotly_js", path=str(PLOTLY_JS_DIR))   # registers the folder
    return f"component/{folder.name}/plotly.min.js"


@functools.cache
def _template() -> dict:
    return pio.templates[TEMPLATE].to_plotly_json()


def figure_json(fig) -> str:
    """The JSON text of a figure (``go.Figure`` or a valid figure dict, not validated again); a
    dict without a template takes the Streamlit theme's (:data:`TEMPLATE`)."""
    if isinstance(fig, go.Figure):
        return fig.to_json(validate=False)
    layout = fig.get("layout", {})
    if "template" not in layout:
        fig = {**fig, "layout": {**layout, "template": _template()}}
    return to_json_plotly(fig)


def show(fig, key: str, config: dict | None = None) -> None:
    """Draw a plotly figure (``go.Figure`` or a figure dict) full width, with a stable ``key``.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        A dict must be a valid figure (``go.Figure(fig)`` would accept it): it is not checked again.
    key : str
        The chart's key: the same key on the next rerun updates the same chart.
    config : dict, optional
        Plotly config, added to :data:`CONFIG`.
    """
    fig = presentation.scaled(fig)
    config = {**CONFIG, **(config or {})}
    if uses_react():
        _component()(key=key, data={"figure": figure_json(fig), "config": config,
                                    "plotly": _plotly_js_url()}, width="stretch", height="content")
    else:
        st.plotly_chart(_Checked(fig) if isinstance(fig, dict) else fig, key=key, width="stretch",
                        config=config)


def skeleton_chart(fig, key: str) -> None:
    """Show a 3-D skeleton figure (:func:`show`).

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        With a 3-D scene (e.g. from ``skeleton_animation``, with ``as_dict=True`` for speed).
    key : str
        The chart's key.
    """
    show(fig, key)
