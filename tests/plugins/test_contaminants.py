"""Contaminant presets: registered as contaminants, sourced, at 25 C, and in a physically sensible order."""

from __future__ import annotations

import pytest

from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.plugins import contaminants
from shoetrib.foundation.records import PluginKind, PresetKind

NAMES = ["dry", "water", "glycerol-25", "glycerol-50", "glycerol-90", "canola-oil", "gear-oil-75w140"]


@pytest.fixture(scope="module")
def registry():
    # Registered in-test until the `contaminants` entry point is in pyproject.toml.
    return PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[contaminants]))


def viscosity(registry, name: str) -> float:
    return registry.get(PluginKind.PRESET, name, preset_kind=PresetKind.CONTAMINANT).values["viscosity_pa_s"]


def test_every_contaminant_is_a_sourced_preset_at_25_c(registry):
    presets = registry.plugins(PluginKind.PRESET)
    assert sorted(p.record.name for p in presets) == sorted(NAMES)
    for preset in presets:
        record = preset.record
        assert record.preset_kind == PresetKind.CONTAMINANT and record.target == "contaminant"
        assert set(record.values) == {"viscosity_pa_s", "temperature_c"}
        assert record.values["temperature_c"] == 25.0
        assert record.source and record.description


def test_viscosities_are_ordered_and_plausible(registry):
    mu = {name: viscosity(registry, name) for name in NAMES}
    assert mu["dry"] == 0.0
    assert mu["water"] == pytest.approx(0.890e-3, rel=1e-3)  # IAPWS at 25 C
    assert mu["water"] < mu["glycerol-25"] < mu["glycerol-50"] < mu["glycerol-90"]
    assert 0.05 <= mu["canola-oil"] <= 0.07
    # A 75W-140 is far thicker than canola at room temperature; a few tenths of a Pa s.
    assert 0.15 <= mu["gear-oil-75w140"] <= 0.6
    assert mu["canola-oil"] < mu["gear-oil-75w140"]


@pytest.mark.parametrize("fraction, temperature_c, handbook_mpa_s, tolerance", [
    # Segur & Oberstar (1951) / Glycerine Producers' Association values; Cheng reports agreement
    # within a few percent over the whole range.
    (0.0, 20.0, 1.005, 0.01),
    (0.5, 20.0, 6.00, 0.02),
    (0.9, 20.0, 219.0, 0.04),
    (1.0, 20.0, 1410.0, 0.02),
    (0.5, 25.0, 5.04, 0.02),
])
def test_glycerol_correlation_against_handbook_values(fraction, temperature_c, handbook_mpa_s, tolerance):
    computed = contaminants.glycerol_water_viscosity_pa_s(fraction, temperature_c) * 1e3
    assert computed == pytest.approx(handbook_mpa_s, rel=tolerance)


def test_walther_relation_goes_through_both_datasheet_points():
    nu40, nu100 = contaminants.GEAR_OIL_NU_40_MM2_S, contaminants.GEAR_OIL_NU_100_MM2_S
    assert contaminants.walther_kinematic_viscosity_mm2_s(nu40, nu100, 40.0) == pytest.approx(nu40, rel=1e-12)
    assert contaminants.walther_kinematic_viscosity_mm2_s(nu40, nu100, 100.0) == pytest.approx(nu100, rel=1e-12)
    assert contaminants.walther_kinematic_viscosity_mm2_s(nu40, nu100, 25.0) > nu40
    # SAE J306: the 140 grade has 24.0 <= nu(100 C) < 32.5 mm^2/s.
    assert 24.0 <= nu100 < 32.5


def test_glycerol_correlation_refuses_out_of_range_inputs():
    with pytest.raises(ValueError):
        contaminants.glycerol_water_viscosity_pa_s(1.2, 25.0)
    with pytest.raises(ValueError):
        contaminants.glycerol_water_viscosity_pa_s(0.5, 120.0)
