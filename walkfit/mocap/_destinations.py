"""Where results are written: a destination checked before the work, a file written atomically.

:func:`check_destination` is what a command calls before a long computation, so that a result
is never lost to a missing folder or a read-only disk found afterwards; :func:`write_atomic`
writes into a temporary file beside the destination and renames it over the destination, so a
failure leaves the old file (or none) and no temporary file behind. Both raise
:class:`~walkfit.errors.OutputError` naming the file and the reason.

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_atomic(folder / "walk.bvh", "HIERARCHY\\n").read_text()
'HIERARCHY\\n'
>>> sorted(p.name for p in folder.iterdir())
['walk.bvh']
>>> try:
...     check_destination(folder / "missing" / "walk.bvh", "--save-bvh")
... except OutputError as err:
...     print(str(err).replace(str(folder), "FOLDER"))
--save-bvh: cannot write FOLDER/missing/walk.bvh: the folder FOLDER/missing does not exist
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

from walkfit.errors import OutputError


def check_destination(path, what: str = "path") -> Path:
    """A path a file can be written to: not a folder, in an existing folder one may write to.

    Parameters
    ----------
    path : str or os.PathLike
    what : str
        The option or parameter that gave it, for the message (``'--save-bvh'``).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OutputError
        The path is a folder, its folder is missing or not a folder, or either is not writable.
    """
    path = Path(path)
    folder = path.parent

    def refuse(reason):
        raise OutputError(f"{what}: cannot write {path}: {reason}")

    if path.is_dir():
        refuse("it is a folder; give a file name")
    if not folder.exists():
        refuse(f"the folder {folder} does not exist")
    if not folder.is_dir():
        refuse(f"{folder} is not a folder")
    if path.exists() and not os.access(path, os.W_OK):
        refuse("the file is not writable")
    if not os.access(folder, os.W_OK | os.X_OK):
        refuse(f"the folder {folder} is not writable")
    return path


def write_atomic(path, text: str, what: str = "path", newline: str | None = None) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through a temporary file renamed over it.

    Parameters
    ----------
    path : str or os.PathLike
    text : str
    what : str
        The option or parameter that gave the path, for the message.
    newline : str or None
        As for :func:`open`: None writes each ``'\\n'`` as the system's line ending, ``''`` writes
        the text as it is.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    OutputError
        The destination cannot be written (:func:`check_destination`) or the write failed; no
        temporary file is left.
    """
    path = check_destination(path, what)
    try:
        handle = tempfile.NamedTemporaryFile("w", encoding="utf-8", newline=newline, dir=path.parent,
                                             prefix=f".{path.name}.", suffix=".tmp", delete=False)
    except OSError as exc:
        raise OutputError(f"{what}: cannot write {path}: {exc.strerror or exc}") from exc
    try:
        with handle:
            handle.write(text)
        os.replace(handle.name, path)
    except OSError as exc:
        Path(handle.name).unlink(missing_ok=True)
        raise OutputError(f"{what}: cannot write {path}: {exc.strerror or exc}") from exc
    except BaseException:
        Path(handle.name).unlink(missing_ok=True)
        raise
    return path
