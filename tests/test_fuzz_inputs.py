"""Property-based tests: arbitrary input to every reader a user feeds gives success or a clean
InputError (exit code 2), never a traceback.

Four readers: the study-file loader (bytes, text, and valid studies with one value, key or sweep
changed), the measured-friction CSV reader, the material-fit CSV reader (through the CLI, so the
fit and the written file are covered too) and the results-file reader (random bytes, and a valid
file with random damage, through `inspect` and `report`).

The default run tries a fixed, derandomised set of examples (EXAMPLES per property, counted in
the note of the issue) so it is quick and repeatable; `pytest -m long` runs the same properties
with LONG_EXAMPLES fresh random examples each.
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shoetrib.cli import main
from shoetrib.inputs.config import load_study, resolve_study
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.plugin_registry import PluginRegistry

EXAMPLES = 40
LONG_EXAMPLES = 1000

QUICK = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                 suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
LONG = settings(max_examples=LONG_EXAMPLES, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

REGISTRY = PluginRegistry.default()

# ---------------------------------------------------------------------------------------------
# Values a TOML file can hold (no None), nested a little.
SCALARS = (st.booleans() | st.integers(min_value=-2**63, max_value=2**63 - 1)
           | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=30))
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.text(max_size=12), inner, max_size=3), max_leaves=8)

STUDIES = {
    "operating-point": {
        "study": {"kind": "operating-point", "name": "fuzz"},
        "conditions": {"normal_force_n": 250.0, "speed_m_s": 0.3, "nominal_contact_area_cm2": 6.0,
                       "real_contact_area_cm2": 0.3},
        "mechanisms": [{"name": "adhesion", "sigma_s_kpa": 50.0}, {"name": "hydrodynamic-wedge"}],
    },
    "material-point": {
        "study": {"kind": "material-point", "name": "fuzz-material"},
        "material": {"law": "prony", "shear_moduli_mpa": [1.0, 0.5], "relaxation_times_s": [0.1, 10.0]},
    },
    "heel-contact": {
        "study": {"kind": "heel-contact", "name": "fuzz-heel"},
        "geometry": {"source": "parametric-heel", "heel_length_mm": 60.0, "heel_width_mm": 50.0,
                     "heel_thickness_mm": 15.0, "groove_depth_mm": 3.0},
        "material": {"preset": "hardness-medium"},
        "loading": {"normal_force_n": 100.0, "angle_deg": 5.0},
        "mesh": {"element_size_mm": 5.0, "contact_refinement": 2.0},
    },
    "micro-sweep": {
        "study": {"kind": "micro-sweep", "name": "fuzz-micro"},
        # allow_unresolved: the 60 um mesh does not resolve the 2.5 um tips, and the base study must load.
        "material": {"preset": "rubber"}, "shoe_surface": {"preset": "shoe-rubber", "allow_unresolved": True},
        "floor_surface": {"preset": "floor-medium", "allow_unresolved": True},
        "loading": {"speed_m_s": 1.0, "pressures_kpa": [100.0, 300.0]}, "block": {"contact_element_um": 60.0},
    },
}


def _paths(tree, prefix=()):
    """Every (path, value) inside a study dict, tables and lists included."""
    items = tree.items() if isinstance(tree, dict) else enumerate(tree) if isinstance(tree, list) else ()
    for key, value in items:
        yield prefix + (key,), value
        yield from _paths(value, prefix + (key,))


@st.composite
def mutated_studies(draw):
    """A valid study with a few changes: a value replaced, a key added or removed, a sweep added."""
    study = copy.deepcopy(STUDIES[draw(st.sampled_from(sorted(STUDIES)))])
    for _ in range(draw(st.integers(1, 3))):
        paths = [path for path, _ in _paths(study)]
        if not paths:  # every table removed already
            break
        action = draw(st.sampled_from(["replace", "add", "remove", "sweep"]))
        path = draw(st.sampled_from(paths))
        parent = study
        for part in path[:-1]:
            parent = parent[part]
        if action == "replace":
            parent[path[-1]] = draw(VALUES)
        elif action == "remove" and isinstance(parent, dict):
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(st.text(max_size=20))] = draw(VALUES)
        elif action == "sweep":
            dotted = ".".join(str(p) for p in path)
            key = draw(st.sampled_from([dotted, dotted + "+" + dotted, draw(st.text(max_size=20))]))
            study.setdefault("sweep", {})[key] = draw(st.lists(VALUES, max_size=3) | VALUES)
    return study


def _loads_or_refuses(call) -> None:
    try:
        call()
    except InputError as error:
        assert str(error)  # a message, not an empty error


def _check_study_dict(study) -> None:
    _loads_or_refuses(lambda: resolve_study(study, REGISTRY))


@QUICK
@given(study=mutated_studies())
def test_config_loader_on_changed_studies(study):
    _check_study_dict(study)


@pytest.mark.long
@LONG
@given(study=mutated_studies())
def test_config_loader_on_changed_studies_long(study):
    _check_study_dict(study)


def _check_study_file(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "study.toml"
    path.write_bytes(data)
    _loads_or_refuses(lambda: load_study(path, REGISTRY))


TOMLISH = st.text(alphabet=st.sampled_from(list('[]="., \n#abkindstudyname0123456789-+_ei\'')), max_size=200)


@QUICK
@given(data=st.binary(max_size=400) | TOMLISH.map(str.encode))
def test_config_loader_on_arbitrary_files(tmp_path, data):
    _check_study_file(tmp_path, data)


@pytest.mark.long
@LONG
@given(data=st.binary(max_size=2000) | TOMLISH.map(str.encode))
def test_config_loader_on_arbitrary_files_long(tmp_path, data):
    _check_study_file(tmp_path, data)


# ---------------------------------------------------------------------------------------------
# Measured friction (the diagnosis's data file)
MEASURED_HEADER = "shoe,floor,contaminant,viscosity_pa_s,speed_m_s,normal_force_n,angle_deg,measured_cof"
MEASURED_ROW = "S1,vinyl,water,0.001,0.3,250,7,0.35"
CELLS = st.sampled_from(["", "nan", "inf", "-1", "0", "1e400", "abc", "\"", "7", "0.3", "S1", ",", "#", "\x00", "é"])


@st.composite
def measured_csv(draw) -> bytes:
    if draw(st.booleans()):
        return draw(st.binary(max_size=300))
    lines = [MEASURED_HEADER] + [MEASURED_ROW] * draw(st.integers(0, 4))
    for _ in range(draw(st.integers(1, 4))):
        line = draw(st.integers(0, len(lines) - 1))
        cells = lines[line].split(",")
        cells[draw(st.integers(0, len(cells) - 1))] = draw(CELLS | st.text(max_size=10))
        lines[line] = ",".join(cells)
    return "\n".join(lines).encode("utf-8", "surrogatepass")


def _check_measurements(tmp_path: Path, data: bytes) -> None:
    from shoetrib.diagnosis.data import read_measurements

    path = tmp_path / "measured.csv"
    path.write_bytes(data)
    _loads_or_refuses(lambda: read_measurements(path))


@QUICK
@given(data=measured_csv())
def test_measured_data_reader(tmp_path, data):
    _check_measurements(tmp_path, data)


@pytest.mark.long
@LONG
@given(data=measured_csv())
def test_measured_data_reader_long(tmp_path, data):
    _check_measurements(tmp_path, data)


# ---------------------------------------------------------------------------------------------
# Material-fit data through `shoetrib fit-material`: exit 0 with a usable file, or exit 2 with none.
NUMBERS = st.sampled_from(["1", "10", "0.5", "1e300", "1e-300", "-3", "0", "nan", "inf", "x", "", "1e5", "3e4"])


@st.composite
def material_csv(draw) -> bytes:
    if draw(st.integers(0, 4)) == 0:
        return draw(st.binary(max_size=300))
    header = draw(st.sampled_from(["t,E_relax\ns,MPa", "t,G_relax\nmin,kPa", "f,E_stor,E_loss\nHz,MPa,MPa",
                                   "t,E\ns,MPa", "t,E_relax\nyears,MPa", "t,E_relax"]))
    columns = header.split("\n")[0].count(",") + 1
    rows = draw(st.lists(st.lists(NUMBERS, min_size=columns, max_size=columns), max_size=6))
    return (header + "\n" + "\n".join(",".join(row) for row in rows) + "\n").encode()


def _check_fit_material(tmp_path: Path, data: bytes, capsys) -> None:
    path = tmp_path / "data.csv"
    path.write_bytes(data)
    output = tmp_path / "fitted.toml"
    if output.exists():
        output.unlink()
    code = main(["fit-material", str(path), "-o", str(output)])
    captured = capsys.readouterr()
    assert code in (0, 2), captured.err
    if code == 0:  # a material file `run` accepts
        text = f'[study]\nkind = "material-point"\nname = "fitted"\n[material]\nfile = "{output.name}"\n'
        (tmp_path / "study.toml").write_text(text)
        load_study(tmp_path / "study.toml", REGISTRY)
    else:
        assert not output.exists()
        assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


@QUICK
@given(data=material_csv())
def test_material_fit_reader(tmp_path, capsys, data):
    _check_fit_material(tmp_path, data, capsys)


@pytest.mark.long
@LONG
@given(data=material_csv())
def test_material_fit_reader_long(tmp_path, capsys, data):
    _check_fit_material(tmp_path, data, capsys)


# ---------------------------------------------------------------------------------------------
# Results files: a valid one with random damage, read by `inspect` and `report`.
@pytest.fixture(scope="module")
def good_results(tmp_path_factory) -> Path:
    from shoetrib.runner.study import run_study

    folder = tmp_path_factory.mktemp("fuzz-results")
    study = copy.deepcopy(STUDIES["operating-point"])
    study["sweep"] = {"conditions.speed_m_s": [0.2, 0.4]}
    return run_study(study, output=folder / "good.h5").path


ARRAYS = st.one_of(
    st.builds(lambda shape, dtype: np.zeros(shape, dtype=dtype),
              st.lists(st.integers(0, 3), max_size=3).map(tuple), st.sampled_from(["f8", "i8", "u1", "f4", "?"])),
    st.text(max_size=20), st.binary(max_size=20).map(np.void), st.floats(), st.integers(-2**31, 2**31),
    st.just(h5py.Empty("f8")),
)


@st.composite
def damage(draw):
    return [(draw(st.sampled_from(["attribute", "delete", "dataset", "group", "soft-link", "external-link"])),
             draw(st.integers(0, 10**6)), draw(st.text(min_size=1, max_size=12).filter(lambda s: "/" not in s
                                                                                      and s != ".")),
             draw(ARRAYS)) for _ in range(draw(st.integers(1, 4)))]


def _apply(handle, action, pick, name, value) -> None:
    objects = ["/"]
    handle.visit(lambda path: objects.append("/" + path))
    target = objects[pick % len(objects)]
    obj = handle[target]
    group = obj if isinstance(obj, h5py.Group) else obj.parent
    attribute = (list(obj.attrs) + [name])[pick % (len(obj.attrs) + 1)]
    if action == "attribute":
        obj.attrs[attribute] = value
    elif action == "delete" and target != "/":
        del handle[target]
    elif action in ("dataset", "group") and target != "/":
        parent, leaf = obj.parent, target.rsplit("/", 1)[1]
        del parent[leaf]
        if action == "dataset":
            parent.create_dataset(leaf, data=value)
        else:
            parent.create_group(leaf)
    elif action == "soft-link" and name not in group:
        group[name] = h5py.SoftLink(target)
    elif action == "external-link" and name not in group:
        group[name] = h5py.ExternalLink("elsewhere.h5", "/runs")


def _check_damaged(tmp_path: Path, good: Path, changes, capsys) -> None:
    path = tmp_path / "damaged.h5"
    shutil.copyfile(good, path)
    with h5py.File(path, "a") as handle:
        for change in changes:
            try:
                _apply(handle, *change)
            except (TypeError, ValueError, KeyError, OSError, RuntimeError):
                pass  # h5py cannot store this value there: not a file we can make
    for argv in (["inspect", str(path)], ["inspect", "--json", str(path)],
                 ["report", str(path), "-o", str(tmp_path / "report")]):
        code = main(argv)
        captured = capsys.readouterr()
        assert code in (0, 2), captured.err
    from shoetrib.results.validate import validate

    assert isinstance(validate(path), list)


@QUICK
@given(changes=damage())
def test_results_reader_on_damaged_files(tmp_path, good_results, capsys, changes):
    _check_damaged(tmp_path, good_results, changes, capsys)


@pytest.mark.long
@LONG
@given(changes=damage())
def test_results_reader_on_damaged_files_long(tmp_path, good_results, capsys, changes):
    _check_damaged(tmp_path, good_results, changes, capsys)


@QUICK
@given(data=st.binary(max_size=600))
def test_results_reader_on_arbitrary_bytes(tmp_path, capsys, data):
    path = tmp_path / "random.h5"
    path.write_bytes(b"\x89HDF\r\n\x1a\n" + data if data[:1] == b"\x00" else data)
    assert main(["inspect", str(path)]) == 2
    assert "error" in capsys.readouterr().err

