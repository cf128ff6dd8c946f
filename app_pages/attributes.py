"""Walk attributes: the 13 numbers of the procedural walk, each with a control and its picture."""
import numpy as np
import streamlit as st

from ui import charts, params
from walkfit.attributes import ATTRIBUTES, DEFAULT_PHASE_FRAMES, PhaseFrames, WalkAttributes, bounds, default_attributes
from walkfit.generator import generate_cycle
from walkfit.plotting import skeleton3d, walk2d
from walkfit.skeleton import default_skeleton, limb_lengths
from walkfit.walk_model import ease

st.title("Walk attributes")
st.markdown(
    "The procedural walk is made from 13 attributes (the paper's Table 1). Move a control and the "
    "walk changes at once: the 3-D animation shows one gait cycle (two steps), the side view "
    "shows the key frames with the attributes measured on the skeleton. One cycle starts at "
    "**K1** (legs cross, left leg swinging), reaches **K2** (left heel strikes) and **K3** (right "
    "toe leaves), then the right leg does the same."
)
params.share_caption()

skeleton = default_skeleton()
L = limb_lengths(skeleton).leg_length
lower, upper = bounds(L)
defaults = default_attributes(skeleton)
default_values = {**defaults.as_dict(), **DEFAULT_PHASE_FRAMES._asdict()}
STEP = {"m": 0.01, "deg": 1.0, "": 0.05, "frames": 1}


def reset():
    """Put every control back to the default walk."""
    for name, value in default_values.items():
        st.session_state[name] = value


st.button("Reset to the default walk", on_click=reset, icon=":material/restart_alt:", key="reset")
st.caption(f"Lengths are in metres for an adult skeleton with leg length L = thigh + shank = {L:.3f} m; "
           "the ranges are Table 1's, many in terms of L.")

GROUPS = {
    "Step": ("step_length", "step_height"),
    "Legs and arms": ("forward_angle", "backward_angle", "arm_angle"),
    "Ankle curve": ("lift_cp", "peak1_cp", "peak2_cp", "land_cp"),
    "Timing": ("ease_exponent", "n1", "n2", "n3"),
}
by_name = {attr.name: attr for attr in ATTRIBUTES}
chart_area = st.container()
values = {}
for tab, names in zip(st.tabs(list(GROUPS)), GROUPS.values()):
    with tab:
        cols = st.columns(len(names))
        for col, name in zip(cols, names):
            attr = by_name[name]
            with col:
                st.markdown(f"**{attr.label}** ({attr.unit or 'no unit'}, range {attr.range_text})")
                st.caption(attr.description)
                if attr.kind == "integer":
                    values[name] = st.slider(attr.label, min_value=2, max_value=80, value=default_values[name],
                                             step=1, key=name, label_visibility="collapsed", **params.BOUND)
                    continue
                for comp in attr.components:
                    j = list(defaults.as_dict()).index(comp)
                    label = attr.label if len(attr.components) == 1 else f"{attr.label}: {comp[-1]}"
                    values[comp] = st.slider(label, min_value=float(lower[j]), max_value=float(upper[j]),
                                             value=float(default_values[comp]), step=STEP[attr.unit],
                                             key=comp, **params.BOUND)

vector = np.array([values[name] for name in defaults.as_dict()])
phase_frames = PhaseFrames(values["n1"], values["n2"], values["n3"])
cycle = generate_cycle(WalkAttributes.from_vector(vector), phase_frames, skeleton)
if np.any(cycle.unreachable):
    chart_area.warning(f"{int(np.sum(cycle.unreachable))} frames ask for a reach the legs cannot make with "
               "these attributes; the generator clamps them (a fit would be penalised there).")

pos = cycle.positions
kf = cycle.key_frames
k2, k3 = kf["K2_left"], kf["K3_left"]
sag = pos[..., [2, 1]]
j = skeleton.index
side_k2 = walk2d.side_view(pos, skeleton.parents, frames=[k2], color=skeleton3d.PROCEDURAL_COLOUR, name="K2",
                           fade=False, title="K2: the left heel strikes", uirevision="attributes-side-k2")
walk2d.add_measure(side_k2, sag[k2, j("r_ankle")], sag[k2, j("l_ankle")],
                   f"step length {values['step_length']:.2f} m", lift=-0.06)
walk2d.add_angle(side_k2, sag[k2, j("r_hip")], sag[k2, j("r_ankle")], label="forward angle", color="#2ca02c")
wrist_z = sag[:, j("l_wrist"), 0] - sag[:, j("l_shoulder"), 0]
front, back = int(np.argmax(wrist_z)), int(np.argmin(wrist_z))
shoulder = sag[k2, j("l_shoulder")]
walk2d.add_angle(side_k2, shoulder, sag[front, j("l_wrist")] - sag[front, j("l_shoulder")] + shoulder,
                 sag[back, j("l_wrist")] - sag[back, j("l_shoulder")] + shoulder, label="arm swing",
                 color="#ff7f0e")
side_k3 = walk2d.side_view(pos, skeleton.parents, frames=[k3], color=skeleton3d.PROCEDURAL_COLOUR, name="K3",
                           fade=False, title="K3: the right toe leaves", uirevision="attributes-side-k3")
walk2d.add_angle(side_k3, sag[k3, j("l_hip")], sag[k3, j("l_ankle")], label="backward angle", color="#9467bd")

with chart_area:
    col_3d, col_k2, col_k3 = st.columns([2, 1, 1])
    with col_3d:
        charts.skeleton_chart(skeleton3d.skeleton_animation(cycle.positions, skeleton.parents,
                                                      frame_rate=cycle.frame_rate, names=["procedural walk"],
                                                      colors=[skeleton3d.PROCEDURAL_COLOUR],
                                                      joint_names=skeleton.names, uirevision="attributes-3d"),
                        key="attributes_3d", distance=1.5)
    with col_k2:
        st.plotly_chart(side_k2, key="attributes_side", width="stretch")
    with col_k3:
        st.plotly_chart(side_k3, key="attributes_side_k3", width="stretch")
    with col_3d:
        e = values["ease_exponent"]
        t = np.linspace(0.0, 1.0, 101)
        u = ease(t, e)
        st.line_chart({"time in the phase t": t, f"progress u (e = {e:.2f})": u, "uniform (e = 1)": t},
                      x="time in the phase t", height=200)
        st.caption("The ease: time t in a phase becomes progress u = tᵉ / (tᵉ + (1 − t)ᵉ). With e = 1 "
                   "the swing ankle and the arms move at a constant pace; a larger e starts and stops "
                   "them more slowly and rushes the middle.")
