"""The broadband design studies (examples/shoe/broadband/) validate completely, resolved, without compute."""

from __future__ import annotations

import importlib.util
import tomllib
from pathlib import Path

import pytest

from shoetrib.inputs.config import load_study
from shoetrib.foundation.plugin_registry import PluginRegistry

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def design():
    spec = importlib.util.spec_from_file_location("design_studies", EXAMPLES / "shoe" / "design_studies.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_broadband_study_validates_with_resolved_audited_micro_runs(design):
    registry = PluginRegistry.default()
    for name in design.STUDIES:
        for path in design.study_files(name, broadband=True):
            raw = tomllib.loads(path.read_text())
            # The point of these files: no surface run unresolved, the quickstart's physical micro settings.
            assert "allow_unresolved" not in raw["floor_surface"] and raw["shoe_surface"] == {"surface": "flat"}, path
            assert raw["micro_solver"]["mass_scaling_mach"] == 0.05 and raw["micro"]["steady_skip_creep_times"] == 1.0
            study = load_study(path, registry)  # the resolution check refuses an unresolved mesh (InputError)
            for run in study.runs:
                material = run["material"]
                assert material.get("law") == "prony-with-branch", (path, material)  # a high-frequency branch
                assert "ASSUMPTION" in path.read_text()


def test_seed_studies_are_unchanged_and_micro_solver_settings_merge(design):
    assert design.study_files("texture_and_floor") == [EXAMPLES / "shoe" / "texture_and_floor.toml"]
    assert [p.name for p in design.study_files("texture_and_floor", broadband=True)] == [
        "texture_vinyl.toml", "texture_ceramic.toml"]
    merged = design.study_configs("hardness", broadband=True, micro_solver={"hourglass_coefficient": 2.0})
    assert merged[0]["micro_solver"] == {"mass_scaling_mach": 0.05, "hourglass_coefficient": 2.0}
    assert design.study_configs("hardness") == [EXAMPLES / "shoe" / "hardness.toml"]


def test_broadband_hardness_runs_are_named_by_their_table_5_1_outsole(design):
    raw = tomllib.loads((EXAMPLES / "shoe" / "broadband" / "hardness.toml").read_text())
    names = [design._hardness_name({"material": material}) for material in raw["sweep"]["material"]]
    assert names == ["hardness-high", "hardness-medium", "hardness-low"]
    assert design._hardness_name({"material.preset": "hardness-low"}) == "hardness-low"
    with pytest.raises(ValueError):
        design._hardness_name({"material": {"long_term_shear_modulus_mpa": 3.0}})


def test_broadband_hardness_seeds_are_table_5_1s_relaxation_functions(design):
    """Below the branch each seed is its preset's standard linear solid: G(t) equal at 10-240 s (the added
    arms relax in < 0.16 s, so at 10 s they hold exp(-60) of their modulus); rtol 1e-9 (the times are
    written 1 / gamma to 12 digits)."""
    import numpy as np

    from shoetrib.multiscale.orchestrator import build_table_plugin
    from shoetrib.foundation.records import PluginKind, PresetKind

    registry = PluginRegistry.default()
    study = load_study(EXAMPLES / "shoe" / "broadband" / "hardness.toml", registry)
    times = np.array([10.0, 30.0, 100.0, 240.0])
    for run in study.runs:
        name = design._hardness_name(run["sweep"])
        broadband = build_table_plugin(registry, run, "material")
        preset = registry.get(PluginKind.PRESET, name, preset_kind=PresetKind.MATERIAL)
        seed = build_table_plugin(registry, {"material": {"law": preset.target, **preset.values}}, "material")
        np.testing.assert_allclose(broadband.relaxation_modulus(times), seed.relaxation_modulus(times), rtol=1e-9)


def test_the_broadband_wear_study_validates_resolved_with_the_micro_solver_table():
    """The wear-over-life COF on physics (examples/wear/treaded_heel_wear_broadband.toml): it validates with
    the resolution check and passes [micro_solver] on to its micro sweeps (the wear study's COF tables)."""
    path = EXAMPLES / "wear" / "treaded_heel_wear_broadband.toml"
    raw = tomllib.loads(path.read_text())
    assert "allow_unresolved" not in raw["floor_surface"] and raw["shoe_surface"] == {"surface": "flat"}
    assert "ASSUMPTION" in path.read_text()
    study = load_study(path, PluginRegistry.default())
    run = study.runs[0]
    assert run["material"]["law"] == "prony-with-branch"
    from shoetrib.multiscale.orchestrator import micro_config
    from shoetrib.studies.wear import cof_condition

    sweep = micro_config(cof_condition(run), run["reference"]["speed_m_s"])
    assert sweep["solver"] == {"mass_scaling_mach": 0.05}  # only the settings the study gives
