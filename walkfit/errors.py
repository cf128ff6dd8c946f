"""Exceptions raised by walkfit: one contract for every error a user can cause.

The contract follows scikit-learn's (``sklearn.utils.check_scalar``):

* a parameter of the wrong **type** raises :class:`InputTypeError`, which is a ``TypeError``;
* a parameter of the right type but a wrong **value** (out of range, an unknown option, a bad
  shape, a name that resolves to nothing) raises :class:`InputError`, which is a ``ValueError``;
* a file that cannot be read raises :class:`MocapFormatError` (an :class:`InputError` with the
  file and line), a clip without a full walking cycle :class:`GaitDetectionError`, a clip that
  reads but is no human walk (its body, speed, units or frame rate outside human ranges, or a
  run) :class:`ImplausibleClipError`, a destination that cannot be written :class:`OutputError`,
  a failed download :class:`DownloadError`;
* input that is accepted but suspicious gives a :class:`WalkfitWarning`, which the command line
  and the app show: an AMC read with another subject's ASF a :class:`SkeletonMismatchWarning`,
  settings that make a search meaningless a :class:`SearchWarning`.

All of them are :class:`WalkfitError`, so the app and the command line catch that one class and
show its message; code that expects the standard library's types (``except ValueError``) keeps
working. :mod:`walkfit._validation` holds the checks that raise the first two.
"""
from __future__ import annotations

__all__ = ["WalkfitError", "InputError", "InputTypeError", "MocapFormatError", "GaitDetectionError",
           "ImplausibleClipError", "OutputError", "DownloadError", "WalkfitWarning",
           "SkeletonMismatchWarning", "SearchWarning"]


class WalkfitError(Exception):
    """Base class of walkfit's own errors: what a user's input or environment can cause."""


class InputError(WalkfitError, ValueError):
    """A parameter or a name has the right type but a wrong value (names it and what was expected)."""


class InputTypeError(WalkfitError, TypeError):
    """A parameter has the wrong type (names it, the type expected and the type given)."""


class MocapFormatError(InputError):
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


class GaitDetectionError(InputError):
    """Gait key frames could not be found in a clip (e.g. it holds no full walking cycle)."""


class ImplausibleClipError(InputError):
    """A clip reads, but is not a human walk (:mod:`walkfit.mocap._plausibility` names the quantity)."""


class WalkfitWarning(UserWarning):
    """Base class of walkfit's warnings: input that is accepted but suspicious."""


class SkeletonMismatchWarning(WalkfitWarning):
    """A motion is read with a skeleton that seems to be another subject's."""


class SearchWarning(WalkfitWarning):
    """A search's settings make it meaningless (every move accepted, too few frames sampled)."""


class OutputError(WalkfitError):
    """A result cannot be written where it was asked to go (names the file and the reason)."""


class DownloadError(WalkfitError):
    """A download failed (offline, HTTP error, timeout, size or checksum mismatch)."""
