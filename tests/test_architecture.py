"""The import graph of the shoetrib package, read from the source with `ast`: no cycles where we ended them,
and the default cache folder written in one module only.

Every `import` and `from ... import` statement counts, at module level or inside a function (an import
deferred into a function still runs the other module, and a cycle hidden that way is still one layer
calling back up). A package's own `__init__` run by importing one of its modules is not counted: that
is how every package works and no design choice.
"""

from __future__ import annotations

import ast
import functools
import tomllib
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]

ENDED_CYCLES = (
    ("shoetrib.executors", "shoetrib.study"),
    ("shoetrib.diagnosis.model", "shoetrib.diagnosis.multiscale_model"),
    ("shoetrib.plugins.studies.micro_sweep", "shoetrib.plugins.studies.micro_contact"),
)
"""Pairs of modules that imported each other (directly or through others) and must never again."""

FOLDERS_MODULE = "shoetrib.results.folders"
"""The one module that spells the default results and cache folders."""

FOLDER_LITERALS = ("shoetrib-results", "cache")


def package_modules() -> dict[str, Path]:
    """Module name -> source file, for every module of the installed package layout in pyproject.toml."""
    setuptools = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapping = setuptools["package-dir"]
    modules = {}
    for package, folder in mapping.items():
        for source in (REPO_ROOT / folder).rglob("*.py"):
            parts = list(source.relative_to(REPO_ROOT / folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            name = ".".join([package, *parts])
            if any(other != package and len(other) > len(package) and name.startswith(other + ".")
                   for other in mapping):
                continue  # a folder mapped on its own (shoetrib/plugins would shadow plugins/)
            modules[name] = source
    return modules


@functools.lru_cache(maxsize=None)
def parsed(source: Path) -> ast.Module:
    """The syntax tree of one source file, parsed once for all tests of this module."""
    return ast.parse(source.read_text(encoding="utf-8"), filename=str(source))


def imported_modules(name: str, source: Path, modules: dict[str, Path]) -> set[str]:
    """The package modules one module imports, by any import statement anywhere in its source."""
    tree = parsed(source)
    is_package = source.name == "__init__.py"
    targets = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = name.split(".")
                anchor = anchor[:len(anchor) - node.level + (1 if is_package else 0)]
                base = ".".join([*anchor, *([node.module] if node.module else [])])
            else:
                base = node.module
            for alias in node.names:
                # `from a import b` imports module a.b when there is one, else a name defined in a
                targets.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base)
    return {_nearest_module(target, modules) for target in targets} - {None, name}


def _nearest_module(target: str, modules: dict[str, Path]) -> str | None:
    while target and target not in modules:
        target = target.rpartition(".")[0]
    return target or None


def import_graph() -> dict[str, set[str]]:
    modules = package_modules()
    return {name: imported_modules(name, source, modules) for name, source in modules.items()}


def strongly_connected(graph: dict[str, set[str]]) -> list[set[str]]:
    """Tarjan's strongly connected components with more than one module: each one is an import cycle."""
    index, low, on_stack, stack, components = {}, {}, set(), [], []
    counter = 0

    def visit(start: str) -> None:  # iterative, so a deep graph cannot hit the recursion limit
        nonlocal counter
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = set()
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.add(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        components.append(component)
            elif child not in index:
                index[child] = low[child] = counter
                counter += 1
                stack.append(child)
                on_stack.add(child)
                work.append((child, iter(sorted(graph[child]))))
            elif child in on_stack:
                low[node] = min(low[node], index[child])

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return components


def test_the_graph_walk_sees_imports_of_every_kind():
    """The walk itself: module-level, function-level, relative and `from package import module` imports."""
    graph = import_graph()
    assert "shoetrib.config" in graph["shoetrib.study"]  # module level
    assert "shoetrib.executors" in graph["shoetrib.study"]  # inside a function
    assert "shoetrib.plugins.materials.elastic" in graph["shoetrib.plugins.materials"]  # from . import x
    assert "shoetrib.kernels.viscoelastic" in graph["shoetrib.plugins.materials.prony"]  # mapped folder
    # A cycle planted in a copy of the graph is found (the check below can fail).
    planted = {name: set(targets) for name, targets in graph.items()}
    planted["shoetrib.config"].add("shoetrib.study")
    assert any({"shoetrib.config", "shoetrib.study"} <= cycle for cycle in strongly_connected(planted))


def test_no_import_cycle_through_the_modules_whose_cycles_were_ended():
    cycles = strongly_connected(import_graph())
    for pair in ENDED_CYCLES:
        touching = [sorted(cycle) for cycle in cycles if cycle & set(pair)]
        assert not touching, f"an import cycle runs through {pair}: {touching}"


def folder_literals(source: Path) -> list[tuple[int, str]]:
    """(line, text) of every string value in `source` that spells a default folder (docstrings and help
    text that mention one in a sentence are not values and do not count)."""
    tree = parsed(source)
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str)
            and (node.value in FOLDER_LITERALS or node.value.startswith(tuple(f"{x}/" for x in FOLDER_LITERALS)))]


def test_default_folders_are_spelled_in_one_module():
    modules = package_modules()
    # The scan finds the spellings where they belong (so it can find them anywhere else).
    assert {text for _, text in folder_literals(modules[FOLDERS_MODULE])} == set(FOLDER_LITERALS)
    found = [f"{name}:{line}: {text!r}" for name, source in sorted(modules.items()) if name != FOLDERS_MODULE
             for line, text in folder_literals(source)]
    assert not found, f"default folder spelled outside {FOLDERS_MODULE} (use it instead):\n" + "\n".join(found)
