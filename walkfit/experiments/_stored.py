"""Results stored in a folder: CSV tables beside a JSON record of how they were measured.

``walkfit table2 --out``, ``walkfit compare --out`` and ``walkfit t0c --out`` write their tables
with :func:`write_results` and the app's Experiments page reads them back with
:func:`read_results`. The record holds the settings, the git commit of the code that ran
(:func:`git_commit`), the command and the date. A missing or damaged file
raises :class:`walkfit.errors.InputError` naming the file, so a caller can say which one and go on.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.errors import InputError

__all__ = ["write_results", "read_results", "read_t0c_grid", "read_comparison", "json_ready",
           "T0C_COLUMNS", "COMPARISON_COLUMNS"]

#: Columns a stored T0 x C grid (``walkfit t0c --out``) must have.
T0C_COLUMNS = ("clip", "schedule", "t0", "c", "run", "start_value", "final_value")
#: Columns a stored optimiser comparison (``walkfit compare --out``) must have, per table.
COMPARISON_COLUMNS = {"table.csv": ("clip", "optimiser"), "runs.csv": ("clip", "optimiser", "fun")}



def git_commit() -> str | None:
    """The commit of the working tree walkfit runs from (None outside a git checkout)."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "."], cwd=here.parent,
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    commit = out.stdout.strip() or None
    return None if commit is None else commit + ("+uncommitted" if dirty else "")

def json_ready(value):
    """``value`` with tuples as lists and numpy scalars as Python numbers (for ``json.dumps``).

    Examples
    --------
    >>> json_ready({'a': (1, np.float64(2.5)), 3: [np.int64(4)]})
    {'a': [1, 2.5], '3': [4]}
    """
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def write_results(folder, tables: dict, record_name: str, record: dict) -> dict:
    """Write each ``tables[name]`` as ``folder/name`` (CSV) and ``record`` as ``folder/record_name``.

    The record gains ``git_commit`` (the code that ran). Returns ``name -> path`` for every file.
    """

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = {name: folder / name for name in (*tables, record_name)}
    for name, frame in tables.items():
        frame.to_csv(paths[name], index=False)
    record = {**json_ready(record), "git_commit": git_commit()}
    paths[record_name].write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    return paths


def _read_table(path: Path, columns) -> pd.DataFrame:
    try:
        frame = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a readable CSV table ({exc})") from exc
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise InputError(f"{path}: expected the columns {', '.join(columns)}; "
                         f"{', '.join(missing)} missing")
    return frame


def read_results(folder, tables: dict, record_name: str, command: str) -> tuple[dict, dict]:
    """Read what :func:`write_results` wrote: ``(name -> DataFrame, record)``.

    Parameters
    ----------
    folder : str or Path
    tables : dict
        ``name -> columns`` each CSV must have.
    record_name : str
        The JSON record's file name.
    command : str
        The command that writes the folder, for the message when files are missing.

    Raises
    ------
    walkfit.errors.InputError
        When a file is missing, is not CSV or JSON, or lacks a column; the message names it.
    """
    folder = Path(folder)
    missing = [name for name in (*tables, record_name) if not (folder / name).is_file()]
    if missing:
        raise InputError(f"{folder}: no stored results ({', '.join(missing)} missing); "
                         f"run '{command} --out {folder.name}' to write them")
    frames = {name: _read_table(folder / name, columns) for name, columns in tables.items()}
    try:
        record = json.loads((folder / record_name).read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{folder / record_name}: not valid JSON ({exc})") from exc
    if not isinstance(record, dict):
        raise InputError(f"{folder / record_name}: expected a JSON object, got {type(record).__name__}")
    return frames, record


def read_t0c_grid(folder) -> tuple[pd.DataFrame, dict]:
    """The grid ``walkfit t0c --out FOLDER`` stored (one row per run) and its record."""
    frames, record = read_results(folder, {"grid.csv": T0C_COLUMNS}, "t0c.json", "walkfit t0c")
    return frames["grid.csv"], record


def read_comparison(folder) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """The table and runs ``walkfit compare --out FOLDER`` stored, and its record."""
    frames, record = read_results(folder, COMPARISON_COLUMNS, "compare.json", "walkfit compare")
    return frames["table.csv"], frames["runs.csv"], record
