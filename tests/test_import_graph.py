"""The packages' seams run one way: every module imports, no import cycle, no forbidden direction.

The graph is read from the source with :mod:`ast`, every ``import`` counted wherever it stands
(inside a function too), so a cycle cannot hide in a late import. An import under ``if
TYPE_CHECKING:`` never runs, so it makes no cycle (a type named back, as the mock's handlers name
its ``Mission``); it still counts as a direction: a side may not even name what it must not import.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("clt_world", "mission_xml", "mock_minecraft", "harness")

#: (importer prefix, imported prefix, why): no module under the first may import one under the second.
FORBIDDEN = (
    ("clt_world", "harness", "the static game is shared by both sides and imports neither"),
    ("clt_world", "mission_xml", "the static game is shared by both sides and imports neither"),
    ("clt_world", "mock_minecraft", "the static game imports no game server"),
    ("mission_xml", "harness", "the mission generator is given the world and the settings, it does not reach back"),
    ("mock_minecraft", "harness", "the mock is a program of its own, which reads only the mission XML"),
    ("mock_minecraft", "mission_xml", "the mock is a program of its own, which reads only the mission XML"),
    ("mock_minecraft", "clt_world", "the mock is a program of its own, which reads only the mission XML"),
    ("harness.construal", "harness.malmo", "construal is pure"),
    ("harness.planning", "harness.malmo", "planning is pure"),
    ("harness.construal", "harness.experiment", "construal is pure"),
    ("harness.planning", "harness.experiment", "planning is pure"),
)
#: The agent reads its observation ranges from the mission it runs, not from the generator's
#: constants; only the wiring that builds its missions (harness.agent.session) names the generator.
AGENT_MAY_BUILD_MISSIONS = {"harness.agent.session"}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def source_modules() -> dict[str, Path]:
    return {module_name(p): p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))}


def _typing_only(tree: ast.AST) -> set[int]:
    """The ids of the nodes under ``if TYPE_CHECKING:``."""
    inside: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            inside.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    return inside


def imported(tree: ast.AST, module: str, is_package: bool, known: set[str], typing: bool = True) -> set[str]:
    """The modules of ours that ``module`` imports (``from a import b`` is ``a.b`` where that is a
    module, else ``a``); ``typing`` False leaves out the imports under ``if TYPE_CHECKING:``."""
    out: set[str] = set()
    package = module if is_package else module.rpartition(".")[0]
    skipped = set() if typing else _typing_only(tree)
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}" if base else anchor
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for name in names:
            while name and name not in known:     # a name inside a module: the module
                name = name.rpartition(".")[0]
            if name and name != module:
                out.add(name)
    return out


def import_graph(typing: bool = True) -> dict[str, set[str]]:
    """module -> the modules of ours it imports (``typing`` False: those that run)."""
    modules = source_modules()
    known = set(modules)
    return {m: imported(ast.parse(p.read_text(encoding="utf-8"), str(p)), m, p.name == "__init__.py", known, typing)
            for m, p in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every strongly connected component of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def under(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    return import_graph()


def test_the_graph_sees_imports_anywhere_in_a_module(tmp_path):
    """The reader itself: a late import, a relative one and one under TYPE_CHECKING all count."""
    src = ("from typing import TYPE_CHECKING\nfrom . import b\nif TYPE_CHECKING:\n    import p.c\n"
           "def f():\n    from p.d import thing\n")
    known = {"p", "p.a", "p.b", "p.c", "p.d"}
    assert imported(ast.parse(src), "p.a", False, known) == {"p.b", "p.c", "p.d"}
    assert imported(ast.parse(src), "p.a", False, known, typing=False) == {"p.b", "p.d"}
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycle():
    assert cycles(import_graph(typing=False)) == []


@pytest.mark.parametrize("importer, imported_prefix, why", FORBIDDEN)
def test_no_forbidden_direction(graph, importer, imported_prefix, why):
    wrong = sorted(f"{m} imports {d}" for m, deps in graph.items() if under(m, importer)
                   for d in deps if under(d, imported_prefix))
    assert wrong == [], why


def test_the_agent_takes_no_constant_from_the_mission_generator(graph):
    wrong = sorted(f"{m} imports {d}" for m, deps in graph.items()
                   if under(m, "harness.agent") and m not in AGENT_MAY_BUILD_MISSIONS
                   for d in deps if under(d, "mission_xml"))
    assert wrong == []


@pytest.mark.parametrize("module", sorted(m for m in source_modules() if not m.endswith("__main__")))
def test_every_module_imports(module):
    importlib.import_module(module)
