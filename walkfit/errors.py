"""Exceptions raised by walkfit.

Every error a user can cause by giving walkfit bad input is a :class:`WalkfitError`, so callers
(the app, the CLI) can catch one type and show its message.
"""
from __future__ import annotations

from pathlib import Path


class WalkfitError(Exception):
    """Base class of walkfit's own errors."""


class MocapFormatError(WalkfitError, ValueError):
    """A motion-capture file could not be read.

    Parameters
    ----------
    path : str or Path or None
        The file (or a name such as ``'<upload>'``) being read.
    line : int or None
        1-based line number where the problem was found, when known.
    message : str
        What was wrong and what was expected.
    """

    def __init__(self, path, line, message):
        self.path = None if path is None else str(path)
        self.line = line
        self.reason = message
        where = self.path if self.path is not None else "<text>"
        if line is not None:
            where = f"{where}, line {line}"
        super().__init__(f"{where}: {message}")


class DownloadError(WalkfitError):
    """A download failed (offline, HTTP error, timeout, size or checksum mismatch)."""


class GaitDetectionError(WalkfitError):
    """Gait key frames could not be found in a clip (e.g. it holds no full walking cycle)."""


def display_name(path) -> str:
    """The short name of a file for messages (``Path(path).name``), or the string itself."""
    try:
        return Path(path).name
    except TypeError:
        return str(path)
