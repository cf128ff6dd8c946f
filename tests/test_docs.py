"""The docs name only what exists.

``docs/ARCHITECTURE.md`` lists every module of ``walkfit/`` and, for each concept, the file and
the names that hold it; the README, the docs, the notebooks and the app's explanations point
students to ``walkfit.module.name``. These tests import every such name, so a rename or a move
that leaves the text behind fails here.
"""
from __future__ import annotations

import dataclasses
import importlib
import json
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
ARCHITECTURE = REPO / "docs" / "ARCHITECTURE.md"
#: A Python name, possibly dotted (``WalkAttributes.to_vector``).
NAME = re.compile(r"^[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*$")
#: A dotted name inside backticks that starts at the package: ```walkfit.walk._walk_model.ease```.
DOTTED = re.compile(r"`(walkfit(?:\.[A-Za-z_]\w*)+)")
#: A repository path inside backticks: ```walkfit/mocap/_clips.py```, ```docs/FITTING.md```.
REPO_PATH = re.compile(r"`((?:walkfit|docs|notebooks|tests|benchmarks|scripts|app_pages|ui|data)/[\w./-]*)`")


def module_name(path: str) -> str:
    """``'walkfit/mocap/_bvh.py'`` -> ``'walkfit.mocap._bvh'`` (``__init__.py`` -> the package)."""
    parts = Path(path).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def has_attribute(owner, name: str) -> bool:
    """``getattr`` that also knows dataclass fields without defaults (not class attributes)."""
    if hasattr(owner, name):
        return True
    return dataclasses.is_dataclass(owner) and name in {f.name for f in dataclasses.fields(owner)}


def resolves(module: str, dotted: str) -> bool:
    """Whether ``dotted`` (``'WalkCycle.positions'``) names something in ``module``."""
    owner = importlib.import_module(module)
    for part in dotted.split("."):
        if not has_attribute(owner, part):
            return False
        owner = getattr(owner, part, None)
    return True


def resolves_dotted(dotted: str) -> bool:
    """Whether ``walkfit.a.b.c`` names a module or something inside one (longest module prefix)."""
    parts = dotted.split(".")
    for split in range(len(parts), 0, -1):
        try:
            importlib.import_module(".".join(parts[:split]))
        except ModuleNotFoundError:
            continue
        return split == len(parts) or resolves(".".join(parts[:split]), ".".join(parts[split:]))
    return False


def tables(text: str) -> list[list[dict]]:
    """The Markdown tables of ``text``, each a list of rows keyed by the header's cells."""
    found, lines = [], text.splitlines()
    for i in range(len(lines) - 1):
        if lines[i].startswith("|") and re.match(r"^\|(\s*:?-+:?\s*\|)+$", lines[i + 1]):
            header = [cell.strip() for cell in lines[i].strip("|").split("|")]
            rows = []
            for line in lines[i + 2:]:
                if not line.startswith("|"):
                    break
                rows.append(dict(zip(header, (cell.strip() for cell in line.strip("|").split("|")))))
            found.append(rows)
    return found


def backticked(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def architecture_tables(first_columns: tuple) -> list[dict]:
    return [row for table in tables(ARCHITECTURE.read_text(encoding="utf-8"))
            for row in table if all(column in row for column in first_columns)]


def walkfit_modules() -> set[str]:
    return {path.relative_to(REPO).as_posix() for path in (REPO / "walkfit").rglob("*.py")}


def test_the_layout_table_lists_every_module_of_walkfit():
    listed = {name for row in architecture_tables(("module", "holds")) for name in backticked(row["module"])}
    assert listed == walkfit_modules(), (
        f"missing from docs/ARCHITECTURE.md: {sorted(walkfit_modules() - listed)}; "
        f"listed but not there: {sorted(listed - walkfit_modules())}")


def test_every_name_a_layout_row_gives_is_in_its_module():
    missing = [(row["module"], name) for row in architecture_tables(("module", "holds"))
               for name in backticked(row["holds"])
               if NAME.match(name) and not resolves(module_name(backticked(row["module"])[0]), name)]
    assert not missing, f"docs/ARCHITECTURE.md names what its module does not hold: {missing}"


def test_every_concept_names_a_file_that_holds_its_names():
    rows = architecture_tables(("concept", "file", "names"))
    assert len(rows) > 40, "the concept tables are missing"
    missing = []
    for row in rows:
        (path,) = backticked(row["file"])
        assert (REPO / path).is_file(), f"{row['concept']}: no file {path}"
        missing += [(row["concept"], path, name) for name in backticked(row["names"])
                    if not resolves(module_name(path), name)]
    assert not missing, f"docs/ARCHITECTURE.md: names not in their file: {missing}"


def test_the_concept_tables_name_each_walk_rule_in_the_reference_model():
    rules = {"pendulum_hip", "double_support_hip", "rear_foot_roll", "swing_ankle", "ease", "leg_ik",
             "upper_arm_angles", "forearm_angle", "mirrored_pose"}
    named = {name for row in architecture_tables(("concept", "file", "names"))
             if backticked(row["file"]) == ["walkfit/walk/_walk_model.py"]
             for name in backticked(row["names"])}
    assert rules <= named, f"rules without a row in walkfit/walk/_walk_model.py: {sorted(rules - named)}"


def public_name_lists() -> dict[str, list[str]]:
    """``{face: [names]}`` from the "Public names" section: a ``### `face``` heading, then a table
    whose first column is each name in backticks."""
    text = ARCHITECTURE.read_text(encoding="utf-8")
    section = text[text.index("## Public names"):]
    section = section[:section.index("\n## ", 1)]
    lists, face = {}, None
    for line in section.splitlines():
        heading = re.match(r"^### `([\w.]+)`", line)
        if heading:
            face = heading.group(1)
            lists[face] = []
        elif face and line.startswith("| `"):
            lists[face].append(backticked(line.split("|")[1])[0])
    return lists


def test_the_public_names_section_is_every_subpackages_all():
    faces = ["walkfit", "walkfit.errors", *(f"walkfit.{s}" for s in
             ("walk", "mocap", "fitting", "directing", "experiments", "plotting", "cli"))]
    listed = public_name_lists()
    assert sorted(listed) == sorted(faces), "a public face without its list, or a list of no face"
    for face in faces:
        names = importlib.import_module(face).__all__
        assert sorted(listed[face]) == sorted(names), (
            f"{face}: in __all__ but not in docs/ARCHITECTURE.md: {sorted(set(names) - set(listed[face]))}; "
            f"listed but not in __all__: {sorted(set(listed[face]) - set(names))}")
    for line in ARCHITECTURE.read_text(encoding="utf-8").splitlines():
        if line.startswith("| `") and line.rstrip().endswith("|  |"):
            raise AssertionError(f"a public name without its line: {line}")


def explanation_texts() -> dict[str, str]:
    """The texts that point readers to code: the README, the docs, the notebooks' markdown, the
    app's pages."""
    texts = {path.relative_to(REPO).as_posix(): path.read_text(encoding="utf-8")
             for path in [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")),
                          REPO / "notebooks" / "README.md", *sorted((REPO / "app_pages").glob("*.py"))]}
    for path in sorted((REPO / "notebooks").glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        texts[path.relative_to(REPO).as_posix()] = "\n".join(
            "".join(cell["source"]) for cell in cells if cell["cell_type"] == "markdown")
    return texts


@pytest.mark.parametrize("name, text", sorted(explanation_texts().items()), ids=lambda value: value
                         if isinstance(value, str) and len(value) < 80 else "")
def test_every_walkfit_name_a_text_points_to_exists(name, text):
    missing = sorted({dotted for dotted in DOTTED.findall(text) if not resolves_dotted(dotted)})
    assert not missing, f"{name} points to names walkfit does not have: {missing}"


@pytest.mark.parametrize("name, text", sorted(explanation_texts().items()), ids=lambda value: value
                         if isinstance(value, str) and len(value) < 80 else "")
def test_every_repository_file_a_text_names_exists(name, text):
    missing = sorted({path for path in REPO_PATH.findall(text) if not (REPO / path.rstrip("/")).exists()})
    assert not missing, f"{name} names files the repository does not have: {missing}"
