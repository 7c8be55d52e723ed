"""The layers of spm_vib import one way, and no module imports itself back through others.

Every ``import`` / ``from ... import`` of every module of the package (at top level and inside
functions, parsed with ``ast``, nothing executed) is an edge of a graph of spm_vib modules.
Every module lives in one of the packages of :data:`PACKAGE_ORDER`, which lists them from the
bottom up; a module may import modules of its own package or of packages below it. The
description (spm_vib.description.*) may import only itself and spm_vib.base; and the graph has
no cycle, not even through imports made only for type checkers.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

#: The package's source in this checkout (an installed copy also holds spm_vib.robots, the
#: bundled robots' data, which pyproject maps in from robots/ and which holds no code).
PACKAGE = Path(__file__).resolve().parents[1] / "spm_vib"

#: The packages of spm_vib from the bottom up: a module may import modules of its own package
#: or of a package below it, never above. A package not listed here fails the test until it
#: is given its place.
PACKAGE_ORDER: tuple[str, ...] = (
    "base",  # the exception tree, conventions and the Pinocchio boundary, poses, argument checks
    "numerics",  # compiled kernels (numba), stacked linear algebra, rotations, screws
    "description",  # spec format, URDF + spec -> Mechanism, the parametric builder
    "mechanism",  # tree kinematics, assembly, chain kinematics, wrench systems, dynamics, loading
    "vibration",  # M, K, C, modes, responses, the VRI and the designer outputs
    "checks",  # the cross-checks and the independent Pinocchio references
    "sweeps",  # sweeps over poses and designs, the kept worker pool, transport, workload
    "importers",  # robots from other formats, written as a robot folder and loaded
    "display",  # viewer, plots, URDF visuals, output files
    "cli",  # the spm-vib command line
)
#: The package's own ``__init__`` (the public API) lies above every package.
TOP = len(PACKAGE_ORDER)


def _module_name(path: Path) -> str:
    parts = ["spm_vib", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _source(node: ast.ImportFrom, name: str, path: Path) -> str:
    """The absolute module a ``from ... import`` of module ``name`` (file ``path``) imports from."""
    if not node.level:
        return node.module or ""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    base = package.split(".")
    return ".".join(base[: len(base) - node.level + 1] + ([node.module] if node.module else []))


def _imports(path: Path, name: str, typing_too: bool = False) -> set[str]:
    """The spm_vib modules ``path`` imports (relative imports resolved); with ``typing_too``
    also those imported only under ``if TYPE_CHECKING:``."""
    found = set()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {  # ``if TYPE_CHECKING:`` imports are for type checkers, never run
        id(inner)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"
        for inner in ast.walk(node)
    }
    for node in ast.walk(tree):
        if id(node) in typing_only and not typing_too:
            continue
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.split(".")[0] == "spm_vib"}
        elif isinstance(node, ast.ImportFrom):
            target = _source(node, name, path)
            if target.split(".")[0] != "spm_vib":
                continue
            for alias in node.names:  # ``from . import vri`` imports a module
                candidate = f"{target}.{alias.name}"
                found.add(candidate if _exists(candidate) else target)
    return found - {name}


def _exists(module: str) -> bool:
    relative = Path(*module.split(".")[1:])
    return (PACKAGE / relative).with_suffix(".py").is_file() or (PACKAGE / relative / "__init__.py").is_file()


@functools.cache  # every test reads the same files: parse them once
def _graph(typing_too: bool = False) -> dict[str, set[str]]:
    return {_module_name(p): _imports(p, _module_name(p), typing_too) for p in sorted(PACKAGE.rglob("*.py"))}


def _package(module: str) -> str:
    """The package of ``module`` below spm_vib (``""`` for spm_vib's own ``__init__``)."""
    parts = module.split(".")
    assert parts[0] == "spm_vib" and (len(parts) == 1 or len(parts) > 2 or parts[1] in PACKAGE_ORDER), f"{module}: every module lives in a package"
    return parts[1] if len(parts) > 1 else ""


def _layer(module: str) -> int:
    package = _package(module)
    if not package:
        return TOP
    assert package in PACKAGE_ORDER, f"package spm_vib.{package} has no place in tests/test_layers.py PACKAGE_ORDER"
    return PACKAGE_ORDER.index(package)


def test_every_module_lives_in_a_listed_package():
    """No module sits at the top level beside the packages (only ``__init__``), and every
    package has its place in the order."""
    loose = sorted(p.name for p in PACKAGE.glob("*.py") if p.name != "__init__.py")
    assert not loose, f"modules outside a package: {loose}"
    folders = sorted(p.parent.name for p in PACKAGE.glob("*/__init__.py"))
    assert sorted(PACKAGE_ORDER) == folders, f"packages {folders} against PACKAGE_ORDER {sorted(PACKAGE_ORDER)}"


def _upward(graph: dict[str, set[str]]) -> list[str]:
    return [
        f"{module} (layer {_layer(module)}) imports {target} (layer {_layer(target)})"
        for module, targets in graph.items()
        for target in sorted(targets)
        if _layer(target) > _layer(module)
    ]


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One import cycle of ``graph`` as its modules in order (the first repeated), or []."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(module: str) -> list[str]:
        state[module] = 1
        path.append(module)
        for target in sorted(graph.get(module, ())):
            if target == "spm_vib" or module == "spm_vib":
                continue  # the package __init__ re-exports; submodules never import it (upward test)
            if state.get(target) == 1:
                return [*path[path.index(target) :], target]
            if target not in state and (found := visit(target)):
                return found
        path.pop()
        state[module] = 2
        return []

    for module in sorted(graph):
        if module not in state and (found := visit(module)):
            return found
    return []


def test_every_import_goes_down_or_sideways():
    upward = _upward(_graph())
    assert not upward, "upward imports:\n" + "\n".join(upward)


def test_the_description_imports_only_itself_and_the_base():
    """The description layer reads files and builds the Pinocchio model; it uses no numerics."""
    bad = [
        f"{module} imports {target}"
        for module, targets in _graph().items()
        if _package(module) == "description"
        for target in sorted(targets)
        if _package(target) not in {"description", "base"}
    ]
    assert not bad, "\n".join(bad)


def test_no_import_cycle():
    """Not even through imports made only for type checkers."""
    cycle = _cycle(_graph(typing_too=True))
    assert not cycle, "import cycle: " + " -> ".join(cycle)


def test_the_checks_catch_an_upward_import_and_a_cycle():
    """A test of the tests: an upward edge and a two-module cycle are found."""
    upward = {"spm_vib.base.errors": {"spm_vib.cli.app"}, "spm_vib.cli.app": set()}
    assert _upward(upward) == ["spm_vib.base.errors (layer 0) imports spm_vib.cli.app (layer 9)"]
    looped = {"spm_vib.description.spec": {"spm_vib.description.plausibility"}, "spm_vib.description.plausibility": {"spm_vib.description.spec"}}
    assert _cycle(looped) == ["spm_vib.description.plausibility", "spm_vib.description.spec", "spm_vib.description.plausibility"]


def _imported_names(tree: ast.Module) -> set[str]:
    """Names a module binds by ``from spm_vib... import`` (relative or absolute) at its top level."""
    return {
        alias.asname or alias.name
        for node in tree.body
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").split(".")[0] == "spm_vib")
        for alias in node.names
    }


def _import_time_mutations(tree: ast.Module) -> list[str]:
    """Top-level statements that change an object imported from another spm_vib module (a
    registry filled at import time, such as ``HOOKS.update(...)`` or ``HOOKS["x"] = f``)."""
    imported = _imported_names(tree)

    def base(node: ast.expr) -> str | None:
        while isinstance(node, (ast.Attribute, ast.Subscript)):
            node = node.value
        return node.id if isinstance(node, ast.Name) else None

    found = []
    for node in tree.body:
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call) and isinstance(node.value.func, ast.Attribute):
            if base(node.value.func) in imported:
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, (ast.Attribute, ast.Subscript)) and base(t) in imported for t in targets):
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
    return found


def test_no_import_time_hook_table():
    """No module fills another module's table when it is imported, so that a lower layer could
    call a higher one through it: layers call down, by import."""
    found = {_module_name(p): m for p in sorted(PACKAGE.rglob("*.py")) if (m := _import_time_mutations(ast.parse(p.read_text(encoding="utf-8"))))}
    assert not found, f"import-time changes of imported objects: {found}"
    planted = ast.parse("from ..description.mechanism import HOOKS\nHOOKS.update(home=f)\nHOOKS['x'] = g\n")
    assert _import_time_mutations(planted) == ["line 2: HOOKS.update(home=f)", "line 3: HOOKS['x'] = g"]


def _private_imports(tree: ast.Module, name: str, path: Path) -> list[str]:
    """``from <another spm_vib module> import _name`` statements of a module (dunders aside)."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            continue
        source = _source(node, name, path)
        if source.split(".")[0] != "spm_vib" or source == name:
            continue
        found += [f"line {node.lineno}: {alias.name} from {source}" for alias in node.names if alias.name.startswith("_") and not alias.name.startswith("__")]
    return found


def test_no_private_name_is_imported_across_modules():
    """A helper two modules use is public in the lower one: no module imports another's ``_name``."""
    found = {_module_name(p): m for p in sorted(PACKAGE.rglob("*.py")) if (m := _private_imports(ast.parse(p.read_text(encoding="utf-8")), _module_name(p), p))}
    assert not found, f"private names imported across modules: {found}"
    planted = ast.parse("from .common import _load, parse_pose\nfrom ..base import errors\n")
    assert _private_imports(planted, "spm_vib.cli.design", Path("design.py")) == ["line 1: _load from spm_vib.cli.common"]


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


def test_no_module_reads_a_pools_private_state():
    """No module of spm_vib reads ``._processes`` or ``._broken`` (``concurrent.futures``'
    private process table and broken flag): whether a pool is alive or broken is asked of
    public objects. Checked on the parsed source (Attribute nodes), and the check on a line
    that does read them (a test of the test)."""
    private = {"_processes", "_broken"}

    def reads(tree: ast.AST) -> list[str]:
        return [f"line {node.lineno}: .{node.attr}" for node in ast.walk(tree) if isinstance(node, ast.Attribute) and node.attr in private]

    assert reads(ast.parse("alive = executor._processes\nbroken = getattr(pool, 'x') or pool._broken")) == ["line 1: ._processes", "line 2: ._broken"]
    found = {str(p.relative_to(PACKAGE)): reads(ast.parse(p.read_text(encoding="utf-8"))) for p in sorted(PACKAGE.rglob("*.py"))}
    assert not {path: lines for path, lines in found.items() if lines}
