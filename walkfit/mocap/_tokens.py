"""Reading numbers out of mocap text files, with errors that name the file and line."""
from __future__ import annotations

import math

from walkfit._validation import check_positive
from walkfit.errors import InputError, MocapFormatError


def finite_number(token, where, line, what) -> float:
    """``float(token)``, or a :class:`MocapFormatError` naming ``where``, ``line`` and ``what``.

    Examples
    --------
    >>> finite_number("1.5", "a.bvh", 3, "OFFSET value")
    1.5
    >>> finite_number("nan", "a.bvh", 3, "OFFSET value")
    Traceback (most recent call last):
    ...
    walkfit.errors.MocapFormatError: a.bvh, line 3: OFFSET value 'nan' is not finite
    """
    try:
        value = float(token)
    except ValueError:
        raise MocapFormatError(where, line, f"{what} {token!r} is not a number") from None
    if not math.isfinite(value):
        raise MocapFormatError(where, line, f"{what} {token!r} is not finite")
    return value


def is_count(token: str) -> bool:
    """Whether a token is a whole number written with the digits 0-9 (what ``int`` reads).

    ``str.isdigit`` alone also accepts digits such as ``'²'``, which ``int`` refuses.

    Examples
    --------
    >>> is_count("120"), is_count("²"), is_count("-1"), is_count("")
    (True, False, False, False)
    """
    return token.isascii() and token.isdigit()


def scale_option(scale) -> float | None:
    """A reader's ``scale`` argument: None for ``'auto'``, else metres per file unit (a finite
    number > 0).

    Examples
    --------
    >>> scale_option("auto") is None, scale_option(0.01)
    (True, 0.01)
    >>> scale_option("cm")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: scale must be a positive number or 'auto', got 'cm'
    """
    if isinstance(scale, str):
        if scale == "auto":
            return None
        raise InputError(f"scale must be a positive number or 'auto', got {scale!r}")
    return check_positive(scale, "scale")
