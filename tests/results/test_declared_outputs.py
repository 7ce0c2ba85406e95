"""Every study kind declares the outputs it writes (name, unit, meaning), the results file refuses anything a
kind did not declare, and stores each declared dataset's meaning beside its unit.

The writer's check runs in every test that runs a study, so the declarations cannot drift from the kinds'
code; the runs here are the cheapest of each kind not run elsewhere in the default suite, and each checks
the file it wrote against the declaration directly (every dataset declared, with its unit and meaning).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from shoetrib.api import (NUMBER, DeclaredOutput, Field, OutputScope, OutputSection, RunOutput, StudyKindRecord,
                          Table, UndeclaredOutputError, fit_parameter, hookimpl, run_field, run_fit, run_scalar,
                          run_series, summary_field)
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.foundation.records import PluginKind
from shoetrib.results import hdf5
from shoetrib.results.declared import check_output, duplicates, find_declared, problems
from shoetrib.results.output import Fit, Quantity, Series
from shoetrib.results.store import ResultsFile
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

BUILT_IN_KINDS = ("heel-contact", "material-point", "micro-contact", "micro-sweep", "operating-point", "shoe-cof",
                  "wear")


def study_kinds():
    return {p.record.name: p.record for p in PluginRegistry.default().plugins(PluginKind.STUDY_KIND)}


def test_every_built_in_kind_declares_its_outputs_once_each_with_a_meaning():
    kinds = study_kinds()
    assert set(BUILT_IN_KINDS) <= set(kinds)
    for name in BUILT_IN_KINDS:
        outputs = kinds[name].outputs
        assert outputs and all(isinstance(output, DeclaredOutput) for output in outputs), name
        assert duplicates(outputs) == [], name
        assert all(output.meaning.strip() for output in outputs), name
        assert any(output.scope is OutputScope.RUN for output in outputs), name
        if kinds[name].summarize is not None:  # a kind with a summary declares what it holds
            assert any(output.scope is OutputScope.SUMMARY for output in outputs), name


def test_plugins_json_lists_a_kinds_outputs():
    described = PluginRegistry.default().registered(PluginKind.STUDY_KIND, "heel-contact").describe()
    outputs = {(o["scope"], o["section"], o["name"]): o for o in described["outputs"]}
    assert outputs[("run", "scalars", "contact_area")]["unit"] == "m^2"
    assert outputs[("summary", "fits", "contact_area_power_law_<group>")]["parameters"][0]["name"] == "a"
    json.dumps(described)  # JSON-ready


def _output() -> RunOutput:
    output = RunOutput()
    output.scalar("force", 2.0, "N")
    output.scalar("cof_adhesion", 0.1, "1")
    output.field("stretch", np.arange(3.0), "m")
    output.series["load"] = Series(time=np.arange(3.0), value=np.ones(3), unit="N")
    output.fits["line"] = Fit(model="F = k x", parameters={"k": Quantity(5.0, "N/m")})
    return output


DECLARED = (
    run_scalar("force", "N", "a force"),
    run_scalar("cof_<mechanism>", "1", "one mechanism's COF"),
    run_field("stretch", "m", "stretches", other_units=("mm",)),
    run_series("load", "N", "load against time"),
    run_fit("line", "a line through the stretches", (fit_parameter("k", "N/m", "stiffness"),)),
)


def test_a_declared_output_passes_and_each_kind_of_drift_is_named():
    assert problems(_output(), DECLARED, OutputScope.RUN) == []
    # A summary is checked against the summary's declarations, not the run's.
    assert len(problems(_output(), DECLARED, OutputScope.SUMMARY)) == 5
    drifted = _output()
    drifted.scalar("torque", 1.0, "N m")  # not declared
    drifted.scalar("force", 2000.0, "mN")  # another unit
    drifted.field("stretch", np.arange(3.0), "mm")  # a declared other unit: fine
    drifted.series["load"].time_unit = "ms"
    drifted.fits["line"].parameters["offset"] = Quantity(0.0, "N")
    found = problems(drifted, DECLARED, OutputScope.RUN)
    assert found == ["run scalars/force has unit 'mN', declared 'N'",
                     "run scalars/torque is not declared",
                     "run series/load has time unit 'ms', declared 's'",
                     "run fits/line/offset is not a declared parameter of 'line'"]
    with pytest.raises(UndeclaredOutputError, match="torque is not declared"):
        check_output(drifted, DECLARED, OutputScope.RUN, kind="spring")


def test_patterns_fill_and_match_and_a_literal_declaration_wins():
    pattern = DECLARED[1]
    assert pattern.matches("cof_hysteresis_sub_mesh") and not pattern.matches("cof")
    assert pattern.part("cof_adhesion") == "adhesion" and pattern.filled(mechanism="wedge") == "cof_wedge"
    literal = run_scalar("cof_total", "1", "the sum")
    assert find_declared((pattern, literal), "cof_total") is literal
    assert find_declared((pattern, literal), "cof_x") is pattern
    with pytest.raises(KeyError):
        pattern.filled()
    with pytest.raises(ValueError, match="say what it means"):
        run_scalar("x", "1", " ")


def test_the_results_file_refuses_undeclared_outputs_before_writing_and_stores_meanings(tmp_path):
    path = tmp_path / "declared.h5"
    with ResultsFile(path, study_name="s", study_kind="spring", study_source={}, outputs=DECLARED) as store:
        wrong = _output()
        wrong.scalar("torque", 1.0, "N m")
        with pytest.raises(UndeclaredOutputError):
            store.commit_run(index=0, config={"a": 1}, provenance={}, output=wrong)
        assert not path.exists()  # refused before anything was written
        store.commit_run(index=0, config={"a": 1}, provenance={}, output=_output())
    h5py = hdf5.h5py()
    with h5py.File(path, "r") as handle:
        run = handle["runs"][next(iter(handle["runs"]))]
        assert run["scalars/force"].attrs["meaning"] == "a force"
        assert run["scalars/cof_adhesion"].attrs["meaning"] == "one mechanism's COF"
        assert run["series/load/value"].attrs["meaning"] == "load against time"
        assert run["fits/line/k"].attrs["meaning"] == "stiffness"
    problems_found = [p for p in validate(path) if "provenance" not in p]  # this test wrote no provenance
    assert problems_found == []


# -- the cheapest run of each kind not run elsewhere, checked against its declaration -----------------------

def assert_file_follows_declaration(path, outputs) -> int:
    """Every dataset of every run and of the summary is declared with its unit, and carries its meaning."""
    h5py = hdf5.h5py()
    checked = 0
    with h5py.File(path, "r") as handle:
        groups = [(OutputScope.RUN, group) for group in handle["runs"].values()]
        if "summary" in handle:
            groups.append((OutputScope.SUMMARY, handle["summary"]))
        for scope, group in groups:
            for section in OutputSection:
                if section.value not in group:
                    continue
                declared = [o for o in outputs if o.scope is scope and o.section is section]
                for name, member in group[section.value].items():
                    match = find_declared(declared, name)
                    assert match is not None, f"{scope.value} {section.value}/{name} not declared"
                    dataset = member["value"] if section is OutputSection.SERIES else member
                    if section is OutputSection.FIT:
                        for parameter, value in member.items():
                            known = find_declared(match.parameters, parameter)
                            assert known is not None and value.attrs["unit"] in known.units, (name, parameter)
                        continue
                    assert dataset.attrs["unit"] in match.units, (name, dataset.attrs["unit"], match.units)
                    assert dataset.attrs["meaning"] == match.meaning
                    checked += 1
    return checked


OPERATING_POINT = {
    "study": {"kind": "operating-point", "name": "op"},
    "conditions": {"normal_force_n": 500.0, "nominal_contact_area_cm2": 20.0, "real_contact_area_cm2": 2.0},
    "mechanisms": [{"name": "adhesion", "sigma_s_kpa": 200.0}],
}

MATERIAL_POINT = {
    "study": {"kind": "material-point", "name": "mp"},
    "material": {"preset": "rubber"},
    "relaxation": {"hold_s": 10.0, "step_count": 50},
    "frequency": {"point_count": 5},
}


FLAT_HEEL = {  # tests/studies/test_study_kinds.py's heel
    "study": {"kind": "heel-contact", "name": "flat-heel"},
    "geometry": {"source": "parametric-heel", "heel_length_mm": 60.0, "heel_width_mm": 50.0, "heel_thickness_mm": 15.0},
    "material": {"preset": "hardness-medium"},
    "loading": {"normal_force_n": 100.0, "angle_deg": 0.0},
    "mesh": {"element_size_mm": 5.0, "contact_refinement": 2.0},
}


@pytest.mark.parametrize("study", [OPERATING_POINT, MATERIAL_POINT, FLAT_HEEL], ids=lambda s: s["study"]["kind"])
def test_a_small_run_writes_only_declared_datasets_with_their_units(tmp_path, study):
    path = run_study(study, output=tmp_path / "out.h5").path
    assert validate(path) == []
    assert assert_file_follows_declaration(path, study_kinds()[study["study"]["kind"]].outputs) > 3


def _spring_registry(outputs):
    table = Table((Field("stiffness_n_m", NUMBER, "spring stiffness", required=True, bounds=(0.0, 1e9), unit="N/m"),))

    def execute(run_config, context):
        output = RunOutput()
        stretch = np.linspace(0.0, 0.01, 5)
        output.field("stretch", stretch, "m")
        output.field("force", run_config["spring"]["stiffness_n_m"] * stretch, "N")
        return output

    def summarize(runs, study):
        output = RunOutput()
        output.field("stiffness", np.array([run.config["spring"]["stiffness_n_m"] for run in runs]), "N/m")
        return output

    class Spring:
        @hookimpl
        def shoetrib_study_kinds(self):
            return [StudyKindRecord(name="third-party-spring", description="a linear spring", schema={"spring": table},
                                    expand=None, execute=execute, summarize=summarize, outputs=outputs)]

    return PluginRegistry(make_plugin_manager(plugins=[Spring()]))


SPRING_OUTPUTS = (run_field("stretch", "m", "the spring's stretches"),
                  run_field("force", "N", "the spring's force at each stretch"),
                  summary_field("stiffness", "N/m", "each run's stiffness"))
SPRING = {"study": {"kind": "third-party-spring", "name": "spring"}, "spring": {"stiffness_n_m": 200.0}}


def test_a_third_party_kind_declares_its_own_outputs_through_the_api(tmp_path):
    path = run_study(SPRING, output=tmp_path / "spring.h5", registry=_spring_registry(SPRING_OUTPUTS)).path
    assert assert_file_follows_declaration(path, SPRING_OUTPUTS) == 3
    # Declared with another unit, the run is refused by the results file, before it is written.
    wrong = (run_field("stretch", "mm", "the spring's stretches"), *SPRING_OUTPUTS[1:])
    with pytest.raises(UndeclaredOutputError, match="stretch has unit 'm', declared 'mm'"):
        run_study(SPRING, output=tmp_path / "wrong.h5", registry=_spring_registry(wrong))
    assert not (tmp_path / "wrong.h5").exists()
    # A kind that declares nothing is not checked (a plugin written before declarations existed).
    run_study(SPRING, output=tmp_path / "plain.h5", registry=_spring_registry(()))
