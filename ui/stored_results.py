"""The Experiments page's stored results: the last measured Table 2, T0 x C grid, comparison and race.

Each is a folder under ``data/`` written by the command that regenerates it (``walkfit table2
--out data/table2``, ``walkfit t0c --out data/t0c``, ``walkfit compare --out data/compare``,
``walkfit race --out data/race``), with a JSON record of the command, the commit and the date.
Each loader reads the module's folder constant when called (None), so a test can point it
elsewhere. The loaders are cached per folder and its files' modification times and sizes
(:func:`ui.loaders.file_stamp`; the race's also by the best-known values' file), so a regenerated
folder or an edited file is read again; a missing or damaged file raises
:class:`walkfit.errors.WalkfitError` naming it, which :func:`show` turns into a message on the
page while the rest of the page goes on.
"""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import streamlit as st

from ui.loaders import file_stamp
from walkfit.errors import WalkfitError
from walkfit.experiments import (
    RaceResult,
    Table2Result,
    anytime_curves,
    best_known_values,
    method_sittings,
    read_comparison,
    read_t0c_grid,
    stored_best_known,
    time_curves,
)

#: The repository's data folder.
DATA = Path(__file__).resolve().parents[1] / "data"
TABLE2, T0C, COMPARISON, RACE = (DATA / name for name in ("table2", "t0c", "compare", "race"))
BEST_KNOWN = DATA / "best_known.json"


def _stamp(folder: str) -> tuple:
    """The folder's files with their modification times and sizes (the loaders' cache key)."""
    path = Path(folder)
    return file_stamp(path.iterdir()) if path.is_dir() else ()


@st.cache_data(max_entries=4, show_spinner=False)
def _table2(folder: str, stamp: tuple) -> Table2Result:
    del stamp  # cache key only
    return Table2Result.read(folder)


@st.cache_data(max_entries=4, show_spinner=False)
def _t0c(folder: str, stamp: tuple):
    del stamp
    return read_t0c_grid(folder)


@st.cache_data(max_entries=4, show_spinner=False)
def _comparison(folder: str, stamp: tuple):
    del stamp
    return read_comparison(folder)


@st.cache_data(max_entries=4, show_spinner=False)
def _race(folder: str, stamp: tuple, best_known: str, best_known_stamp: tuple):
    del stamp, best_known_stamp
    result = RaceResult.read(folder)
    best = best_known_values(result, stored_best_known(best_known))
    return anytime_curves(result, best), time_curves(result, best), result.settings


def table2(folder=None) -> Table2Result:
    """The stored Table 2 (:meth:`walkfit.experiments.Table2Result.read`)."""
    folder = TABLE2 if folder is None else folder
    return _table2(str(folder), _stamp(folder))


def t0c_grid(folder=None):
    """The stored T0 x C grid and its record (:func:`walkfit.experiments.read_t0c_grid`)."""
    folder = T0C if folder is None else folder
    return _t0c(str(folder), _stamp(folder))


def comparison(folder=None):
    """The stored comparison: table, runs, record (:func:`walkfit.experiments.read_comparison`)."""
    folder = COMPARISON if folder is None else folder
    return _comparison(str(folder), _stamp(folder))


def race_curves(folder=None, best_known=None):
    """The stored race's curves against evaluations and wall time, and its settings."""
    folder = RACE if folder is None else folder
    best_known = BEST_KNOWN if best_known is None else best_known
    return _race(str(folder), _stamp(folder), str(best_known), file_stamp([best_known]))


def measured(record: dict, lead: str = "Measured by") -> str:
    """'Measured by `command` at commit abc123, date.' for a stored result's record."""
    return f"{lead} {_sitting_text(record)}."


def race_measured(settings: dict, lead: str = "Stored:") -> str:
    """:func:`measured` for a race: each sitting (:func:`walkfit.experiments.method_sittings`)
    named once, with the methods measured in it when there is more than one."""
    methods_of = {}
    for method, sitting in method_sittings(settings).items():
        methods_of.setdefault(_sitting_text(sitting), []).append(method)
    if len(methods_of) == 1:
        return f"{lead} {next(iter(methods_of))}."
    return f"{lead} " + "; ".join(f"{text} ({', '.join(methods)})"
                                  for text, methods in methods_of.items()) + "."


def _sitting_text(record: dict) -> str:
    commit = str(record.get("git_commit") or "unknown")
    return (f"`{record.get('command', 'unknown command')}` at commit `{commit[:12]}`"
            f"{' (with uncommitted changes)' if commit.endswith('+uncommitted') else ''}, "
            f"{record.get('date', 'date unknown')}")


#: Plain-word headers of the experiments' tables (code names, on the left, stay in the CSV files).
HEADERS = {
    "local_search": "local search", "iters_mean": "iterations to converge", "iters_std": "iterations sd",
    "value_mean": "converged value", "value_std": "value sd", "unconverged": "not converged",
    "best_mean": "best value", "nfev_mean": "evaluations", "converged_window_inside": "window inside",
    "fun_mean": "mean f", "fun_std": "f sd", "fun_median": "median f", "fun_best": "best f",
    "nfev_max": "most evaluations", "wall_mean": "seconds", "wall": "seconds",
    "reached": "seeds reaching it", "runs": "runs",
}
#: What a table shows where a target was not reached (an infinite median).
NOT_REACHED = "not reached"


def plain_table(table: pd.DataFrame, digits: int = 4) -> pd.DataFrame:
    """``table`` as the page shows it: plain-word headers (:data:`HEADERS`, else the code name's
    underscores as spaces) and floats to ``digits`` significant digits; an infinite value
    (a target not reached) reads :data:`NOT_REACHED`.

    Examples
    --------
    >>> plain_table(pd.DataFrame({"fun_best": [0.4452917], "evaluations": [float("inf")]}))
       best f  evaluations
    0  0.4453  not reached
    """
    out = table.copy()
    for column in out.columns:
        if pd.api.types.is_float_dtype(out[column]):
            values = out[column]
            rounded = values.map(lambda v: v if not math.isfinite(v) or v == 0
                                 else round(v, digits - 1 - math.floor(math.log10(abs(v)))))
            if values.map(math.isinf).any():
                rounded = rounded.map(lambda v: NOT_REACHED if math.isinf(v) else f"{v:g}")
            out[column] = rounded
    return out.rename(columns=lambda name: HEADERS.get(name, str(name).replace("_", " ")))


def show(what: str, loader, *args):
    """``loader(*args)``, or None after a warning naming ``what`` and the problem."""
    try:
        return loader(*args)
    except (WalkfitError, OSError) as err:
        st.warning(f"The stored {what} cannot be shown: {err}. The Run button below still "
                   "computes it on the current reference walk.")
        return None
