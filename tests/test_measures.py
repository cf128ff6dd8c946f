"""The attributes measured back on a walk's skeleton equal the attributes that made it."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.walk import (
    LimbLengths,
    PhaseFrames,
    bounds,
    default_attributes,
    default_skeleton,
    generate_cycle,
    limb_lengths,
    loa1_skeleton,
)
from walkfit.walk._measures import measure_key_frames, sagittal_angle

VECTOR_INDEX = {"step_length": 0, "arm_angle": 2, "forward_angle": 3, "backward_angle": 4}


def walks():
    """(vector, cycle) for reachable walks on two skeletons: the default and random ones in the box."""
    limbs = LimbLengths.default()
    other = loa1_skeleton(type(limbs)(**{**limbs.__dict__, "thigh": limbs.thigh * 0.9,
                                         "upper_arm": limbs.upper_arm * 1.1}))
    rng = np.random.default_rng(1)
    for skeleton in (default_skeleton(), other):
        lower, upper = bounds(limb_lengths(skeleton).leg_length)
        base = default_attributes(skeleton).to_vector()
        found = 0
        while found < 4:
            step = rng.normal(0, 0.08, 14) * (upper - lower)
            v = base if found == 0 else np.clip(base + step, lower, upper)
            cycle = generate_cycle(v, PhaseFrames(20 + found, 12, 25), skeleton)
            if not cycle.any_unreachable:
                found += 1
                yield v, cycle


def test_measures_of_a_generated_walk_are_its_attributes():
    count = 0
    for v, cycle in walks():
        m = measure_key_frames(cycle.positions, cycle.key_frames)
        assert m.step_length == pytest.approx(v[VECTOR_INDEX["step_length"]], abs=1e-9)
        assert m.forward_angle == pytest.approx(v[VECTOR_INDEX["forward_angle"]], abs=1e-7)
        assert m.backward_angle == pytest.approx(v[VECTOR_INDEX["backward_angle"]], abs=1e-7)
        assert m.arm_swing == pytest.approx(v[VECTOR_INDEX["arm_angle"]], abs=1e-7)
        assert (m.k2, m.k3) == (cycle.key_frames["K2_left"], cycle.key_frames["K3_left"])
        count += 1
    assert count == 8


def test_sagittal_angle_from_the_vertical_and_between_rays():
    assert sagittal_angle((0, 1), (0.0, 0.0)) == pytest.approx(0.0)
    assert sagittal_angle((0, 1), (1, 1)) == pytest.approx(90.0)
    assert sagittal_angle((0, 0), (1, 0), (-1, 0)) == pytest.approx(180.0)
    with pytest.raises(ValueError, match="vertex"):
        sagittal_angle((0, 1), (0, 1))


def test_measures_need_the_key_frames():
    cycle = generate_cycle(default_attributes(), PhaseFrames(26, 13, 26))
    with pytest.raises(ValueError, match="K3_left"):
        measure_key_frames(cycle.positions, {"K2_left": 26})
    with pytest.raises(ValueError, match="K2_left"):
        measure_key_frames(cycle.positions, {"K2_left": 500, "K3_left": 39})
