"""Solutions to the exercises of notebook 01_walk_model.

Run from anywhere once walkfit is installed: ``python notebooks/solutions/01_walk_model.py``. Each
exercise prints its answer.
"""
import numpy as np

from walkfit.walk import (
    VECTOR_NAMES,
    PhaseFrames,
    WalkAttributes,
    ankle_path_control_points,
    cubic_bezier,
    default_attributes,
    generate_cycle,
    generate_positions,
)
from walkfit.walk import _walk_model as walk_model
from walkfit.walk._skeleton import LOA1_MIRROR, default_skeleton, limb_lengths

skeleton = default_skeleton()
limbs = limb_lengths(skeleton)
attrs = default_attributes(skeleton)
v = attrs.to_vector()
pf = PhaseFrames(26, 13, 26)
j = {name: k for k, name in enumerate(skeleton.names)}


def leg_angle(hip, ankle):
    """Angle (degrees) of the line hip -> ankle with the vertical, in the side view."""
    d = ankle - hip
    return float(np.degrees(np.arctan2(abs(d[2]), -d[1])))


def with_value(vector, name, value):
    out = np.array(vector, dtype=float)
    out[VECTOR_NAMES.index(name)] = value
    return out


print("1. Backward angle: the front (left) leg at K3, and the root height there")
for angle in (5.0, 15.0, 25.0):
    cycle = generate_cycle(with_value(v, "backward_angle", angle), pf, skeleton)
    k3 = cycle.key_frames["K3_left"]
    P = cycle.positions
    print(f"   a_B = {angle:4.1f}: measured {leg_angle(P[k3, j['l_hip']], P[k3, j['l_ankle']]):5.2f} deg, "
          f"root height {P[k3, 0, 1]:.4f} m, unreachable {cycle.any_unreachable}")
print("   A steeper front leg puts the hips lower: the leg reaches forward, so the root drops at K3.")

print("2. Mirror: frame k + N of a right joint = frame k of its left partner, x negated, z + S")
cycle = generate_cycle(attrs, pf, skeleton)
P = cycle.positions
N = pf.step_frames
mirrored = P[:N][:, list(LOA1_MIRROR)] * np.array([-1.0, 1.0, 1.0]) + np.array([0.0, 0.0, attrs.step_length])
print(f"   largest difference: {np.abs(P[N:2 * N] - mirrored).max():.2e} m")

print("3. Phase frames (18, 8, 18) at 120 fps")
fast = generate_cycle(attrs, PhaseFrames(18, 8, 18), skeleton)
travel = fast.positions[-1, 0, 2] - fast.positions[0, 0, 2]
speed = 2 * attrs.step_length / fast.duration
print(f"   {fast.n_frames} frames = {fast.duration:.3f} s per cycle; speed 2 S / duration = {speed:.2f} m/s "
      f"(the root travels {travel:.3f} m over the {fast.n_frames - 1} frame steps of the cycle)")
default_speed = 2 * attrs.step_length / cycle.duration
print(f"   the default (26, 13, 26): {cycle.duration:.3f} s, {default_speed:.2f} m/s")

print("4. Peak control points (0, 0): the path gets a corner at the peak")
flat_vector = v
for name in ("peak1_z", "peak1_y", "peak2_z", "peak2_y"):
    flat_vector = with_value(flat_vector, name, 0)
flat = WalkAttributes.from_vector(flat_vector)
c2 = generate_cycle(flat, pf, skeleton)
sag = c2.positions[:, j["r_ankle"]][:, [2, 1]]
kf = c2.key_frames
lift, peak, land = sag[kf["K3_left"]], sag[kf["K1_right"]], sag[kf["K2_right"]]
polys = ankle_path_control_points(lift, peak, land, flat.lift_cp, flat.peak1_cp, flat.peak2_cp, flat.land_cp)
u = np.array([0.999, 1.0])
end1 = cubic_bezier(polys[0], u)
start2 = cubic_bezier(polys[1], 1 - u[::-1])
d_in = (end1[1] - end1[0]) / np.linalg.norm(end1[1] - end1[0])
d_out = (start2[1] - start2[0]) / np.linalg.norm(start2[1] - start2[0])
corner = np.degrees(np.arccos(np.clip(d_in @ d_out, -1, 1)))
print(f"   direction into the peak {d_in.round(3)}, out of it {d_out.round(3)}: a corner of {corner:.1f} deg")
print("   A Bezier curve arrives at P3 along P2 -> P3 and leaves P0 along P0 -> P1. With the peak control")
print("   points at (0, 0), P2 = P3 for curve 1 and P1 = P0 for curve 2, so those tangents vanish and the")
print("   curves arrive from lift + Lift CP and leave towards land + Land CP instead: two directions that")
print("   need not agree, hence a corner. Equal and opposite peak offsets (the defaults: -0.12 L and")
print("   +0.12 L horizontally) make the tangents line up and the top smooth.")
print("   (Drawing: walkfit.plotting.ankle_path_figure(cubic_bezier(polys[0], u),")
print("    cubic_bezier(polys[1], u), polys).)")

print("5. Longest reachable step length (5 cm grid) per forward angle")
lengths = np.round(np.arange(0.05, 1.75, 0.05), 2)
for angle in (10.0, 20.0, 30.0):
    batch = np.tile(with_value(v, "forward_angle", angle), (len(lengths), 1))
    batch[:, 0] = lengths
    _, bad = generate_positions(batch, pf, skeleton)          # every frame of the cycle
    ok = lengths[~bad]
    longest = ok.max() if ok.size else float("nan")
    print(f"   forward angle {angle:4.1f} deg: longest reachable S = {longest:.2f} m")

print("6. The swing, by hand: the right ankle in phase 3 of the left step")
cycle = generate_cycle(attrs, pf, skeleton)
curve1 = walk_model.swing_control_points(attrs, limbs, attrs.step_length,
                                         walk_model.lift_off(attrs, limbs).ankle)[0]
from_model, by_hand = [], []
n1, n2, n3 = pf
for frame in range(n1 + n2, n1 + n2 + n3):
    phase = walk_model.frame_phase(frame, pf)
    recorded = cycle.positions[frame, j["r_ankle"], [2, 1]]
    from_model.append(np.subtract(walk_model.swing_ankle(3, phase.time, attrs, limbs), recorded))
    point = cubic_bezier(curve1, walk_model.ease(phase.time, attrs.ease_exponent))
    by_hand.append(point - recorded)
print(f"   {n3} frames; largest difference from cycle.positions: swing_ankle "
      f"{np.abs(from_model).max():.1e} m, cubic_bezier by hand {np.abs(by_hand).max():.1e} m")
print("   swing_ankle takes the lift point from lift_off (the rear foot rolled about its toe at K3),")
print("   builds the two curves with swing_control_points (bezier.ankle_path_control_points, the peak")
print("   above the stance ankle, the landing S ahead of it), eases the phase's time with ease and")
print("   evaluates curve 1 (phase 3) or curve 2 (phase 1) there with bezier.cubic_bezier.")
