"""Progress of long computations: one callback shape, drawn by tqdm in a terminal.

Everything in walkfit that takes a while (Table 2, the optimiser comparison, a download, a long
fit) reports its progress through one kind of callback, ``progress(done, total)``: ``done`` units
of work finished out of ``total`` (None when the total is not known, as for a download whose server
does not send its size). The caller decides how to show it:

* in a terminal, :class:`TerminalProgress` draws a tqdm bar on stderr, and draws nothing with
  ``quiet=True`` or when stderr is not a terminal (a pipe, a log file, a test);
* in the app, a page turns the same callback into ``st.progress``, e.g.
  ``lambda done, total: bar.progress(done / total if total else 0.0)``;
* :class:`CallbackProgressBar` is the adapter that lets pooch, which drives a progress-bar object
  (``total``, ``update``, ``reset``, ``close``), report through such a callback.

Examples
--------
>>> seen = []
>>> bar = CallbackProgressBar(lambda done, total: seen.append((done, total)))
>>> bar.total = 2500
>>> for chunk in range(3):
...     bar.update(1024)                  # pooch counts whole chunks
>>> seen
[(1024, 2500), (2048, 2500), (2500, 2500)]
"""
from __future__ import annotations

import sys
from collections.abc import Callable

from walkfit._validation import check_bool, check_callable

#: The shape of every progress callback in walkfit: ``progress(done, total_or_None)``.
ProgressCallback = Callable[[int, "int | None"], None]


class TerminalProgress:
    """A ``progress(done, total)`` callback that draws a tqdm bar on stderr.

    The bar opens on the first call and closes when the object is closed (or at the end of a
    ``with`` block). It draws nothing when `quiet` is set or when the stream is not a terminal,
    so the same code serves an interactive run, a redirected one and a test.

    Parameters
    ----------
    description : str
        Shown before the bar, e.g. ``'table2'``.
    unit : str, default 'task'
        What ``done`` counts (``'task'``, ``'it'``; ``'B'`` for bytes, shown as kB/MB).
    quiet : bool, default False
        Draw nothing (the command line's ``--quiet``).
    file : file object, optional
        Where to draw (default ``sys.stderr`` at the first call).

    Examples
    --------
    Not a terminal (as under a test runner): nothing is drawn, the calls are harmless.

    >>> import io
    >>> stream = io.StringIO()
    >>> with TerminalProgress("table2", file=stream) as progress:
    ...     for done in range(4):
    ...         progress(done, 3)
    >>> stream.getvalue()
    ''
    """

    def __init__(self, description: str, *, unit: str = "task", quiet: bool = False, file=None):
        self.description = str(description)
        self.unit = str(unit)
        self.quiet = check_bool(quiet, "quiet")
        self.file = file
        self._bar = None

    def __call__(self, done: int, total: int | None) -> None:
        if self.quiet:
            return
        if self._bar is None:
            self._bar = self._open(total)
        bar = self._bar
        if total != bar.total:
            bar.total = total
            bar.refresh()
        bar.update(done - bar.n)

    def _open(self, total):
        from tqdm.auto import tqdm

        stream = self.file if self.file is not None else sys.stderr
        return tqdm(total=total, desc=self.description, unit=self.unit, file=stream,
                    unit_scale=self.unit == "B", dynamic_ncols=True, leave=True,
                    disable=None if hasattr(stream, "isatty") else True)

    def close(self) -> None:
        """Close the bar (it stays on screen at its last state)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> TerminalProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class CallbackProgressBar:
    """A progress-bar object for pooch that reports through a ``progress(done, total)`` callback.

    pooch's downloader sets :attr:`total` from the server's Content-Length (0 when absent, passed
    on as None), calls :meth:`update` with the chunk size after each chunk (so the last call may
    count more bytes than arrived: ``done`` is clipped to the total), then :meth:`reset`,
    ``update(total)`` and :meth:`close`. `offset` is added to both numbers, so that several files
    can count as one download.

    Parameters
    ----------
    progress : callable
        ``progress(done, total_or_None)``, in bytes.
    offset : int, default 0
        Bytes already done before this file (files fetched earlier in the same download).
    """

    def __init__(self, progress: ProgressCallback, offset: int = 0):
        self.progress = check_callable(progress, "progress")
        self.offset = int(offset)
        self.total = 0
        self.done = 0

    def _report(self) -> None:
        known = self.total or None
        total = None if known is None else self.offset + known
        self.progress(self.offset + self.done, total)

    def update(self, n: int) -> None:
        """Count `n` more bytes (pooch passes its chunk size)."""
        if n <= 0:
            return
        self.done += int(n)
        if self.total:
            self.done = min(self.done, self.total)
        self._report()

    def finish(self, size: int) -> None:
        """Report the file's actual size once it is complete (corrects the chunk-size count)."""
        self.done = int(size)
        self._report()

    def restart(self) -> None:
        """Count from zero again (a new attempt after a failed one)."""
        self.done = 0

    def reset(self) -> None:
        """pooch calls this before its final ``update(total)``; the count is kept."""

    def close(self) -> None:
        """Nothing to release."""
