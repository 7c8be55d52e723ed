"""The layers of spm_vib import one way, and no module imports itself back through others.

Every ``import`` / ``from ... import`` of every module of the package (at top level and inside
functions, parsed with ``ast``, nothing executed) is an edge of a graph of spm_vib modules. The
description layer (spm_vib.description.*) may import only itself and the base modules; every
module has a layer number and may import only modules of its own layer or below; and the graph
has no cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import spm_vib

PACKAGE = Path(spm_vib.__file__).resolve().parent

#: Lower numbers lie below. A module not listed here fails the test until it is given a layer.
LAYERS: dict[str, int] = {
    "spm_vib.base": 0,
    "spm_vib.numerics": 0,
    "spm_vib.mechanism": 2,
    "spm_vib.sweeps": 8,
    "spm_vib.checks": 8,
    "spm_vib.display": 8,
    "spm_vib.base.errors": 0,
    "spm_vib.base.conventions": 0,
    "spm_vib.base.pose": 0,
    "spm_vib.numerics.screws": 0,
    "spm_vib.base.options": 0,
    "spm_vib.base.finite": 0,
    "spm_vib.numerics.stacked_linalg": 0,
    "spm_vib.display.outputs": 0,
    "spm_vib.numerics.rotations": 0,
    "spm_vib.sweeps.allocator": 0,
    "spm_vib.base.interrupts": 0,  # a Ctrl-C held over imports that would swallow it  # glibc malloc thresholds for the sweeps' chunk arrays
    "spm_vib.numerics.kernels": 0,  # compiled loops (numba): forward kinematics and closure equations
    "spm_vib.description": 1,
    "spm_vib.mechanism.per_mechanism": 1,
    "spm_vib.mechanism.tree_kinematics": 2,  # the stacked forward kinematics of the Pinocchio tree (assembly and kinematics read it)
    "spm_vib.mechanism.assembly": 2,
    "spm_vib.mechanism.kinematics": 3,
    "spm_vib.mechanism.wrench_system": 4,
    "spm_vib.mechanism.dynamics": 5,
    "spm_vib.mechanism.assembly_modes": 5,  # assembly modes (assembly) and the conditioning of the Jacobians (kinematics, wrenches)
    "spm_vib.vibration": 6,
    "spm_vib.checks.pinocchio_reference": 6,
    "spm_vib.mechanism.wrench_derivation": 6,
    "spm_vib.mechanism.loading": 7,
    "spm_vib.vibration.sensitivity": 8,  # rebuilds robots (loading) for design derivatives
    "spm_vib.sweeps.sweep": 8,
    "spm_vib.sweeps.worker_pool": 8,
    "spm_vib.sweeps.transport": 2,  # how a sweep's robot and targets travel to a worker  # the local process pool sweeps keep between calls
    "spm_vib.checks.cross_checks": 8,
    "spm_vib.display.plots": 8,
    "spm_vib.display.viewer": 8,
    "spm_vib.display.urdf_visuals": 7,
    "spm_vib.importers": 9,  # write a robot folder, then load it (loading) and derive its wrenches
    "spm_vib.sweeps.workload": 9,  # estimates a sweep's run time by timing a few poses (sweep)
    "spm_vib.cli.common": 9,
    "spm_vib.cli.design": 9,
    "spm_vib.cli": 10,
    "spm_vib": 11,  # the package's __init__: the public API
}
BASE = {name for name, layer in LAYERS.items() if layer == 0}


def _module_name(path: Path) -> str:
    parts = ["spm_vib", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, name: str) -> set[str]:
    """The spm_vib modules ``path`` imports (relative imports resolved)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {  # ``if TYPE_CHECKING:`` imports are for type checkers, never run
        id(inner)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"
        for inner in ast.walk(node)
    }
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.split(".")[0] == "spm_vib"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "spm_vib":
                continue
            for alias in node.names:  # ``from . import vri`` imports a module
                candidate = f"{target}.{alias.name}"
                found.add(candidate if _exists(candidate) else target)
    return found - {name}


def _exists(module: str) -> bool:
    relative = Path(*module.split(".")[1:])
    return (PACKAGE / relative).with_suffix(".py").is_file() or (PACKAGE / relative / "__init__.py").is_file()


def _graph() -> dict[str, set[str]]:
    return {_module_name(p): _imports(p, _module_name(p)) for p in sorted(PACKAGE.rglob("*.py"))}


def _layer(module: str) -> int:
    while module not in LAYERS:
        assert "." in module, f"{module} has no layer in tests/test_layers.py LAYERS"
        module = module.rpartition(".")[0]
    return LAYERS[module]


def test_every_import_goes_down_or_sideways():
    upward = [
        f"{module} (layer {_layer(module)}) imports {target} (layer {_layer(target)})"
        for module, targets in _graph().items()
        for target in sorted(targets)
        if _layer(target) > _layer(module)
    ]
    assert not upward, "upward imports:\n" + "\n".join(upward)


def test_the_description_imports_only_itself_and_the_base():
    bad = [
        f"{module} imports {target}"
        for module, targets in _graph().items()
        if module.startswith("spm_vib.description")
        for target in sorted(targets)
        if not target.startswith("spm_vib.description") and target not in BASE
    ]
    assert not bad, "\n".join(bad)


def test_no_import_cycle():
    graph = _graph()
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(module: str) -> None:
        state[module] = 1
        path.append(module)
        for target in sorted(graph.get(module, ())):
            if target == "spm_vib" or module == "spm_vib":
                continue  # the package __init__ re-exports; submodules never import it (upward test)
            assert state.get(target) != 1, "import cycle: " + " -> ".join([*path[path.index(target) :], target])
            if target not in state:
                visit(target)
        path.pop()
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module)


def test_the_graph_sees_the_imports():
    """The parser finds known edges (a test of the test)."""
    graph = _graph()
    assert "spm_vib.mechanism.assembly" in graph["spm_vib.mechanism.kinematics"]
    assert "spm_vib.mechanism.kinematics" in graph["spm_vib.mechanism.loading"]
    assert "spm_vib.vibration.vri" in graph["spm_vib.sweeps.sweep"]
    assert "spm_vib.description.spec" in graph["spm_vib.description.mechanism"]


def test_every_subpackage_is_installed():
    """pyproject's explicit package list names every folder of spm_vib with an __init__.py (a
    missing one installs without it: the tests pass from a checkout and fail after pip install)."""
    import tomllib

    repository = Path(__file__).resolve().parents[1]  # the checkout (the package under test may be installed elsewhere)
    listed = set(tomllib.loads((repository / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    source = repository / "spm_vib"
    folders = {".".join(["spm_vib", *init.parent.relative_to(source).parts]) for init in source.rglob("__init__.py")}
    assert folders <= listed, f"not in pyproject [tool.setuptools] packages: {sorted(folders - listed)}"
