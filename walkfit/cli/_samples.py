"""``walkfit samples``: download the sample CMU clips into the cache, or list them.

The seventeen files of :mod:`walkfit.mocap._samples` (4.7 MB; four of them also ship in the
package) are fetched once into ``{cache}/samples/`` and checked by sha256; the command prints the
folder and nothing else on stdout, which can then be used as ``$WALKFIT_MOCAP_DIR``
(``folder=$(walkfit samples --quiet) && export WALKFIT_MOCAP_DIR="$folder"``). When a file cannot
be fetched (offline) it prints nothing on stdout, says why on stderr and exits with 2.
``--list`` prints each file with its source instead, and fetches nothing.
"""
from __future__ import annotations

from walkfit._progress import TerminalProgress
from walkfit.mocap import _samples as samples

__all__ = ["register", "run_samples_command"]


def register(subparsers) -> None:
    """Add the ``samples`` subcommand."""
    p = subparsers.add_parser(
        "samples", help="download the sample CMU clips (4.7 MB) into the cache",
        description="Download the sample CMU walking clips (BVH and ASF/AMC, from public GitHub "
                    "repositories at fixed commits, checked by sha256) into walkfit's cache and "
                    "print their folder. Files already there are not fetched again.")
    p.add_argument("--list", action="store_true", help="list the files and their sources only")
    p.add_argument("--cache-dir", metavar="DIR",
                   help="cache folder (default $WALKFIT_CACHE_DIR or ~/.cache/walkfit)")
    p.add_argument("--quiet", action="store_true",
                   help="print the folder only: no progress bar (there is none either when stderr is "
                        "not a terminal)")
    p.set_defaults(func=run_samples_command)


def run_samples_command(args) -> int:
    """``walkfit samples``."""

    if args.list:
        for file in samples.SAMPLE_FILES:
            print(f"{file.name}\t{file.size} bytes\t{samples.sample_url(file)}\tsha256 {file.sha256}")
        return 0
    with TerminalProgress("samples", unit="B", quiet=args.quiet) as progress:
        folder = samples.fetch_samples(cache_dir=args.cache_dir, progress=progress)
    print(folder)
    return 0
