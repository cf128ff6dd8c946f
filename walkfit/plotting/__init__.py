"""Plotly figures of walkfit's skeletons, walks and searches, used by the app and the notebooks.

No Streamlit here: every function returns a :class:`plotly.graph_objects.Figure`.

* :mod:`walkfit.plotting.skeleton3d`: 3-D poses and animations of one or more skeletons.
* :mod:`walkfit.plotting.walk2d`: side (sagittal) views, the ankle's Bézier path, foot events.
* :mod:`walkfit.plotting.fitting`: cooling schedules, acceptance, objective curves.
"""
from walkfit.plotting.skeleton3d import (MOCAP_COLOUR, PROCEDURAL_COLOUR, side_by_side_offsets,
                                         skeleton_animation, skeleton_pose)
from walkfit.plotting.walk2d import (add_angle, add_measure, ankle_path_figure,
                                     foot_events_figure, side_view)

__all__ = ["MOCAP_COLOUR", "PROCEDURAL_COLOUR", "add_angle", "add_measure", "ankle_path_figure",
           "foot_events_figure", "side_by_side_offsets", "side_view", "skeleton_animation",
           "skeleton_pose"]
