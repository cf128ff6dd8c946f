"""Fit: run hill climbing + simulated annealing (or the least-squares fit) on the reference walk."""
import json
import time

import streamlit as st

from ui import charts, fit_views, params, reference
from walkfit.extensions import ModelSpec
from walkfit.fitting import SCHEDULES, anneal, calibrate_c, fit_least_squares
from walkfit.fitting.annealing import DEFAULT_C, DEFAULT_ITERATIONS, DEFAULT_SCHEDULE, DEFAULT_T0
from walkfit.fitting.least_squares import DEFAULT_MAX_NFEV
from walkfit.fitting.objective import WalkObjective
from walkfit.plotting import fitting as fitplots
from walkfit.plotting.skeleton3d import COMPARE_LAYOUTS

RESULT_KEY = "_wf_fit_result"
METHODS = ("Simulated annealing (the paper)", "Least squares (walkfit)")

st.title("Fit the procedural walk to the reference")
reference.quick_picker("fit_reference")
ref = reference.current_reference()
st.caption(reference.summary(ref))
st.markdown(
    "The search starts from the default attributes. With **local search**, hill climbing first "
    "improves one attribute at a time; its iterations count inside the budget. Then simulated "
    "annealing tries random neighbours while the temperature falls from **T0** to 0 along the "
    "**schedule**; **C** sets how readily it accepts a worse walk (see *Cooling schedules*). "
    "**Least squares** treats eq. (1)-(2) as the sum of squares it is: a trust-region method on the "
    "residuals, a few hundred evaluations (its result is the best reachable walk it evaluated). "
    "The **model** is the paper's walk unless you add **extensions** (rules it lacks, such as a "
    "torso lean or arms that lag behind the legs: see *What the model misses*); every method "
    "then searches their numbers too."
)
params.share_caption()

with st.form("fit_settings", border=True):
    method = st.segmented_control("Method", METHODS, default=METHODS[0], required=True,
                                  key="fit_method", **params.BOUND)
    extensions = st.multiselect("Model: the paper's walk, plus the extensions", fit_views.EXTENSION_CHOICES,
                                default=[], format_func=fit_views.model_label, key="fit_model",
                                placeholder="none: the paper's model", **params.BOUND,
                                help="Each extension adds numbers to the search vector; with none the "
                                     "fit is the paper's (13 attributes, 14 numbers).")
    col1, col2, col3 = st.columns(3)
    schedule = col1.selectbox("Cooling schedule", SCHEDULES, index=SCHEDULES.index(DEFAULT_SCHEDULE),
                              key="schedule", **params.BOUND)
    t0 = col1.number_input("Start temperature T0", min_value=0.01, max_value=1e6, value=DEFAULT_T0,
                           step=50.0, key="fit_t0", **params.BOUND)
    iterations = col2.slider("Iterations (local search included)", min_value=10, max_value=3000,
                             value=DEFAULT_ITERATIONS, step=10, key="iterations", **params.BOUND)
    local_search = col2.checkbox("Local search (hill climbing) first", value=True, key="local",
                                 **params.BOUND)
    with col2:
        neighbour = params.neighbour_select("neighbour")
    calibrate = col3.checkbox("Calibrate C", value=False, key="calibrate", **params.BOUND,
                              help="Choose C so that a typical worse neighbour of the start is "
                                   "accepted with the probability below at T = T0.")
    target = col3.slider("…accepted at the start with probability", min_value=0.05, max_value=0.95,
                         value=0.5, step=0.05, key="p_start", **params.BOUND)
    c_value = col3.number_input("C (when not calibrated)", min_value=0.01, max_value=1e9, value=DEFAULT_C,
                                step=100.0, key="fit_c", **params.BOUND)
    max_nfev = col1.slider("Evaluations (least squares)", min_value=50, max_value=5000,
                           value=DEFAULT_MAX_NFEV, step=50, key="max_nfev", **params.BOUND)
    seed = params.seed_input("seed")
    run_clicked = st.form_submit_button("Run the fit", type="primary")

if run_clicked:
    model = ModelSpec(extensions)
    objective = WalkObjective(ref, model=model)
    x0 = objective.default_vector()
    least_squares = method == METHODS[1]
    c = float("nan") if least_squares else (calibrate_c(objective, x0, t0=t0, target_acceptance=target,
                                                        neighbour=neighbour) if calibrate else c_value)
    bar = st.progress(0.0, text="Starting…")
    total = max_nfev // 15 if least_squares else iterations    # about one Jacobian per iteration
    every = max(1, total // 100)

    def report(info):
        if info.iteration % every == 0 or info.iteration == total - 1:
            bar.progress(min((info.iteration + 1) / total, 1.0),
                         text=f"Iteration {info.iteration + 1} ({info.phase}): best f = {info.best_fun:.5g}")

    start = time.perf_counter()
    if least_squares:
        result = fit_least_squares(objective, x0, max_nfev=max_nfev, seed=seed, callback=report)
    else:
        result = anneal(objective, x0, schedule=schedule, t0=t0, c=c, iterations=iterations,
                        local_search=local_search, seed=seed, neighbour=neighbour, callback=report)
    seconds = time.perf_counter() - start
    bar.empty()
    search = fit_views.search_figure(result, ref, model)
    st.session_state[RESULT_KEY] = fit_views.FitRecord(result, ref.fingerprint, ref.name,
                                                       float(c), seconds, search, model)

record = st.session_state.get(RESULT_KEY)
if record is None or record.reference_key != ref.fingerprint:
    st.info("Press **Run the fit** to start. A short run (100 iterations) takes a second or two.")
else:
    result, model = record.result, record.model
    objective = WalkObjective(ref, model=model)
    default_x = objective.default_vector()
    how = (f"C = {record.c:.4g}; neighbour {result.settings['neighbour']}"
           if result.settings["method"] == "anneal" else "least squares")
    st.success(f"{result.message[:1].upper()}{result.message[1:]}. The objective fell from {result.fun0:.5g} "
               f"to {result.fun:.5g}; {result.nfev} evaluations in {record.seconds:.1f} s "
               f"({result.nit / max(record.seconds, 1e-9):.0f} iterations/s); {how}; "
               f"model: {fit_views.model_description(model)}.")
    rms = objective.rms_cm(result.x)
    cols = st.columns(4)
    cols[0].metric("Objective f (best)", f"{result.fun:.4g}", f"{result.fun - result.fun0:.3g}",
                   delta_color="inverse")
    cols[1].metric("RMS error, all joints", f"{rms['all']:.1f} cm")
    cols[2].metric("RMS error, wrists", f"{rms['wrists']:.1f} cm")
    cols[3].metric("RMS error, ankles", f"{rms['ankles']:.1f} cm")

    st.subheader("Watch the search")
    st.caption("Press ▶ Play: the red walk is the best found so far, at iterations spread over the run, over "
               "the reference (blue) at the same moment of the cycle (K2, the left heel strikes); the faint "
               "lines are the paths of the ankles and wrists relative to the root, which is what the "
               "objective compares. On the right the marker moves along the objective curve in step.")
    charts.skeleton_chart(record.search, key="fit_search_chart")
    links = st.columns(3)
    fitted = params.walk_query(result.x[:14], reference.current_choice())
    what = "fitted walk" if model.is_paper else "fitted walk's 14 attributes"
    links[0].page_link("app_pages/attributes.py", label=f"Open the {what} in Walk attributes",
                       icon=":material/tune:", query_params=fitted)
    links[1].page_link("app_pages/ankle_path.py", label=f"Open the {what} in Ankle path",
                       icon=":material/gesture:", query_params=fitted)

    st.subheader("Replay the search, one iteration at a time")
    trace = result.trace
    k = st.slider("The walk at iteration", min_value=-1, max_value=result.nit - 1,
                  value=result.nit - 1, key="replay",
                  help="-1 is the start (the default attributes).")
    st.caption(fit_views.iteration_caption(result, k, model))
    st.plotly_chart(fitplots.objective_figure(trace["current"].to_numpy(), trace["best"].to_numpy(),
                                              trace["temperature"].to_numpy(),
                                              iteration=max(k, 0), local_search_end=result.n_local),
                    key="fit_objective_chart", width="stretch")
    x_k = result.x_at(k)
    layout = st.segmented_control("Compare the walks", COMPARE_LAYOUTS, default="side by side", required=True,
                                  key="fit_compare", **params.BOUND,
                                  help="Overlay: the procedural walk on the reference's root path, so "
                                       "only what the objective compares differs. Side by side: each on "
                                       "its own path.")
    title = f"Red: procedural walk at iteration {k}; blue: reference"
    charts.skeleton_chart(fit_views.compare_figure(model.full_vector(x_k), ref, layout, title=title),
                          key="fit_skeletons_chart")

    col_err, col_attr = st.columns(2)
    with col_err:
        st.plotly_chart(fitplots.joint_group_error_figure(
            objective.rms_cm(x_k).drop("all").to_dict(),
            compare=objective.rms_cm(default_x).drop("all").to_dict(),
            labels=(f"iteration {k}", "default attributes"), unit="RMS error (cm)"),
            key="fit_error_chart", width="stretch")
    with col_attr:
        hidden = None if ref.hidden_vector is None else model.search_vector(ref.hidden_vector)
        st.plotly_chart(fitplots.attribute_comparison_figure(
            model.names, x_k, default_x, objective.lower, objective.upper, hidden=hidden,
            units=fit_views.vector_units(model)), key="fit_attributes_chart", width="stretch")

    col_bvh, col_json = st.columns(2)
    col_bvh.download_button("Download the fitted walk (BVH)",
                            lambda: fit_views.fitted_bvh(result.x, ref, model),
                            file_name=f"walkfit_{ref.name}.bvh", mime="text/plain", key="download_bvh",
                            on_click="ignore")
    col_json.download_button("Download the result (JSON)",
                             lambda: json.dumps(fit_views.result_dict(result, ref, record), indent=1),
                             file_name=f"walkfit_{ref.name}_fit.json", mime="application/json",
                             key="download_json", on_click="ignore")
