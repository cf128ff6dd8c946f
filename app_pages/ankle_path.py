"""Ankle path: the two Bézier curves the swinging ankle follows, their control points, the ease."""
import numpy as np
import streamlit as st

from ui import params, reference
from walkfit.attributes import ATTRIBUTES, DEFAULT_PHASE_FRAMES, VECTOR_NAMES, WalkAttributes, bounds, default_attributes
from walkfit.bezier import ankle_path_control_points, cubic_bezier
from walkfit.generator import generate_cycle
from walkfit.plotting import walk2d
from walkfit.skeleton import default_skeleton, limb_lengths

st.title("Ankle path")
st.markdown(
    "While a leg swings, its ankle travels from **lift-off** (where it leaves the ground, at K3) "
    "over a **peak** (at K1, where the legs cross, *step height* above standing) to **landing** "
    "(at K2, *step length* ahead of the other foot). The path is two cubic **Bézier curves** "
    "joined at the peak. Each curve has four control points P0..P3: it starts at P0 heading "
    "towards P1 and ends at P3 arriving from P2, without passing through P1 and P2. Four of the "
    "walk attributes are those inner control points, as offsets from the point they belong to:\n\n"
    "* curve 1 (lift → peak): lift, lift + **Lift CP**, peak + **Peak 1 CP**, peak;\n"
    "* curve 2 (peak → land): peak, peak + **Peak 2 CP**, land + **Land CP**, land."
)
params.share_caption()

skeleton = default_skeleton()
L = limb_lengths(skeleton).leg_length
lower, upper = bounds(L)
defaults = default_attributes(skeleton).to_vector()
by_attr = {a.name: a for a in ATTRIBUTES}


def slider(name, step=0.01):
    """A control of one vector component, kept in the link under the component's name."""
    i = VECTOR_NAMES.index(name)
    return st.slider(name.replace("_", " "), min_value=float(lower[i]), max_value=float(upper[i]),
                     value=float(defaults[i]), step=step, key=name, **params.BOUND)


values = dict(zip(VECTOR_NAMES, defaults.tolist()))
cols = st.columns(5)
with cols[0]:
    st.markdown("**Step**")
    values["step_length"] = slider("step_length")
    values["step_height"] = slider("step_height")
    values["ease_exponent"] = slider("ease_exponent", 0.05)
for col, attr_name in zip(cols[1:], ("lift_cp", "peak1_cp", "peak2_cp", "land_cp")):
    with col:
        attr = by_attr[attr_name]
        st.markdown(f"**{attr.label}**", help=attr.description)
        for comp in attr.components:
            values[comp] = slider(comp)

vector = np.array([values[name] for name in VECTOR_NAMES])
attrs = WalkAttributes.from_vector(vector)
cycle = generate_cycle(attrs, DEFAULT_PHASE_FRAMES, skeleton)
kf = cycle.key_frames
sag = cycle.positions[:, skeleton.index("r_ankle")][:, [2, 1]]       # the right leg swings K3_left -> K2_right
lift, peak, land = sag[kf["K3_left"]], sag[kf["K1_right"]], sag[kf["K2_right"]]
polys = ankle_path_control_points(lift, peak, land, attrs.lift_cp, attrs.peak1_cp, attrs.peak2_cp, attrs.land_cp)
u = np.linspace(0.0, 1.0, 100)
samples = sag[kf["K3_left"]:kf["K2_right"] + 1]

with st.columns(3)[0]:
    reference.quick_picker("ankle_reference")
ref = reference.current_reference()
rkf = ref.key_frames
ref_path = None
if all(k in rkf for k in ("K3_left", "K2_right")) and rkf["K3_left"] < rkf["K2_right"]:
    ref_sag = ref.positions[rkf["K3_left"]:rkf["K2_right"] + 1, ref.skeleton.index("r_ankle")][:, [2, 1]]
    ref_path = ref_sag + np.array([lift[0] - ref_sag[0, 0], 0.0])   # same lift-off z, heights as recorded

fig = walk2d.ankle_path_figure(cubic_bezier(polys[0], u), cubic_bezier(polys[1], u), polys,
                               ankle_samples=samples, reference=ref_path,
                               title="The swing ankle's path (side view, metres)", uirevision="ankle-path")
st.plotly_chart(fig, key="ankle_path_chart", width="stretch")
st.caption(f"Black dots: the ankle at each frame of the swing ({len(samples)} frames at "
           f"{cycle.frame_rate:g} fps). They bunch up near lift-off, peak and landing and spread out "
           f"between: that is the ease (exponent {values['ease_exponent']:.2f}). "
           + (f"Dotted blue: the reference walk {ref.name!r}'s ankle over its own swing, moved "
              "forward so that both lift off at the same place." if ref_path is not None else ""))

times = np.arange(len(samples)) / cycle.frame_rate
st.line_chart({"time since lift-off (s)": times, "forward z (m)": samples[:, 0] - samples[0, 0],
               "height y (m)": samples[:, 1]}, x="time since lift-off (s)", height=240)
st.caption("The same swing against time: forward distance and height of the ankle.")
