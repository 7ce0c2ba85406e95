"""Whole-shoe COF: the composition over contact faces by hand, speed interpolation, and the cached chain."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.multiscale.orchestrator import MicroResponseMemoised
from shoetrib.multiscale.response import ContactField, MicroResponse, SpeedResponse
from shoetrib.plugins.mechanisms.hysteresis import MechanismHysteresis
from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study

HERE = Path(__file__).parent


def _response(speed: float, scale: float = 1.0) -> MicroResponse:
    pressure = np.array([1e5, 2e5, 4e5, 8e5])
    return MicroResponse(speed=speed, pressure=pressure, shear_stress=scale * 0.2 * pressure,
                         contact_area_per_normal_force=np.full(4, 1e-6),
                         cof_fit=(0.1 * scale, 0.3 * scale, 2e-6))


def _field(response) -> ContactField:
    return ContactField(face_pressure=np.array([0.0, 3e5, 4e5, 7e5]), face_area=np.array([1e-4, 2e-4, 1e-4, 5e-5]),
                        response=response, speed=0.3)


def test_hysteresis_compositions_equal_a_hand_computation():
    field = _field(SpeedResponse((_response(0.3),)))
    point = OperatingPoint(normal_force=field.normal_force, contact=field)
    p, a = field.face_pressure[1:], field.face_area[1:]
    # sigma_f = 0.2 p is linear, so PCHIP reproduces it exactly: F = sum 0.2 p_i A_i.
    assert MechanismHysteresis("shear-stress").friction_force_n(point) == pytest.approx(np.sum(0.2 * p * a), rel=1e-12)
    cof = 0.1 + (0.3 - 0.1) * np.exp(-2e-6 * p)
    assert MechanismHysteresis("cof-fit").friction_force_n(point) == pytest.approx(np.sum(cof * p * a), rel=1e-12)
    assert field.real_contact_area() == pytest.approx(1e-6 * np.sum(p * a), rel=1e-12)
    # Under a film carrying half the load every face pressure halves before the response is read.
    half = OperatingPoint(normal_force=0.5 * field.normal_force, contact=field)
    assert MechanismHysteresis("shear-stress").friction_force_n(half) == pytest.approx(np.sum(0.2 * 0.5 * p * a))


def test_speed_interpolation_is_linear_in_log_speed_and_never_extrapolates():
    response = SpeedResponse((_response(0.1, 1.0), _response(1.0, 2.0)))
    pressure = np.array([2e5])
    at = response.evaluate("shear_stress", pressure, np.sqrt(0.1 * 1.0))  # halfway in log(speed)
    assert at == pytest.approx(0.5 * (0.2 + 0.4) * 2e5)
    with pytest.raises(ValueError, match="outside the simulated micro speeds"):
        response.evaluate("shear_stress", pressure, 2.0)


def test_load_outside_the_micro_pressures_is_reported():
    field = _field(SpeedResponse((_response(0.3),)))
    # Every loaded face lies inside the swept 1e5-8e5 Pa: nothing outside.
    assert field.share_outside_micro_range() == 0.0
    hot = ContactField(face_pressure=np.array([5e4, 3e5]), face_area=np.array([1e-4, 1e-4]), response=field.response,
                       speed=0.3)
    assert hot.share_outside_micro_range() == pytest.approx(5e4 / (5e4 + 3e5))


@pytest.mark.parametrize("response_kind", [MicroResponse, MicroResponseMemoised])
def test_outside_the_micro_pressures_the_friction_per_load_is_held_not_the_shear_stress(response_kind):
    """A face below (above) the swept pressures gets sigma_f/p of the lowest (highest) one: COF stays bounded."""
    base = _response(0.3)
    pressure = np.array([1e5, 2e5, 4e5, 8e5])
    curved = response_kind(speed=0.3, pressure=pressure, shear_stress=np.array([0.30, 0.25, 0.20, 0.15]) * pressure,
                           contact_area_per_normal_force=base.contact_area_per_normal_force, cof_fit=base.cof_fit)
    at = SpeedResponse((curved,)).evaluate("shear_stress", np.array([2.5e4, 1e5, 8e5, 1.6e6]), 0.3)
    np.testing.assert_allclose(at / np.array([2.5e4, 1e5, 8e5, 1.6e6]), [0.30, 0.30, 0.15, 0.15], rtol=1e-12)


def test_whole_shoe_chain_breaks_down_by_mechanism_and_reuses_cached_runs(tmp_path):
    study = tomllib.loads((HERE / "shoe_small.toml").read_text())
    first = open_results(run_study(study, output=tmp_path / "shoe.h5").path).runs[0]
    forces = [first.scalar(f"friction_force_{name}") for name in ("hysteresis", "adhesion", "hydrodynamic-wedge")]
    assert sum(forces) == pytest.approx(first.scalar("friction_force"), rel=1e-12)
    assert first.scalar("cof") == pytest.approx(first.scalar("friction_force") / 250.0)
    assert 0.0 < first.scalar("solid_load_fraction") < 1.0  # canola under a 60 x 50 mm heel at 1 m/s
    assert first.scalar("micro_reused_from_cache") == 0.0
    # shoe_small.toml allows its 50 um micro mesh on 2.5 um sawtooth tips: flagged, in the file and the line.
    assert first.scalar("micro_surface_resolved") == 0.0
    from shoetrib.studies.shoe_cof import headline

    assert "resolved = false" in headline(first)
    second = open_results(run_study(study, output=tmp_path / "again.h5").path).runs[0]
    assert second.scalar("micro_reused_from_cache") == 1.0 and second.scalar("macro_reused_from_cache") == 1.0
    assert second.scalar("cof") == first.scalar("cof")
    from shoetrib.report.page import make_report

    names = [p.name for p in make_report(tmp_path / "shoe.h5", tmp_path / "report")]
    assert names == ["mechanism-breakdown.png", f"pressure-map-{first.run_id}.png", "material-0.png", "index.html"]


def test_micro_solver_settings_reach_the_micro_sweep_and_only_the_given_ones():
    from shoetrib.inputs.config import config_hash, resolve_study
    from shoetrib.multiscale.orchestrator import micro_config
    from shoetrib.foundation.plugin_registry import PluginRegistry

    registry = PluginRegistry.default()
    study = tomllib.loads((HERE / "shoe_small.toml").read_text())
    plain, = resolve_study(study, registry).runs
    assert "solver" not in micro_config(plain, 1.0)  # unset: the micro sweep's defaults, the same cached sweep
    nodes_only, = resolve_study({**study, "micro_solver": {"contact_rule": "nodes"}}, registry).runs
    sub = micro_config(nodes_only, 1.0)
    assert sub["solver"] == {"contact_rule": "nodes"}
    assert config_hash(sub) != config_hash(micro_config(plain, 1.0))
    micro_run, = resolve_study({**sub, "loading": {**sub["loading"], "pressures_kpa": [100.0]}}, registry).runs
    assert micro_run["solver"]["contact_rule"] == "nodes" and micro_run["solver"]["hourglass_coefficient"] == 1.0


def test_micro_window_skip_in_creep_times_reaches_the_micro_sweep_only_where_given():
    """[micro].steady_skip_creep_times is the micro sweep's [loading] key: unset, the sub-study (and so its
    cached file) is the same as before the key existed; set, the micro runs skip that many creep times."""
    from shoetrib.inputs.config import resolve_study
    from shoetrib.multiscale.orchestrator import micro_config
    from shoetrib.foundation.plugin_registry import PluginRegistry

    registry = PluginRegistry.default()
    study = tomllib.loads((HERE / "shoe_small.toml").read_text())
    plain, = resolve_study(study, registry).runs
    assert "steady_skip_creep_times" not in micro_config(plain, 1.0)["loading"]
    skipping, = resolve_study({**study, "micro": {**study.get("micro", {}), "steady_skip_creep_times": 3.0}},
                              registry).runs
    sub = micro_config(skipping, 1.0)
    assert sub["loading"]["steady_skip_creep_times"] == 3.0
    micro_run = resolve_study(sub, registry).runs[0]
    assert micro_run["loading"]["steady_skip_creep_times"] == 3.0



def test_sub_studies_are_laid_out_by_the_sub_kinds_records():
    """The whole-shoe run asks the micro-sweep and heel-contact records for their configs (their
    `sub_study` hook) and writes none of their keys itself: a registry whose sub-kinds lay their configs
    out differently gets exactly those configs back, and the built-in layouts resolve under the sub-kinds'
    own schemas."""
    from dataclasses import replace

    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind
    from shoetrib.inputs.config import resolve_study
    from shoetrib.multiscale.orchestrator import heel_config, micro_config

    registry = PluginRegistry.default()
    run, = resolve_study(tomllib.loads((HERE / "shoe_small.toml").read_text()), registry).runs
    asked = []

    class Relaid:
        def get(self, kind, name, **_):
            record = registry.get(kind, name)
            if kind is PluginKind.STUDY_KIND and name in ("micro-sweep", "heel-contact"):
                return replace(record, sub_study=lambda **inputs: asked.append((name, inputs)) or {"laid out by": name})
            return record

    assert micro_config(run, 1.0, Relaid()) == {"laid out by": "micro-sweep"}
    assert heel_config(run, Relaid()) == {"laid out by": "heel-contact"}
    (_, micro_inputs), (_, heel_inputs) = asked
    assert micro_inputs["speed_m_s"] == 1.0 and micro_inputs["pressures_kpa"] == run["micro"]["pressures_kpa"]
    assert heel_inputs["normal_force_n"] == run["gait"]["normal_force_n"]
    for sub in (micro_config(run, 1.0, registry), heel_config(run, registry)):
        assert resolve_study(sub, registry).runs, sub["study"]

@pytest.mark.slow
def test_load_by_angle_sweep_is_fitted_per_group_and_mapped(tmp_path, capsys):
    """A load x angle sweep: Eq. 5-2 and A = a F^b per angle (the runs apart from their load), every run's
    terms in the summary, the map in the report, and one printed line per run."""
    from shoetrib.cli import main
    from shoetrib.report.page import make_report

    path = tmp_path / "map.toml"
    path.write_text((HERE / "shoe_small.toml").read_text()
                    + '\n[sweep]\n"gait.normal_force_n" = [150.0, 250.0, 400.0, 600.0]\n"gait.angle_deg" = [4.0, 10.0]\n')
    assert main(["run", str(path), "-o", str(tmp_path / "map.h5"), "--quiet"]) == 0
    printed = capsys.readouterr().out
    results = open_results(tmp_path / "map.h5")
    assert printed.count("COF ") == len(results.runs) == 8
    summary = results.summary
    group = summary.field("group")
    assert sorted(np.unique(group)) == [0, 1]
    for g in (0, 1):
        members = group == g
        assert len(np.unique(summary.field("angle")[members])) == 1  # a group is one angle, four loads
        area = summary.fits[f"contact_area_power_law_{g}"]
        assert 0.0 < area["b"][0] <= 1.0, area
    np.testing.assert_allclose(summary.field("cof"), [run.scalar("cof") for run in results.runs])
    total = sum(summary.field(f"cof_{name}") for name in ("hysteresis", "adhesion", "hydrodynamic-wedge"))
    np.testing.assert_allclose(total, summary.field("cof"), rtol=1e-12)
    names = [p.name for p in make_report(tmp_path / "map.h5", tmp_path / "report")]
    assert "cof-response.png" in names


def test_a_study_is_validated_against_the_registry_it_is_given():
    """A kind's expansion checks its inputs against the study's own registry (a third-party contaminant
    preset registered beside the built-ins is found), never against a registry it builds itself."""
    from shoetrib.api import PresetKind, PresetRecord, hookimpl
    from shoetrib.foundation.errors import InputError
    from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
    from shoetrib.inputs.config import resolve_study

    class HoneyPreset:
        @hookimpl
        def shoetrib_presets(self):
            return [PresetRecord(name="test-honey", description="a contaminant only this registry knows",
                                 preset_kind=PresetKind.CONTAMINANT, values={"viscosity_pa_s": 10.0}, source="test")]

    study = tomllib.loads((HERE / "shoe_small.toml").read_text())
    study = {**study, "contaminant": {"preset": "test-honey"}}
    with pytest.raises(InputError, match="test-honey"):
        resolve_study(study, PluginRegistry.default())
    run, = resolve_study(study, PluginRegistry(make_plugin_manager(plugins=[HoneyPreset()]))).runs
    assert run["contaminant"]["preset"] == "test-honey"
