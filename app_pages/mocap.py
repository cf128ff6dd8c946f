"""Mocap and key frames: from a recorded clip to the reference walk a fit runs against."""
from dataclasses import replace

import streamlit as st

from ui import charts, misses, params, reference
from walkfit.errors import WalkfitError
from walkfit.mocap import CYCLE_KEYS, cycle_from_key_frames, foot_curves
from walkfit.plotting import MOCAP_COLOUR, foot_events_figure, side_by_side_offsets, skeleton_animation

st.title("Mocap and key frames")
st.markdown(
    "A motion-capture clip records a real walker's skeleton, which has other joints and "
    "proportions than the procedural walk's **LOA1** skeleton (H-Anim's simplest humanoid). walkfit "
    "**retargets** the clip: it places each of LOA1's 21 joints at the recorded joint it stands "
    "for (the midtarsal half-way between ankle and toe), and measures the performer's limb lengths "
    "for the procedural walk's skeleton. It then "
    "finds the **key frames** of each step from "
    "the feet: **K1** the legs cross (the swinging foot passes the standing one), **K2** the "
    "front heel strikes the ground, **K3** the rear toe leaves it. The frame counts between them, "
    "n1 (K1→K2), n2 (K2→K3) and n3 (K3→next K1), are copied into the procedural walk so that "
    "both walks hit their key frames together; they are not searched."
)
params.share_caption()

reference.quick_picker("mocap_reference")
ref = reference.current_reference()
st.caption(reference.summary(ref))
F = ref.n_frames
parents = ref.skeleton.parents

if ref.motion is not None:
    recorded = ref.motion.positions()
    layout = st.segmented_control("Show the two skeletons", ["overlaid", "side by side"], default="overlaid",
                                  required=True, key="mocap_layout", **params.BOUND)
    fig3d = skeleton_animation(
        [recorded, ref.positions], [ref.motion.skeleton.parents, parents], frame_rate=ref.frame_rate,
        names=[f"recorded skeleton ({ref.motion.skeleton.n_joints} joints)",
               "LOA1 joints at the recorded positions (21 joints)"],
        colors=["#7f7f7f", MOCAP_COLOUR], title="One gait cycle of the clip (as Fig. 7)",
        offsets=side_by_side_offsets(2, 1.3, axis="z") if layout == "side by side" else None,
        uirevision=f"mocap-3d-{layout}")
    gap = misses.target_gap(ref, ref.fingerprint)
    st.caption("Grey: the recorded skeleton as captured; blue: LOA1's 21 joints at the positions of the "
               "recorded joints they stand for, joined as LOA1's bones. These positions are what the fit "
               "compares against. The LOA1 skeleton posed by inverse kinematics to follow the recording "
               "(the paper's Fig. 6-7 pipeline; walkfit.mocap.retarget_to_loa1) lands within "
               f"{max(gap.drop(['head', 'any joint'])):.1f} mm of them at the elbows, wrists, ankles "
               "and toes "
               f"and within {gap['head']:.1f} mm at the head top on this clip: its single neck bone cannot "
               "follow the recorded neck exactly, so fitting against it would only add that error "
               "(docs/RESULTS.md, \"What the fit compares against\").")
else:
    fig3d = skeleton_animation(ref.positions, parents, frame_rate=ref.frame_rate,
                                          names=[f"LOA1 reference {ref.name}"],
                                          colors=[MOCAP_COLOUR],
                                          joint_names=ref.skeleton.names, uirevision="mocap-3d")
    st.caption("The synthetic target has no recorded clip behind it: it is already an LOA1 walk. "
               "Pick a CMU clip on the Home page to see a recorded skeleton retargeted.")
charts.skeleton_chart(fig3d, key="mocap_3d")

st.subheader("Key frames from the feet")
st.markdown("The cycle starts at K1 with the left leg swinging (frame 0) and ends where that "
            f"happens again (frame {F}). Move a key frame to see how the phase-frame counts follow: "
            "each count is the mean of the left and the right step.")
kf = {"K1_left": 0}
cols = st.columns(len(CYCLE_KEYS) - 1)
for col, name in zip(cols, CYCLE_KEYS[1:]):
    kf[name] = int(col.number_input(name.replace("_", " "), min_value=0, max_value=F,
                                    value=int(ref.key_frames[name]), step=1, key=f"kf_{name}",
                                    **params.BOUND))
try:  # the library's own rule for the phase frames, with every key frame set by hand
    cycle = cycle_from_key_frames(kf, F, ref.frame_rate)
except WalkfitError as err:
    st.error(f"These key frames do not make a cycle: {err}")
else:
    pf = cycle.phase_frames
    st.success(f"Phase frames n1 = {pf.n1}, n2 = {pf.n2}, n3 = {pf.n3} (left step {cycle.steps['left']}, "
               f"right step {cycle.steps['right']}); the procedural cycle then has {pf.cycle_frames} "
               f"frames, the reference {F}. The reference walk uses {tuple(ref.phase_frames)}.")
    if pf != ref.phase_frames and st.button("Use these phase frames for the fit", key="kf_apply"):
        reference.set_reference(replace(ref, phase_frames=pf, key_frames=dict(kf)),
                                reference.current_choice())
        st.rerun()

curves = foot_curves(ref.positions, ref.frame_rate)
height, speed = curves["ankle_height"], curves["toe_speed"]
fig = foot_events_figure(curves["time"], height["left"], height["right"], speed["left"],
                                speed["right"], {k: [min(v, F - 1)] for k, v in kf.items()},
                                title="Ankle height and toe speed of the cycle, key frames marked",
                                uirevision="mocap-events")
st.plotly_chart(fig, key="mocap_events", width="stretch")
st.caption("K2 (heel strike): the ankle has come down and stops. K3 (toe off): the toe starts "
           "moving forward for good. K1 (legs cross): the swinging ankle passes the standing one.")
