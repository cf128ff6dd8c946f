"""How the pages put plotly charts on the screen.

:func:`skeleton_chart` shows a 3-D skeleton figure of :mod:`walkfit.plotting.skeleton3d` with the
camera moved back a little from the figure's own default: inside Streamlit's columns the default
view cuts off the head of a standing skeleton. The direction of view is kept.
"""
from __future__ import annotations

import streamlit as st

#: How much further from the scene the camera sits than in the figure, for a full-width chart.
CAMERA_DISTANCE = 1.15


def skeleton_chart(fig, key: str, distance: float = CAMERA_DISTANCE) -> None:
    """Show a 3-D skeleton figure (``st.plotly_chart`` with a stable ``key``), camera moved back.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure
        With a 3-D scene (e.g. from ``skeleton_animation``); changed in place.
    key : str
        The chart's widget key (stable, so reruns update the chart instead of replacing it).
    distance : float
        Camera distance relative to the figure's, > 0 (a chart in a narrow column needs more).
    """
    if not distance > 0:
        raise ValueError(f"distance must be > 0, got {distance!r}")
    eye = fig.layout.scene.camera.eye
    if eye is not None and eye.x is not None:
        fig.update_scenes(camera_eye=dict(x=eye.x * distance, y=eye.y * distance, z=eye.z * distance))
    st.plotly_chart(fig, key=key, width="stretch", config={"displaylogo": False})
