"""The package's dependencies point one way, read from the code with ast.

- no import cycles between the package's modules;
- no module inside the package imports the facade ``ngcrack`` (``from . import x`` where x is a
  name of ``__init__``): modules import what they need from the module that owns it;
- no private name (``_x``) is imported from another module;
- the physics (the law, the forms, J*, the asymptotic fields, the closed forms) imports no I/O,
  command line, study or plotting module;
- every module imports only from its own layer or lower ones (:data:`LAYERS`).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import ngcrack

pytestmark = pytest.mark.unit

PACKAGE = Path(ngcrack.__file__).resolve().parent

NOT_FOR_PHYSICS_PACKAGES = ("ngcrack.io", "ngcrack.studies", "ngcrack.cli", "ngcrack.plotting", "ngcrack.analysis")


def _modules() -> dict[str, Path]:
    mods = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = ["ngcrack", *path.relative_to(PACKAGE).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = path
    return mods


MODULES = _modules()
PHYSICS = {m for m in MODULES if m.startswith("ngcrack.physics.")}


def _edges():
    """(importer, imported module, names taken from it) for every import inside the package."""
    out = []
    for mod, path in MODULES.items():
        is_pkg = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
                    base = base[: len(base) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                names = [a.name for a in node.names]
                for name in names:
                    if f"{target}.{name}" in MODULES:
                        out.append((mod, f"{target}.{name}", []))
                if target in MODULES:
                    out.append((mod, target, [n for n in names if f"{target}.{n}" not in MODULES]))
            elif isinstance(node, ast.Import):
                out += [(mod, a.name, []) for a in node.names if a.name in MODULES]
    return out


EDGES = _edges()


def _cycles() -> list[list[str]]:
    graph = {m: set() for m in MODULES}
    for a, b, _ in EDGES:
        if a != b and not (MODULES[b].name == "__init__.py" and a.startswith(b + ".")):
            graph[a].add(b)
    index, low, stack, on, comps = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return comps


def test_no_import_cycles():
    assert _cycles() == []


def test_the_reader_finds_a_cycle_and_a_facade_import(tmp_path, monkeypatch):
    """The checks are not vacuous: two modules that import each other are a cycle."""
    global MODULES, EDGES
    (tmp_path / "a.py").write_text("from . import b\n")
    (tmp_path / "b.py").write_text("from .a import thing\n")
    saved = MODULES, EDGES
    try:
        MODULES = {"ngcrack.a": tmp_path / "a.py", "ngcrack.b": tmp_path / "b.py", "ngcrack": PACKAGE / "__init__.py"}
        EDGES = [e for e in _edges() if e[0] != "ngcrack"]
        assert _cycles() == [["ngcrack.a", "ngcrack.b"]]
    finally:
        MODULES, EDGES = saved


def test_no_module_imports_the_facade():
    inside = sorted({a for a, b, names in EDGES
                     if b == "ngcrack" and names and a not in ("ngcrack", "ngcrack.__main__")})
    assert inside == []


def test_no_private_name_crosses_a_module():
    taken = sorted({f"{a} takes {b}.{x}" for a, b, names in EDGES for x in names
                    if x.startswith("_") and not x.startswith("__") and a != b})
    assert taken == []


def test_the_physics_imports_no_io_cli_study_or_plotting():
    bad = sorted({f"{a} imports {b}" for a, b, _ in EDGES if a in PHYSICS and b.startswith(NOT_FOR_PHYSICS_PACKAGES)})
    assert bad == []
    assert len(PHYSICS) >= 5  # the physics modules exist under these names

LAYERS = (
    # ngcrack.specimens: the geometry/*.toml data, a package only in an installed copy
    ("ngcrack.errors", "ngcrack.version", "ngcrack.validation", "ngcrack.specimens"),
    ("ngcrack.problems", "ngcrack.discretization", "ngcrack.sheet_inputs", "ngcrack.tip_inputs"),
    ("ngcrack.physics",),
    ("ngcrack.checks", "ngcrack.result"),
    ("ngcrack.fem",),
    ("ngcrack.models",),
    ("ngcrack.api", "ngcrack.sheet_choice"),  # sheet_choice: the sheet's discretisation for --tol
    ("ngcrack.analysis",),
    ("ngcrack.io",),
    ("ngcrack.studies",),
    ("ngcrack.plotting",),
    ("ngcrack.cli",),
    ("ngcrack", "ngcrack.__main__"),
)
"""The layers of the package, lowest first: a module may import from its own layer (where
the cycle test applies) or a lower one, never a higher one.  A name is a module or a
subpackage with every module in it; the last layer is the facade."""


def _layer(module: str) -> int | None:
    """The index in :data:`LAYERS` of ``module``: that of the longest name that is it or a
    subpackage holding it (the facade ``ngcrack`` holds only itself)."""
    best, index = "", None
    for i, names in enumerate(LAYERS):
        for name in names:
            holds = name != "ngcrack" and module.startswith(name + ".")
            if (module == name or holds) and len(name) >= len(best):
                best, index = name, i
    return index


def _upward(edges) -> list[str]:
    """The imports of ``edges`` that point to a higher layer.  Importing a submodule runs the
    ``__init__`` of its package first, so ``from . import x`` (an edge to the module's own
    package) is not an import of that package's layer."""
    return sorted({f"{a} (layer {_layer(a)}) imports {b} (layer {_layer(b)})" for a, b, _ in edges
                   if a != b and not (MODULES[b].name == "__init__.py" and a.startswith(b + "."))
                   and _layer(b) > _layer(a)})


def test_every_module_has_a_layer():
    assert sorted(m for m in MODULES if _layer(m) is None) == []


def test_layers_point_one_way():
    assert _upward(EDGES) == []


def test_the_layer_check_sees_an_upward_import():
    """The check is not vacuous: the physics importing the command line points up."""
    assert _upward([("ngcrack.physics.law", "ngcrack.cli.main", ["main"])]) == [
        "ngcrack.physics.law (layer 2) imports ngcrack.cli.main (layer 11)"]
    assert _upward([("ngcrack.cli.main", "ngcrack.physics.law", ["PlaneStressLaw"]),
                    ("ngcrack.cli.main", "ngcrack.cli", [])]) == []


@pytest.mark.unit
def test_the_lazy_facade_serves_every_public_name():
    """ngcrack/__init__.py imports a name's module on first use: its table of homes holds exactly
    the public names (but __version__, imported eagerly), each home holds its name, and the
    type-checking imports name the same modules (the import graph reads those)."""
    import ast
    import importlib

    import ngcrack

    homes = vars(ngcrack)["_HOMES"]
    assert set(homes) | {"__version__"} == set(ngcrack.__all__)
    for name, home in homes.items():
        module = importlib.import_module(home, "ngcrack")
        assert getattr(ngcrack, name) is getattr(module, name), name
    tree = ast.parse(Path(ngcrack.__file__).read_text())
    checked = {(("." * node.level) + (node.module or ""), alias.name)
               for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.level
               for alias in node.names if alias.name != "__version__"}
    assert checked == {(home, name) for name, home in homes.items()}
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        ngcrack.nonesuch  # noqa: B018
