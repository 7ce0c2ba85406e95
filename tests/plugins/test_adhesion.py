"""Adhesion mechanism: F_adh = sigma_s A_c w, built from its config in kPa; w the film's weakening (1 by default)."""

from __future__ import annotations

from pathlib import Path

import math

import pytest

from shoetrib.inputs.config import build_plugin, resolve_plugin_table
from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.studies.shoe_cof import MECHANISMS
from shoetrib.foundation.records import PluginKind


def _point(real_contact_area_m2: float) -> OperatingPoint:
    return OperatingPoint(normal_force=250.0, sliding_speed=0.3, viscosity=0.057, nominal_contact_area=5e-4,
                          real_contact_area=real_contact_area_m2)


def _adhesion(sigma_s_kpa: float, **weakening):
    registry = PluginRegistry.default()
    table = resolve_plugin_table(MECHANISMS, {"name": "adhesion", "sigma_s_kpa": sigma_s_kpa, **weakening},
                                 "mechanisms[0]", registry, base_dir=Path("."))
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


def test_weakening_by_hand_and_nesting():
    point = _point(0.25e-4)  # mu v = 0.057 Pa s x 0.3 m/s
    weakened = _adhesion(40.0, weakening_exponent=1.5, transition_viscosity_pa_s=0.004)
    by_hand = 40e3 * 0.25e-4 * (1.0 + 0.057 * 0.3 / (0.004 * 1.0)) ** -1.5
    assert weakened.friction_force_n(point) == pytest.approx(by_hand, rel=1e-12)
    # Dry floor: nothing to weaken; m = 0 (the default): plain sigma_s A_c to the last bit.
    dry = OperatingPoint(normal_force=250.0, sliding_speed=0.3, viscosity=0.0, real_contact_area=0.25e-4)
    assert weakened.friction_force_n(dry) == 40e3 * 0.25e-4
    assert _adhesion(40.0, transition_viscosity_pa_s=0.004).friction_force_n(point) == 40e3 * 0.25e-4


def test_weakening_falls_with_viscosity_and_speed():
    mechanism = _adhesion(100.0, weakening_exponent=1.0, transition_viscosity_pa_s=0.002)
    forces = [mechanism.friction_force_n(OperatingPoint(normal_force=250.0, sliding_speed=v, viscosity=mu,
                                                        real_contact_area=0.3e-4))
              for mu, v in ((0.001, 0.1), (0.001, 1.0), (0.05, 1.0))]
    assert forces[0] > forces[1] > forces[2] > 0.0
    assert math.isclose(forces[2] / (100e3 * 0.3e-4), 1.0 / (1.0 + 0.05 / 0.002))
