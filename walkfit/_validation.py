"""Checks of user-given parameters: one helper per kind, one message style, one error contract.

In the spirit of ``sklearn.utils.check_scalar``: each check names the parameter, what was
expected and what was given, raises :class:`~walkfit.errors.InputTypeError` (a ``TypeError``) for
a wrong type and :class:`~walkfit.errors.InputError` (a ``ValueError``) for a wrong value, and
returns the value in the form the caller uses (a Python ``float`` or ``int``, a float array).
Booleans are not numbers here (``True`` is not accepted as ``1``); numpy scalars are.

Examples
--------
>>> check_scalar(400, "t0", min_val=0, include_boundaries="neither")
400.0
>>> check_scalar(0.0, "t0", min_val=0, include_boundaries="neither")
Traceback (most recent call last):
...
walkfit.errors.InputError: t0 = 0.0 is outside (0, inf)
>>> check_integer(2.5, "iterations", min_val=1)
Traceback (most recent call last):
...
walkfit.errors.InputTypeError: iterations must be an integer, got float 2.5
"""
from __future__ import annotations

import dataclasses
import numbers
from pathlib import Path

import numpy as np

from walkfit.errors import InputError, InputTypeError

_BOUNDARIES = ("both", "left", "right", "neither")


def interval_text(min_val=None, max_val=None, include_boundaries: str = "both") -> str:
    """An interval as text, e.g. ``'[1, inf)'`` or ``'(0, 90]'``.

    Examples
    --------
    >>> interval_text(0, 90), interval_text(0, None, "neither"), interval_text(None, 1, "left")
    ('[0, 90]', '(0, inf)', '(-inf, 1)')
    """
    left = "[" if include_boundaries in ("both", "left") and min_val is not None else "("
    right = "]" if include_boundaries in ("both", "right") and max_val is not None else ")"
    low = "-inf" if min_val is None else f"{min_val:g}"
    high = "inf" if max_val is None else f"{max_val:g}"
    return f"{left}{low}, {high}{right}"


def _type_name(value) -> str:
    return type(value).__name__


def check_scalar(x, name: str, target_type=numbers.Real, *, min_val=None, max_val=None,
                 include_boundaries: str = "both", finite: bool = True, unit: str = ""):
    """A number of the given type inside an interval.

    Parameters
    ----------
    x : object
        The value to check.
    name : str
        The parameter's name, for the message.
    target_type : type, default numbers.Real
        ``numbers.Real`` (returns a float) or ``numbers.Integral`` (returns an int).
    min_val, max_val : float, optional
        Bounds of the interval; None: unbounded on that side.
    include_boundaries : {'both', 'left', 'right', 'neither'}, default 'both'
        Which bounds belong to the interval.
    finite : bool, default True
        Reject NaN and infinities.
    unit : str, optional
        Unit shown after the interval in messages (``'m'``, ``'deg'``).

    Returns
    -------
    float or int

    Raises
    ------
    InputTypeError
        `x` is not a number of `target_type` (a bool never is).
    InputError
        `x` is not finite (with ``finite``) or outside the interval.

    Examples
    --------
    >>> check_scalar(3, "runs", numbers.Integral, min_val=1)
    3
    >>> check_scalar("3", "runs", numbers.Integral, min_val=1)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputTypeError: runs must be an integer, got str '3'
    >>> check_scalar(95.0, "forward_angle", min_val=0, max_val=90, unit="deg")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: forward_angle = 95.0 is outside [0, 90] deg
    """
    if include_boundaries not in _BOUNDARIES:
        raise InputError(f"include_boundaries must be one of {_BOUNDARIES}, got "
                         f"{include_boundaries!r}")
    integral = target_type is numbers.Integral or target_type is int
    wanted = "an integer" if integral else "a real number"
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Integral if integral
                                                          else numbers.Real):
        raise InputTypeError(f"{name} must be {wanted}, got {_type_name(x)} {x!r}")
    value = int(x) if integral else float(x)
    if finite and not integral and not np.isfinite(value):
        raise InputError(f"{name} = {value!r} is not finite; expected a number in "
                         f"{interval_text(min_val, max_val, include_boundaries)}"
                         + (f" {unit}" if unit else ""))
    low_ok = (min_val is None or value > min_val
              or (value == min_val and include_boundaries in ("both", "left")))
    high_ok = (max_val is None or value < max_val
               or (value == max_val and include_boundaries in ("both", "right")))
    if not (low_ok and high_ok):
        raise InputError(f"{name} = {value!r} is outside "
                         f"{interval_text(min_val, max_val, include_boundaries)}"
                         + (f" {unit}" if unit else ""))
    return value


def check_integer(x, name: str, *, min_val=None, max_val=None) -> int:
    """An integer in ``[min_val, max_val]``: :func:`check_scalar` with ``numbers.Integral``.

    Examples
    --------
    >>> check_integer(np.int64(5), "seeds", min_val=1)
    5
    >>> check_integer(0, "seeds", min_val=1)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: seeds = 0 is outside [1, inf)
    """
    return check_scalar(x, name, numbers.Integral, min_val=min_val, max_val=max_val)


def check_positive(x, name: str, unit: str = "") -> float:
    """A finite real number > 0.

    Examples
    --------
    >>> check_positive(2000, "c")
    2000.0
    """
    return check_scalar(x, name, min_val=0, include_boundaries="neither", unit=unit)


def check_bool(x, name: str) -> bool:
    """``True`` or ``False`` (numpy's bool too); anything else is an :class:`InputTypeError`.

    Examples
    --------
    >>> check_bool(np.True_, "local_search")
    True
    >>> check_bool(1, "local_search")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputTypeError: local_search must be True or False, got int 1
    """
    if not isinstance(x, (bool, np.bool_)):
        raise InputTypeError(f"{name} must be True or False, got {_type_name(x)} {x!r}")
    return bool(x)


def check_option(x, name: str, options):
    """One of a fixed set of values (names of schedules, neighbours, methods, ...).

    Examples
    --------
    >>> check_option("cos", "schedule", ("linear", "cos"))
    'cos'
    >>> check_option("exp", "schedule", ("linear", "cos"))
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: schedule = 'exp' is not one of ('linear', 'cos')
    """
    options = tuple(options)
    try:
        known = x in options
    except TypeError:      # an unhashable or incomparable value
        known = False
    if not known:
        raise InputError(f"{name} = {x!r} is not one of {options}")
    return x


def check_callable(x, name: str, *, allow_none: bool = False):
    """A callable (or None when ``allow_none``).

    Examples
    --------
    >>> check_callable(None, "callback", allow_none=True) is None
    True
    >>> check_callable(3, "callback")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputTypeError: callback must be callable, got int 3
    """
    if x is None and allow_none:
        return None
    if not callable(x):
        raise InputTypeError(f"{name} must be callable{' or None' if allow_none else ''}, "
                             f"got {_type_name(x)} {x!r}")
    return x


def check_instance(x, name: str, cls, what: str | None = None):
    """An instance of `cls` (a type or a tuple of types); `what` describes it in the message.

    Examples
    --------
    >>> check_instance("a", "name", str)
    'a'
    >>> check_instance(1, "reference", str, "a ReferenceWalk")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputTypeError: reference must be a ReferenceWalk, got int 1
    """
    if not isinstance(x, cls):
        if what is None:
            names = cls if isinstance(cls, tuple) else (cls,)
            what = " or ".join(f"a {c.__name__}" for c in names)
        raise InputTypeError(f"{name} must be {what}, got {_type_name(x)} {x!r}"[:300])
    return x


def with_options(settings, settings_class, options: dict, name: str = "settings", default=None):
    """A settings dataclass ``settings`` with ``options`` replaced; None: ``default`` (a
    function's own defaults), or else ``settings_class()``.

    The keyword options a public function takes besides its ``settings`` (``anneal(..., t0=1.0)``)
    are fields of its settings dataclass; ``dataclasses.replace`` builds (and so validates) the
    new object once. An option that is no field is an :class:`InputTypeError` naming it and
    listing the valid ones.

    Examples
    --------
    >>> @dataclasses.dataclass(frozen=True)
    ... class Demo:
    ...     runs: int = 1
    >>> with_options(None, Demo, {"runs": 3})
    Demo(runs=3)
    >>> with_options(Demo(), Demo, {"rnus": 3})
    Traceback (most recent call last):
    ...
    walkfit.errors.InputTypeError: unknown option 'rnus'; the options (fields of Demo) are: runs
    """
    if settings is None:
        settings = settings_class() if default is None else default
    else:
        check_instance(settings, name, settings_class)
    fields = [f.name for f in dataclasses.fields(settings_class) if f.init]
    unknown = [key for key in options if key not in fields]
    if unknown:
        raise InputTypeError(
            f"unknown option{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}; "
            f"the options (fields of {settings_class.__name__}) are: {', '.join(fields)}")
    return dataclasses.replace(settings, **options) if options else settings


def set_fields(instance, **values) -> None:
    """Store validated ``values`` on a frozen dataclass ``instance`` (from its ``__post_init__``)."""
    for key, value in values.items():
        object.__setattr__(instance, key, value)


def _shape_text(shape) -> str:
    parts = ["?" if s is None else str(s) for s in shape]
    return "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"


def check_array(x, name: str, *, shape=None, finite: bool = True, dtype=float) -> np.ndarray:
    """An array of numbers with a given shape, as a fresh array of `dtype`.

    Parameters
    ----------
    x : array_like
    name : str
    shape : tuple, optional
        Expected shape; an entry may be an int (that length), a str (any length, named in the
        message, e.g. ``'B'``) or None (any length).
    finite : bool, default True
        Reject NaN and infinities (the message gives the first index that holds one).
    dtype : numpy dtype, default float

    Returns
    -------
    ndarray

    Raises
    ------
    InputTypeError
        `x` does not convert to an array of numbers.
    InputError
        Wrong shape, or not finite.

    Examples
    --------
    >>> check_array([[1, 2]], "x", shape=("B", 2)).shape
    (1, 2)
    >>> check_array([1.0, float("nan")], "x0", shape=(2,))
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: x0 holds nan at index 1; every entry must be finite
    >>> check_array([1.0, 2.0, 3.0], "x0", shape=(14,))
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: x0 must have shape (14,), got (3,)
    """
    try:
        arr = np.array(x, dtype=dtype)
    except (TypeError, ValueError):
        raise InputTypeError(f"{name} must be an array of numbers, got {_type_name(x)}") from None
    if shape is not None:
        ok = arr.ndim == len(shape) and all(
            not isinstance(s, (int, np.integer)) or n == s for n, s in zip(arr.shape, shape))
        if not ok:
            raise InputError(f"{name} must have shape {_shape_text(shape)}, got {arr.shape}")
    if finite and arr.dtype.kind in "fc" and not np.all(np.isfinite(arr)):
        index = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        where = index[0] if len(index) == 1 else index
        raise InputError(f"{name} holds {arr[index].item()!r} at index {where}; every entry must be "
                         "finite")
    return arr


def as_rng(seed, name: str = "seed") -> np.random.Generator:
    """The one place a seed becomes a generator: ``numpy.random.default_rng(seed)``.

    Parameters
    ----------
    seed : None, int, sequence of int, SeedSequence or Generator
        Anything ``numpy.random.default_rng`` accepts (a Generator is passed through).

    Examples
    --------
    >>> float(as_rng(0).random()) == float(np.random.default_rng(0).random())
    True
    >>> as_rng(-1)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: seed = -1 is not a valid seed (None, an integer >= 0, a SeedSequence
    or a Generator)
    """
    if isinstance(seed, (bool, np.bool_, float)):
        raise InputTypeError(f"{name} must be None, an integer >= 0, a SeedSequence or a "
                             f"Generator, got {_type_name(seed)} {seed!r}")
    try:
        return np.random.default_rng(seed)
    except TypeError:
        raise InputTypeError(f"{name} must be None, an integer >= 0, a SeedSequence or a "
                             f"Generator, got {_type_name(seed)} {seed!r}") from None
    except ValueError:
        raise InputError(f"{name} = {seed!r} is not a valid seed (None, an integer >= 0, a "
                         "SeedSequence or a Generator)") from None


def display_name(path) -> str:
    """The short name of a file for messages (``Path(path).name``), or the string itself."""
    try:
        return Path(path).name
    except TypeError:
        return str(path)
