"""Plotly figures of walkfit's skeletons, walks, searches and experiments, for the app and the
notebooks. No Streamlit here: every function returns a :class:`plotly.graph_objects.Figure` (or,
where asked with ``as_dict=True``, the same figure as a plain dict, for speed).

* 3-D: :func:`skeleton_pose`, :func:`skeleton_animation` (its looks in
  :class:`AnimationSettings`), :func:`compare_walks` (the procedural walk against a mocap
  walk), :func:`walk_steps_animation` (a walk of many steps),
  :func:`search_animation` (a search's best walk so far and its objective);
* side views and 2-D: :func:`side_view` (:class:`SideViewSettings`), :func:`ankle_path_figure`,
  :func:`foot_events_figure`, :func:`key_frame_views`, :func:`ease_figure`, :func:`swing_figure`;
* the searches: :func:`schedules_figure`, :func:`acceptance_figure`, :func:`objective_figure`,
  :func:`runs_figure`, :func:`peers_figure`, :func:`race_figure`;
* the paper's experiments: :func:`fig8_iterations` ... :func:`fig12_fitted_walk`,
  :func:`heatmap_t0_c`, :func:`table2_boxes`;
* what the model misses: :func:`error_parts_figure`, :func:`offsets_figure`,
  :func:`error_strip_figure`, :func:`drops_figure`.

The colours of every figure are :data:`PROCEDURAL_COLOUR` (red) and :data:`MOCAP_COLOUR` (blue).
"""
from walkfit.plotting._colours import MOCAP_COLOUR, PROCEDURAL_COLOUR, lighter
from walkfit.plotting._diagnosis import drops_figure, error_parts_figure, error_strip_figure, offsets_figure
from walkfit.plotting._experiments import (
    fig8_iterations,
    fig9_c,
    fig10_local_search,
    fig11_failure,
    fig12_fitted_walk,
    heatmap_t0_c,
    table2_boxes,
)
from walkfit.plotting._fitting import (
    acceptance_figure,
    attribute_comparison_figure,
    joint_group_error_figure,
    objective_figure,
    peers_figure,
    race_figure,
    runs_figure,
    schedules_figure,
    write_race_figures,
)
from walkfit.plotting._search import SNAPSHOT_MS, search_animation
from walkfit.plotting._skeleton3d import (
    COMPARE_LAYOUTS,
    LOA1_FEET,
    LOA1_TRAILS,
    AnimationSettings,
    compare_walks,
    side_by_side_offsets,
    skeleton_animation,
    skeleton_pose,
)
from walkfit.plotting._walk2d import (
    SideViewSettings,
    add_angle,
    add_measure,
    ankle_path_figure,
    foot_events_figure,
    side_view,
)
from walkfit.plotting._walk_steps import walk_steps_animation
from walkfit.plotting._walk_views import ease_figure, key_frame_views, swing_figure

__all__ = [
    "MOCAP_COLOUR", "PROCEDURAL_COLOUR", "lighter",
    # 3-D
    "AnimationSettings", "COMPARE_LAYOUTS", "LOA1_FEET", "LOA1_TRAILS", "compare_walks",
    "side_by_side_offsets", "skeleton_animation", "skeleton_pose", "walk_steps_animation", "SNAPSHOT_MS",
    "search_animation",
    # side views and 2-D
    "SideViewSettings", "add_angle", "add_measure", "ankle_path_figure", "foot_events_figure",
    "side_view",
    "ease_figure", "key_frame_views", "swing_figure",
    # the searches
    "acceptance_figure", "attribute_comparison_figure", "joint_group_error_figure",
    "objective_figure", "peers_figure", "race_figure", "runs_figure", "schedules_figure",
    "write_race_figures",
    # the paper's experiments
    "fig8_iterations", "fig9_c", "fig10_local_search", "fig11_failure", "fig12_fitted_walk",
    "heatmap_t0_c", "table2_boxes",
    # what the model misses
    "drops_figure", "error_parts_figure", "error_strip_figure", "offsets_figure",
]
