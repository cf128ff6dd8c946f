"""The package's shape: layers that import one way, a public face per subpackage, short functions.

These tests read the source (the AST) and the subpackages' ``__all__``; they fail on an upward
import, a stray public name, a function over 80 lines or a public function with more than eight
parameters.
"""
import ast
import dataclasses
import importlib
import inspect
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "walkfit"

#: walkfit's layers, bottom to top: a module may import its own layer and those below it.
#: Floor 0 is the root's modules (the error contract, parameter checks, progress reporting).
LAYERS = (
    ("errors", "_validation", "_progress"),
    ("walk",),
    ("mocap",),
    ("fitting",),
    ("directing",),
    ("experiments",),
    ("plotting",),
    ("cli", "__main__"),
)
SUBPACKAGES = ("walk", "mocap", "fitting", "directing", "experiments", "plotting", "cli")
MAX_FUNCTION_LINES = 80
MAX_PARAMETERS = 8


def layer_of(module: str) -> int:
    """The floor of a dotted module name inside walkfit (``walkfit.fitting._objective`` -> 3)."""
    parts = module.split(".")
    assert parts[0] == "walkfit", module
    if len(parts) == 1:
        return len(LAYERS)  # the package's own face sits above everything it re-exports
    for floor, names in enumerate(LAYERS):
        if parts[1] in names:
            return floor
    raise AssertionError(f"{module}: in no layer of tests/test_architecture.py's LAYERS")


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def walkfit_imports(path: Path, here: str):
    """Every ``(line, imported module)`` of walkfit in a file, top-level and inside functions.

    ``here`` is the file's own dotted module name (it resolves relative imports)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = here if path.name == "__init__.py" else here.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "walkfit":
                    yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "walkfit":
                continue
            if target == "walkfit":  # from walkfit import X: X is a subpackage or a root name
                for alias in node.names:
                    yield node.lineno, ("walkfit" if alias.name == "__version__"
                                        else f"walkfit.{alias.name}")
            else:
                yield node.lineno, target


def upward_imports(path: Path, here: str) -> list[str]:
    """The imports of ``path`` (module ``here``) that reach a higher layer than its own."""
    floor = layer_of(here)
    found = []
    for line, target in walkfit_imports(path, here):
        if target == "walkfit" and here != "walkfit":
            continue  # `from walkfit import __version__`
        if layer_of(target) > floor:
            found.append(f"{path.name}:{line}: {here} (floor {floor}) imports {target} "
                         f"(floor {layer_of(target)})")
    return found


def library_files():
    return sorted(PACKAGE.rglob("*.py"))


def test_every_library_module_sits_in_a_layer():
    for path in library_files():
        layer_of(module_name(path))


def test_imports_go_one_way_from_the_model_up_to_the_command_line():
    upward = [line for path in library_files() for line in upward_imports(path, module_name(path))]
    assert not upward, "upward imports:\n" + "\n".join(upward)


def test_the_layering_check_catches_an_upward_import_even_inside_a_function(tmp_path):
    probe = tmp_path / "_probe.py"
    probe.write_text("from walkfit.walk import WalkAttributes\n\n"
                     "def f():\n    from ..fitting import WalkObjective\n", encoding="utf-8")
    found = upward_imports(probe, "walkfit.walk._probe")
    assert len(found) == 1 and "walkfit.fitting" in found[0] and ":4:" in found[0]
    assert upward_imports(probe, "walkfit.experiments._probe") == []


# ---- the public face ----------------------------------------------------------------------------

def public_faces():
    """``{module name: its __all__}`` for the package, its error module and every subpackage."""
    faces = {}
    for name in ("walkfit", "walkfit.errors", *(f"walkfit.{s}" for s in SUBPACKAGES)):
        module = importlib.import_module(name)
        faces[name] = list(module.__all__)
    return faces


@pytest.mark.parametrize("name", ["walkfit", "walkfit.errors", *(f"walkfit.{s}" for s in SUBPACKAGES)])
def test_a_public_face_exposes_exactly_its_all(name):
    module = importlib.import_module(name)
    assert len(set(module.__all__)) == len(module.__all__), f"{name}.__all__ repeats a name"
    for public in module.__all__:
        assert hasattr(module, public), f"{name}.__all__ names {public!r}, which it does not have"
    if name == "walkfit":
        return  # the top level loads its names lazily; dir() is __all__ plus the subpackages
    def own(value):  # defined in this subpackage (a name imported from elsewhere is not its own)
        home = getattr(value, "__module__", None)
        return home is None or home == name or home.startswith(f"{name}.")

    stray = sorted(n for n, v in vars(module).items()
                   if not n.startswith("_") and n not in module.__all__
                   and not inspect.ismodule(v) and n != "annotations" and own(v))
    assert not stray, f"{name}: public names outside __all__: {stray}"


def test_subpackage_modules_are_private():
    public_modules = [str(p.relative_to(ROOT)) for s in SUBPACKAGES for p in (PACKAGE / s).glob("*.py")
                      if not p.name.startswith("_")]
    assert not public_modules, f"modules that should be _-prefixed: {public_modules}"


def test_the_top_level_names_come_from_the_subpackages():
    import walkfit

    for name in walkfit.__all__:
        value = getattr(walkfit, name)
        owners = [s for s in SUBPACKAGES + ("errors",)
                  if name in importlib.import_module(f"walkfit.{s}").__all__]
        assert owners, f"walkfit.{name} is in no subpackage's __all__"
        assert getattr(importlib.import_module(f"walkfit.{owners[0]}"), name) is value


def test_each_public_name_has_one_home():
    faces = public_faces()
    homes = {}
    for face, names in faces.items():
        if face == "walkfit":
            continue
        for public in names:
            homes.setdefault(public, []).append(face)
    twice = {n: f for n, f in homes.items() if len(f) > 1}
    assert not twice, f"names in two subpackages' __all__: {twice}"


#: Outside code that imports a private module on purpose: {file: private modules it may import}.
PRIVATE_ON_PURPOSE = {
    # measures variants of the least-squares fit's own stages (swaps _stage and _one_start)
    "benchmarks/bench_least_squares.py": {"walkfit.fitting._least_squares"},
}


def test_outside_code_imports_only_public_names():
    """The app, its helpers, the notebooks, the scripts and the benchmarks use the public faces,
    not private modules (but for :data:`PRIVATE_ON_PURPOSE`)."""
    faces = public_faces()
    sources = [p for d in ("ui", "app_pages", "scripts", "benchmarks") for p in (ROOT / d).rglob("*.py")]
    sources.append(ROOT / "app.py")
    texts = [(p, p.read_text(encoding="utf-8")) for p in sources]
    for notebook in sorted((ROOT / "notebooks").rglob("*.ipynb")):
        cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        texts.append((notebook, "\n".join(line for line in code.splitlines()
                                          if not line.lstrip().startswith(("%", "!")))))
    wrong = []
    for path, text in texts:
        allowed = PRIVATE_ON_PURPOSE.get(path.relative_to(ROOT).as_posix(), set())
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "walkfit":
                for alias in node.names:
                    if f"{node.module}.{alias.name}" in allowed:
                        continue
                    if node.module not in faces or alias.name not in faces[node.module]:
                        wrong.append(f"{path.relative_to(ROOT)}:{node.lineno}: "
                                     f"from {node.module} import {alias.name}")
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith("walkfit.") and alias.name not in faces \
                            and alias.name not in allowed:
                        wrong.append(f"{path.relative_to(ROOT)}:{node.lineno}: import {alias.name}")
    assert not wrong, "private imports outside the library:\n" + "\n".join(wrong)


def test_scripts_and_benchmarks_do_not_edit_the_import_path():
    """walkfit is installed (editable); a script finds it without ``sys.path`` edits or loading
    files by path (``importlib.util.spec_from_file_location``)."""
    edits = []
    for path in sorted(p for d in ("scripts", "benchmarks") for p in (ROOT / d).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Attribute) and node.attr == "path"
                    and isinstance(node.value, ast.Name) and node.value.id == "sys") or \
                    (isinstance(node, ast.Attribute) and node.attr == "spec_from_file_location"):
                edits.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not edits, "import path edits:\n" + "\n".join(edits)


def test_scripts_import_only_what_an_installed_walkfit_and_their_folder_give():
    """A script runs as ``python3 scripts/NAME.py``: it sees the installed packages and its own
    folder, not the tests' conftest, the app's ``ui`` or ``app_pages``."""
    found = []
    for path in sorted(p for d in ("scripts", "benchmarks") for p in (ROOT / d).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            found += [f"{path.relative_to(ROOT)}:{node.lineno}: {n}" for n in names
                      if n.split(".")[0] in {"conftest", "ui", "app_pages", "tests"}]
    assert not found, "imports a script cannot make:\n" + "\n".join(found)


# ---- function size ------------------------------------------------------------------------------

def test_no_function_in_the_library_is_over_80_lines():
    long = []
    for path in library_files():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name}: {lines} lines")
    assert not long, "functions over 80 lines:\n" + "\n".join(long)


def parameter_count(func) -> int:
    """Named parameters of a callable, not counting ``self``/``cls`` or ``**options`` (which a
    function hands whole to a settings dataclass)."""
    params = [p for p in inspect.signature(func).parameters.values()
              if p.kind is not inspect.Parameter.VAR_KEYWORD and p.name not in {"self", "cls"}]
    return len(params)


def public_callables():
    for face, names in public_faces().items():
        if face == "walkfit":
            continue
        module = importlib.import_module(face)
        for name in names:
            value = getattr(module, name)
            if inspect.isfunction(value):
                yield f"{face}.{name}", value
            elif inspect.isclass(value) and not dataclasses.is_dataclass(value):
                for attr, member in vars(value).items():
                    if inspect.isfunction(member) and not attr.startswith("_"):
                        yield f"{face}.{name}.{attr}", member


def test_no_public_function_takes_more_than_8_parameters():
    wide = [f"{name}: {parameter_count(f)}" for name, f in public_callables()
            if parameter_count(f) > MAX_PARAMETERS]
    assert not wide, "public functions with more than 8 parameters:\n" + "\n".join(wide)
