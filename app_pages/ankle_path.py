"""Ankle path: the two Bézier curves the swinging ankle follows, over the reference ankle's path."""
import numpy as np
import streamlit as st

from ui import charts, params, presentation, reference
from walkfit.mocap import LEGS, compare_swings
from walkfit.plotting import PROCEDURAL_COLOUR, lighter, swing_figure
from walkfit.walk import ATTRIBUTES, VECTOR_NAMES, bounds, default_attributes, limb_lengths

st.title("Ankle path")
st.caption("While a leg swings, its ankle follows two Bézier curves joined at the peak; four walk "
           "attributes are their inner control points. Move a control: the curves beside it change.")

ref = reference.current_reference()
lower, upper = bounds(limb_lengths(ref.skeleton).leg_length)
defaults = default_attributes(ref.skeleton).to_vector()
by_attr = {a.name: a for a in ATTRIBUTES}
GROUPS = {"Step": ("step_length", "step_height", "ease_exponent"),
          "Legs": ("forward_angle", "backward_angle"),
          "Control points": ("lift_cp", "peak1_cp", "peak2_cp", "land_cp")}


def controls() -> dict:
    """The sliders of the attributes that move the ankle, one tab per group (the rest: default)."""
    values = dict(zip(VECTOR_NAMES, defaults.tolist()))   # the arm angle does not move the ankle
    for tab, names in zip(st.tabs(list(GROUPS)), GROUPS.values()):
        with tab:
            if names == GROUPS["Legs"]:
                st.caption("The leg angles at K2 and K3 set where the rear foot rolls to and so the "
                           "lift-off point.")
            for name in names:
                attr = by_attr.get(name)
                if attr is None or len(attr.components) == 1:
                    values[name] = params.attribute_slider(name, lower, upper, defaults)
                    continue
                for comp in attr.components:
                    values[comp] = params.attribute_slider(comp, lower, upper, defaults,
                                                           f"{attr.label}: {comp[-1]}", help=attr.description)
    return values


@st.fragment
def ankle_view():
    """The controls beside the curves they change; a control reruns only this part of the page."""
    col_controls, col_chart = st.columns([1, 2], gap="medium")
    with col_controls:
        reference.quick_picker("ankle_reference")
        if reference.current_reference() is not ref:   # a new walk: the whole page changes
            st.rerun()
        values = controls()
    vector = np.array([values[name] for name in VECTOR_NAMES])
    swings = compare_swings(vector, ref)
    with col_chart:
        charts.show(swing_figure(swings, title=f"The ankle's path (side view, m) over {ref.name}'s ankles"),
                    key="ankle_path_chart")
        metrics = st.columns(4)
        for k, leg in enumerate(LEGS):
            side = leg.capitalize()
            metrics[2 * k].metric(f"{side} ankle: RMS distance", f"{100 * swings[leg].rms:.1f} cm")
            metrics[2 * k + 1].metric(f"{side} ankle: largest distance", f"{100 * swings[leg].max:.1f} cm")
    swing = swings["right"].procedural
    st.caption(
        "Both legs' swings are drawn in the **step frame**: forward distance from the standing ankle at the "
        "moment the legs cross, height above the ground as recorded. Red and purple: the procedural walk's "
        "two curves (both its legs follow them: its right step mirrors the left), dashed: their control "
        f"polygons; black dots: its ankle at each frame ({len(swing.points)} frames at "
        f"{ref.frame_rate:g} fps). They bunch up near lift-off, peak and landing and spread out between: "
        f"that is the ease (exponent "
        f"{values['ease_exponent']:.2f}). Blue: the reference walk {ref.name!r}'s ankles, each with its "
        "distance to the nearest point of the curves. The procedural walk uses the reference's skeleton and "
        "phase frames."
    )
    times = np.arange(len(swing.points)) / ref.frame_rate
    st.line_chart({"time since lift-off (s)": times, "forward z (m)": swing.points[:, 0] - swing.points[0, 0],
                   "height y (m)": swing.points[:, 1]}, x="time since lift-off (s)", height=240,
                  color=[PROCEDURAL_COLOUR, lighter(PROCEDURAL_COLOUR, 0.5)])
    st.caption("The procedural swing against time: forward distance and height of the ankle.")
    st.page_link("app_pages/attributes.py", label="Open this walk in Walk attributes", icon=":material/tune:",
                 query_params=params.walk_query(vector, reference.current_choice()))


ankle_view()
presentation.explain(
    "While a leg swings, its ankle travels from **lift-off** (where it leaves the ground, at K3) "
    "over a **peak** (at K1, where the legs cross, *step height* above standing) to **landing** "
    "(at K2, *step length* ahead of the other foot). The path is two cubic **Bézier curves** "
    "joined at the peak. Each curve has four control points P0..P3: it starts at P0 heading "
    "towards P1 and ends at P3 arriving from P2, without passing through P1 and P2. Four of the "
    "walk attributes are those inner control points, as offsets from the point they belong to:\n\n"
    "* curve 1 (lift → peak): lift, lift + **Lift CP**, peak + **Peak 1 CP**, peak;\n"
    "* curve 2 (peak → land): peak, peak + **Peak 2 CP**, land + **Land CP**, land."
,
    label="The two curves, point by point")
presentation.in_the_code(
    "`walkfit.walk.swing_control_points` builds the two curves from the attributes "
    "(with `walkfit.walk.ankle_path_control_points`), and `walkfit.walk._walk_model.swing_ankle` moves the "
    "ankle along them at the eased time (`walkfit.walk.ease`, `walkfit.walk.cubic_bezier`). The "
    "lift point is where the rear foot's roll about its toe leaves the ankle at K3 "
    "(`walkfit.walk.lift_off`). The recorded ankles are compared with the curves by "
    "`walkfit.mocap.compare_swings`.")
params.share_caption()
