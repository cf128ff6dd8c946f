"""The command line: ``walkfit COMMAND`` (the installed script) or ``python -m walkfit COMMAND``.

Each subcommand group lives in its own module with a ``register(subparsers)`` function that adds
its parser(s) and sets ``func``, a callable ``(args) -> int`` returning the exit code. Long
commands show their progress with :class:`walkfit.progress.TerminalProgress` (off with
``--quiet`` and when stderr is not a terminal).
"""
from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from walkfit import __version__
from walkfit.errors import WalkfitError, WalkfitWarning

#: Modules (under ``walkfit.cli``) that register subcommands, in the order of ``--help``.
COMMAND_MODULES: tuple[str, ...] = ("inspect", "fit", "experiments", "samples")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="walkfit",
        description="Fit a procedural walk to motion capture (Liang & Li), and inspect clips.",
    )
    parser.add_argument("--version", action="version", version=f"walkfit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(f"walkfit.cli.{name}").register(sub)
    return parser


def main(argv=None) -> int:
    """Run the CLI; returns the exit code (2 for a walkfit error such as a bad file)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", WalkfitWarning)
            warnings.showwarning = _show_warning
            return int(args.func(args) or 0)
    except WalkfitError as exc:
        print(f"walkfit: error: {exc}", file=sys.stderr)
        return 2


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """walkfit's own warnings as one line, ``walkfit: warning: ...``; others as Python shows them."""
    if issubclass(category, WalkfitWarning):
        print(f"walkfit: warning: {message}", file=sys.stderr)
    else:
        sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))
