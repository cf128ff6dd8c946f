"""Experiments: the last measured results first, then Table 2, a T0 × C grid and a race to run again."""
import streamlit as st

from ui import params, reference, stored_results
from walkfit.errors import WalkfitError
from walkfit.experiments import (
    PAPER_TABLE2_SCHEDULES,
    anytime_curves,
    available_peers,
    best_known_values,
    run_race,
    run_table2,
    t0_c_grid,
    time_curves,
    time_to_target,
)
from walkfit.fitting import SCHEDULES, WalkObjective
from walkfit.mocap import DEFAULT_STYLES
from walkfit.plotting import heatmap_t0_c, peers_figure, race_figure, table2_boxes

TABLE2_KEY, GRID_KEY, RACE_KEY = "_wf_table2", "_wf_t0c", "_wf_race"
#: The short race's budgets: a method that takes its budget up front (the paper's annealing, whose
#: schedule spans its budget) runs once per budget, so these are the points of its curve.
SHORT_RACE_BUDGETS = (100, 150, 200, 300, 450, 700, 1000, 1500, 2000, 3000)

st.title("Experiments")
st.markdown(
    "The paper compares its settings by running each one many times and asking two questions: "
    "**how many iterations until the objective curve settles** (it has *converged* at iteration i "
    "when the next 200 values all stay within a small tolerance of the value at i) and **how "
    "good the settled value is**. First the results as last measured (`docs/RESULTS.md` says what "
    "they show); below, run them again on the current reference walk. Runs take from seconds to "
    "minutes: start small."
)
params.share_caption()
ref = reference.current_reference()
CURRENT = "current reference walk"
clip_options = [CURRENT] + [f"{trial} ({style})" for style, trial in DEFAULT_STYLES.items()]

st.header("As last measured")
tab_table2, tab_grid, tab_peers, tab_race = st.tabs(
    ["Table 2", "T0 × C", "Optimisers at 1000 evaluations", "The race"])
with tab_table2:
    stored_table2 = stored_results.show("Table 2", stored_results.table2)
    if stored_table2 is not None:
        settings = stored_table2.settings
        st.caption(stored_results.measured(settings) + f" Neighbour {settings['neighbour']}, C "
                   f"{'calibrated per clip' if settings['c'] == 'auto' else settings['c']}, "
                   f"{settings['runs']} runs of {settings['iterations']} iterations per cell; "
                   "*window inside* counts the runs that converge with the whole 200-iteration "
                   "window inside the run; *sd* is the standard deviation over the runs.")
        st.dataframe(stored_results.plain_table(stored_table2.table), hide_index=True, width="stretch",
                     key="stored_table2")
with tab_grid:
    stored_grid = stored_results.show("T0 × C grid", stored_results.t0c_grid)
    if stored_grid is not None:
        grid_runs, grid_record = stored_grid
        schedule = st.radio("Schedule", sorted(grid_runs["schedule"].unique()), horizontal=True,
                            key="stored_t0c_schedule")
        shown_grid = grid_runs[grid_runs["schedule"] == schedule]
        st.plotly_chart(heatmap_t0_c(shown_grid, "final_value"), key="stored_t0c_heatmap", width="stretch")
        st.caption(stored_results.measured(grid_record) + f" Clip {grid_runs['clip'].iloc[0]}, "
                   f"{grid_record['settings']['runs']} runs per pair; each cell is the mean final objective.")
with tab_peers:
    stored_peers = stored_results.show("optimiser comparison", stored_results.comparison)
    if stored_peers is not None:
        peers_table, peers_runs, peers_record = stored_peers
        st.dataframe(stored_results.plain_table(peers_table), hide_index=True, width="stretch",
                     key="stored_peers")
        st.plotly_chart(peers_figure(peers_runs), key="stored_peers_chart", width="stretch")
        st.caption(stored_results.measured(peers_record) + f" {peers_record['settings']['seeds']} seeds, "
                   f"{peers_record['settings']['budget']} evaluations per run. The short race below runs "
                   "these methods on the current reference walk.")
with tab_race:
    st.markdown("Every method gets the same objective, start and box and is counted by the same evaluation "
                "counter; each curve is the best reachable objective so far, as the excess over the best "
                "known (median over seeds, the band the quartiles). *walkfit_least_squares* fits the "
                "residuals by least squares; *walkfit_sa_paper* is the paper's annealing.")
    axis = st.segmented_control("Against", ("evaluations", "wall time"), default="evaluations",
                                required=True, key="race_axis", **params.BOUND)
    x_column = "evaluations" if axis == "evaluations" else "wall"
    stored_race = stored_results.show("race", stored_results.race_curves)
    if stored_race is not None:
        curves, timed, race_settings = stored_race
        shown = st.multiselect("Clips", race_settings["clips"], default=race_settings["clips"][:2],
                               key="race_clips", **params.BOUND)
        st.plotly_chart(race_figure(curves if x_column == "evaluations" else timed, x=x_column,
                                             clips=shown), key="race_stored_chart", width="stretch")
        st.caption(stored_results.race_measured(race_settings)
                   + f" {race_settings['seeds']} seeds, budgets up to {race_settings['max_budget']:,} "
                   "evaluations.")

st.header("Run them again")
st.markdown("The buttons below compute on the current reference walk; what they compute stays below its "
            "form for this session, beside the stored results above.")


def progress_bar(label):
    """An st.progress bar and the ``progress(done, total)`` callback that moves it."""
    bar = st.progress(0.0, text=label)
    return bar, lambda done, total: bar.progress(done / total, text=f"{label}: {done} of {total}")


def chosen_references(labels):
    """The reference walks of the chosen clip labels (the four styles through the picker's loader),
    each walk once: a style that is the current reference walk too is not run twice."""
    refs = []
    for label in labels:
        walk = ref if label == CURRENT else reference.load_choice(f"cmu:{label.split()[0]}")
        if all(walk.name != other.name for other in refs):
            refs.append(walk)
    return refs


st.subheader("Table 2: styles × local search × cooling schedule")
with st.form("table2_form"):
    clips = st.multiselect("Clips", clip_options, default=[CURRENT], key="t2_clips", **params.BOUND,
                           help=f"The current reference walk is {ref.name!r} ({ref.source}).")
    c1, c2, c3 = st.columns(3)
    schedules = c1.multiselect("Schedules", SCHEDULES, default=list(PAPER_TABLE2_SCHEDULES),
                               key="t2_schedules", **params.BOUND)
    runs = c2.slider("Runs per cell", 2, 10, 3, key="t2_runs", **params.BOUND)
    iterations = c3.slider("Iterations per run", 50, 1500, 500, step=50, key="t2_iterations",
                           **params.BOUND)
    c4, c5 = st.columns(2)
    with c4:
        t2_neighbour = params.neighbour_select("t2_neighbour")
    with c5:
        t2_seed = params.seed_input("t2_seed", "Master seed")
    go_table2 = st.form_submit_button("Run Table 2", type="primary")
if go_table2:
    if not clips or not schedules:
        st.warning("Choose at least one clip and one schedule.")
    else:
        try:
            refs = chosen_references(clips)
        except WalkfitError as err:
            st.error(f"A clip could not be loaded: {err}")
        else:
            bar, progress = progress_bar("Table 2 cells")
            st.session_state[TABLE2_KEY] = run_table2(refs, runs=runs, iterations=iterations,
                                                      schedules=schedules, c="auto", seed=t2_seed,
                                                      neighbour=t2_neighbour, progress=progress)
            bar.empty()
table2 = st.session_state.get(TABLE2_KEY)
if table2 is not None:
    st.caption(f"{len(table2.runs)} runs in {table2.wall:.1f} s with the "
               f"{table2.settings['neighbour']} neighbour; C calibrated per clip so that a "
               "typical worse neighbour is accepted with probability 0.5 at the start.")
    st.dataframe(stored_results.plain_table(table2.table), hide_index=True, width="stretch")
    value = st.radio("Box plot of", ["iterations_to_converge", "converged_value", "best_value"],
                     horizontal=True, key="t2_box")
    st.plotly_chart(table2_boxes(table2.runs, value), key="table2_boxes", width="stretch")
    st.download_button("Download the runs (CSV)", table2.runs.to_csv(index=False), "table2_runs.csv",
                       mime="text/csv", key="t2_download", on_click="ignore")

st.subheader("Start temperature × C")
st.markdown("Fig. 11 of the paper: with a bad pair the search climbs and never comes down. Each cell "
            "is the mean final objective of a few runs on the current reference walk.")
with st.form("t0c_form"):
    g1, g2, g3 = st.columns(3)
    t0_text = g1.text_input("Start temperatures T0 (comma-separated)", "10, 100, 400, 1000", key="grid_t0",
                            **params.BOUND)
    c_text = g2.text_input("C values (comma-separated)", "20, 200, 2000, 20000", key="grid_c", **params.BOUND)
    grid_iterations = g3.slider("Iterations per run", 50, 1500, 300, step=50, key="grid_iterations",
                                **params.BOUND)
    go_grid = st.form_submit_button("Run the grid", type="primary")
if go_grid:
    try:
        t0s = [float(v) for v in t0_text.split(",") if v.strip()]
        cs = [float(v) for v in c_text.split(",") if v.strip()]
    except ValueError:
        st.error(f"T0 and C must be comma-separated numbers, got {t0_text!r} and {c_text!r}")
    else:
        objective = WalkObjective(ref)
        bar, progress = progress_bar("T0 × C pairs")
        try:
            st.session_state[GRID_KEY] = t0_c_grid(objective, objective.default_vector(), t0s, cs, runs=2,
                                                   iterations=grid_iterations, progress=progress)
        except WalkfitError as err:
            st.error(str(err))
        bar.empty()
grid = st.session_state.get(GRID_KEY)
if grid is not None:
    st.plotly_chart(heatmap_t0_c(grid, "final_value"), key="t0c_heatmap", width="stretch")



st.subheader("A short race")
with st.form("race_form"):
    r1, r2 = st.columns(2)
    methods = r1.multiselect("Methods", available_peers(),
                             default=[m for m in ("walkfit_least_squares", "walkfit_sa_paper", "nelder_mead")
                                      if m in available_peers()], key="race_methods", **params.BOUND)
    max_budget = r2.select_slider("Largest budget (evaluations)", options=[300, 1000, 3000], value=1000,
                                  key="race_budget", **params.BOUND)
    race_seeds = r2.slider("Seeds", 1, 5, 2, key="race_seeds", **params.BOUND)
    go_race = st.form_submit_button("Run a short race on the current reference", type="primary")
if go_race and methods:
    bar, progress = progress_bar("Race runs")
    try:
        st.session_state[RACE_KEY] = run_race([ref], methods=methods, seeds=race_seeds,
                                                   max_budget=max_budget, budgets=SHORT_RACE_BUDGETS,
                                                   progress=progress)
    except WalkfitError as err:
        st.error(str(err))
    bar.empty()
short = st.session_state.get(RACE_KEY)
if short is not None:
    best = best_known_values(short)
    frame = anytime_curves(short, best) if x_column == "evaluations" else time_curves(short, best)
    st.plotly_chart(race_figure(frame, x=x_column), key="race_short_chart", width="stretch")
    st.dataframe(stored_results.plain_table(time_to_target(short, best)), hide_index=True,
                 width="stretch")
    n_methods, n_seeds = len(short.settings["methods"]), short.settings["seeds"]
    st.caption(f"{n_methods} method{'s' * (n_methods != 1)} × {n_seeds} seed{'s' * (n_seeds != 1)} "
               f"on {ref.name!r} (a method that takes its budget up front runs once per budget: "
               f"{len(short.runs)} runs in all); the best known here is the best of these runs "
               f"({min(best.values()):.5g}). *target* is the excess over it; *not reached*: fewer than "
               "half the seeds got there.")
