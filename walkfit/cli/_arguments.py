"""Argument types shared by the subcommands: numbers checked against a range."""
from __future__ import annotations

import argparse

from walkfit._validation import interval_text


def number(kind=float, *, above=None, at_least=None, below=None, at_most=None, keywords=()):
    """An argparse ``type``: the text as ``kind`` inside the range, or one of ``keywords`` as is.

    Parameters
    ----------
    kind : type, default float
        ``int`` or ``float``.
    above, at_least, below, at_most : number, optional
        Open lower bound, closed lower bound, open upper bound, closed upper bound.
    keywords : tuple of str
        Words accepted as they are (e.g. ``('auto',)``).

    Examples
    --------
    >>> number(int, at_least=1)("3")
    3
    >>> number(float, above=0, keywords=("auto",))("auto")
    'auto'
    >>> number(float, above=0, below=1)("1.5")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a number in (0, 1), got '1.5'
    >>> number(int, above=0, at_most=1000000)("100000000")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected an integer in (0, 1e+06], got '100000000'
    """
    noun = "an integer" if kind is int else "a number"
    low = above if above is not None else at_least
    high = below if below is not None else at_most
    if low is None and high is None:
        wanted = noun
    else:
        closed = {(True, True): "both", (True, False): "left", (False, True): "right",
                  (False, False): "neither"}[(at_least is not None, at_most is not None)]
        wanted = f"{noun} in {interval_text(low, high, closed)}"
    if keywords:
        wanted += " or " + " or ".join(repr(k) for k in keywords)

    def parse(text):
        if text in keywords:
            return text
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {wanted}, got {text!r}") from None
        if not ((above is None or value > above) and (at_least is None or value >= at_least)
                and (below is None or value < below) and (at_most is None or value <= at_most)):
            raise argparse.ArgumentTypeError(f"expected {wanted}, got {text!r}")
        return value
    return parse
