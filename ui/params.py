"""Settings kept in the page's link, so a teacher can share a link that reproduces a page.

Every setting of a page is a widget bound to a query parameter (Streamlit's
``bind="query-params"``): the widget's key is the parameter's name, a value that equals the
default is left out of the link, and an invalid value in a link is ignored. The helpers here keep
the keys and the seed control the same on every page.
"""
from __future__ import annotations

import streamlit as st

from ui.reference import QUERY_KEY
from walkfit.fitting import DEFAULT_NEIGHBOUR, NEIGHBOURS, all_attribute_scale
from walkfit.walk import ATTRIBUTES, VECTOR_NAMES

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
    "**one-attribute**: always the first kind."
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
        One of :data:`walkfit.fitting.NEIGHBOURS` (default ``'mixed'``).
    """
    return st.selectbox(label, NEIGHBOURS, index=NEIGHBOURS.index(DEFAULT_NEIGHBOUR), key=key,
                        help=NEIGHBOUR_HELP, **BOUND)


def share_caption() -> None:
    """Tell the reader that the page's link reproduces it."""
    st.caption(":material/link: The settings of this page are in its link: copy the address bar "
               "to share exactly this view.")


#: Slider step of an attribute component, by unit.
ATTRIBUTE_STEP = {"m": 0.01, "deg": 1.0, "": 0.05}
_UNIT = {comp: attr.unit for attr in ATTRIBUTES for comp in attr.components}


def attribute_slider(name: str, lower, upper, default, label: str | None = None,
                     help: str | None = None) -> float:
    """A slider of one attribute-vector component, kept in the link under the component's name.

    Every page that shows a walk names its controls after :data:`walkfit.walk.VECTOR_NAMES`,
    so one link (:func:`walk_query`) opens the same walk on any of them.

    Parameters
    ----------
    name : str
        A name of ``VECTOR_NAMES`` (widget key and query parameter).
    lower, upper : array_like, shape (14,)
        The ranges of every component (``walkfit.walk.bounds``).
    default : array_like, shape (14,)
        The default walk's vector.
    label : str, optional
        Default: the name with spaces.
    help : str, optional
        The tooltip of the slider.

    Returns
    -------
    float
    """
    i = VECTOR_NAMES.index(name)
    return st.slider(name.replace("_", " ") if label is None else label, min_value=float(lower[i]),
                     max_value=float(upper[i]), value=float(default[i]), step=ATTRIBUTE_STEP[_UNIT[name]],
                     key=name, help=help, **BOUND)


def walk_query(vector, choice: str | None) -> dict[str, str]:
    """The link parameters that open the walk of `vector` (against the reference `choice`).

    Parameters
    ----------
    vector : array_like, shape (14,)
    choice : str or None
        The reference walk's choice string (:func:`ui.reference.current_choice`); None for an
        upload, which a link cannot carry.

    Returns
    -------
    dict of str to str
        One entry per component (its shortest exact decimal form) and ``ref`` (the walk).
    """
    query = {name: repr(float(v)) for name, v in zip(VECTOR_NAMES, vector)}
    if choice is not None:
        query[QUERY_KEY] = choice
    return query
