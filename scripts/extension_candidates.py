"""Which extensions pay: candidate rules tried on every walking clip, chosen by forward selection.

This is the measurement that chose walkfit's extensions (``walkfit.walk._extensions``). Each candidate
rule is tried here as a quick, vectorised *approximation*: a change applied to the paper's walk
(``walkfit.walk.generate_positions``) after it is generated, not a rule inside the model.
The rules that paid were then written into the readable model and the kernel exactly
(``walkfit.walk._walk_model``, ``docs/WALK_GENERATOR.md``, "Extensions") and measured again with the
real objective (``scripts/ablation.py``, ``docs/RESULTS.md``); the others were left out.

Candidates (components; the paper's walk at the neutral values):

==============  ===============================================================================
``lean``        constant torso pitch and roll about the root (the arms hang from the shoulders)
``torso_wave``  torso pitch twice a cycle, roll once a cycle (cos and sin parts)
``torso_yaw``   shoulder-girdle yaw once a cycle (cos and sin parts)
``arm_lag``     arm extremes a share of a step after the heel strikes
``elbow``       elbow flexion at the rearmost and its gain per degree of swing
``pelvis_yaw``  pelvis rotation about the vertical once a cycle: the root moves with the stance
                hip's turned offset (cos and sin parts)
``cross``       the stance leg's angle at K1 (the hip passes the stance ankle before K1)
``knee``        the stance reach shortened around K1 (stance knee flexion), a share of the leg
``sway``        the root's sideways sway once a cycle (the feet keep their tracks)
``toe_out``     the feet turned outwards about the vertical
``arm_ease``    the arms' own ease exponent (an offset to the legs')
``arm_centre``  the arms' swing centre (ARM_CENTRE_DEG)
``arm_asym``    left-right differences of the arms' swing range and centre
``arm_timing``  the share of a step the arm swings forward (the rest it swings back)
``arm_plane``   the arms swing in planes turned inwards about the vertical
==============  ===============================================================================

Approximations: the root's new path moves the leg joints relative to the root and re-rolls the
rear foot in double support; the reach of both legs is checked at every sampled frame; the legs'
tilt under the sway and the knees are not posed (the objective has no knee).

Forward selection: for each clip the paper's best vector (``data/best_known.json``, else a
12-start least-squares fit here); then, step by step, every remaining candidate is added to the chosen ones
and fitted on every clip (``--chains`` annealing chains of ``--iterations`` iterations from the
paper's best and random starts, a least-squares polish, a hill climb), and the candidate with the
lowest mean of (best objective / paper's best objective) over the clips is chosen. Prints every
step's ranking and writes everything to ``--out``.

Usage::

    python scripts/extension_candidates.py [--steps 8] [--clips ...] [--chains 8] [--iterations 3000]
        [--jobs 2] [--out extension_candidates.json]
"""
from __future__ import annotations

import argparse
import json
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from walkfit.fitting import (
    DEFAULT_WEIGHTS,
    GROUP_JOINTS,
    WalkObjective,
    anneal_chains,
    fit_least_squares_multistart,
    hill_climb,
)
from walkfit.mocap import WALKING_TRIALS, resolve_clip
from walkfit.walk import (
    ARM_CENTRE_DEG,
    EASE_LIMITS,
    ELBOW_GAIN,
    ELBOW_REST_DEG,
    NEIGHBOUR_STEPS,
    VECTOR_NAMES,
    bounds,
    ease,
    generate_positions,
    limb_lengths,
    reach_limits,
    rear_foot_roll,
    stance_reach,
)

REPO = Path(__file__).resolve().parents[1]

DEG = np.pi / 180
#: component: (neutral, lower, upper, neighbour step)
COMPONENTS = {
    "cross": (0.0, -20, 20, 1.0), "knee": (0.0, 0.0, 0.15, 0.005),
    "sway_c": (0.0, -0.1, 0.1, 0.005), "sway_s": (0.0, -0.1, 0.1, 0.005),
    "pyaw_c": (0.0, -30, 30, 1.0), "pyaw_s": (0.0, -30, 30, 1.0), "toe_out": (0.0, -30, 30, 2.0),
    "lean_p": (0.0, -30, 30, 1.0), "lean_r": (0.0, -20, 20, 1.0),
    "pitch_c": (0.0, -15, 15, 1.0), "pitch_s": (0.0, -15, 15, 1.0),
    "roll_c": (0.0, -15, 15, 1.0), "roll_s": (0.0, -15, 15, 1.0),
    "yaw_c": (0.0, -30, 30, 1.0), "yaw_s": (0.0, -30, 30, 1.0),
    "lag": (0.0, -0.5, 0.5, 0.02), "arm_ease": (0.0, -5, 5, 0.1),
    "elbow_rest": (ELBOW_REST_DEG, -30, 90, 3.0), "elbow_gain": (ELBOW_GAIN, -1.0, 2.0, 0.05),
    "centre": (ARM_CENTRE_DEG, -45, 45, 1.0), "dA": (0.0, -90, 90, 3.0), "dc": (0.0, -45, 45, 1.0),
    "kappa": (0.0, -0.6, 0.6, 0.02), "plane": (0.0, -45, 45, 2.0),
}
CANDIDATES = {
    "lean": ("lean_p", "lean_r"), "torso_wave": ("pitch_c", "pitch_s", "roll_c", "roll_s"),
    "torso_yaw": ("yaw_c", "yaw_s"), "arm_lag": ("lag",), "elbow": ("elbow_rest", "elbow_gain"),
    "pelvis_yaw": ("pyaw_c", "pyaw_s"), "cross": ("cross",), "knee": ("knee",),
    "sway": ("sway_c", "sway_s"), "toe_out": ("toe_out",), "arm_ease": ("arm_ease",),
    "arm_centre": ("centre",), "arm_asym": ("dA", "dc"), "arm_timing": ("kappa",), "arm_plane": ("plane",),
}
NAMES = tuple(COMPONENTS)
NEUTRAL = np.array([COMPONENTS[n][0] for n in NAMES])
JOINTS = tuple(j for g in GROUP_JOINTS for j in GROUP_JOINTS[g])


def arm_segment(length, angle, outset, sign, plane):
    """An arm segment's (x, y, z) at a sagittal angle, turned inwards by ``plane`` (rad)."""
    z, y = length * np.sin(angle), -length * np.cos(angle)
    return np.stack([sign * outset - sign * z * np.sin(plane), y, z * np.cos(plane)], -1)


class CandidateWalk:
    """The paper's walk of a clip at its sampled frames, changed by the candidates' rules."""

    def __init__(self, reference, period=12):
        self.reference, self.skeleton, self.pf = reference, reference.skeleton, reference.phase_frames
        self.limbs = limb_lengths(self.skeleton)
        self.stance_reach, self.reach_max = stance_reach(self.limbs), reach_limits(self.limbs)[1]
        n = min(reference.n_frames, self.pf.cycle_frames)
        self.frames = np.arange(0, n, period)
        n1, n2, n3 = self.pf
        N = self.pf.step_frames
        g = self.frames % N
        self.p1, self.p2 = g < n1, (g >= n1) & (g < n1 + n2)
        self.p3 = ~(self.p1 | self.p2)
        self.t = np.where(self.p1, g / n1, np.where(self.p2, (g - n1) / n2, (g - n1 - n2) / n3))[None]
        self.right = self.frames >= N
        self.cycle = 2 * np.pi * self.frames / self.pf.cycle_frames
        self.index = {name: self.skeleton.index(name) for name in self.skeleton.names}
        self.legs = np.array([k for k, name in enumerate(self.skeleton.names)
                              if name[2:] in ("hip", "knee", "ankle", "midtarsal", "toe")])

    def hip_path(self, V, e):
        """The hip's (z, y) in the left step's coordinates (B, K): pendulum and Hermite curves."""
        r, ah = self.stance_reach, self.limbs.ankle_height
        S, aF, aB, c = V[:, :1], V[:, 3:4] * DEG, V[:, 4:5] * DEG, e["cross"] * DEG
        n1, n2, n3 = self.pf
        t = self.t
        angle = np.where(self.p1, c + t * (aF - c), np.where(self.p3, -(1 - t) * aB + t * c, 0.0))
        bump = np.where(self.p1, np.cos(np.pi * t / 2) ** 2,
                        np.where(self.p3, np.sin(np.pi * t / 2) ** 2, 0.0))
        radius = r - e["knee"] * self.limbs.sagittal_leg_length * bump
        z, y = np.where(self.p3, S, 0.0) + radius * np.sin(angle), ah + radius * np.cos(angle)
        z2, y2, z3, y3 = r * np.sin(aF), ah + r * np.cos(aF), S - r * np.sin(aB), ah + r * np.cos(aB)
        vz2, vy2 = np.maximum(r * np.cos(aF) * (aF - c) * n2 / n1, 0), -r * np.sin(aF) * (aF - c) * n2 / n1
        vz3, vy3 = np.maximum(r * np.cos(aB) * (aB + c) * n2 / n3, 0), r * np.sin(aB) * (aB + c) * n2 / n3
        dz = z3 - z2
        scale = np.where(dz > 0, np.minimum(1.0, 3 * dz / np.maximum(np.hypot(vz2, vz3), 1e-300)), 0.0)
        h = (2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2)
        zh = h[0] * z2 + h[1] * vz2 * scale + h[2] * z3 + h[3] * vz3 * scale
        yh = h[0] * y2 + h[1] * vy2 + h[2] * y3 + h[3] * vy3
        return np.where(self.p2, zh, z), np.where(self.p2, yh, y)

    def rear_ankle(self, hip_z, hip_y):
        """The rear ankle's (z, y) rolled about its toe base for the hips (arrays of one shape)."""
        rolled = [rear_foot_roll((z, y), self.limbs.foot, self.limbs).ankle
                  for z, y in zip(hip_z.ravel().tolist(), hip_y.ravel().tolist())]
        ankle_z, ankle_y = np.array(rolled, dtype=float).reshape(-1, 2).T
        return ankle_z.reshape(hip_z.shape), ankle_y.reshape(hip_z.shape)

    def legs_relative(self, V, e, world):
        """The leg joints relative to the changed root (B, K, J, 3), and the legs' reach failures."""
        neutral = {k: np.full_like(v, COMPONENTS[k][0]) for k, v in e.items()}
        z0, y0 = self.hip_path(V, neutral)
        z1, y1 = self.hip_path(V, e)
        if self.p2.any():       # the rear foot re-rolled about its toe for the new hip
            k2 = np.flatnonzero(self.p2)
            ankle_z, ankle_y = self.rear_ankle(z1[:, k2], y1[:, k2])
            for column, k in enumerate(k2):
                joint = self.index["l_ankle" if self.right[k] else "r_ankle"]
                world[:, k, joint, 2] = ankle_z[:, column] + (V[:, 0] if self.right[k] else 0.0)
                world[:, k, joint, 1] = ankle_y[:, column]
        root = world[:, :, 0].copy()
        root[..., 2] += z1 - z0
        root[..., 1] += y1 - y0
        relative = world - world[:, :, :1]
        relative[:, :, self.legs] = world[:, :, self.legs] - root[:, :, None]
        hip_y = root[..., 1] - self.limbs.pelvis_drop
        fails = np.zeros(len(V), dtype=bool)
        for side in "lr":
            ankle = world[:, :, self.index[f"{side}_ankle"]]
            reach = np.hypot(ankle[..., 2] - root[..., 2], hip_y - ankle[..., 1])
            fails |= (reach > self.reach_max).any(axis=1)
        sway = e["sway_c"] * np.cos(self.cycle) + e["sway_s"] * np.sin(self.cycle)
        relative[:, :, self.legs, 0] -= sway[:, :, None]
        psi = (e["pyaw_c"] * np.cos(self.cycle) + e["pyaw_s"] * np.sin(self.cycle)) * DEG
        stance = (np.where(self.p1, -1.0, np.where(self.p3, 1.0, 2 * self.t[0] - 1))
                  * np.where(self.right, -1, 1))
        relative[:, :, self.legs, 2] += (stance * self.limbs.hip_half_width * np.sin(psi))[:, :, None]
        toe_out = e["toe_out"] * DEG
        for side, out in (("l", 1.0), ("r", -1.0)):
            ankle, toe = self.index[f"{side}_ankle"], self.index[f"{side}_toe"]
            dx, dz = (relative[:, :, toe] - relative[:, :, ankle])[..., [0, 2]].transpose(2, 0, 1)
            cos, sin = np.cos(toe_out), np.sin(toe_out)
            relative[:, :, toe, 0] = relative[:, :, ankle, 0] + dx * cos + out * dz * sin
            relative[:, :, toe, 2] = relative[:, :, ankle, 2] - out * dx * sin + dz * cos
        return relative, fails

    def turn_torso(self, relative, e):
        pitch = (e["lean_p"] + e["pitch_c"] * np.cos(2 * self.cycle)
                 + e["pitch_s"] * np.sin(2 * self.cycle)) * DEG
        roll = (e["lean_r"] + e["roll_c"] * np.cos(self.cycle) + e["roll_s"] * np.sin(self.cycle)) * DEG
        yaw = (e["yaw_c"] * np.cos(self.cycle) + e["yaw_s"] * np.sin(self.cycle)) * DEG
        for name in ("head_top", "l_shoulder", "r_shoulder"):
            x, y, z = np.moveaxis(relative[:, :, self.index[name]].copy(), -1, 0)
            y, z = np.cos(pitch) * y - np.sin(pitch) * z, np.sin(pitch) * y + np.cos(pitch) * z
            x, y = np.cos(roll) * x + np.sin(roll) * y, -np.sin(roll) * x + np.cos(roll) * y
            x, z = np.cos(yaw) * x + np.sin(yaw) * z, -np.sin(yaw) * x + np.cos(yaw) * z
            relative[:, :, self.index[name]] = np.stack([x, y, z], -1)

    def swing_arms(self, relative, V, e):
        n1, N = self.pf.n1, self.pf.step_frames
        exponent = np.clip(V[:, 5:6] + e["arm_ease"], *EASE_LIMITS)
        for side, sign in (("l", 1.0), ("r", -1.0)):
            swing = V[:, 2:3] * DEG + sign * e["dA"] * DEG / 2
            centre = (e["centre"] + sign * e["dc"] / 2) * DEG
            clock = np.mod((self.frames - n1) / N - e["lag"] - (0 if side == "l" else 1), 2.0)
            forward = clock < 1 + e["kappa"]
            kappa = e["kappa"]
            t = np.clip(np.where(forward, clock / (1 + kappa), (clock - 1 - kappa) / (1 - kappa)), 0, 1)
            upper = centre + np.where(forward, 1.0, -1.0) * swing * (ease(t, exponent) - 0.5)
            forearm = upper + e["elbow_rest"] * DEG + e["elbow_gain"] * (upper - (centre - swing / 2))
            plane = e["plane"] * DEG
            elbow = relative[:, :, self.index[f"{side}_shoulder"]] + arm_segment(
                self.limbs.sagittal_upper_arm, upper, self.limbs.elbow_outset, sign, plane)
            relative[:, :, self.index[f"{side}_elbow"]] = elbow
            relative[:, :, self.index[f"{side}_wrist"]] = elbow + arm_segment(
                self.limbs.sagittal_forearm, forearm, self.limbs.wrist_outset, sign, plane)

    def positions(self, V, e):
        """Root-relative (B, K, 9, 3) positions of the objective's joints, and reach failures."""
        world, paper_fails = generate_positions(V, self.pf, self.skeleton, frames=self.frames)
        relative, fails = self.legs_relative(V, e, world.copy())
        self.turn_torso(relative, e)
        self.swing_arms(relative, V, e)
        return relative[:, :, [self.index[j] for j in JOINTS]], paper_fails | fails


class CandidateObjective:
    """Eq. (1)-(2) of a clip for the paper's 14 numbers plus some candidates' components."""

    penalty = 1e6

    def __init__(self, reference, candidates):
        self.walk = CandidateWalk(reference)
        self.free = [c for name in candidates for c in CANDIDATES[name]]
        self.columns = [NAMES.index(c) for c in self.free]
        lower, upper = bounds(self.walk.limbs.leg_length)
        self.lower = np.concatenate([lower, [COMPONENTS[c][1] for c in self.free]])
        self.upper = np.concatenate([upper, [COMPONENTS[c][2] for c in self.free]])
        self.steps = np.concatenate([NEIGHBOUR_STEPS, [COMPONENTS[c][3] for c in self.free]])
        recorded = reference.positions[self.walk.frames]
        self.target = (recorded - recorded[:, :1])[:, [self.walk.index[j] for j in JOINTS]]
        self.weights = np.sqrt([DEFAULT_WEIGHTS[g] for g in GROUP_JOINTS for _ in GROUP_JOINTS[g]])

    def start(self, paper_x):
        return np.concatenate([paper_x, [COMPONENTS[c][0] for c in self.free]])

    def residuals(self, X):
        values = np.tile(NEUTRAL, (len(X), 1))
        values[:, self.columns] = X[:, 14:]
        e = {name: values[:, k:k + 1] for k, name in enumerate(NAMES)}
        positions, fails = self.walk.positions(X[:, :14], e)
        return ((positions - self.target) * self.weights[None, None, :, None]).reshape(len(X), -1), fails

    def __call__(self, X):
        X = np.atleast_2d(X)
        out = np.full(len(X), 3.0 * self.penalty)
        inside = ((X >= self.lower) & (X <= self.upper)).all(axis=1)
        if inside.any():
            r, fails = self.residuals(X[inside])
            f = (r * r).sum(axis=1)
            f[fails] = self.penalty + np.minimum(f[fails], self.penalty)
            out[inside] = f
        return out


def fit(reference, candidates, paper_x, chains, iterations, seed):
    """The best objective of the paper's model plus the candidates (the docstring's search)."""
    f = CandidateObjective(reference, candidates)
    x0 = f.start(paper_x)
    rng = np.random.default_rng(seed)
    starts = [x0] + [np.clip(x0 + rng.uniform(-2, 2, x0.shape) * f.steps, f.lower, f.upper)
                     for _ in range(chains - 1)]
    runs = anneal_chains(f, np.array(starts), seeds=[seed * 100 + k for k in range(chains)],
                         iterations=iterations, steps=f.steps)
    x = min(runs, key=lambda r: r.fun).x
    try:
        polished = least_squares(lambda z: f.residuals(z[None])[0][0], x, bounds=(f.lower, f.upper),
                                 diff_step=1e-6, max_nfev=200).x
        if f(polished[None])[0] < f(x[None])[0]:
            x = polished
    except ValueError:        # a start on the box's edge the solver will not take
        pass
    climb = hill_climb(f, x, steps=f.steps / 4, sweeps=5)
    return float(min(climb.fun, f(x[None])[0]))


def paper_best(clip: str) -> list:
    """The paper's best vector for a clip: data/best_known.json's, else a 12-start least-squares
    fit (``scripts/best_known.py``'s search, 6000 evaluations a start)."""
    known = json.loads((REPO / "data" / "best_known.json").read_text())["clips"]
    if clip in known:
        return [known[clip]["best_vector"][n] for n in VECTOR_NAMES]
    f = WalkObjective(resolve_clip(clip))
    return fit_least_squares_multistart(f, f.default_vector(), starts=12, seed=1, max_nfev=6000).x.tolist()


def _job(task):
    clip, candidates, paper_x, chains, iterations = task
    return clip, candidates[-1], fit(resolve_clip(clip), candidates, np.array(paper_x), chains, iterations,
                                     seed=len(candidates))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clips", nargs="+", default=list(WALKING_TRIALS))
    parser.add_argument("--steps", type=int, default=8, help="forward-selection steps (default 8)")
    parser.add_argument("--chains", type=int, default=8)
    parser.add_argument("--iterations", type=int, default=3000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("extension_candidates.json"))
    args = parser.parse_args(argv)
    with Pool(args.jobs) as pool:
        papers = dict(zip(args.clips, pool.map(paper_best, args.clips)))
    paper_f = {clip: float(WalkObjective(resolve_clip(clip))(np.array(papers[clip]))) for clip in args.clips}
    state = {"paper_objective": paper_f, "paper_vector": papers, "steps": []}
    chosen = []
    for step in range(min(args.steps, len(CANDIDATES))):
        t = time.perf_counter()
        tasks = [(clip, chosen + [c], papers[clip], args.chains, args.iterations)
                 for c in CANDIDATES if c not in chosen for clip in args.clips]
        with Pool(args.jobs) as pool:
            results = pool.map(_job, tasks)
        ratios = {}
        for clip, candidate, fun in results:
            ratios.setdefault(candidate, {})[clip] = fun / paper_f[clip]
        mean = {c: float(np.mean(list(r.values()))) for c, r in ratios.items()}
        best = min(mean, key=mean.get)
        chosen.append(best)
        state["steps"].append({"chosen": best, "mean_ratio": mean, "ratio": ratios})
        args.out.write_text(json.dumps(state, indent=1) + "\n")
        ranking = ", ".join(f"{c} {m:.3f}" for c, m in sorted(mean.items(), key=lambda kv: kv[1]))
        print(f"step {step + 1}: {best} ({ranking}) [{time.perf_counter() - t:.0f} s]", flush=True)
        print("   per clip: " + ", ".join(f"{clip} {r:.3f}" for clip, r in ratios[best].items()), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
