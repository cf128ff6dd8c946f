"""The command line: ``walkfit COMMAND`` (the installed script) or ``python -m walkfit COMMAND``.

Each subcommand group lives in its own module with a ``register(subparsers)`` function that adds
its parser(s) and sets ``func``, a callable ``(args) -> int`` returning the exit code. Long
commands show their progress with :class:`walkfit._progress.TerminalProgress` (off with
``--quiet`` and when stderr is not a terminal).
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings

from walkfit import __version__
from walkfit.errors import WalkfitError, WalkfitWarning

__all__ = ["COMMAND_MODULES", "build_parser", "main"]

#: Modules (under ``walkfit.cli``) that register subcommands, in the order of ``--help``.
COMMAND_MODULES: tuple[str, ...] = ("inspect", "fit", "adapt", "experiments", "samples")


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
        importlib.import_module(f"walkfit.cli._{name}").register(sub)
    return parser


def main(argv=None) -> int:
    """Run the CLI; returns the exit code (2 for a walkfit error such as a bad file).

    When the reader of standard output goes away (``walkfit fit 07_01 --json | head -1``), the
    command stops quietly with the exit code 141 of a shell's SIGPIPE, without a traceback.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", WalkfitWarning)
            warnings.showwarning = _show_warning
            code = int(args.func(args) or 0)
        sys.stdout.flush()
        return code
    except WalkfitError as exc:
        print(f"walkfit: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # Python flushes stdout again at exit; point it at /dev/null so that flush cannot fail.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """walkfit's own warnings as one line, ``walkfit: warning: ...``; others as Python shows them."""
    if issubclass(category, WalkfitWarning):
        print(f"walkfit: warning: {message}", file=sys.stderr)
    else:
        sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))
