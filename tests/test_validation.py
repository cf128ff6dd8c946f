"""The error contract: a wrong type is a TypeError, a wrong value a ValueError, both WalkfitErrors."""
import numbers

import numpy as np
import pytest

from walkfit._validation import (
    as_rng,
    check_array,
    check_bool,
    check_callable,
    check_instance,
    check_integer,
    check_option,
    check_positive,
    check_scalar,
    interval_text,
)
from walkfit.errors import GaitDetectionError, InputError, InputTypeError, MocapFormatError, WalkfitError


def test_input_errors_are_both_walkfit_errors_and_the_standard_types():
    assert issubclass(InputError, WalkfitError) and issubclass(InputError, ValueError)
    assert issubclass(InputTypeError, WalkfitError) and issubclass(InputTypeError, TypeError)
    assert issubclass(MocapFormatError, InputError)
    assert issubclass(GaitDetectionError, InputError)


@pytest.mark.parametrize("value", ["1", None, [1.0], True, np.bool_(False), 1 + 2j])
def test_a_non_number_is_a_type_error_naming_the_parameter(value):
    with pytest.raises(InputTypeError, match=r"^t0 must be a real number, got "):
        check_scalar(value, "t0")


@pytest.mark.parametrize("value", [1.5, np.float64(2.0), "2"])
def test_a_non_integer_is_a_type_error_for_an_integer_parameter(value):
    with pytest.raises(InputTypeError, match="runs must be an integer"):
        check_integer(value, "runs", min_val=1)


@pytest.mark.parametrize("value, boundaries, ok", [
    (0.0, "both", True), (0.0, "right", False), (1.0, "both", True), (1.0, "left", False),
    (0.5, "neither", True), (-1e-12, "both", False), (1 + 1e-12, "both", False)])
def test_boundaries_are_included_only_where_asked(value, boundaries, ok):
    if ok:
        assert check_scalar(value, "p", min_val=0, max_val=1, include_boundaries=boundaries) == value
    else:
        with pytest.raises(InputError, match=r"^p = .* is outside"):
            check_scalar(value, "p", min_val=0, max_val=1, include_boundaries=boundaries)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -np.inf])
def test_non_finite_numbers_are_value_errors(value):
    with pytest.raises(InputError, match="is not finite"):
        check_scalar(value, "c")


def test_the_message_gives_the_interval_and_unit():
    with pytest.raises(InputError) as err:
        check_scalar(95.0, "forward_angle", min_val=0, max_val=90, unit="deg")
    assert str(err.value) == "forward_angle = 95.0 is outside [0, 90] deg"
    assert interval_text(1, None) == "[1, inf)"


def test_returned_values_are_python_numbers():
    assert type(check_scalar(np.float32(2.5), "x")) is float
    assert type(check_integer(np.int16(3), "n")) is int
    assert check_positive(np.int64(4), "c") == 4.0 and isinstance(
        check_scalar(3, "x", numbers.Integral), int)


def test_bool_option_callable_and_instance_checks():
    assert check_bool(np.False_, "flag") is False
    with pytest.raises(InputTypeError):
        check_bool("yes", "flag")
    assert check_option("power", "schedule", ["cos", "power"]) == "power"
    with pytest.raises(InputError, match="schedule = 'tan' is not one of"):
        check_option("tan", "schedule", ["cos", "power"])
    with pytest.raises(InputError):
        check_option(["cos"], "schedule", ["cos"])    # unhashable: not an option
    assert check_callable(len, "callback") is len
    with pytest.raises(InputTypeError, match="callback must be callable or None"):
        check_callable(1, "callback", allow_none=True)
    with pytest.raises(InputTypeError, match="skeleton must be a Skeleton"):
        check_instance(3, "skeleton", dict, "a Skeleton")


def test_arrays_are_checked_for_shape_and_finiteness():
    x = check_array([[1, 2, 3]], "x", shape=("B", 3))
    assert x.dtype == float and x.shape == (1, 3)
    with pytest.raises(InputError, match=r"x must have shape \(B, 14\), got \(1, 3\)"):
        check_array([[1, 2, 3]], "x", shape=("B", 14))
    with pytest.raises(InputError, match=r"holds inf at index \(0, 1\)"):
        check_array([[1.0, np.inf]], "x", shape=(None, 2))
    with pytest.raises(InputTypeError, match="x must be an array of numbers"):
        check_array(["a", "b"], "x")
    assert np.isnan(check_array([np.nan], "x", finite=False)[0])


def test_seeds_become_generators_in_one_place_and_reruns_repeat():
    assert as_rng(5).random() == as_rng(5).random()
    rng = np.random.default_rng(1)
    assert as_rng(rng) is rng
    with pytest.raises(InputTypeError):
        as_rng(1.5)
    with pytest.raises(InputError):
        as_rng(-3)
