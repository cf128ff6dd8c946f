"""Plotly figures of walkfit's skeletons, walks and searches, used by the app and the notebooks.

No Streamlit here: every function returns a :class:`plotly.graph_objects.Figure`.

* :mod:`walkfit.plotting.colours`: the colours of every figure (procedural red, mocap blue).
* :mod:`walkfit.plotting.scene3d`: the 3-D scene: axes, the camera that follows the walkers, the
  ground with footprints, trails.
* :mod:`walkfit.plotting.skeleton3d`: 3-D poses and animations of one or more skeletons, and the
  procedural walk compared with a mocap walk (overlaid or side by side).
* :mod:`walkfit.plotting.search`: a search as an animation (the best walk so far and the objective).
* :mod:`walkfit.plotting.walk2d`: side (sagittal) views, the ankle's Bézier path, foot events.
* :mod:`walkfit.plotting.walk_views`: the attributes measured at the key frames, the ease, the
  swing curves over a recorded ankle's path.
* :mod:`walkfit.plotting.fitting`: cooling schedules, acceptance, objective curves.
"""
from walkfit.plotting.colours import MOCAP_COLOUR, PROCEDURAL_COLOUR
from walkfit.plotting.search import search_animation
from walkfit.plotting.skeleton3d import (
                                         LOA1_FEET,
                                         LOA1_TRAILS,
                                         compare_walks,
                                         side_by_side_offsets,
                                         skeleton_animation,
                                         skeleton_pose,
)
from walkfit.plotting.walk2d import add_angle, add_measure, ankle_path_figure, foot_events_figure, side_view
from walkfit.plotting.walk_views import ease_figure, key_frame_views, swing_figure

__all__ = ["LOA1_FEET", "LOA1_TRAILS", "MOCAP_COLOUR", "PROCEDURAL_COLOUR", "add_angle", "add_measure",
           "ankle_path_figure", "compare_walks", "ease_figure", "foot_events_figure", "key_frame_views",
           "search_animation", "side_by_side_offsets", "side_view", "skeleton_animation",
           "skeleton_pose", "swing_figure"]
