"""How the pages put plotly charts on the screen.

:func:`skeleton_chart` shows a 3-D skeleton figure of :mod:`walkfit.plotting` (its height and
camera are the figure's own: :mod:`walkfit.plotting.scene3d` sizes the scene so the walkers fill
it) at the width of its column, with a stable key so reruns update it in place.
"""
from __future__ import annotations

import streamlit as st


def skeleton_chart(fig, key: str) -> None:
    """Show a 3-D skeleton figure (``st.plotly_chart`` with a stable ``key``, full column width).

    Parameters
    ----------
    fig : plotly.graph_objects.Figure
        With a 3-D scene (e.g. from ``skeleton_animation``).
    key : str
        The chart's widget key (stable, so reruns update the chart instead of replacing it).
    """
    st.plotly_chart(fig, key=key, width="stretch", config={"displaylogo": False})
