"""Walk attributes: the 13 numbers of the procedural walk, each with a control and its picture."""
import numpy as np
import streamlit as st

from ui import charts, params, presentation, reference
from walkfit.plotting import (
    LOA1_TRAILS,
    PROCEDURAL_COLOUR,
    compare_walks,
    ease_figure,
    key_frame_views,
    skeleton_animation,
)
from walkfit.walk import (
    ATTRIBUTES,
    VECTOR_NAMES,
    PhaseFrames,
    bounds,
    default_attributes,
    generate_cycle,
    limb_lengths,
    measure_key_frames,
)

st.title("Walk attributes")
st.caption("The procedural walk is made from 13 attributes (the paper's Table 1). Move a control: "
           "the walk beside it changes at once.")

ref = reference.current_reference()
skeleton = ref.skeleton
L = limb_lengths(skeleton).leg_length
lower, upper = bounds(L)
default_vector = default_attributes(skeleton).to_vector()
default_values = {**dict(zip(VECTOR_NAMES, default_vector.tolist())), **ref.phase_frames._asdict()}

GROUPS = {
    "Step": ("step_length", "step_height"),
    "Legs and arms": ("forward_angle", "backward_angle", "arm_angle"),
    "Ankle curve": ("lift_cp", "peak1_cp", "peak2_cp", "land_cp"),
    "Timing": ("ease_exponent", "n1", "n2", "n3"),
}
by_name = {attr.name: attr for attr in ATTRIBUTES}


def reset():
    """Put every control back to the default walk."""
    for name, value in default_values.items():
        st.session_state[name] = value


@st.cache_data(show_spinner=False, max_entries=64)
def ease_chart(exponent: float) -> dict:
    """The ease figure of an exponent, as a figure dict (drawn by ``ui.charts.show``)."""
    return ease_figure(exponent).to_dict()


def controls() -> dict:
    """The attribute controls, one tab per group; returns every control's value by name."""
    st.button("Reset to the default walk", on_click=reset, icon=":material/restart_alt:", key="reset")
    values = {}
    for tab, names in zip(st.tabs(list(GROUPS)), GROUPS.values()):
        with tab:
            for name in names:
                attr = by_name[name]
                if attr.kind == "integer":
                    values[name] = st.slider(f"{attr.label} (frames)", min_value=2, max_value=80, step=1,
                                             key=name, value=default_values[name], help=attr.description,
                                             **params.BOUND)
                    continue
                for comp in attr.components:
                    label = attr.label if len(attr.components) == 1 else f"{attr.label}: {comp[-1]}"
                    unit = attr.unit or "no unit"
                    values[comp] = params.attribute_slider(comp, lower, upper, default_vector,
                                                           f"{label} ({unit})", help=attr.description)
    return values


@st.fragment
def walk_view():
    """The controls beside the walk they change; a control reruns only this part of the page."""
    col_controls, col_3d = st.columns([2, 3], gap="medium")
    with col_controls:
        reference.quick_picker("attributes_reference")
        if reference.current_reference() is not ref:   # a new walk: the whole page changes
            st.rerun()
        compare = st.segmented_control("Show", ["procedural walk", "overlay", "side by side"],
                                       default="procedural walk", required=True, key="attributes_compare",
                                       help="The procedural walk alone, or with the reference walk (blue): "
                                            "on one root path, or side by side.", **params.BOUND)
        values = controls()
    vector = np.array([values[name] for name in VECTOR_NAMES])
    phase_frames = PhaseFrames(values["n1"], values["n2"], values["n3"])
    cycle = generate_cycle(vector, phase_frames, skeleton, frame_rate=ref.frame_rate)
    with col_3d:
        if np.any(cycle.unreachable):
            st.warning(f"{int(np.sum(cycle.unreachable))} frames ask for a reach the legs cannot make with "
                       "these attributes; the generator clamps them (a fit would be penalised there).")
        if compare == "procedural walk":
            fig3d = skeleton_animation(cycle.positions, skeleton.parents, frame_rate=cycle.frame_rate,
                                       names=["procedural walk"], colors=[PROCEDURAL_COLOUR],
                                       trails=LOA1_TRAILS, joint_names=skeleton.names,
                                       uirevision="attributes-3d", as_dict=True)
        else:
            fig3d = compare_walks(cycle.positions, ref.positions, skeleton.parents, frame_rate=ref.frame_rate,
                                  layout=compare, names=("procedural walk", f"reference {ref.name}"),
                                  uirevision=f"attributes-compare-{compare}", as_dict=True)
        charts.skeleton_chart(fig3d, key="attributes_3d")
    side_k2, side_k3 = key_frame_views(cycle.positions, skeleton.parents, measure_key_frames(
        cycle.positions, cycle.key_frames), uirevision="attributes-side", as_dict=True)
    col_k2, col_k3, col_ease = st.columns(3)
    with col_k2:
        charts.show(side_k2, key="attributes_side")
    with col_k3:
        charts.show(side_k3, key="attributes_side_k3")
    with col_ease:
        charts.show(ease_chart(values["ease_exponent"]), key="attributes_ease")
        st.caption("The ease: time t in a phase becomes progress u = tᵉ / (tᵉ + (1 − t)ᵉ). With e = 1 "
                   "the swing ankle and the arms move at a constant pace; a larger e starts and stops "
                   "them more slowly and rushes the middle.")
    st.page_link("app_pages/ankle_path.py", label="Open this walk in Ankle path", icon=":material/gesture:",
                 query_params=params.walk_query(vector, reference.current_choice()))


walk_view()

presentation.explain(
    "The 3-D animation shows one gait cycle (two steps), the side views show the key frames with "
    "the attributes measured on the skeleton. One cycle starts at **K1** (legs cross, left leg "
    "swinging), reaches **K2** (left heel strikes) and **K3** (right toe leaves), then the right "
    f"leg does the same. The walk is drawn on the skeleton of the reference walk **{ref.name}** (leg "
    f"length L = thigh + shank = {L:.3f} m), with its phase frames by default; lengths are in metres, "
    "the ranges Table 1's, many in terms of L. Choose another reference walk to see its skeleton.",
    label="How to read this page")
presentation.in_the_code(
    "each rule is one function of the reference model `walkfit.walk._walk_model`: the step "
    "length and the leg angles put the hip over the stance ankle (`walkfit.walk.key_frame_hips`, "
    "`walkfit.walk._walk_model.pendulum_hip`; in double support "
    "`walkfit.walk._walk_model.double_support_hip`), "
    "the legs follow by two-bone IK (`walkfit.walk.leg_ik`), the rear foot rolls about its toe "
    "(`walkfit.walk._walk_model.rear_foot_roll`), the swing ankle follows the Bézier curves "
    "(`walkfit.walk._walk_model.swing_ankle`, the Ankle path page), the arms swing "
    "(`walkfit.walk.upper_arm_angles`) with the elbow rule (`walkfit.walk.forearm_angle`), "
    "and the right step is the left one mirrored (`walkfit.walk.mirrored_pose`); the ease is "
    "`walkfit.walk.ease`. The page draws the same walk from the fast generator "
    "(`walkfit.walk.generate_cycle`) and measures it with `walkfit.walk.measure_key_frames`.")
params.share_caption()
