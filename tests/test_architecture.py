"""The layout's rules (docs/architecture.md), read from the sources' module-level imports:
layers import only downward, the runtime never imports the generator, and no two modules
import each other round a circle."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
#: The runtime's layers, lowest first: a module may import its own layer and those below.
LAYERS = ("kernels", "lookup", "surfaces", "aero", "aeroelastic", "interop", "cli")
#: Modules of the package's top level that every layer may use (no imports of their own
#: from the layers): version, input checks, memory and thread helpers.
SHARED = {"_version", "_validate", "_memory", "_threads", "_parallel", "_compiled_cache", "_data"}


def _module(path: Path) -> str:
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """The package modules imported at module level (not inside functions: those are
    loaded on use, the way to keep a heavy or higher module out of an import)."""
    tree = ast.parse(path.read_text())
    found = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return {name for name in found if name.split(".")[0] in ("houbolt_tables", "tablegen")}


def _graph() -> dict[str, set[str]]:
    files = [*REPO.glob("houbolt_tables/**/*.py"), *REPO.glob("tablegen/**/*.py")]
    modules = {_module(path): path for path in files}
    return {name: {m for m in _imports(path) if m in modules and m != name}
            for name, path in modules.items()}  # fmt: skip


GRAPH = _graph()


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if parts[0] != "houbolt_tables" or len(parts) < 2 or parts[1] in SHARED:
        return None
    return LAYERS.index(parts[1]) if parts[1] in LAYERS else None


def test_the_runtime_never_imports_the_generator():
    bad = sorted(
        (m, i) for m, deps in GRAPH.items() if m.startswith("houbolt_tables")
        for i in deps if i.startswith("tablegen")
    )  # fmt: skip
    assert not bad


@pytest.mark.parametrize("module", sorted(m for m in GRAPH if _layer(m) is not None))
def test_layers_import_only_downward(module):
    mine = _layer(module)
    upward = sorted(i for i in GRAPH[module] if (_layer(i) or -1) > mine)
    assert not upward, f"{module} imports {upward} from a higher layer"


def test_no_import_circles():
    """A depth-first search for a cycle among the module-level imports (a package's
    __init__ importing its own modules is not one: they do not import it back)."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(GRAPH[node]):
            if nxt.startswith(node + "."):
                continue  # a package importing its own submodule
            if state.get(nxt) == 1 and not node.startswith(nxt + "."):
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(GRAPH):
        if node not in state and (cycle := visit(node)):
            pytest.fail(" -> ".join(cycle))
