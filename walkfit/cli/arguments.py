"""Argument types shared by the subcommands: numbers checked against a range."""
from __future__ import annotations

import argparse


def number(kind=float, *, above=None, at_least=None, below=None, keywords=()):
    """An argparse ``type``: the text as ``kind`` inside the range, or one of ``keywords`` as is.

    Parameters
    ----------
    kind : type, default float
        ``int`` or ``float``.
    above, at_least, below : number, optional
        Open lower bound, closed lower bound, open upper bound.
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
    """
    noun = "an integer" if kind is int else "a number"
    if above is not None and below is not None:
        wanted = f"{noun} in ({above}, {below})"
    else:
        wanted = " ".join(p for p in (
            noun,
            f"> {above}" if above is not None else "",
            f">= {at_least}" if at_least is not None else "",
            f"< {below}" if below is not None else "") if p)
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
                and (below is None or value < below)):
            raise argparse.ArgumentTypeError(f"expected {wanted}, got {text!r}")
        return value
    return parse
