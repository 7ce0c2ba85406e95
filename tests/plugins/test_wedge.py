"""Hydrodynamic-wedge mechanism: Proctor & Coleman film, Couette force, load sharing, composition with adhesion."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.multiscale.friction_composition import compose_friction, is_film_mechanism
from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.plugins.mechanisms.adhesion import MechanismAdhesion
from shoetrib.plugins.mechanisms.hydrodynamic_wedge import HYDRODYNAMIC_WEDGE, MechanismHydrodynamicWedge
from shoetrib.foundation.records import OperatingCondition, PluginKind

# The worked example of the wedge reference (l = 0.03 m, v = 0.5 m/s, F_N = 500 N).
WORKED = OperatingPoint(normal_force=500.0, sliding_speed=0.5, viscosity=1e-3, untreaded_length=0.03,
                        composite_roughness=5e-6, nominal_contact_area=10e-4, real_contact_area=0.3e-4)


def wedge(**overrides) -> MechanismHydrodynamicWedge:
    defaults = {p.name: p.default for p in HYDRODYNAMIC_WEDGE.parameters}
    return HYDRODYNAMIC_WEDGE.factory(**{**defaults, **overrides})


@pytest.mark.parametrize("viscosity, expected_m", [(1e-3, 1.335e-6), (60e-3, 1.034e-5), (1.0, 4.221e-5)])
def test_film_thickness_matches_the_worked_example(viscosity, expected_m):
    # The worked numbers are given to 4 significant figures, so 0.1 % is the tightest fair check.
    point = dataclasses.replace(WORKED, viscosity=viscosity)
    assert wedge().film_thickness_m(point) == pytest.approx(expected_m, rel=1e-3)
    # And the formula itself, to rounding.
    by_hand = math.sqrt(0.066 * viscosity * 0.03**3 * 0.5 / 500.0)
    assert wedge().film_thickness_m(point) == pytest.approx(by_hand, rel=1e-12)


def test_coefficient_scale_scales_the_film_as_its_square_root():
    assert wedge(film_coefficient_scale=4.0).film_thickness_m(WORKED) == pytest.approx(
        2.0 * wedge().film_thickness_m(WORKED), rel=1e-12)


def test_fluid_force_is_couette_shear_over_the_untreaded_area():
    mechanism = wedge()
    h = mechanism.film_thickness_m(WORKED)
    force = mechanism.friction_force_n(WORKED)
    assert force == pytest.approx(1e-3 * 0.5 * 0.03**2 / h, rel=1e-12)
    # Closed form with h eliminated: F = sqrt(mu v l F_N / C).
    assert force == pytest.approx(math.sqrt(1e-3 * 0.5 * 0.03 * 500.0 / 0.066), rel=1e-12)
    # The sliding direction does not matter.
    assert mechanism.friction_force_n(dataclasses.replace(WORKED, sliding_speed=-0.5)) == pytest.approx(force)


def test_solid_load_fraction_law_and_defaults():
    mechanism = wedge()
    sigma = WORKED.composite_roughness
    cases = [(1.73, 0.5), (1.0, 1.0 / (1.0 + (1 / 1.73) ** 4)), (3.0, 1.0 / (1.0 + (3 / 1.73) ** 4))]
    for film_parameter, expected in cases:
        # Choose the speed that gives this film parameter: h ~ sqrt(v).
        h0 = mechanism.film_thickness_m(WORKED)
        point = dataclasses.replace(WORKED, sliding_speed=0.5 * (film_parameter * sigma / h0) ** 2)
        assert mechanism.film_parameter(point) == pytest.approx(film_parameter, rel=1e-12)
        assert mechanism.solid_load_fraction(point) == pytest.approx(expected, rel=1e-12)
    # The defaults put the mixed regime between film parameters 1 and 3 (phi_s 0.9 -> 0.1).
    assert 0.89 < 1.0 / (1.0 + (1 / 1.73) ** 4) < 0.91 and 0.09 < 1.0 / (1.0 + (3 / 1.73) ** 4) < 0.11


def test_solid_fraction_falls_monotonically_as_the_film_thickens():
    mechanism = wedge()
    speeds = np.geomspace(1e-4, 10.0, 60)
    viscosities = np.geomspace(1e-4, 10.0, 60)
    for points in ([dataclasses.replace(WORKED, sliding_speed=v) for v in speeds],
                   [dataclasses.replace(WORKED, viscosity=mu) for mu in viscosities]):
        thickness = np.array([mechanism.film_thickness_m(p) for p in points])
        fraction = np.array([mechanism.solid_load_fraction(p) for p in points])
        assert np.all(np.diff(thickness) > 0.0)
        assert np.all(np.diff(fraction) < 0.0)
        assert np.all((fraction > 0.0) & (fraction < 1.0))
    # Limits: phi_s -> 1 for a vanishing film, -> 0 for a film far thicker than the roughness.
    assert mechanism.solid_load_fraction(dataclasses.replace(WORKED, sliding_speed=1e-12)) > 1.0 - 1e-9
    assert mechanism.solid_load_fraction(dataclasses.replace(WORKED, composite_roughness=1e-9)) < 1e-9


def test_adhesion_through_the_composition_falls_as_speed_or_viscosity_rise():
    mechanisms = {"adhesion": MechanismAdhesion(shear_strength=100e3), "hydrodynamic-wedge": wedge()}
    for points in ([dataclasses.replace(WORKED, sliding_speed=v) for v in np.geomspace(1e-3, 5.0, 30)],
                   [dataclasses.replace(WORKED, viscosity=mu) for mu in np.geomspace(1e-3, 5.0, 30)]):
        results = [compose_friction(p, mechanisms) for p in points]
        adhesion = np.array([r["forces_n"]["adhesion"] for r in results])
        film = np.array([r["film_thickness_m"] for r in results])
        assert np.all(np.diff(film) > 0.0)
        assert np.all(np.diff(adhesion) < 0.0)


def test_composition_equals_a_hand_computation_for_adhesion_and_wedge():
    point = dataclasses.replace(WORKED, viscosity=60e-3)
    result = compose_friction(point, [("adhesion", MechanismAdhesion(shear_strength=100e3)),
                                      ("hydrodynamic-wedge", wedge())])
    h = math.sqrt(0.066 * 60e-3 * 0.03**3 * 0.5 / 500.0)
    phi = 1.0 / (1.0 + (h / 5e-6 / 1.73) ** 4)
    adhesion = 100e3 * 0.3e-4 * phi
    fluid = 60e-3 * 0.5 * 0.03**2 / h
    assert result["film_thickness_m"] == pytest.approx(h, rel=1e-12)
    assert result["solid_load_fraction"] == pytest.approx(phi, rel=1e-12)
    assert result["forces_n"] == pytest.approx({"adhesion": adhesion, "hydrodynamic-wedge": fluid}, rel=1e-12)
    assert result["solid_force_n"] == pytest.approx(adhesion, rel=1e-12)
    assert result["fluid_force_n"] == pytest.approx(fluid, rel=1e-12)
    assert result["cof"] == pytest.approx((adhesion + fluid) / 500.0, rel=1e-12)


def test_solid_mechanisms_see_the_reduced_normal_force_too():
    class Coulomb:
        def friction_force_n(self, point):
            return 0.4 * point.normal_force

    result = compose_friction(WORKED, {"coulomb": Coulomb(), "wedge": wedge()})
    assert result["forces_n"]["coulomb"] == pytest.approx(0.4 * 500.0 * result["solid_load_fraction"], rel=1e-12)


@pytest.mark.parametrize("change", [{"viscosity": 0.0}, {"sliding_speed": 0.0}, {"untreaded_length": 0.0}])
def test_no_film_gives_no_fluid_force_and_full_solid_load(change):
    point = dataclasses.replace(WORKED, **change)
    mechanism = wedge()
    assert mechanism.film_thickness_m(point) == 0.0
    assert mechanism.friction_force_n(point) == 0.0
    assert mechanism.solid_load_fraction(point) == 1.0
    result = compose_friction(point, {"adhesion": MechanismAdhesion(shear_strength=100e3), "wedge": mechanism})
    assert result["forces_n"]["adhesion"] == pytest.approx(100e3 * 0.3e-4, rel=1e-15)
    assert result["fluid_force_n"] == 0.0 and result["film_thickness_m"] == 0.0
    # Without a film mechanism the composition is the plain sum.
    assert compose_friction(point, {"adhesion": MechanismAdhesion(shear_strength=100e3)})["cof"] == \
        pytest.approx(100e3 * 0.3e-4 / 500.0, rel=1e-15)


def test_a_film_without_roughness_is_refused_naming_the_key():
    with pytest.raises(InputError, match="composite_roughness"):
        wedge().solid_load_fraction(dataclasses.replace(WORKED, composite_roughness=0.0))


@pytest.mark.parametrize("key, value", [("lambda_0", 0.0), ("load_sharing_exponent", -1.0),
                                        ("film_coefficient_scale", math.nan)])
def test_bad_parameters_raise_parameter_errors(key, value):
    with pytest.raises(ParameterError) as error:
        wedge(**{key: value})
    assert error.value.key == key


def test_bad_points_and_mechanism_sets_are_refused():
    with pytest.raises(InputError, match="normal_force"):
        wedge().film_thickness_m(dataclasses.replace(WORKED, normal_force=0.0))
    with pytest.raises(InputError, match="viscosity"):
        wedge().film_thickness_m(dataclasses.replace(WORKED, viscosity=-1.0))
    with pytest.raises(InputError, match="more than one fluid-film"):
        compose_friction(WORKED, {"a": wedge(), "b": wedge()})
    with pytest.raises(InputError, match="share one name"):
        compose_friction(WORKED, [("a", wedge()), ("a", MechanismAdhesion(shear_strength=1.0))])


def test_wedge_is_registered_with_its_dependencies_and_free_parameters():
    registered = PluginRegistry.default().registered(PluginKind.FRICTION_MECHANISM, "hydrodynamic-wedge")
    record = registered.record
    assert registered.module == "shoetrib.plugins.mechanisms"
    assert record.depends_on == {OperatingCondition.SLIDING_SPEED, OperatingCondition.CONTAMINANT_VISCOSITY,
                                 OperatingCondition.NORMAL_FORCE, OperatingCondition.UNTREADED_LENGTH,
                                 OperatingCondition.ROUGHNESS}
    assert [p.key for p in record.free_parameters] == ["lambda_0", "load_sharing_exponent", "film_coefficient_scale",
                                                       "roughness_exponent", "film_area_fraction"]
    assert is_film_mechanism(wedge()) and not is_film_mechanism(MechanismAdhesion(shear_strength=1.0))


def test_new_parameters_at_their_defaults_give_the_plain_law_bit_for_bit():
    # What shoe-cof studies build (no new keys) and the explicit defaults: equal to the last bit.
    plain = MechanismHydrodynamicWedge(lambda_0=1.73, load_sharing_exponent=4.0)
    explicit = wedge(roughness_exponent=1.0, film_area_fraction=1.0, film_coefficient_scale=1.0)
    for viscosity in (1e-3, 60e-3, 1.0):
        point = dataclasses.replace(WORKED, viscosity=viscosity)
        h = math.sqrt(0.066 * viscosity * 0.03**3 * 0.5 / 500.0)
        assert explicit.solid_load_fraction(point) == plain.solid_load_fraction(point) == \
            1.0 / (1.0 + (h / 5e-6 / 1.73) ** 4.0)
        assert explicit.friction_force_n(point) == plain.friction_force_n(point) == viscosity * 0.5 * 0.03**2 / h


def test_film_area_fraction_zero_is_no_film_at_all():
    """The nesting value: f = 0 leaves the solid mechanisms the whole load and adds no force."""
    off = wedge(film_area_fraction=0.0, lambda_0=0.3, load_sharing_exponent=2.0, film_coefficient_scale=5.0)
    for viscosity in (1e-3, 60e-3, 1.0):
        point = dataclasses.replace(WORKED, viscosity=viscosity)
        assert off.solid_load_fraction(point) == 1.0 and off.friction_force_n(point) == 0.0
        composed = compose_friction(point, {"adhesion": MechanismAdhesion(shear_strength=100e3), "wedge": off})
        assert composed["cof"] == compose_friction(point, {"adhesion": MechanismAdhesion(shear_strength=100e3)})["cof"]


def test_partial_film_and_roughness_scale_by_hand():
    point = dataclasses.replace(WORKED, viscosity=60e-3, composite_roughness=8e-6)
    h = math.sqrt(0.066 * 2.0 * 60e-3 * 0.03**3 * 0.5 / 500.0)
    sigma_eff = 5e-6 * (8e-6 / 5e-6) ** 0.5  # sigma_ref (sigma / sigma_ref)^q, q = 0.5
    phi = 1.0 / (1.0 + (h / sigma_eff / 2.0) ** 3.0)
    mechanism = wedge(lambda_0=2.0, load_sharing_exponent=3.0, film_coefficient_scale=2.0, roughness_exponent=0.5,
                      film_area_fraction=0.6)
    assert mechanism.film_thickness_m(point) == pytest.approx(h, rel=1e-12)
    assert mechanism.solid_load_fraction(point) == pytest.approx(1.0 - 0.6 * (1.0 - phi), rel=1e-12)
    assert mechanism.friction_force_n(point) == pytest.approx(0.6 * 60e-3 * 0.5 * 0.03**2 / h, rel=1e-12)


@pytest.mark.parametrize("key, value", [("roughness_exponent", -0.1), ("film_area_fraction", 1.5)])
def test_new_parameters_out_of_range_are_refused(key, value):
    with pytest.raises(ParameterError) as error:
        wedge(**{key: value})
    assert error.value.key == key
