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


def package_sources(work: Path) -> Path:
    """`work` holding what the build reads of the checkout: pyproject.toml, README.md, walkfit/."""
    shutil.copy(REPO / "pyproject.toml", work)
    shutil.copy(REPO / "README.md", work)
    shutil.copytree(REPO / "walkfit", work / "walkfit", ignore=shutil.ignore_patterns("__pycache__"))
    return work


@pytest.fixture(scope="module")
def metadata(tmp_path_factory):
    """The core metadata setuptools builds from pyproject.toml (a copy of it, README and walkfit/)."""
    work = package_sources(tmp_path_factory.mktemp("build"))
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


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel built from a copy of the checkout (pyproject.toml, README and walkfit/)."""
    work = package_sources(tmp_path_factory.mktemp("wheel"))
    code = ("from setuptools import build_meta; "
            f"print(build_meta.build_wheel({str(work / 'dist')!r}))")
    done = subprocess.run([sys.executable, "-c", code], cwd=work, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    return work / "dist" / done.stdout.strip().splitlines()[-1]


def test_the_wheel_ships_the_four_sample_clips_byte_for_byte(wheel):
    import hashlib
    import zipfile

    from walkfit.mocap import _samples as samples

    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        for file in samples.SHIPPED_CLIPS:
            data = archive.read(f"walkfit/mocap/sample_clips/{file.name}")
            assert hashlib.sha256(data).hexdigest() == file.sha256
        assert "walkfit/mocap/sample_clips/README.md" in names
    assert not any(name.startswith(("tests/", "data/", "app_pages/")) for name in names)


@pytest.mark.slow
def test_an_installed_wheel_fits_07_01_offline_with_no_folder_set(wheel, tmp_path):
    """``pip install`` of the wheel into a fresh environment (the dependencies from this one), then
    ``walkfit inspect 07_01`` from an empty folder, with an empty cache and no mocap folder set."""
    import sysconfig

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    # the dependencies: this environment's site-packages on the path (a .pth line, so its own .pth
    # files, this checkout's editable walkfit among them, are not run)
    inner = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                           capture_output=True, text=True, check=True).stdout.strip()
    outer = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (Path(inner) / "outer_environment.pth").write_text("\n".join(sorted(outer)) + "\n")
    subprocess.run([python, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index",
                    "--disable-pip-version-check", str(wheel)], check=True)
    env = {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": str(tmp_path),
           "WALKFIT_CACHE_DIR": str(tmp_path / "cache"),
           # no network: a download attempt would fail at once
           "WALKFIT_CMU_URL": "http://127.0.0.1:9/", "WALKFIT_SAMPLES_URL": "http://127.0.0.1:9"}
    run = subprocess.run([python, "-P", "-m", "walkfit", "inspect", "07_01", "--json"], cwd=tmp_path,
                         env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    where = subprocess.run([python, "-P", "-c", "import walkfit; print(walkfit.__file__)"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    assert str(venv) in where.stdout          # the installed copy ran, not the checkout
    import json
    assert json.loads(run.stdout)["clip"].endswith("site-packages/walkfit/mocap/sample_clips/07_01.bvh")
