"""Cooling schedules: the four schedules, the acceptance probability, and annealing step by step."""
import streamlit as st

from ui import annealing_steps, charts, params, presentation, reference
from walkfit.fitting import DEFAULT_SCHEDULE, SCHEDULES, acceptance_probability, temperature_schedule
from walkfit.plotting import acceptance_figure, schedules_figure

st.title("Cooling schedules")
st.markdown(
    "Simulated annealing keeps a **temperature** T that falls from a start value **T0** to 0 over "
    "the **n** iterations of the search. At each iteration it tries a *randomly selected "
    "neighbour* of the current walk. A better neighbour is always taken. A worse one, ΔE worse, is "
    "taken with probability **exp(−C·ΔE / T)**: often while T is high (the search explores), "
    "almost never when T is near 0 (the search settles). The *cooling schedule* is the shape of "
    "that fall."
)
presentation.in_the_code("`walkfit.fitting.temperature_schedule` (the paper's eq. 3-5 and "
           "walkfit's tanh), `walkfit.fitting.acceptance_probability` (the probability) and "
           "`walkfit.fitting.anneal` (the search, the paper's Fig. 3).")
params.share_caption()

col_t0, col_n = st.columns(2)
t0 = col_t0.slider("Start temperature T0", min_value=1.0, max_value=1000.0, value=400.0, step=1.0,
                   key="t0", help="The temperature at iteration 0 (the paper found about 400 best).",
                   **params.BOUND)
n = col_n.slider("Iterations n", min_value=10, max_value=3000, value=1000, step=10, key="n",
                 help="The schedule reaches T = 0 at iteration n − 1.", **params.BOUND)
temps = {name: temperature_schedule(name, t0, n) for name in SCHEDULES}
charts.show(schedules_figure(temps), key="schedules_chart")
st.page_link("app_pages/fit.py", label="Their effect on a fit: Compare the four schedules on the Fit page", icon=":material/compare_arrows:")  # noqa: E501
st.markdown(
    "* **linear**: T falls by the same amount every iteration.\n"
    "* **cos**: half a cosine wave: slow at the start and the end, fastest in the middle.\n"
    "* **power**: falls fast at first, then creeps towards 0 (most of the run is cold).\n"
    "* **tanh**: walkfit's own (the paper draws it but gives no formula): stays warm for a while, "
    "drops around the middle, then stays cold."
)

st.subheader("Acceptance probability")
st.markdown(
    "**C**, the paper's *probability suppress* constant, converts a difference of the objective "
    "(ΔE, in the objective's units) into something comparable with a temperature. With a larger C "
    "the same worse neighbour is accepted less often; with a smaller C the search wanders more. "
    "T0 and C act together: only the ratio C/T matters, so doubling both changes nothing. "
    "walkfit's objective is in square metres, not the paper's units, so the paper's C = 2000 is a "
    "starting point only (the Fit page can calibrate C: `walkfit.fitting.calibrate_c`)."
)
col_de, col_c = st.columns(2)
delta_e = col_de.number_input("ΔE: how much worse the neighbour is", min_value=1e-6, max_value=10.0,
                              value=0.1, step=0.01, format="%.4f", key="delta_e", **params.BOUND)
c = col_c.number_input("C (probability suppress)", min_value=0.01, max_value=1e7, value=2000.0,
                       step=100.0, key="c", **params.BOUND)
charts.show(acceptance_figure(temps, delta_e, c), key="acceptance_chart")
mid = n // 2
p_start = float(acceptance_probability(delta_e, c, temps["linear"][1] if n > 1 else 0.0))
p_mid = float(acceptance_probability(delta_e, c, temps["linear"][mid]))
st.markdown(f"With the linear schedule, a neighbour {delta_e:g} worse is accepted with probability "
            f"**{p_start:.3f}** at the start and **{p_mid:.3f}** halfway (iteration {mid}).")

st.subheader("Annealing, one decision at a time")
presentation.explain(
    "Here the search runs on the current reference walk, starting from the default attributes, "
    "with the schedule chosen below and the T0, n and C above. Each iteration makes one decision:\n\n"
    "1. **A randomly selected neighbour**, of one of two kinds. Every attribute has a "
    "*neighbour range* r from the paper's Table 1 (5 cm for lengths and control points, 3° for "
    "angles, 0.05 for the ease exponent).\n"
    "   * **One attribute**: pick one of the 14 attribute numbers at random (each equally likely) "
    "and add a random step between −r and +r to it; the other 13 stay as they are.\n"
    "   * **All attributes at once**: every one of the 14 numbers gets its own small random step, "
    f"between −{params.ALL_ATTRIBUTE_SCALE:.2f}·r and +{params.ALL_ATTRIBUTE_SCALE:.2f}·r. "
    "Some changes only help together (a longer step with wider leg angles, say); this kind of "
    "neighbour can try them in one go.\n\n"
    "   With the **mixed** neighbour (the default) a coin toss chooses the kind at each "
    "iteration; with **one-attribute** every neighbour is of the first kind (the paper's "
    "literal reading). Either way no attribute moves by more than its range.\n"
    "2. **ΔE** = f(neighbour) − f(current): how much worse (positive) or better (negative) it is.\n"
    "3. **The probability** of moving there: 1 if it is better, else exp(−C·ΔE / T).\n"
    "4. **The random draw**: a number u uniform between 0 and 1; the move is **accepted** when "
    "u is below the probability.",
    label="How one decision is made")
presentation.in_the_code(
    "`walkfit.fitting.draw_moves` draws the neighbours (and the draws u) of "
    "a run from its seed, `walkfit.fitting._annealing.lockstep_iteration` makes one decision, and the "
    "table below is `walkfit.fitting.decision_table` of the run's result."
)
col_sched, col_neighbour, col_seed = st.columns(3)
with col_sched:
    step_schedule = st.selectbox("Schedule", SCHEDULES, index=SCHEDULES.index(DEFAULT_SCHEDULE),
                                 key="step_schedule", **params.BOUND)
with col_neighbour:
    step_neighbour = params.neighbour_select("step_neighbour")
with col_seed:
    step_seed = params.seed_input("step_seed", "Seed of the random choices")
ref = reference.current_reference()
run = annealing_steps.first_decisions(ref, step_schedule, t0, n, c, step_seed, step_neighbour)
k = st.slider("Decision", min_value=0, max_value=len(run.table) - 1, value=0, key="step", **params.BOUND)
row = run.table.iloc[k]
verdict = "**accepted**: the neighbour becomes the current walk" if row["accepted"] else \
    "**rejected**: the current walk stays"
st.markdown(
    f"**Iteration {k}** (temperature T = {row['T']:.4g}). The current walk has f = {row['f current']:.6g}. "
    + annealing_steps.describe_move(run, k)
    + f" and has f = {row['f neighbour']:.6g}, so "
    f"ΔE = {row['ΔE']:+.4g}. "
    + ("It is better, so the probability is 1. " if row["ΔE"] < 0 else
       f"The probability is exp(−{c:g} × {row['ΔE']:.4g} / {row['T']:.4g}) = {row['probability']:.4f}. ")
    + f"The random draw is u = {row['u']:.4f}: {verdict}."
)
shown = run.table.iloc[max(0, k - 7):k + 1].copy()
shown["attribute"] = shown["attribute"].map(presentation.plain)
for column in ("from", "to", "step"):   # an all-attribute move has no single from/to/step
    shown[column] = [f"{v:.4g}" if v == v else "—" for v in shown[column]]
st.dataframe(shown, hide_index=True)
