"""docs/RESULTS.md says what the repository measured, with commands that exist.

Every ``walkfit`` command the page names parses with the CLI's own parser, every script it names
exists, every ``--out`` folder it names is stored under ``data/`` with the command the page gives
and a commit the page names, its Table 2 is the stored one, and it holds no paths of the machine
the numbers were measured on.
"""
from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from walkfit.cli import build_parser
from walkfit.experiments import Table2Result, beside_paper, read_results

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "docs" / "RESULTS.md"
#: Paths of a machine rather than of the repository.
MACHINE_PATH = re.compile(r"(?<![\w.])/(?:work|tmp|root|home|Users|mnt|var)/")
#: A history word: the page describes what is.
HISTORY = re.compile(r"\b(?:no longer|is now|are now|used to|before the change|previously)\b",
                     re.IGNORECASE)


def page() -> str:
    return RESULTS.read_text(encoding="utf-8")


def shell_lines(text: str) -> list[str]:
    """The commands of the page's ``bash`` blocks, continuation lines joined, loop variables set."""
    lines = []
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S):
        joined = re.sub(r"\\\n\s*", " ", block)
        for line in joined.splitlines():
            line = line.split("#", 1)[0].strip()
            if line and not line.startswith(("for ", "done")):
                lines.append(line.replace("$n", "1000"))
    return lines


def walkfit_commands(text: str) -> list[list[str]]:
    """Every walkfit command on the page (in code blocks and in backticks), as argv lists."""
    candidates = shell_lines(text) + re.findall(r"`((?:python -m )?walkfit [^`]+)`", text)
    commands = []
    for line in candidates:
        words = ["1000" if word == "N" else word for word in shlex.split(line)]   # Fig. 8's N
        if words[:3] == ["python", "-m", "walkfit"]:
            commands.append(words[3:])
        elif words[:1] == ["walkfit"] and len(words) > 1 and not words[1].startswith("."):
            commands.append(words[1:])
    return commands


def test_every_walkfit_command_on_the_page_parses():
    commands = walkfit_commands(page())
    assert len(commands) > 15, "the page's commands were not found"
    parser = build_parser()
    for argv in commands:
        try:
            parser.parse_args(argv)
        except SystemExit:
            pytest.fail(f"docs/RESULTS.md names a command walkfit does not parse: walkfit {shlex.join(argv)}")


def test_every_script_the_page_runs_exists():
    scripts = {word for line in shell_lines(page()) + re.findall(r"`(python [^`]+)`", page())
               for word in shlex.split(line) if word.startswith("scripts/")}
    assert scripts, "no scripts found on the page"
    assert all((REPO / script).is_file() for script in scripts), sorted(
        s for s in scripts if not (REPO / s).is_file())


def test_the_page_holds_no_machine_paths_and_no_history():
    text = page()
    assert not MACHINE_PATH.findall(text), MACHINE_PATH.findall(text)
    assert not HISTORY.findall(text), HISTORY.findall(text)


def _stored_folders(text):
    """``data/...`` folder -> the page's command that writes it (argv without ``--quiet``)."""
    folders = {}
    for argv in walkfit_commands(text):
        if "--out" in argv and argv[0] != "race":
            folders[argv[argv.index("--out") + 1]] = argv
    return folders


_RECORDS = {"table2": "table2.json", "compare": "compare.json", "t0c": "t0c.json"}


def test_every_stored_folder_holds_the_pages_command_and_a_commit_the_page_names():
    text = page()
    folders = _stored_folders(text)
    assert "data/table2" in folders and "data/t0c" in folders and "data/compare" in folders
    for folder, argv in folders.items():
        record_name = _RECORDS[argv[0]]
        _, record = read_results(REPO / folder, {}, record_name, f"walkfit {argv[0]}")
        stored = [w for w in shlex.split(record["command"])[1:] if w != "--quiet"]
        assert sorted(stored) == sorted(argv), f"{folder}: stored by {record['command']!r}, page says {argv}"
        commit = record["git_commit"]
        assert not commit.endswith("+uncommitted"), f"{folder} was measured on uncommitted code"
        assert f"`{commit[:7]}`" in text, f"{folder}: its commit {commit[:7]} is not named on the page"


def test_the_pages_table2_is_the_stored_one():
    stored = Table2Result.read(REPO / "data" / "table2")
    table = beside_paper(stored.table).merge(
        stored.table[["clip", "local_search", "schedule", "converged_window_inside"]],
        on=["clip", "local_search", "schedule"])
    text = page()
    for row in table.itertuples():
        line = (f"| {row.clip} {row.style} | {'yes' if row.local_search else 'no'} | {row.schedule} | "
                f"{row.paper_iters:.1f} ± {row.paper_iters_std:.1f} | {row.our_iters:.1f} ± "
                f"{row.our_iters_std:.1f} | {row.converged_window_inside}/10 | {row.paper_value:.2f} ± "
                f"{row.paper_value_std:.2f} | {row.our_value:.3f} ± {row.our_value_std:.3f} |")
        assert line in text, f"docs/RESULTS.md's Table 2 differs from data/table2: expected {line}"
