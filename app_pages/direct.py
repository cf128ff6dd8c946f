"""Direct the walk: a fitted walk at another speed and stride, beside the performer's own recording."""
import streamlit as st

from ui import charts, direct, params, reference
from walkfit.directing import SPEED_RANGE, STEP_RANGE, walk_gait
from walkfit.errors import WalkfitError

st.title("Direct the walk")
reference.quick_picker("direct_reference")
ref = reference.current_reference()
st.markdown(
    "A fit gives the walk of one recording at one speed. Here it walks at the speed and stride you "
    "choose: the performer's style stays, the timing and stride change by a rule measured on real "
    "walkers. Beside it (blue) walks the performer's own recording at the nearest speed, if there is one."
)

col_source, col_model = st.columns(2)
source = col_source.selectbox("The fitted walk", direct.SOURCES, index=2, key="direct_source", **params.BOUND)
model_label = col_model.selectbox("Model (of a stored fit or a fit here)", list(direct.MODELS),
                                  key="direct_model", **params.BOUND)
fitted = direct.fitted_walk(ref, source, model_label)
if fitted is None:
    st.info("There is no such fit of this walk: run one on the **Fit** page, or choose another.")
    st.stop()
st.caption(f"Directing {fitted.how}. In the code: `walkfit.directing.adapt_walk`, then "
           "`walkfit.directing.walk_many_steps` (its swing cleaned by `walkfit.directing.clean_swing`).")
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
        exact = st.toggle("Walk at exactly the speed asked", key="direct_exact", **params.BOUND,
                          help="Off: the step keeps the fit's proportions, and the walk moves about 10 % "
                               "slower than asked (a fitted step is the feet's distance at heel strike, "
                               "shorter than the distance travelled). On: the step is the distance "
                               "travelled.")
        cycles = st.slider("Gait cycles (two steps each)", 1, 8, value=4, key="direct_cycles", **params.BOUND)
        try:
            view = direct.directed_view(ref, fitted, speed, step if own_stride else None, cycles, recordings,
                                        exact)
        except WalkfitError as err:
            st.warning(f"This walk cannot be directed there: {err}")
            return
        st.metric("Speed walked", f"{view.speed:.2f} m/s", f"{view.speed - speed:+.2f} m/s from the asked",
                  delta_color="off", help="The walk's root moves one step length per step.")
        st.caption(f"{view.step_length:.2f} m a step, {view.cadence:.0f} steps a minute.")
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
