"""What the model misses: the fit's residual diagnosed, and the extensions that bring it down."""
import streamlit as st

from ui import charts, misses, params, presentation, reference
from walkfit.fitting import diagnose
from walkfit.plotting import (
    COMPARE_LAYOUTS,
    compare_walks,
    drops_figure,
    error_parts_figure,
    error_strip_figure,
    offsets_figure,
)
from walkfit.walk import EXTENSIONS, PAPER_MODEL, ModelSpec, generate_positions

st.title("What the model misses")
st.caption("What is left after the paper's best fit is what the walk model cannot do; tick an "
           "extension to give it the rule it lacks.")
presentation.explain(
    "No optimiser can fit the paper's walk better than its best fit: what is left is what the "
    "**model** cannot do. Here is that residual, joint group by joint group and frame by frame, "
    "each error split into a **constant offset** (the same at every frame: a joint held in the "
    "wrong place, such as a head too far back because the torso cannot lean) and a **varying "
    "part** (a motion of the wrong shape or timing). The two add in squares. Tick an "
    "**extension** to give the model the rule it lacks: the walk is refitted and the objective "
    "drops. The percentage beside each is what a first-order (Gauss–Newton) step predicts.",
    label="How to read this page")
params.share_caption()
with st.columns(3)[0]:
    reference.quick_picker("misses_reference")
ref = reference.current_reference()
st.caption(reference.summary(ref))

paper_x, paper_source = misses.paper_fit(ref)
paper = misses.model_fit(ref, paper_x, PAPER_MODEL)
drops = misses.ranked_drops(ref, ref.fingerprint, tuple(paper_x), ())
st.markdown(f"The paper's fit: objective **{paper[1]:.4g} m²**, from {paper_source}.")
exact = paper[1] < misses.EXACT_FIT
if exact:
    st.info("The paper's model fits this walk exactly (it is a synthetic walk made by the model): "
            "nothing is missing. Choose a recorded clip above to see what the model cannot do.")

columns = st.columns(4)
chosen = []
for k, extension in enumerate(EXTENSIONS):
    share = 0.0 if exact else 100.0 * max(drops.get(extension.name, 0.0), 0.0) / paper[1]
    label = extension.label if exact else f"{extension.label} (≈ {share:.0f} %)"
    if columns[k % 4].checkbox(label, key=f"ext_{extension.name}",
                               help=extension.description, **params.BOUND):
        chosen.append(extension.name)
model = ModelSpec(chosen)
x, fun = misses.model_fit(ref, paper_x, model)

cols = st.columns(3)
cols[0].metric("Objective, the paper's model", f"{paper[1]:.4g} m²")
cols[1].metric("Objective, with the extensions ticked", f"{fun:.4g} m²",
               misses.change_text(fun, paper[1], exact), delta_color="inverse")
stored = misses.stored_fit(ref, model)
if stored is not None and not model.is_paper:
    cols[2].metric("The serious search reaches", f"{stored[1]:.4g} m²",
                   misses.change_text(stored[1], paper[1], exact), delta_color="inverse",
                   help="scripts/ablation.py: least squares from 8 starts, confirmed by annealing.")

full = model.full_vector(x)
diagnosis = diagnose(ref, full)
paper_diagnosis = diagnosis if model.is_paper else diagnose(ref, paper_x)  # the paper's: x is paper_x
tables = {"paper's model": paper_diagnosis.group_table()}
if not model.is_paper:
    tables["with the extensions"] = diagnosis.group_table()
if exact:
    st.success("Nothing left to explain: every joint of the fitted walk is where the reference's is "
               "(RMS error below a micrometre), so there is no residual to split or rank.")
else:
    charts.show(error_parts_figure(tables), key="misses_parts")
    st.caption("Each bar is one group's squared RMS error: the constant part squared (solid) under the "
               "varying part squared (light); the label is the RMS in cm. Wrists and ankles weigh double "
               "in the objective.")
    charts.show(offsets_figure(diagnosis.joint_table()), key="misses_offsets")
    charts.show(error_strip_figure(diagnosis.distances(), key_frames=ref.key_frames),
                    key="misses_strip")

positions, _ = generate_positions(full, ref.phase_frames, ref.skeleton)
layout = st.segmented_control("Compare the walks", COMPARE_LAYOUTS, default="side by side", required=True,
                              key="misses_compare", **params.BOUND,
                              help="Overlay: the fitted walk on the reference's root path, so only what "
                                   "the objective compares differs. Side by side: each on its own path.")
charts.skeleton_chart(compare_walks(positions, ref.positions, ref.skeleton.parents, frame_rate=ref.frame_rate,
                                    layout=layout, names=("procedural walk", f"reference {ref.name}"),
                                    title="Red: the fitted walk; blue: the reference",
                                    uirevision=f"misses-skeletons-{layout}", as_dict=True),
                      key="misses_skeletons")

rest = misses.ranked_drops(ref, ref.fingerprint, tuple(x), model.extensions)
if len(rest) and not exact:
    charts.show(drops_figure(rest, fun, title="What each extension not ticked would lower the "
                                                          "objective by (first order)"),
                    key="misses_drops")
