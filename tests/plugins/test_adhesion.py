"""Adhesion mechanism: F_adh = sigma_s A_c, built from its config in kPa, proportional to the real contact area."""

from __future__ import annotations

from pathlib import Path

import pytest

from shoetrib.config import build_plugin, resolve_plugin_table
from shoetrib.mechanism import OperatingPoint
from shoetrib.plugin_registry import PluginRegistry
from shoetrib.plugins.studies.shoe_cof import MECHANISMS
from shoetrib.records import PluginKind


def _point(real_contact_area_m2: float) -> OperatingPoint:
    return OperatingPoint(normal_force=250.0, sliding_speed=0.3, viscosity=0.057, nominal_contact_area=5e-4,
                          real_contact_area=real_contact_area_m2)


def _adhesion(sigma_s_kpa: float):
    registry = PluginRegistry.default()
    table = resolve_plugin_table(MECHANISMS, {"name": "adhesion", "sigma_s_kpa": sigma_s_kpa}, "mechanisms[0]",
                                 registry, base_dir=Path("."))
    return build_plugin(registry, PluginKind.FRICTION_MECHANISM, "name", table, where="mechanisms[0]")


def test_adhesion_is_shear_strength_times_real_contact_area():
    # 40 kPa over 0.25 cm^2 of real contact: 1 N, from the config's kPa through SI.
    assert _adhesion(40.0).friction_force_n(_point(0.25e-4)) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("factor", [0.5, 2.0, 10.0])
def test_adhesion_scales_with_real_contact_area_and_nothing_else(factor):
    mechanism = _adhesion(20.0)
    base = mechanism.friction_force_n(_point(0.3e-4))
    assert mechanism.friction_force_n(_point(factor * 0.3e-4)) == pytest.approx(factor * base, rel=1e-12)
    other = OperatingPoint(normal_force=900.0, sliding_speed=2.0, viscosity=0.3, nominal_contact_area=9e-4,
                           real_contact_area=0.3e-4)
    assert mechanism.friction_force_n(other) == pytest.approx(base, rel=1e-12)  # load, speed, fluid: no effect
