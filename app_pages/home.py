"""Home: what the paper does, the pipeline as a picture, and the reference-walk picker."""
import streamlit as st

from ui import charts, presentation, reference
from walkfit.plotting import MOCAP_COLOUR, skeleton_animation

st.title("walkfit: fitting a procedural walk to motion capture")
st.markdown(
    "A **procedural walk** is a small program that makes a walking animation from a handful of "
    "numbers: how long a step is, how high the foot lifts, how far the arms swing, and so on "
    "(13 *walk attributes*). Choosing those numbers by hand so that the walk looks real is hard. "
    "Liang & Li's paper, *Enhancing Procedural Animation with Motion Capture Data*, lets the "
    "computer choose them: it searches for the attributes whose animation comes closest to a "
    "real walk recorded by **motion capture** (mocap)."
)
walker = st.container()   # filled once the picker below has run: it shows the walk chosen now
presentation.explain(
    "The search has two stages. **Hill climbing** changes one attribute at a time while that makes "
    "the walk closer. **Simulated annealing** then tries random small changes and sometimes accepts "
    "a worse walk, less and less often as the *temperature* cools, so that it can climb out of a "
    "poor local answer. When no attributes fit, the walk model is missing something: the lesson "
    "of the paper's fourth walking style."
)

st.graphviz_chart(
    """
    digraph pipeline {
      rankdir=LR; bgcolor="transparent"; nodesep=0.25; ranksep=0.35;
      node [shape=box, style="rounded,filled", fillcolor="#eef3fb", fontname="Helvetica", fontsize=13];
      edge [fontname="Helvetica", fontsize=11];
      subgraph cluster_clip { label="1. from a clip to a reference walk"; fontname="Helvetica";
        color="#bbbbbb";
        clip [label="mocap clip\n(BVH or ASF + AMC)"];
        retarget [label="retarget to\nthe LOA1 skeleton"];
        keys [label="key frames K1 K2 K3\n→ phase frames"];
        clip -> retarget -> keys; }
      subgraph cluster_search { label="2. the search"; fontname="Helvetica"; color="#bbbbbb";
        hc [label="hill climbing\n(one attribute at a time)"];
        sa [label="simulated annealing\n(schedule, T0, C)"];
        hc -> sa; }
      ref [label="reference walk\n(one gait cycle)", fillcolor="#d6e4f5"];
      attrs [label="13 walk attributes"];
      gen [label="procedural walk", fillcolor="#f9dcdc"];
      obj [label="objective f:\nhow far apart\nthe joints are"];
      fit [label="fitted walk", fillcolor="#f9dcdc"];
      keys -> ref -> obj;
      attrs -> gen -> obj -> hc;
      sa -> fit;
      sa -> attrs [label="try a neighbour", style=dashed, constraint=false];
    }
    """,
    width="stretch",
)
presentation.in_the_code(
    "In the code, each step is one part of the `walkfit` library, to read beside the paper "
    "(`docs/ARCHITECTURE.md` lists every concept's file and function):\n\n"
    "* a clip by name: `walkfit.mocap.resolve_clip`; reading it: `walkfit.mocap.load_motion`;\n"
    "* retargeting to LOA1: `walkfit.mocap.retarget_to_loa1`;\n"
    "* key frames K1 K2 K3 (Fig. 1) and the phase frames: `walkfit.mocap.detect_gait_events`, "
    "`walkfit.mocap.cut_cycle`; the whole clip to a reference walk: "
    "`walkfit.mocap.reference_from_motion`;\n"
    "* the procedural walk of the 13 attributes (Table 1): the reference model `walkfit.walk._walk_model`, "
    "one function per rule (`walkfit.walk.frame_pose` poses one frame), computed fast by "
    "`walkfit.walk.generate_positions`;\n"
    "* the objective f (eq. 1-2): `walkfit.fitting.WalkObjective`;\n"
    "* hill climbing (Fig. 2): `walkfit.fitting.hill_climb`; simulated annealing "
    "(Fig. 3): `walkfit.fitting.anneal`, with the cooling schedules (eq. 3-5) of "
    "`walkfit.fitting.temperature_schedule`."
)

reference.render_picker()
with walker:
    ref = reference.current_reference()
    charts.skeleton_chart(skeleton_animation(
        ref.positions, ref.skeleton.parents, frame_rate=ref.frame_rate, names=[f"reference walk {ref.name}"],
        colors=[MOCAP_COLOUR], joint_names=ref.skeleton.names,
        title="The reference walk: one gait cycle (press ▶ Play)", uirevision="home-3d", as_dict=True),
        key="home_3d")

st.subheader("The pages")
st.page_link("app_pages/attributes.py", label="Walk attributes: what each of the 13 numbers does",
             icon=":material/tune:")
st.page_link("app_pages/ankle_path.py", label="Ankle path: the two Bézier curves of a step",
             icon=":material/gesture:")
st.page_link("app_pages/mocap.py", label="Mocap and key frames: from a clip to a reference walk",
             icon=":material/accessibility_new:")
st.page_link("app_pages/schedules.py", label="Cooling schedules: how annealing decides",
             icon=":material/thermostat:")
st.page_link("app_pages/fit.py", label="Fit: run the search and watch it", icon=":material/model_training:")
st.page_link("app_pages/misses.py", label="What the model misses: the fit's residual and the extensions "
             "that bring it down", icon=":material/troubleshoot:")
st.page_link("app_pages/direct.py", label="Direct the walk: the fitted walk at a new speed and stride",
             icon=":material/directions_run:")
st.page_link("app_pages/experiments.py", label="Experiments: the paper's Table 2 and more",
             icon=":material/science:")
