"""The import graph of the shoetrib package (the walk in import_walk.py): no import cycle anywhere, imports
only downward through the layers ARCHITECTURE.md states (the listed exceptions apart), plugins written
against the public API only, the report page knowing no study kind, and the default cache folder written
in one module only.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from import_walk import (ARCHITECTURE, REPO_ROOT, import_graph, imported_modules, layer_edges, layer_of,
                         package_modules, parsed, read_layers, read_upward_imports, strongly_connected, upward_imports)

ENDED_CYCLES = (
    ("shoetrib.runner.executors", "shoetrib.runner.study"),
    ("shoetrib.diagnosis.model", "shoetrib.diagnosis.multiscale_model"),
    ("shoetrib.studies.micro_sweep", "shoetrib.studies.micro_contact"),
)
"""Pairs of modules that imported each other (directly or through others) and must never again."""

PUBLIC_API = "shoetrib.api"
"""The one core module a plugin may import."""

PLUGINS = "shoetrib.plugins"
STUDY_KINDS = "shoetrib.studies"
"""The built-in study kinds: core modules (they drive the solvers, the registry and the results), registered
through the same entry point as a third-party study kind."""
FORMER_STUDY_KINDS_FOLDER = REPO_ROOT / "plugins" / "studies"
"""Where the study kinds lived as plugins, outside the public-API rule; nothing may come back there."""

TEMPLATE_SOURCE = REPO_ROOT / "examples" / "plugin_template" / "src"
"""The third-party plugin template, which must need nothing but the public API."""

CROSS_PLUGIN_IMPORTS = {
    # The Persson mechanism evaluates the floor's own spectrum: it reads the built-in surfaces' parameters.
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces"),
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces.measured"),
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces.sawtooth"),
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces.self_affine"),
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces.sinusoid"),
    ("shoetrib.plugins.mechanisms.persson_surfaces", "shoetrib.plugins.surfaces.statistics"),
    # Presets name the stylus radius a sawtooth profile is measured with, and the material families.
    ("shoetrib.plugins.presets", "shoetrib.plugins.surfaces.sawtooth"),
    ("shoetrib.plugins.presets", "shoetrib.plugins.materials.families"),
}
"""Imports from one built-in plugin package into another: plugin-to-plugin, not into the core, but each is a
coupling a third-party plugin could not have, so each is listed here with its reason. Imports between the
modules of one built-in plugin package (`surfaces.sawtooth` -> `surfaces.base`) are that plugin's own business."""

FOLDERS_MODULE = "shoetrib.results.folders"
"""The one module that spells the default results and cache folders."""

FOLDER_LITERALS = ("shoetrib-results", "cache")


def test_the_graph_walk_sees_imports_of_every_kind():
    """The walk itself: module-level, function-level, relative and `from package import module` imports."""
    graph = import_graph()
    assert "shoetrib.inputs.config" in graph["shoetrib.runner.study"]  # module level
    assert "shoetrib.runner.executors" in graph["shoetrib.runner.study"]  # inside a function
    assert "shoetrib.plugins.materials.elastic" in graph["shoetrib.plugins.materials"]  # from . import x
    assert "shoetrib.kernels.status" in graph["shoetrib.explicit.checks"]  # mapped folder
    # A cycle planted in a copy of the graph is found (the check below can fail).
    planted = {name: set(targets) for name, targets in graph.items()}
    planted["shoetrib.inputs.config"].add("shoetrib.runner.study")
    assert any({"shoetrib.inputs.config", "shoetrib.runner.study"} <= cycle for cycle in strongly_connected(planted))


def test_no_import_cycle_through_the_modules_whose_cycles_were_ended():
    cycles = strongly_connected(import_graph())
    for pair in ENDED_CYCLES:
        touching = [sorted(cycle) for cycle in cycles if cycle & set(pair)]
        assert not touching, f"an import cycle runs through {pair}: {touching}"


def test_no_import_cycle_anywhere_in_the_package():
    cycles = strongly_connected(import_graph())
    assert not cycles, "import cycles:\n" + "\n".join(" <-> ".join(sorted(cycle)) for cycle in cycles)


def _plugin_package(name: str) -> str:
    """`shoetrib.plugins.surfaces` for any module of that package; a top-level plugin module is its own."""
    return ".".join(name.split(".")[:3])


def _is_core(name: str) -> bool:
    return name != PLUGINS and not name.startswith(PLUGINS + ".")


def template_modules() -> dict[str, Path]:
    """Module name -> source file of the plugin template's package (its source tree, not a build copy)."""
    modules = {}
    for source in TEMPLATE_SOURCE.rglob("*.py"):
        parts = list(source.relative_to(TEMPLATE_SOURCE).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = source
    return modules


def public_api_breaches(graph: dict[str, set[str]], template: dict[str, set[str]]) -> list[str]:
    """`importer -> imported` for every plugin import the public-API rule refuses: a core module other
    than the API (built-in plugins and the template), a built-in plugin module from the template, and an
    unlisted import from one built-in plugin package into another."""
    breaches = []
    for name, targets in sorted(graph.items()):
        if _is_core(name):
            continue
        for target in sorted(targets):
            if _is_core(target):
                if target != PUBLIC_API:
                    breaches.append(f"{name} -> {target}")
            elif _plugin_package(target) not in (_plugin_package(name), PLUGINS) \
                    and (name, target) not in CROSS_PLUGIN_IMPORTS:
                breaches.append(f"{name} -> {target} (another built-in plugin package)")
    for name, targets in sorted(template.items()):
        breaches += [f"{name} -> {target}" for target in sorted(targets) if target != PUBLIC_API]
    return breaches


def _template_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """The package modules (and shoetrib modules) the template imports, by the same walk."""
    own = template_modules()
    known = {**modules, **own}
    return {name: imported_modules(name, source, known) - set(own) for name, source in own.items()}


def test_plugins_import_the_core_only_through_the_public_api():
    modules = package_modules()
    graph = import_graph()
    template = _template_graph(modules)
    assert template, f"no template sources found under {TEMPLATE_SOURCE}"
    # The rule finds a breach where there is one (so an empty list below means something).
    planted = {name: set(targets) for name, targets in graph.items()}
    planted["shoetrib.plugins.wear.archard"].add("shoetrib.foundation.records")
    planted["shoetrib.plugins.wear.archard"].add("shoetrib.plugins.surfaces.base")
    planted_template = {name: targets | {"shoetrib.contracts.mechanism"} for name, targets in template.items()}
    found = public_api_breaches(planted, planted_template)
    assert "shoetrib.plugins.wear.archard -> shoetrib.foundation.records" in found
    assert any(b.startswith("shoetrib.plugins.wear.archard -> shoetrib.plugins.surfaces.base") for b in found)
    assert any(b.endswith("-> shoetrib.contracts.mechanism") and not b.startswith(PLUGINS) for b in found)
    breaches = public_api_breaches(graph, template)
    assert not breaches, f"plugins importing the core other than through {PUBLIC_API}:\n" + "\n".join(breaches)


def test_the_study_kinds_live_in_the_core_and_register_through_the_entry_point():
    # The kinds moved out of plugins/ (where they were the one package outside the public-API rule): no
    # module is left there or may come back, and the package is installed and registered from the core.
    left = sorted(str(p.relative_to(FORMER_STUDY_KINDS_FOLDER)) for p in FORMER_STUDY_KINDS_FOLDER.rglob("*.py"))
    assert not left, f"modules under plugins/studies/ again (study kinds belong in shoetrib/studies/): {left}"
    modules = package_modules()
    assert STUDY_KINDS in modules and f"{STUDY_KINDS}.shoe_cof" in modules
    assert not [name for name in modules if name.startswith(f"{PLUGINS}.studies")]
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())
    assert project["project"]["entry-points"]["shoetrib"]["studies"] == STUDY_KINDS
    # A third-party kind registers through the same entry-point group; the built-in ones arrive through it too.
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    registry = PluginRegistry.default()
    kinds = [registry.registered(PluginKind.STUDY_KIND, name) for name in registry.names(PluginKind.STUDY_KIND)]
    assert {"shoe-cof", "micro-sweep", "wear"} <= {p.record.name for p in kinds}
    assert {p.module for p in kinds if p.distribution == "shoetrib"} == {STUDY_KINDS}


def test_the_public_api_is_core_only_and_every_listed_name_resolves():
    graph = import_graph()
    assert not [t for t in graph[PUBLIC_API] if not _is_core(t)], "the public API imports a plugin module"
    api = importlib.import_module(PUBLIC_API)
    assert len(api.__all__) == len(set(api.__all__)), "a name listed twice in __all__"
    unresolved = [name for name in api.__all__ if not hasattr(api, name)]
    assert not unresolved, f"listed in {PUBLIC_API}.__all__ but not defined there: {unresolved}"
    # Every name the module imports for re-export is listed (the list is the whole public surface).
    imported = {alias.asname or alias.name for node in parsed(package_modules()[PUBLIC_API]).body
                if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("shoetrib.")
                for alias in node.names}
    assert imported <= set(api.__all__), f"imported but not public: {sorted(imported - set(api.__all__))}"
    # The Warp names are looked up by module name on first use, an edge the walk cannot see: that module and
    # all it imports must stay clear of plugins and of the API, or the lookup would close a cycle.
    reached, todo = set(), [api._WARP_MODULE]
    while todo:
        name = todo.pop()
        if name not in reached:
            reached.add(name)
            todo += graph[name]
    assert PUBLIC_API not in reached and all(_is_core(name) for name in reached), sorted(reached)


def test_importing_the_public_api_starts_no_heavy_library():
    # A mechanism, surface or wear plugin imports the API and must not pay for Warp, HDF5 or plotting
    # (a fresh interpreter, since this test process may have loaded them already).
    heavy = ("warp", "h5py", "matplotlib", "dask")
    probe = f"import sys, {PUBLIC_API}; print([m for m in {heavy!r} if m in sys.modules])"
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]", result.stdout + result.stderr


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


REPORT_PAGE = "shoetrib.report.page"
"""The report page: it draws any study kind's figures through the kind's record, so it may know none by name."""


def _reached(graph: dict[str, set[str]], start: str) -> set[str]:
    """Every module `start` imports, directly or through others."""
    reached, todo = set(), [start]
    while todo:
        name = todo.pop()
        if name not in reached:
            reached.add(name)
            todo += graph[name]
    return reached - {start}


def _study_kind_modules(reached: set[str]) -> list[str]:
    return sorted(name for name in reached if name == STUDY_KINDS or name.startswith(STUDY_KINDS + "."))


def test_the_report_page_knows_no_study_kind():
    graph = import_graph()
    # The check finds a study-kind import where there is one, also through another module.
    planted = {name: set(targets) for name, targets in graph.items()}
    planted["shoetrib.report.material_figures"].add(f"{STUDY_KINDS}.wear")
    assert f"{STUDY_KINDS}.wear" in _study_kind_modules(_reached(planted, REPORT_PAGE))
    assert not _study_kind_modules(_reached(graph, REPORT_PAGE)), "the report page imports a study kind"
    # Nor does it spell a kind's name (a branch on `kind == "wear"` needs no import).
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    registry = PluginRegistry.default()
    built_in = {p.record.name for p in registry.plugins(PluginKind.STUDY_KIND) if p.module == STUDY_KINDS}
    assert {"wear", "shoe-cof", "micro-contact"} <= built_in
    strings = {node.value for node in ast.walk(parsed(package_modules()[REPORT_PAGE]))
               if isinstance(node, ast.Constant) and isinstance(node.value, str)}
    spelled = sorted(name for name in built_in if any(name in text for text in strings))
    assert not spelled, f"{REPORT_PAGE} names built-in study kinds: {spelled}"


def test_imports_run_down_the_layers_the_architecture_document_states():
    text = ARCHITECTURE.read_text(encoding="utf-8")
    layers, listed = read_layers(text), read_upward_imports(text)
    names = [name for _, names in layers for name in names]
    assert len(layers) >= 10 and layers[0][0] == "kernels" and layers[-1][0] == "plugins", [n for n, _ in layers]
    assert len(names) == len(set(names)), "a module named in two layers of the table"
    graph = import_graph()
    unplaced = sorted(name for name in graph if layer_of(name, layers) is None)
    assert not unplaced, f"modules in no layer of {ARCHITECTURE.name} (add each to its layer's row):\n" + "\n".join(unplaced)
    stale = sorted(name for name in names if name.removesuffix(".*") not in graph)
    assert not stale, f"{ARCHITECTURE.name} names modules that do not exist: {stale}"
    # The check finds an import that runs up (a solver importing a study kind), so the comparison below can fail.
    planted = {name: set(targets) for name, targets in graph.items()}
    planted["shoetrib.micro.driver"].add("shoetrib.studies.micro_sweep")
    assert ("shoetrib.micro.driver", "shoetrib.studies.micro_sweep") in upward_imports(planted, layers)
    assert layer_edges(planted, layers)[(layer_of("shoetrib.micro.driver", layers),
                                         layer_of("shoetrib.studies", layers))] == 1
    found = upward_imports(graph, layers)
    unlisted = sorted(found - listed)
    assert not unlisted, (f"imports that run up the layers, not listed in {ARCHITECTURE.name} with their reason:\n"
                          + "\n".join(f"{a} -> {b}" for a, b in unlisted))
    gone = sorted(listed - found)
    assert not gone, (f"listed in {ARCHITECTURE.name} as running up, but no longer imported (take them off "
                      "the list):\n" + "\n".join(f"{a} -> {b}" for a, b in gone))



ENTRY_MODULES = {"__init__.py", "api.py", "cli.py"}
"""The only modules directly under shoetrib/: the package, the public plugin API and the command line. Every
other module lives in a package whose name says its layer."""


def test_no_loose_module_sits_directly_under_the_package():
    loose = sorted(p.name for p in (REPO_ROOT / "shoetrib").glob("*.py") if p.name not in ENTRY_MODULES)
    assert not loose, f"modules directly under shoetrib/ (move each into the package of its layer): {loose}"
    # Each package is in one layer: none is split over two rows of the table by its module names.
    layers = read_layers(ARCHITECTURE.read_text(encoding="utf-8"))
    split = sorted(name for _, names in layers for name in names
                   if not name.endswith(".*") and name != "shoetrib" and name.count(".") > 1)
    assert not split, f"modules placed one by one rather than by their package: {split}"


KERNEL_TWINS = (
    ("contact2d", "contact3d"),        # frictionless penalty contact with the rigid floor
    ("plate2d", "last3d"),             # the rigid top that drives the top nodes: a plate in 2-D, the last in 3-D
    ("integrate2d", "integrate3d"),    # the central-difference update
    ("reductions2d", "reductions3d"),  # the per-step sums and their ledger
    ("element_quad", "element_hex"),   # element forces, named by the element's shape
)
"""The kernel modules that come as a 2-D and a 3-D version, (2-D, 3-D) in each pair."""

DIMENSION_OF_ELEMENT = {"element_quad": "2d", "element_hex": "3d"}

FORMER_TWIN_NAMES = ("contact_floor", "contact_rigid", "boundary_plate", "rigid_last", "integrate", "reductions")
"""The twins' names before they said their dimension; none may come back."""


def test_the_kernel_twins_say_their_dimension_in_their_name():
    kernels = {name.removeprefix("shoetrib.kernels.") for name in package_modules()
               if name.startswith("shoetrib.kernels.")}
    missing = sorted(name for pair in KERNEL_TWINS for name in pair if name not in kernels)
    assert not missing, f"kernel twins listed here but not in kernels/: {missing}"
    for pair in KERNEL_TWINS:
        said = tuple(DIMENSION_OF_ELEMENT.get(name, name[-2:]) for name in pair)
        assert said == ("2d", "3d"), f"the twins {pair} do not say 2-D and 3-D in their names"
    back = sorted(set(FORMER_TWIN_NAMES) & kernels)
    assert not back, f"kernel modules whose names do not say their dimension (2-D or 3-D twin): {back}"


LAYER_GRAPH_SCRIPT = REPO_ROOT / "examples" / "architecture" / "layer_graph.py"
"""The script that draws ARCHITECTURE.md's picture from the same walk (it imports import_walk, copies nothing)."""


def test_the_architecture_picture_is_drawn_from_this_walk_and_this_document():
    # The graph data the picture is drawn from, regenerated (the image itself is not redrawn here): the
    # document's layers, every module counted once, and the same layer-to-layer counts as the check above.
    spec = importlib.util.spec_from_file_location("layer_graph", LAYER_GRAPH_SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    names, edges, sizes = script.graph_data()
    text = ARCHITECTURE.read_text(encoding="utf-8")
    layers, graph = read_layers(text), import_graph()
    assert names == [name for name, _ in layers]
    assert sum(sizes) == len(graph) and all(sizes), dict(zip(names, sizes))
    assert edges == layer_edges(graph, layers)
    upward = sum(number for (importer, imported), number in edges.items() if imported > importer)
    assert upward == len(read_upward_imports(text))
    assert (REPO_ROOT / "examples" / "architecture" / "layer_graph.png").stat().st_size < 300_000
    assert "](layer_graph.png)" in text and (ARCHITECTURE.parent / "layer_graph.png").exists()  # shown beside it


GAIT_MODULE = "shoetrib.inputs.gait"
"""The one module that declares the gait quantities (key, unit, meaning, range) for every table and column."""

HEEL_SOLVER_SOURCE = REPO_ROOT / "shoetrib" / "solid3d" / "heel.py"


def gait_declarations(tree: ast.Module, keys: set[str]) -> list[tuple[int, str, str]]:
    """(line, constructor, key) of every constructor call in `tree` that declares a gait key: a call of a class
    (`Field`, `Column`, `Parameter`, `GaitQuantity`, ...) with the key as its first argument or as `key=` /
    `name=`. An error naming the key (`InputError(..., key="speed_m_s")`) reports it and declares nothing."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        callee = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
        if not callee[:1].isupper() or callee.endswith(("Error", "Warning")):
            continue
        named = [node.args[0]] if node.args else []
        named += [keyword.value for keyword in node.keywords if keyword.arg in ("key", "name")]
        found += [(node.lineno, callee, value.value) for value in named
                  if isinstance(value, ast.Constant) and value.value in keys]
    return found


def test_each_gait_key_is_declared_in_one_module():
    from shoetrib.inputs.gait import GAIT_BY_KEY

    keys = set(GAIT_BY_KEY)
    assert keys == {"normal_force_n", "speed_m_s", "angle_deg", "lateral_angle_deg", "temperature_c"}
    # The scan finds a declaration where there is one, and passes over an error that names the key.
    planted = ast.parse('Field("speed_m_s", NUMBER, "sliding speed", bounds=(0.0, 10.0))\n'
                        'config.Column(name="angle_deg")\nInputError("bad", key="normal_force_n")\n'
                        'x.get("temperature_c")\n')
    assert [(callee, key) for _, callee, key in gait_declarations(planted, keys)] \
        == [("Field", "speed_m_s"), ("Column", "angle_deg")]
    modules = package_modules()
    declared = {name: gait_declarations(parsed(source), keys) for name, source in sorted(modules.items())}
    assert sorted(key for _, _, key in declared[GAIT_MODULE]) == sorted(keys), declared[GAIT_MODULE]
    elsewhere = [f"{name}:{line}: {callee}({key!r})" for name, found in declared.items() if name != GAIT_MODULE
                 for line, callee, key in found]
    assert not elsewhere, f"gait keys declared outside {GAIT_MODULE} (build them from it):\n" + "\n".join(elsewhere)


def _module_constants(source: Path) -> dict[str, float]:
    return {target.id: node.value.value for node in parsed(source).body if isinstance(node, ast.Assign)
            and isinstance(node.value, ast.Constant) for target in node.targets if isinstance(target, ast.Name)}


def test_study_tables_and_diagnosis_columns_take_the_gait_declarations():
    from shoetrib.inputs.config import NUMBER, Table
    from shoetrib.diagnosis.data import COLUMNS
    from shoetrib.inputs.gait import GAIT_BY_KEY, HEEL_ANGLE_DEG, LATERAL_ANGLE, NARROWER_RANGES, ValueRange
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    def allowed(key: str) -> list[ValueRange]:
        return [GAIT_BY_KEY[key].range, *NARROWER_RANGES.get(key, ())]

    def taken(key, unit, bounds, lower_open, upper_open) -> bool:
        ranges = [(r.low, r.high, r.lower_open, r.upper_open) for r in allowed(key)]
        return unit == GAIT_BY_KEY[key].unit and (*bounds, lower_open, upper_open) in ranges

    registry = PluginRegistry.default()
    fields, wrong = [], []
    for plugin in registry.plugins(PluginKind.STUDY_KIND):
        if plugin.module != STUDY_KINDS:
            continue
        for table_name, table in plugin.record.schema.items():
            for field in table.fields if isinstance(table, Table) else ():
                if field.key in GAIT_BY_KEY:
                    fields.append(f"{plugin.record.name} {table_name}.{field.key}")
                    if field.type != NUMBER or field.is_list \
                            or not taken(field.key, field.unit, field.bounds, field.lower_open, field.upper_open):
                        wrong.append(f"{fields[-1]}: {field.unit}, {field.bounds}, open {field.lower_open}/"
                                     f"{field.upper_open}")
    # Every table that has a gait key today is seen (so an empty `wrong` means something).
    assert len(fields) == 21 and {"shoe-cof gait.speed_m_s", "heel-contact loading.normal_force_n",
                                  "wear schedule.speed_m_s", "micro-sweep loading.speed_m_s",
                                  "operating-point conditions.angle_deg"} <= set(fields), fields
    columns = [c for c in COLUMNS if c.name in GAIT_BY_KEY]
    assert {c.name for c in columns} == {"normal_force_n", "speed_m_s", "angle_deg", "temperature_c"}
    wrong += [f"diagnosis column {c.name}: {c.unit}, {c.bounds}" for c in columns
              if not taken(c.name, c.unit, c.bounds, c.lower_open, c.upper_open)]
    assert not wrong, "gait keys whose unit or bounds are not the shoetrib.inputs.gait declaration's:\n" + "\n".join(wrong)
    # The named narrower ranges lie inside their quantity's range, and the heel model's are the solver's own limits.
    for key, ranges in NARROWER_RANGES.items():
        assert all(r.within(GAIT_BY_KEY[key].range) and r.reason for r in ranges), key
    heel = _module_constants(HEEL_SOLVER_SOURCE)
    assert (HEEL_ANGLE_DEG.low, HEEL_ANGLE_DEG.high) == (0.0, heel["MAX_SHOE_FLOOR_ANGLE_DEG"])
    assert (LATERAL_ANGLE.range.low, LATERAL_ANGLE.range.high) == (-heel["MAX_LATERAL_ANGLE_DEG"],
                                                                   heel["MAX_LATERAL_ANGLE_DEG"])


def test_an_open_end_of_a_gait_range_is_refused():
    # normal_force_n > 0 and angle < 90 deg: the open end itself is out of range; a micro run's speed from 1 mm/s.
    from shoetrib.inputs.config import resolve_table
    from shoetrib.foundation.errors import InputError
    from shoetrib.studies import micro_sweep, operating_point

    conditions = {"normal_force_n": 250.0, "nominal_contact_area_cm2": 6.0}
    assert resolve_table(operating_point.CONDITIONS, conditions, "conditions")["normal_force_n"] == 250.0
    for table, values, key, valid in (
            (operating_point.CONDITIONS, {**conditions, "normal_force_n": 0.0}, "conditions.normal_force_n",
             "> 0 and <= 100000"),
            (operating_point.CONDITIONS, {**conditions, "angle_deg": 90.0}, "conditions.angle_deg", ">= 0 and < 90"),
            (micro_sweep.LOADING, {"speed_m_s": 0.0}, "loading.speed_m_s", "0.001 to 10")):
        with pytest.raises(InputError) as caught:
            resolve_table(table, values, key.split(".")[0])
        assert (caught.value.key, caught.value.valid) == (key, valid)
    assert resolve_table(micro_sweep.LOADING, {"speed_m_s": 10.0}, "loading")["speed_m_s"] == 10.0


WALK_HEADING = "## The walk of a gait speed"


def test_the_gait_speed_walks_down_the_layers_to_the_kernel():
    """The walk ARCHITECTURE.md tabulates: every function exists; every direct call goes to the same or
    a lower layer; every hook is a study-kind record's own hook, which the caller reaches through the
    registry without importing the kind."""
    import re

    from import_walk import _section
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    text = ARCHITECTURE.read_text(encoding="utf-8")
    layers, graph = read_layers(text), import_graph()
    rows = [re.findall(r"`([^`]+)`", cells[2] + cells[3]) + [cells[4].strip()]
            for cells in (line.split("|") for line in _section(text, WALK_HEADING).splitlines())
            if len(cells) > 5 and cells[1].strip().isdigit()]
    assert len(rows) >= 8 and rows[-1][0].startswith("shoetrib.micro"), rows
    records = PluginRegistry.default().plugins(PluginKind.STUDY_KIND)
    for (caller, _, _), (module, function, how) in zip(rows, rows[1:]):
        target = importlib.import_module(module)
        for part in function.split("."):
            target = getattr(target, part)
        if how == "call":
            assert layer_of(module, layers) <= layer_of(caller, layers), f"{caller} calls up into {module}"
        else:
            hook = re.fullmatch(r"hook \(`(\w+)`\)", how).group(1)
            assert any(getattr(r.record, hook, None) is target for r in records), f"{module}.{function} is no {hook} hook"
            assert module not in graph[caller], f"{caller} imports the kind {module} it should reach by its hook"
