"""The 13 walk attributes, the 14-vector, ranges, neighbour steps and phase frames."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import WalkfitError
from walkfit.walk import (
    ATTRIBUTES,
    DEFAULT_PHASE_FRAMES,
    NEIGHBOUR_STEPS,
    VECTOR_NAMES,
    LimbLengths,
    PhaseFrames,
    WalkAttributes,
    bounds,
    default_attributes,
    default_skeleton,
    loa1_skeleton,
    validate_vector,
)

TABLE1_ORDER = ("step_length step_height arm_angle forward_angle backward_angle ease_exponent "
                "land_z land_y lift_z lift_y peak1_z peak1_y peak2_z peak2_y").split()


def test_vector_names_follow_table1():
    assert list(VECTOR_NAMES) == TABLE1_ORDER


def test_thirteen_attributes_cover_the_vector_once_in_order():
    assert len(ATTRIBUTES) == 13
    comps = [c for a in ATTRIBUTES for c in a.components]
    assert comps == list(VECTOR_NAMES)
    kinds = [a.kind for a in ATTRIBUTES]
    assert kinds.count("real") == 6 and kinds.count("point") == 4 and kinds.count("integer") == 3
    for a in ATTRIBUTES:
        assert a.label and a.description and a.range_text and a.neighbour_text
        assert len(a.components) == {"real": 1, "point": 2, "integer": 0}[a.kind]
    assert {a.name for a in ATTRIBUTES if a.kind == "integer"} == set(PhaseFrames._fields)


@pytest.mark.parametrize("L", [0.5, 0.86, 1.1])
def test_bounds_are_table1_in_terms_of_leg_length(L):
    lo, hi = bounds(L)
    expected_lo = [0, 0, 0, 0, 0, 1] + [-2 * L] * 8
    expected_hi = [2 * L, 2 * L, 180, 90, 90, 10] + [2 * L] * 8
    np.testing.assert_allclose(lo, expected_lo)
    np.testing.assert_allclose(hi, expected_hi)


@pytest.mark.parametrize("L, error", [(0.0, ValueError), (-1.0, ValueError), (np.nan, ValueError),
                                      ("0.9", TypeError), (None, TypeError)])
def test_bounds_reject_a_bad_leg_length(L, error):
    with pytest.raises(error, match="leg_length") as info:
        bounds(L)
    assert isinstance(info.value, WalkfitError)


def test_neighbour_steps_are_table1_and_read_only():
    expected = {"step_length": 0.05, "step_height": 0.05, "arm_angle": 3, "forward_angle": 3,
                "backward_angle": 3, "ease_exponent": 0.05}
    for i, name in enumerate(VECTOR_NAMES):
        assert NEIGHBOUR_STEPS[i] == pytest.approx(expected.get(name, 0.05)), name
    with pytest.raises(ValueError):
        NEIGHBOUR_STEPS[0] = 1.0


def test_vector_round_trip_and_names():
    rng = np.random.default_rng(5)
    lo, hi = bounds(0.9)
    for _ in range(10):
        v = rng.uniform(lo, hi)
        a = WalkAttributes.from_vector(v)
        np.testing.assert_array_equal(a.to_vector(), v)
        assert a.land_cp == (v[6], v[7]) and a.peak2_cp == (v[12], v[13])
        assert a.as_dict()["backward_angle"] == v[4]


@pytest.mark.parametrize("limbs", [LimbLengths.default(),
                                   LimbLengths(0.38, 0.36, 0.07, 0.12, 0.08, 0.06, 0.45, 0.11,
                                               0.11, 0.17, 0.06, 0.27, 0.23)])
def test_default_attributes_are_in_range_and_scale_with_the_leg(limbs):
    sk = loa1_skeleton(limbs)
    a = default_attributes(sk)
    a.validate(limbs.leg_length)
    assert a.step_length / limbs.leg_length == pytest.approx(
        default_attributes().step_length / LimbLengths.default().leg_length)
    assert 1.0 <= a.ease_exponent <= 10.0
    assert default_attributes(default_skeleton()) == default_attributes()


@pytest.mark.parametrize("index, value, error, pattern", [
    (0, np.nan, ValueError, r"step_length = nan is not finite; allowed range \[0, 2L\]"),
    (5, 0.5, ValueError, r"ease_exponent = 0.5 is outside its range \[1, 10\]"),
    (2, 181.0, ValueError, r"arm_angle = 181.0 is outside its range \[0, 180\] \(deg\)"),
    (9, -2.0, ValueError,
     r"lift_y = -2.0 is outside its range \[-2L, 2L\] = \[-1.72, 1.72\] for L = 0.86 m"),
    (1, np.inf, ValueError, r"step_height = inf is not finite"),
    (4, "x", TypeError, r"backward_angle must be a real number in \[0, 90\], got 'x'"),
    (3, True, TypeError, r"forward_angle must be a real number"),
])
def test_validate_vector_names_attribute_value_and_range(index, value, error, pattern):
    v = default_attributes().to_vector().astype(object)
    v[index] = value
    with pytest.raises(error, match=pattern) as info:
        validate_vector(v, 0.86)
    assert isinstance(info.value, WalkfitError)


def test_validate_vector_checks_the_shape_and_returns_a_copy():
    v = default_attributes().to_vector()
    with pytest.raises(ValueError, match=r"shape \(14,\)"):
        validate_vector(v[:13], 0.86)
    out = validate_vector(v, 0.86)
    out[0] = -5
    assert v[0] != -5
    # bounds are inclusive
    lo, hi = bounds(0.86)
    validate_vector(lo, 0.86)
    validate_vector(hi, 0.86)


def test_walk_attributes_reject_non_finite_or_mistyped_values():
    good = default_attributes()
    with pytest.raises(ValueError, match="step_height = nan"):
        WalkAttributes(good.step_length, float("nan"), *[getattr(good, n) for n in
                       ("arm_angle", "forward_angle", "backward_angle", "ease_exponent", "land_cp",
                        "lift_cp", "peak1_cp", "peak2_cp")])
    with pytest.raises(TypeError, match="lift_cp must be a \\(z, y\\) pair"):
        WalkAttributes(*good.to_vector()[:6], good.land_cp, 0.3, good.peak1_cp, good.peak2_cp)
    with pytest.raises(ValueError, match="lift_cp must be a \\(z, y\\) pair"):
        WalkAttributes(*good.to_vector()[:6], good.land_cp, (0.1, 0.2, 0.3), good.peak1_cp,
                       good.peak2_cp)
    with pytest.raises(TypeError, match="peak1_y"):
        WalkAttributes(*good.to_vector()[:6], good.land_cp, good.lift_cp, (0.1, "up"), good.peak2_cp)


def test_phase_frames():
    pf = PhaseFrames(np.int64(20), 10, 30)
    assert pf == (20, 10, 30) and type(pf.n1) is int
    assert pf.cycle_frames == 120 and pf.step_frames == 60
    assert pf.key_frames == {"K1_left": 0, "K2_left": 20, "K3_left": 30,
                             "K1_right": 60, "K2_right": 80, "K3_right": 90}
    assert hash(pf) == hash(PhaseFrames(20, 10, 30))
    assert DEFAULT_PHASE_FRAMES.cycle_frames == 2 * sum(DEFAULT_PHASE_FRAMES)
    assert PhaseFrames(20.0, 10, 30) == (20, 10, 30)
    for bad, error, pattern in [((1, 10, 30), ValueError, "n1 = 1"),
                                ((20, 10.5, 30), TypeError, "n2 must be an integer"),
                                ((20, 10, "3"), TypeError, "n3 must be an integer"),
                                ((20, True, 3), TypeError, "n2")]:
        with pytest.raises(error, match=pattern):
            PhaseFrames(*bad)
