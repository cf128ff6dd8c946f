"""Progress: tqdm bars in a terminal only (never with --quiet or into a pipe), and pooch's bar protocol."""
from __future__ import annotations

import io
import re

import pytest

from walkfit._progress import CallbackProgressBar, TerminalProgress
from walkfit.cli import main
from walkfit.errors import InputTypeError


class Terminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self):
        return True


def last_count(text: str) -> tuple[int, int]:
    done, total = re.findall(r"(\d+)/(\d+)", text)[-1]
    return int(done), int(total)


def test_terminal_progress_draws_a_bar_on_a_terminal():
    stream = Terminal()
    with TerminalProgress("table2", file=stream) as progress:
        for done in range(4):
            progress(done, 3)
    text = stream.getvalue()
    assert "table2" in text and last_count(text) == (3, 3)


@pytest.mark.parametrize("stream, quiet", [(Terminal(), True), (io.StringIO(), False)],
                         ids=["quiet", "not-a-terminal"])
def test_terminal_progress_draws_nothing_when_quiet_or_not_a_terminal(stream, quiet):
    with TerminalProgress("table2", file=stream, quiet=quiet) as progress:
        progress(0, 2)
        progress(2, 2)
    assert stream.getvalue() == ""


def test_terminal_progress_follows_a_total_that_becomes_known():
    stream = Terminal()
    with TerminalProgress("07_01", unit="B", file=stream) as progress:
        progress(10_000, None)
        progress(30_000, 50_000)
        progress(50_000, 50_000)
    assert "50.0k/50.0k" in stream.getvalue().replace(" ", "")


TABLE2 = ["table2", "--clips", "synthetic:1", "--runs", "2", "--iterations", "40", "--schedules",
          "power", "linear", "--local-search", "no", "--window", "10"]


def test_table2_shows_progress_on_a_terminal_and_not_with_quiet(monkeypatch, capsys):
    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    assert main(TABLE2) == 0
    done, total = last_count(terminal.getvalue())
    assert "table2" in terminal.getvalue() and done == total >= 1
    quiet = Terminal()
    monkeypatch.setattr("sys.stderr", quiet)
    assert main([*TABLE2, "--quiet"]) == 0
    assert quiet.getvalue() == ""


def test_compare_shows_progress_on_a_terminal(monkeypatch, capsys):
    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    assert main(["compare", "--clips", "synthetic:1", "--budget", "30", "--seeds", "1",
                 "--optimisers", "walkfit_sa_paper", "nelder_mead"]) == 0
    assert "compare" in terminal.getvalue() and last_count(terminal.getvalue()) == (2, 2)


def test_callback_bar_reports_pooch_chunks_clipped_and_an_unknown_total_as_none():
    calls = []
    bar = CallbackProgressBar(lambda done, total: calls.append((done, total)), offset=100)
    bar.total = 0                          # no Content-Length
    bar.update(64)
    bar.finish(50)                         # the file turned out to hold 50 bytes
    assert calls == [(164, None), (150, None)]
    calls.clear()
    bar.restart()
    bar.total = 50
    for _ in range(2):
        bar.update(32)
    bar.reset()
    bar.update(50)                         # pooch's final update(total)
    bar.close()
    assert calls == [(132, 150), (150, 150), (150, 150)]


def test_callback_bar_needs_a_callable():
    with pytest.raises(InputTypeError, match="progress"):
        CallbackProgressBar(3)
