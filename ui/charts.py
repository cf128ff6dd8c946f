"""How the pages put plotly charts on the screen.

:func:`show` draws a plotly figure at the width of its column with a stable key, so reruns update
it in place, grown for a projector in presentation mode (:func:`ui.presentation.scaled`). A
figure may be a ``go.Figure`` or the plain dict of :mod:`walkfit.plotting`'s ``as_dict=True``
builders: ``st.plotly_chart`` validates a dict by building a ``go.Figure`` of it (most of the
time a 3-D animation takes on the server), so :func:`show` hands the dict over as already
checked (:class:`_Checked`). The dict builders are tested against their ``go.Figure`` twins.

:func:`skeleton_chart` shows a 3-D skeleton figure (its height and camera are the figure's own:
:mod:`walkfit.plotting._scene3d` sizes the scene so the walkers fill it).
"""
from __future__ import annotations

import plotly.graph_objects as go
import streamlit as st

from ui import presentation

#: Plotly's tool bar options of every chart.
CONFIG = {"displaylogo": False}


class _Checked(go.Figure):
    """A figure dict that ``st.plotly_chart`` takes as a ``go.Figure`` (already validated): it only
    calls ``to_dict``, which returns the dict itself."""

    def __init__(self, spec: dict):   # no go.Figure state: nothing but to_dict is ever read
        self._spec = spec

    def to_dict(self) -> dict:
        return self._spec


def show(fig, key: str, config: dict | None = None) -> None:
    """Draw a plotly figure (``go.Figure`` or a figure dict) full width, with a stable ``key``.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        A dict must be a valid figure (``go.Figure(fig)`` would accept it): it is not checked again.
    key : str
        The chart's widget key (stable, so reruns update the chart instead of replacing it).
    config : dict, optional
        Plotly config, added to :data:`CONFIG`.
    """
    fig = presentation.scaled(fig)
    st.plotly_chart(_Checked(fig) if isinstance(fig, dict) else fig, key=key, width="stretch",
                    config={**CONFIG, **(config or {})})


def skeleton_chart(fig, key: str) -> None:
    """Show a 3-D skeleton figure (:func:`show`).

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        With a 3-D scene (e.g. from ``skeleton_animation``, with ``as_dict=True`` for speed).
    key : str
        The chart's widget key.
    """
    show(fig, key)
