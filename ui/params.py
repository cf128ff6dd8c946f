"""Settings kept in the page's link, so a teacher can share a link that reproduces a page.

Every setting of a page is a widget bound to a query parameter (Streamlit's
``bind="query-params"``): the widget's key is the parameter's name, a value that equals the
default is left out of the link, and an invalid value in a link is ignored. The helpers here keep
the keys and the seed control the same on every page.
"""
from __future__ import annotations

import streamlit as st

from walkfit.attributes import VECTOR_NAMES
from walkfit.fitting.neighbours import DEFAULT_NEIGHBOUR, NEIGHBOURS, all_attribute_scale

#: Pass as ``**BOUND`` together with ``key=...`` to a widget to keep it in the link.
BOUND = {"bind": "query-params"}

#: Largest seed the seed controls accept.
MAX_SEED = 2**31 - 1


def seed_input(key: str = "seed", label: str = "Seed", default: int = 0) -> int:
    """A seed control kept in the link (``?seed=...``): same seed, same run.

    Parameters
    ----------
    key : str
        Widget key and query-parameter name.
    label : str
        Label shown.
    default : int
        Value when the link has none, in ``[0, MAX_SEED]``.

    Returns
    -------
    int
    """
    if not 0 <= default <= MAX_SEED:
        raise ValueError(f"default must be in [0, {MAX_SEED}], got {default!r}")
    return int(st.number_input(label, min_value=0, max_value=MAX_SEED, value=default, step=1, key=key,
                               help="Randomness comes only from this seed: the same seed and settings "
                                    "give the same result.", **BOUND))


#: Largest all-attribute step of a ``'mixed'`` neighbour, as a share of the neighbour range.
ALL_ATTRIBUTE_SCALE = all_attribute_scale(len(VECTOR_NAMES))

#: What each simulated-annealing neighbour definition does, in plain words.
NEIGHBOUR_HELP = (
    "How simulated annealing picks a random neighbour of the current walk. "
    "**mixed** (the default): half the time one attribute, chosen at random, moves by a random "
    "step of at most its neighbour range; the other half every attribute moves a little at once "
    f"(each by at most {ALL_ATTRIBUTE_SCALE:.2f} of its range), so attributes that only help "
    "together can change together. "
    "**one-attribute**: always the first kind (walkfit's earlier definition)."
)


def neighbour_select(key: str = "neighbour", label: str = "Random neighbour") -> str:
    """A choice of SA's neighbour definition kept in the link (``?neighbour=one-attribute``).

    Parameters
    ----------
    key : str
        Widget key and query-parameter name.
    label : str
        Label shown.

    Returns
    -------
    str
        One of :data:`walkfit.fitting.neighbours.NEIGHBOURS` (default ``'mixed'``).
    """
    return st.selectbox(label, NEIGHBOURS, index=NEIGHBOURS.index(DEFAULT_NEIGHBOUR), key=key,
                        help=NEIGHBOUR_HELP, **BOUND)


def share_caption() -> None:
    """Tell the reader that the page's link reproduces it."""
    st.caption(":material/link: The settings of this page are in its link: copy the address bar "
               "to share exactly this view.")
