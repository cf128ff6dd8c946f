"""The README says what the project is and does: its commands are the ones the project runs, and its
lists of pages, notebooks and subcommands are whole."""
from __future__ import annotations

import ast
import re
from pathlib import Path

from walkfit.cli import build_parser

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")
#: The README's shell commands: the lines of its ```bash blocks.
COMMANDS = [line.strip() for block in re.findall(r"```bash\n(.*?)```", README, re.S)
            for line in block.splitlines() if line.strip()]


def page_titles() -> list[str]:
    """The titles of the pages app.py registers (``st.Page(..., title="...")``)."""
    titles = []
    for node in ast.walk(ast.parse((REPO / "app.py").read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "Page":
            titles += [k.value.value for k in node.keywords if k.arg == "title"]
    return titles


def subcommands() -> list[str]:
    parser = build_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return list(action.choices)


def test_readme_is_read_in_two_minutes():
    words = len(re.findall(r"\S+", README))
    assert 300 < words <= 1000, words


def test_the_two_commands_are_the_set_up_scripts_and_ci_runs_the_second():
    assert COMMANDS[:2] == ["bash scripts/app.sh", "bash scripts/test.sh"]
    ci = [line.strip() for line in (REPO / ".ci" / "run").read_text().splitlines()
          if line.strip() and not line.lstrip().startswith("#")]
    assert ci[-1] == f"exec {COMMANDS[1]}"
    for command in COMMANDS[:2]:
        assert (REPO / command.split()[1]).is_file()


def test_the_set_up_scripts_make_their_own_virtual_environment():
    for script in ("app.sh", "test.sh"):
        text = (REPO / "scripts" / script).read_text()
        assert ". scripts/venv.sh" in text and "walkfit_venv" in text
        assert "sudo" not in text and "pip install" not in text.replace("python -m pip install", "")
    assert "-m venv" in (REPO / "scripts" / "venv.sh").read_text()


def test_readme_names_every_page_of_the_app():
    titles = page_titles()
    assert len(titles) >= 8
    missing = [t for t in titles if f"**{t}**" not in README]
    assert not missing, missing


def test_home_lists_every_page():
    home = (REPO / "app_pages" / "home.py").read_text(encoding="utf-8")
    missing = [t for t in page_titles() if t != "Home" and t not in home]
    assert not missing, missing


def test_readme_counts_the_notebooks_it_has():
    notebooks = sorted((REPO / "notebooks").glob("*.ipynb"))
    numbers = {"four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8}
    said = re.search(r"\b(\w+) notebooks in `notebooks/`", README)
    assert said and numbers[said.group(1).lower()] == len(notebooks)
    solutions = {p.stem for p in (REPO / "notebooks" / "solutions").glob("*.py")}
    assert {p.stem for p in notebooks} == solutions


def test_every_subcommand_is_in_the_readme_and_in_help():
    names = subcommands()
    assert {"inspect", "fit", "bench", "table2", "compare", "race", "t0c", "samples"} <= set(names)
    help_text = build_parser().format_help()
    for name in names:
        assert f"`walkfit {name}`" in README, name
        assert re.search(rf"^\s+{name}\s", help_text, re.M), name


def test_readme_holds_no_commit_hashes_and_no_machine_paths():
    assert not re.search(r"`[0-9a-f]{7,40}`", README)
    assert not re.search(r"/(root|home|work|tmp)/", README)


def test_readme_links_point_at_files_that_exist():
    for path in re.findall(r"`((?:docs|notebooks|walkfit|scripts)/[\w./-]+)`", README):
        assert (REPO / path).exists(), path
    for image in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README):
        assert (REPO / image).is_file(), image


def test_venv_without_ensurepip_gets_pip_from_debians_wheel(tmp_path):
    """Debian's python3-pip without python3-venv: ``python3 -m venv`` fails for want of ensurepip;
    scripts/venv.sh then makes the environment without pip and installs Debian's pip wheel."""
    import shutil
    import subprocess
    import sys

    import pytest

    wheels = sorted(Path("/usr/share/python-wheels").glob("pip-*.whl"))
    if not wheels:
        pytest.skip("needs Debian's pip wheel (/usr/share/python-wheels, package python3-pip-whl)")
    fake = tmp_path / "bin" / "python3"
    fake.parent.mkdir()
    fake.write_text(f'#!/bin/sh\nif [ "$1 $2 $3" = "-m venv .venv" ]; then echo "ensurepip is not '
                    f'available" >&2; exit 1; fi\nexec {sys.executable} "$@"\n')
    fake.chmod(0o755)
    shutil.copy(REPO / "scripts" / "venv.sh", tmp_path)
    done = subprocess.run(["bash", "-c", f". ./venv.sh && walkfit_make_venv {fake} && "
                           ".venv/bin/python -m pip --version"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("pip ") and str(tmp_path / ".venv") in done.stdout


def test_the_library_example_runs_and_prints_what_it_says():
    import subprocess
    import sys

    (block,) = re.findall(r"```python\n(.*?)```", README, re.S)
    done = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, timeout=300,
                          cwd=REPO)
    assert done.returncode == 0, done.stderr
    assert re.fullmatch(r"objective \d+\.\d{3} m² after \d+ evaluations\n", done.stdout), done.stdout
