"""Mocap and key frames: from a recorded clip to the reference walk a fit runs against."""
import numpy as np
import streamlit as st

from ui import params, reference
from walkfit.attributes import PhaseFrames
from walkfit.plotting import skeleton3d, walk2d

st.title("Mocap and key frames")
st.markdown(
    "A motion-capture clip records a real walker's skeleton, which has other joints and "
    "proportions than the procedural walk's **LOA1** skeleton (H-Anim's simplest humanoid). walkfit "
    "**retargets** the clip: it builds an LOA1 skeleton with the performer's limb lengths and "
    "poses it to follow the recorded joints. It then finds the **key frames** of each step from "
    "the feet: **K1** the legs cross (the swinging foot passes the standing one), **K2** the "
    "front heel strikes the ground, **K3** the rear toe leaves it. The frame counts between them, "
    "n1 (K1→K2), n2 (K2→K3) and n3 (K3→next K1), are copied into the procedural walk so that "
    "both walks hit their key frames together; they are not searched."
)
params.share_caption()

ref = reference.current_reference()
st.markdown("Reference walk: " + reference.summary(ref))
F = ref.n_frames
j = ref.skeleton.index
parents = ref.skeleton.parents

st.plotly_chart(skeleton3d.skeleton_animation(ref.positions, parents, frame_rate=ref.frame_rate,
                                              names=[f"LOA1 reference {ref.name}"],
                                              colors=[skeleton3d.MOCAP_COLOUR], joint_names=ref.skeleton.names,
                                              uirevision="mocap-3d"),
                key="mocap_3d", width="stretch")
if ref.motion is None:
    st.caption("The synthetic target has no recorded clip behind it: it is already an LOA1 walk. "
               "Pick a CMU clip on the Home page to see a recorded skeleton retargeted.")

st.subheader("Key frames from the feet")
kf = dict(ref.key_frames)
names = ["K2_left", "K3_left", "K1_right", "K2_right", "K3_right"]
st.markdown("The cycle starts at K1 with the left leg swinging (frame 0). Move a key frame to see "
            "how the phase-frame counts follow (each count is the mean of the two steps).")
cols = st.columns(len(names))
for col, name in zip(cols, names):
    kf[name] = col.number_input(name.replace("_", " "), min_value=1, max_value=F - 1, value=int(kf[name]),
                                step=1, key=f"kf_{name}", **params.BOUND)
order = [0] + [kf[n] for n in names]
if any(b <= a for a, b in zip(order, order[1:])):
    st.error(f"Key frames must increase: K1 left (0) < {' < '.join(names)}; got {order[1:]}.")
else:
    n1 = ((kf["K2_left"] - 0) + (kf["K2_right"] - kf["K1_right"])) / 2
    n2 = ((kf["K3_left"] - kf["K2_left"]) + (kf["K3_right"] - kf["K2_right"])) / 2
    n3 = ((kf["K1_right"] - kf["K3_left"]) + (F - kf["K3_right"])) / 2
    try:
        pf = PhaseFrames(int(round(n1)), int(round(n2)), int(round(n3)))
    except ValueError as err:
        st.error(str(err))
    else:
        st.success(f"Phase frames n1 = {pf.n1}, n2 = {pf.n2}, n3 = {pf.n3} (a procedural cycle of "
                   f"{pf.cycle_frames} frames; the reference cycle has {F}). "
                   f"The reference was built with {tuple(ref.phase_frames)}.")

toe_l, toe_r = ref.positions[:, j("l_toe")], ref.positions[:, j("r_toe")]
ank_l, ank_r = ref.positions[:, j("l_ankle")], ref.positions[:, j("r_ankle")]
dt = 1.0 / ref.frame_rate
speed = lambda p: np.linalg.norm(np.gradient(p, dt, axis=0), axis=-1)  # noqa: E731
fig = walk2d.foot_events_figure(np.arange(F) * dt, ank_l[:, 1], ank_r[:, 1], speed(toe_l), speed(toe_r),
                                {k: [v] for k, v in kf.items() if k != "K1_left"} | {"K1_left": [0]},
                                title="Ankle height and toe speed, key frames marked", uirevision="mocap-events")
st.plotly_chart(fig, key="mocap_events", width="stretch")
