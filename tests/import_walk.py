"""The import graph of the shoetrib package, read from the source with `ast`, and its layers as ARCHITECTURE.md
states them: the one walk tests/test_architecture.py checks and examples/architecture/layer_graph.py draws.

Every `import` and `from ... import` statement counts, at module level or inside a function (an import
deferred into a function still runs the other module, and a cycle hidden that way is still one layer
calling back up). A package's own `__init__` run by importing one of its modules is not counted: that
is how every package works and no design choice.
"""

from __future__ import annotations

import ast
import functools
import re
import tomllib
from collections import Counter
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
ARCHITECTURE = REPO_ROOT / "examples" / "architecture" / "ARCHITECTURE.md"
"""The document that states the layers (its table under LAYERS_HEADING) and the imports that still run up
(the list under UPWARD_HEADING)."""
LAYERS_HEADING = "## Layers"
UPWARD_HEADING = "## Imports that run up"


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


def _section(text: str, heading: str) -> str:
    """The lines of one `## ` section of a markdown document, up to the next `## ` heading."""
    lines = text.splitlines()
    try:
        start = lines.index(heading)
    except ValueError:
        raise ValueError(f"no {heading!r} heading in the architecture document") from None
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    return "\n".join(lines[start + 1:end])


def read_layers(text: str) -> list[tuple[str, tuple[str, ...]]]:
    """(layer name, module names) from the document's layer table, bottom layer first.

    A row reads `| name | `module` `package.*` ... | what it does |`: a plain name is that one module,
    `package.*` is the package and every module under it. The longest name that matches places a module.
    """
    layers = []
    for line in _section(text, LAYERS_HEADING).splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) < 2 or not cells[1].startswith("`"):
            continue  # the header and its rule
        layers.append((cells[0], tuple(re.findall(r"`([A-Za-z0-9_.]+(?:\.\*)?)`", cells[1]))))
    return layers


def read_upward_imports(text: str) -> set[tuple[str, str]]:
    """The (importer, imported) pairs the document lists, each as a line `- `a` -> `b`: why`."""
    return set(re.findall(r"^- `([A-Za-z0-9_.]+)` -> `([A-Za-z0-9_.]+)`", _section(text, UPWARD_HEADING), re.M))


def layer_of(module: str, layers: list[tuple[str, tuple[str, ...]]]) -> int | None:
    """The index (0 = bottom) of the layer that places `module` by its longest matching name; None if none."""
    best = None
    for index, (_, names) in enumerate(layers):
        for name in names:
            package = name[:-2] if name.endswith(".*") else None
            matches = module == name if package is None else module == package or module.startswith(package + ".")
            if matches and (best is None or len(name) > best[1]):
                best = (index, len(name))
    return None if best is None else best[0]


def layer_edges(graph: dict[str, set[str]], layers: list[tuple[str, tuple[str, ...]]]) -> Counter:
    """(importing layer, imported layer) -> number of module imports between two different layers."""
    counts = Counter()
    for importer, targets in graph.items():
        for target in targets:
            edge = (layer_of(importer, layers), layer_of(target, layers))
            if edge[0] != edge[1]:
                counts[edge] += 1
    return counts


def upward_imports(graph: dict[str, set[str]], layers: list[tuple[str, tuple[str, ...]]]) -> set[tuple[str, str]]:
    """Every module import from a lower layer into a higher one."""
    return {(importer, target) for importer, targets in graph.items() for target in targets
            if layer_of(target, layers) > layer_of(importer, layers)}
