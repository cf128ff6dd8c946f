"""The package: its metadata as the build backend makes it, and requirements.txt in step with it."""
from __future__ import annotations

import email
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import walkfit
from walkfit.cli import main

try:
    import tomllib
except ImportError:                    # Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]


def requirement_lines(path: Path) -> list[str]:
    lines = (line.split("#")[0].strip() for line in path.read_text(encoding="utf-8").splitlines())
    return [line for line in lines if line]


@pytest.fixture(scope="module")
def metadata(tmp_path_factory):
    """The core metadata setuptools builds from pyproject.toml (a copy of it, README and walkfit/)."""
    work = tmp_path_factory.mktemp("build")
    shutil.copy(REPO / "pyproject.toml", work)
    shutil.copy(REPO / "README.md", work)
    shutil.copytree(REPO / "walkfit", work / "walkfit", ignore=shutil.ignore_patterns("__pycache__"))
    out = work / "out"
    out.mkdir()
    code = ("from setuptools import build_meta; "
            f"print(build_meta.prepare_metadata_for_build_wheel({str(out)!r}))")
    done = subprocess.run([sys.executable, "-c", code], cwd=work, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    info = out / done.stdout.strip().splitlines()[-1]
    return {"metadata": email.message_from_string((info / "METADATA").read_text()),
            "entry_points": (info / "entry_points.txt").read_text(),
            "top_level": (info / "top_level.txt").read_text().split()}


def test_version_has_one_source(metadata):
    assert metadata["metadata"]["Version"] == walkfit.__version__
    assert "version" not in tomllib.loads((REPO / "pyproject.toml").read_text())["project"]


def test_walkfit_command_runs_the_cli(metadata, capsys):
    assert re.search(r"^walkfit\s*=\s*walkfit\.cli:main$", metadata["entry_points"], re.M)
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"walkfit {walkfit.__version__}"


def test_only_the_library_is_packaged(metadata):
    assert metadata["top_level"] == ["walkfit"]


def test_requirements_txt_is_the_dependencies_and_the_app_extra():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    expected = project["dependencies"] + project["optional-dependencies"]["app"]
    assert requirement_lines(REPO / "requirements.txt") == expected


def test_metadata_requires_what_pyproject_lists(metadata):
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    required = [r.replace(" ", "") for r in metadata["metadata"].get_all("Requires-Dist")
                if "extra ==" not in r]
    assert required == project["dependencies"]
    extras = set(metadata["metadata"].get_all("Provides-Extra"))
    assert extras == {"app", "experiments", "notebooks", "test"}
