"""Direct the walk: a fitted walk at another speed and stride, beside the performer's own recording."""
import streamlit as st

from ui import charts, direct, params, reference
from walkfit.adaptation import SPEED_RANGE, STEP_RANGE, walk_gait

st.title("Direct the walk")
reference.quick_picker("direct_reference")
ref = reference.current_reference()
st.markdown(
    "A fit gives the walk of one recording at one speed. Here it walks at the speed and the stride "
    "you choose: the performer's style stays, the timing and the stride change by a rule measured on "
    "real walkers. Beside it walks the performer's own recording at the nearest speed, when there is "
    "one, with the error between the two."
)

col_source, col_model = st.columns(2)
source = col_source.segmented_control("The fitted walk", direct.SOURCES, default=direct.SOURCES[2],
                                      required=True, key="direct_source", **params.BOUND)
model_label = col_model.segmented_control("Model (stored fit and fit here)", list(direct.MODELS),
                                          default=list(direct.MODELS)[0], required=True,
                                          key="direct_model", **params.BOUND)
fitted = direct.fitted_walk(ref, source, model_label)
if fitted is None:
    st.info("There is no such fit of this walk: run one on the **Fit** page, or choose another.")
    st.stop()
st.caption(f"Directing {fitted.how}. In the code: `walkfit.adaptation.adapt_walk`, then "
           "`walkfit.many_steps.walk_many_steps` (its swing cleaned by `walkfit.many_steps.clean_swing`).")
recordings = direct.recordings(ref)
own_speed = walk_gait(ref).speed


@st.fragment
def directed_walk():
    col_controls, col_chart = st.columns([1, 2.4])
    with col_controls:
        speed = st.slider("Speed (m/s)", *SPEED_RANGE, value=direct.speed_default(ref), step=0.05,
                          key="direct_speed", help=f"The recording walks at {own_speed:.2f} m/s.",
                          **params.BOUND)
        own_stride = st.toggle("Choose the stride", key="direct_own_stride", **params.BOUND,
                               help="Off: the stride that the performer's rule gives at this speed.")
        step = st.slider("Stride: step length (m)", *STEP_RANGE, value=0.7, step=0.02, key="direct_step",
                         disabled=not own_stride, **params.BOUND)
        cycles = st.slider("Gait cycles (two steps each)", 1, 8, value=4, key="direct_cycles", **params.BOUND)
        view = direct.directed_view(ref, fitted, speed, step if own_stride else None, cycles, recordings)
        st.metric("Step length", f"{view.step_length:.2f} m")
        st.metric("Steps per minute", f"{view.cadence:.0f}")
        if view.error is None:
            st.caption("The performer has no other recording here to compare with.")
        else:
            st.metric(f"Error against {view.recording} ({view.recording_speed:.2f} m/s)",
                      f"{view.error['rms_cm']:.1f} cm",
                      help=f"RMS distance of all joints. Objective {view.error['objective']:.3g}; the fitted "
                           f"walk carried unchanged: {view.error['unchanged']:.3g}.")
        if view.clamped_frames:
            st.caption(f"A leg is stretched to its full reach at {view.clamped_frames} frames of a cycle.")
        st.download_button(f"Download the walk (BVH, {cycles} cycles)", lambda: direct.bvh_text(view.walk),
                           file_name=f"walkfit_{ref.name}_{speed:.2f}ms.bvh", mime="text/plain",
                           key="direct_bvh", on_click="ignore")
    with col_chart:
        charts.skeleton_chart(view.figure, key="direct_chart")


directed_walk()
