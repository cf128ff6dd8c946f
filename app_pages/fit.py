"""Fit: hill climbing + simulated annealing (or least squares) on the reference walk, run after run."""
import json
import time

import streamlit as st

from ui import charts, fit_views, params, presentation, reference
from walkfit.fitting import (
    DEFAULT_C,
    DEFAULT_ITERATIONS,
    DEFAULT_MAX_NFEV,
    DEFAULT_SCHEDULE,
    DEFAULT_T0,
    SCHEDULES,
    WalkObjective,
    anneal,
    anneal_schedules,
    calibrate_c,
    fit_least_squares,
)
from walkfit.plotting import (
    COMPARE_LAYOUTS,
    attribute_comparison_figure,
    joint_group_error_figure,
    objective_figure,
    runs_figure,
)
from walkfit.walk import ModelSpec

RESULT_KEY = "_wf_fit_result"   # the run shown in detail (a FitRecord)
BOOK_KEY = "_wf_fit_runs"       # the session's runs (a RunBook)
#: The methods, as the Method control and the link (``?fit_method=``) name them.
METHODS = ("Simulated annealing", "Least squares")
#: The app's annealing settings: C calibrated so that the median uphill neighbour of the start
#: is accepted with probability 0.05 at T0, which gives annealing a gain after hill climbing on
#: every walking clip (docs/FITTING.md, "Annealing settings of the app").
APP_TARGET = 0.05
#: The paper's literal settings, one click away.
PAPER_SETTINGS = {"fit_t0": DEFAULT_T0, "fit_c": DEFAULT_C, "calibrate": False, "schedule": DEFAULT_SCHEDULE,
                  "iterations": DEFAULT_ITERATIONS, "local": True}
APP_SETTINGS = {**PAPER_SETTINGS, "calibrate": True, "p_start": APP_TARGET}
VIEWS = ("every run", "the four schedules")


def use_settings(values):
    for key, value in values.items():
        st.session_state[key] = value


st.title("Fit the procedural walk to the reference")
book = st.session_state.setdefault(BOOK_KEY, fit_views.RunBook())
ref = reference.current_reference()
controls, picture = st.columns([5, 7], gap="medium")


@st.fragment
def settings_and_run():
    """The settings and the Run buttons; a run reruns only this part (the sidebar stays), then the page."""
    with st.form("fit_settings", border=True):
        method = st.segmented_control("Method", METHODS, default=METHODS[0], required=True,
                                      key="fit_method", **params.BOUND,
                                      help="Simulated annealing after hill climbing is the paper's "
                                           "search; least squares is walkfit's.")
        col1, col2 = st.columns(2)
        schedule = col1.selectbox("Cooling schedule", SCHEDULES, index=SCHEDULES.index(DEFAULT_SCHEDULE),
                                  key="schedule", **params.BOUND)
        iterations = col2.number_input("Iterations", min_value=10, max_value=3000, value=DEFAULT_ITERATIONS,
                                       step=10, key="iterations", **params.BOUND,
                                       help="The whole budget, hill climbing included.")
        t0 = col1.number_input("Start temperature T0", min_value=0.01, max_value=1e6, value=DEFAULT_T0,
                               step=50.0, key="fit_t0", **params.BOUND)
        c_value = col2.number_input("C", min_value=0.01, max_value=1e9, value=DEFAULT_C, step=100.0,
                                    key="fit_c", **params.BOUND,
                                    help="How readily a worse walk is accepted (lower: more readily); "
                                         "used when C is not calibrated.")
        col3, col4 = st.columns(2, vertical_alignment="bottom")
        target = col4.number_input("…for acceptance p", min_value=0.01, max_value=0.95,
                                   value=APP_TARGET, step=0.05, key="p_start", **params.BOUND,
                                   help="The probability with which the calibrated C accepts a typical "
                                        "worse neighbour of the start at T = T0.")
        calibrate = col3.checkbox("Calibrate C", value=True, key="calibrate", **params.BOUND,
                                  help="Choose C so that a typical worse neighbour of the start is "
                                       "accepted with the probability p beside at T = T0.")
        with st.expander("More settings (model, seed…)"):
            extensions = st.multiselect("Model: the paper's walk, plus the extensions",
                                        fit_views.EXTENSION_CHOICES, default=[],
                                        format_func=fit_views.model_label, key="fit_model",
                                        placeholder="none: the paper's model", **params.BOUND,
                                        help="Each extension adds numbers to the search vector; with "
                                             "none the fit is the paper's (13 attributes, 14 numbers).")
            local_search = st.checkbox("Local search (hill climbing) first", value=True, key="local",
                                       **params.BOUND)
            neighbour = params.neighbour_select("neighbour")
            max_nfev = st.slider("Evaluations (least squares)", min_value=50, max_value=5000,
                                 value=DEFAULT_MAX_NFEV, step=50, key="max_nfev", **params.BOUND)
            seed = params.seed_input("seed")
        run_clicked = st.form_submit_button("Run the fit", type="primary", width="stretch",
                                             key="fit_run")
        compare_clicked = st.form_submit_button("Compare the four schedules", width="stretch",
                                                         key="fit_compare_schedules",
                                                         help="Annealing with each cooling schedule, "
                                                              "from the same start and seed.")
    paper_col, app_col = st.columns(2)
    paper_col.button("The paper's settings", on_click=use_settings, args=(PAPER_SETTINGS,),
                     key="paper_settings", width="stretch",
                     help="The paper's literal T0 = 400, C = 2000, power schedule, 1000 iterations.")
    app_col.button("walkfit's settings", on_click=use_settings, args=(APP_SETTINGS,), key="app_settings",
                   width="stretch", help=f"C calibrated for acceptance {APP_TARGET:g} at T0 = 400: "
                                         "annealing improves after hill climbing on every walking clip.")
    if not (run_clicked or compare_clicked):
        return
    model = ModelSpec(extensions)
    objective = WalkObjective(ref, model=model)
    x0 = objective.default_vector()
    least_squares = method == METHODS[1] and not compare_clicked
    c = float("nan") if least_squares else (calibrate_c(objective, x0, t0=t0, target_acceptance=target,
                                                        neighbour=neighbour) if calibrate else c_value)
    bar = st.progress(0.0, text="Starting…")
    total = max_nfev // 15 if least_squares else iterations    # about one Jacobian per iteration
    every = max(1, total // 100)

    def report(info):
        if info.chain == 0 and (info.iteration % every == 0 or info.iteration == total - 1):
            bar.progress(min((info.iteration + 1) / total, 1.0),
                         text=f"Iteration {info.iteration + 1} ({info.phase}): best f = {info.best_fun:.5g}")

    start = time.perf_counter()
    settings = dict(t0=t0, c=c, iterations=iterations, local_search=local_search, seed=seed,
                    neighbour=neighbour, callback=report)
    if compare_clicked:
        results = list(anneal_schedules(objective, x0, **settings).values())
        group = book.new_group()
        st.session_state["fit_view"] = VIEWS[1]
    elif least_squares:
        results = [fit_least_squares(objective, x0, max_nfev=max_nfev, seed=seed, callback=report)]
        group = None
    else:
        results = [anneal(objective, x0, schedule=schedule, **settings)]
        group = None
    seconds = (time.perf_counter() - start) / len(results)
    for result in results:
        book.add(fit_views.FitRecord(result, ref.fingerprint, ref.name, float(c), seconds,
                                     model=model, group=group))
    if compare_clicked:
        book.shown_number = book.last_group(ref.fingerprint)[SCHEDULES.index(schedule)].number
    st.session_state[RESULT_KEY] = book.shown
    bar.empty()
    st.rerun()


with controls:
    settings_and_run()

runs = book.of_reference(ref.fingerprint)
if book.shown is not None and book.shown.reference_key != ref.fingerprint:
    book.shown_number = runs[-1].number if runs else None
record = book.shown
st.session_state[RESULT_KEY] = record

@st.fragment
def runs_view(runs, group):
    """The objective chart of the session's runs, or of the last four schedules with their table
    (switching between them reruns only this part)."""
    view = VIEWS[0]
    if group:
        st.session_state.setdefault("fit_view", VIEWS[0])
        view = st.session_state["fit_view"]
    if view == VIEWS[1]:
        by_schedule = {r.result.settings["schedule"]: r for r in group}
        fig = runs_figure({name: r.curve() for name, r in by_schedule.items()},
                                   temperatures={name: r.result.trace["temperature"].to_numpy()
                                                 for name, r in by_schedule.items()},
                                   marks={name: fit_views.convergence_iteration(r)
                                          for name, r in by_schedule.items()},
                                   local_search_end=group[0].result.n_local, uirevision="fit-compare")
        fig.update_layout(title=f"The four schedules from one start, {group[0].label.split(', ', 2)[-1]}",
                          height=420)
    else:
        fig = runs_figure({r.label: r.curve() for r in runs}, uirevision="fit-runs")
        fig.update_layout(height=420)
    charts.show(fig, key="fit_runs_chart")
    if group:
        st.segmented_control("Show", VIEWS, required=True, key="fit_view", label_visibility="collapsed")
    if view == VIEWS[1]:
        st.dataframe(fit_views.schedules_table(group), hide_index=True, width="stretch",
                     key="fit_schedules_table")
        st.caption(f"The paper's Table 2 for one seed: each schedule's run converges where the next 200 "
                   f"values stay within 0.2 % of its value (the diamond). All four climb the same hill "
                   f"first, to f = {fit_views.after_climb(group[0].result):.5g}; annealing gain is how "
                   f"much lower each run's best is.")


with picture:
    reference.quick_picker("fit_reference")
    runs_view(runs, book.last_group(ref.fingerprint))
    if not runs:
        st.info("Press **Run the fit** to start. A run of 1000 iterations takes a second or two; "
                "**Compare the four schedules** runs all four at once.")
    else:
        labels = {r.number: r.label for r in runs}
        pick, drop, clear = st.columns([5, 2, 2], vertical_alignment="bottom")
        shown = pick.selectbox("Run shown below", list(labels), index=list(labels).index(record.number),
                               format_func=labels.get, key=f"fit_shown_{record.number}")
        if shown != record.number:
            book.shown_number = shown
            st.rerun()
        if drop.button("Remove", key="fit_remove", help="Forget the run shown.", width="stretch"):
            book.remove(record.number)
            st.rerun()
        if clear.button("Clear all", key="fit_clear", help="Forget every run.", width="stretch"):
            book.clear()
            st.rerun()
        result = record.result
        how = (f"C = {record.c:.4g}; neighbour {result.settings['neighbour']}"
               if record.is_annealing else "least squares")
        st.success(f"{record.label}: {result.message}. The objective fell from {result.fun0:.5g} to "
                   f"{result.fun:.5g}; {result.nfev} evaluations in {record.seconds:.1f} s "
                   f"({result.nit / max(record.seconds, 1e-9):.0f} iterations/s); {how}; "
                   f"model: {fit_views.model_description(record.model)}.")

with st.expander("How the search works"):
    presentation.explain(
        "The search starts from the default attributes. With **local search**, hill climbing first "
        "improves one attribute at a time; its iterations count inside the budget. Then simulated "
        "annealing tries random neighbours while the temperature falls from **T0** to 0 along the "
        "**schedule**; **C** sets how readily it accepts a worse walk (see *Cooling schedules*). "
        "**Least squares** treats eq. (1)-(2) as the sum of squares it is: a trust-region method on the "
        "residuals, a few hundred evaluations (its result is the best reachable walk it evaluated). "
        "The **model** is the paper's walk unless you add **extensions** (rules it lacks, such as a "
        "torso lean or arms that lag behind the legs: see *What the model misses*); every method "
        "then searches their numbers too. *The paper's settings* are its literal T0 = 400 and "
        "C = 2000; *walkfit's settings* calibrate C, which on the exaggerated stride (08_07) is what "
        "lets annealing improve after hill climbing at all.")
    params.share_caption()

if record is not None:
    result, model = record.result, record.model
    objective = WalkObjective(ref, model=model)
    default_x = objective.default_vector()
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
    if record.search is None:
        book.set_search(record.number, fit_views.search_figure(result, ref, model))
        record = book.shown
        st.session_state[RESULT_KEY] = record
    charts.skeleton_chart(record.search, key="fit_search_chart")
    links = st.columns(3)
    fitted = params.walk_query(result.x[:14], reference.current_choice())
    what = "fitted walk" if model.is_paper else "fitted walk's 14 attributes"
    links[0].page_link("app_pages/attributes.py", label=f"Open the {what} in Walk attributes",
                       icon=":material/tune:", query_params=fitted)
    links[1].page_link("app_pages/ankle_path.py", label=f"Open the {what} in Ankle path",
                       icon=":material/gesture:", query_params=fitted)

    @st.fragment
    def replay():
        """The replay slider and the pictures it changes (a move reruns only this part)."""
        st.subheader("Replay the search, one iteration at a time")
        trace = result.trace
        k = st.slider("The walk at iteration", min_value=-1, max_value=result.nit - 1,
                      value=result.nit - 1, key=f"replay_{record.number}",
                      help="-1 is the start (the default attributes).")
        st.caption(fit_views.iteration_caption(result, k, model))
        charts.show(objective_figure(
            trace["current"].to_numpy(), trace["best"].to_numpy(), trace["temperature"].to_numpy(),
            iteration=max(k, 0), local_search_end=result.n_local), key="fit_objective_chart")
        x_k = result.x_at(k)
        layout = st.segmented_control("Compare the walks", COMPARE_LAYOUTS, default="side by side",
                                      required=True, key="fit_compare", **params.BOUND,
                                      help="Overlay: the procedural walk on the reference's root path, so "
                                           "only what the objective compares differs. Side by side: each "
                                           "on its own path.")
        title = f"Red: procedural walk at iteration {k}; blue: reference"
        charts.skeleton_chart(fit_views.compare_figure(model.full_vector(x_k), ref, layout, title=title),
                              key="fit_skeletons_chart")
        col_err, col_attr = st.columns(2)
        with col_err:
            charts.show(joint_group_error_figure(
                objective.rms_cm(x_k).drop("all").to_dict(),
                compare=objective.rms_cm(default_x).drop("all").to_dict(),
                labels=(f"iteration {k}", "default attributes"), unit="RMS error (cm)"),
                key="fit_error_chart")
        with col_attr:
            hidden = None if ref.hidden_vector is None else model.search_vector(ref.hidden_vector)
            charts.show(attribute_comparison_figure(
                model.names, x_k, default_x, objective.lower, objective.upper, hidden=hidden,
                units=fit_views.vector_units(model)), key="fit_attributes_chart")

    replay()
    col_bvh, col_json = st.columns(2)
    col_bvh.download_button("Download the fitted walk (BVH)",
                            lambda: fit_views.fitted_bvh(result.x, ref, model),
                            file_name=f"walkfit_{ref.name}.bvh", mime="text/plain", key="download_bvh",
                            on_click="ignore")
    col_json.download_button("Download the result (JSON)",
                             lambda: json.dumps(fit_views.result_dict(result, ref, record), indent=1),
                             file_name=f"walkfit_{ref.name}_fit.json", mime="application/json",
                             key="download_json", on_click="ignore")
