"""The tutorials in notebooks/ run top to bottom, import an installed walkfit from any folder,
and are committed without outputs."""
from __future__ import annotations

import json
from pathlib import Path

import nbclient
import nbformat
import pytest

import walkfit

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((REPO / "notebooks").glob("*.ipynb"))
EXPECTED = ["01_walk_model", "02_mocap_and_key_frames", "03_annealing", "04_reproduce_table2",
            "05_what_the_model_misses", "06_direct_the_walk"]


def test_the_six_tutorials_are_there():
    assert [p.stem for p in NOTEBOOKS] == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_notebook_holds_no_outputs(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    dirty = [
        i for i, cell in enumerate(nb["cells"])
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count"))
    ]
    assert not dirty, f"{path.name}: cells {dirty} hold outputs; strip them (nbstripout) before committing"


def cell_errors(nb) -> list:
    return [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
            if o.get("output_type") == "error"]


def test_set_up_cells_import_the_installed_walkfit_from_any_folder(tmp_path, monkeypatch):
    """The first code cell of every notebook, run in a kernel started in an empty folder."""
    monkeypatch.delenv("PYTHONPATH", raising=False)
    cells = [nbformat.v4.new_code_cell(next(c.source for c in nbformat.read(p, as_version=4).cells
                                            if c.cell_type == "code")) for p in NOTEBOOKS]
    check = nbformat.v4.new_code_cell("import walkfit\nprint(walkfit.__version__)")
    nb = nbformat.v4.new_notebook(cells=[*cells, check])
    client = nbclient.NotebookClient(nb, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as exc:
        pytest.fail(f"a set-up cell failed outside the repository (is walkfit installed? "
                    f"python3 -m pip install -e .): {exc}"[:3000])
    assert not cell_errors(nb)
    assert nb.cells[-1].outputs[0]["text"].strip() == walkfit.__version__


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_top_to_bottom(path, monkeypatch):
    # this checkout's walkfit, whether or not (or wherever else) walkfit is installed
    monkeypatch.setenv("PYTHONPATH", str(REPO))
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()  # raises CellExecutionError naming the failing cell
    assert not cell_errors(nb)
