"""The colours of walkfit's figures, in one place.

The procedural walk is red and the motion-capture walk blue in every figure of the app and the
notebooks, as in the paper's Fig. 12 (red: procedural animation, blue: motion capture).

Examples
--------
>>> lighter(PROCEDURAL_COLOUR, 0.5)
'rgb(234,147,148)'
"""
from __future__ import annotations

import re

from walkfit._validation import check_scalar

#: The procedural walk (the paper's red skeleton).
PROCEDURAL_COLOUR = "#d62728"
#: The motion-capture walk (the paper's blue skeleton).
MOCAP_COLOUR = "#1f77b4"
#: Further motions in one figure, after red and blue.
MOTION_COLOURS = (PROCEDURAL_COLOUR, MOCAP_COLOUR, "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
#: Lines of several schedules, optimisers or clips in one chart.
SERIES_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")
#: The ground of 3-D scenes and its grid lines.
GROUND_COLOUR = "#f3f3f1"
GRID_COLOUR = "#c8c8c8"
#: The measures drawn on the Walk attributes page's side views.
MEASURE_COLOURS = {"step length": "#000000", "forward angle": "#2ca02c", "arm swing": "#ff7f0e",
                   "backward angle": "#9467bd"}
#: The second swing curve (peak -> land), beside the first in the procedural red.
SECOND_CURVE_COLOUR = "#9467bd"
#: A walk shown for comparison only (e.g. the default attributes).
MUTED_COLOUR = "#aaaaaa"

_HEX = re.compile(r"#([0-9a-fA-F]{6})")


def lighter(colour: str, amount: float) -> str:
    """`colour` mixed with white: ``amount`` 0 keeps it, 1 gives white.

    Trails and footprints are lighter versions of their walker's colour, so a walker's own pixels
    stay the only ones of its exact colour (the browser test measures the walkers by colour).

    Parameters
    ----------
    colour : str
        ``'#rrggbb'``.
    amount : float
        In [0, 1].

    Returns
    -------
    str
        ``'rgb(r,g,b)'``.
    """
    match = _HEX.fullmatch(str(colour))
    if match is None:
        raise ValueError(f"colour={colour!r}: expected '#rrggbb'")
    amount = check_scalar(amount, "amount", min_val=0.0, max_val=1.0)
    rgb = [int(match.group(1)[i:i + 2], 16) for i in (0, 2, 4)]
    mixed = [round(c + (255 - c) * amount) for c in rgb]
    return f"rgb({mixed[0]},{mixed[1]},{mixed[2]})"
