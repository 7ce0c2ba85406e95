"""Built-in material laws: registration, parameter checks, closed forms and their Warp stress update."""

import json

import numpy as np
import pluggy
import pytest

from shoetrib.foundation import hookspecs
from shoetrib.foundation.errors import ParameterError
from shoetrib.contracts.material import MaterialLaw, harmonic_test, relaxation_test
from shoetrib.plugins import materials
from shoetrib.plugins.materials.elastic import gent_youngs_modulus_pa, make_elastic, make_shore_a
from shoetrib.plugins.materials.prony import make_prony
from shoetrib.plugins.materials.standard_linear_solid import make_standard_linear_solid

MPA = 1e6
NEOLITE = dict(shear_moduli=[16.36 * MPA, 3.47 * MPA, 5.028 * MPA, 2.638 * MPA, 3.093 * MPA], tau1=4703.7)
HARDNESS_HIGH = dict(g0=4.39 * MPA, ginf=1.84 * MPA, gamma=0.022)  # SCIENCE.md Table 5-1


def registered_records():
    manager = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    manager.add_hookspecs(hookspecs)
    manager.register(materials)
    return {record.name: record for records in manager.hook.shoetrib_material_laws() for record in records}


def all_laws():
    return [make_prony(**NEOLITE), make_standard_linear_solid(**HARDNESS_HIGH),
            make_elastic(youngs_modulus=10 * MPA), make_shore_a(hardness=76.0)]


def test_hook_registers_every_law_with_documented_parameters():
    records = registered_records()
    assert set(records) == {"prony", "standard-linear-solid", "elastic", "shore-a", "master-curve", "glass-transition",
                            "prony-with-branch"}
    for record in records.values():
        assert record.description and callable(record.factory)
        for parameter in record.parameters:
            assert parameter.description
            json.dumps(parameter.describe())
    assert [p.key for p in records["prony"].parameters] == [
        "shear_moduli_mpa", "relaxation_times_s", "tau1_s", "long_term_shear_modulus_mpa", "poisson_ratio",
        "density_kg_m3"]
    assert records["standard-linear-solid"].parameter("gamma").key == "gamma_per_s"
    assert records["shore-a"].parameter("hardness").key == "hardness_shore_a"


@pytest.mark.parametrize("law", all_laws(), ids=lambda law: law.name)
def test_every_law_follows_the_contract(law):
    assert isinstance(law, MaterialLaw)
    description = json.loads(json.dumps(law.describe()))
    assert description["law"] == law.name
    nu = law.poisson_ratio
    g0 = law.instantaneous_shear_modulus
    assert law.relaxation_modulus(0.0) == pytest.approx(g0, rel=1e-12)
    assert law.relaxation_modulus(1e30) == pytest.approx(law.long_term_shear_modulus, rel=1e-12, abs=1e-9)
    assert law.complex_modulus(1e30).real == pytest.approx(g0, rel=1e-9)
    assert law.bulk_modulus == pytest.approx(2 * g0 * (1 + nu) / (3 * (1 - 2 * nu)), rel=1e-12)
    assert law.youngs_modulus_instantaneous == pytest.approx(2 * g0 * (1 + nu), rel=1e-12)
    assert law.history_slots == 9 and law.density == 1200.0


def test_neolite_relaxation_through_the_warp_law(device):
    # SCIENCE.md Table 3-2 neolite, 10 % isochoric compression held 240 s: apparent G(t) from
    # sigma11 - sigma22 within 0.5 % of the Prony series (the law is exact up to float32 rounding).
    law = make_prony(**NEOLITE)
    test = relaxation_test(law, compression_strain=0.1, hold_s=240.0, step_count=2400, device=device)
    assert test.time_s[-1] == pytest.approx(240.0)
    expected = (np.array(NEOLITE["shear_moduli"]) * np.exp(-test.time_s[:, None] / law.relaxation_times_s)).sum(1)
    assert np.abs(test.shear_modulus_pa / expected - 1.0).max() < 5e-3


def test_standard_linear_solid_relaxation_through_the_warp_law(device):
    # Table 5-1 hardness-high: G(t) = G_inf + (G_0 - G_inf) exp(-gamma t) within 0.5 %.
    law = make_standard_linear_solid(**HARDNESS_HIGH)
    test = relaxation_test(law, device=device)
    expected = 1.84 * MPA + (4.39 - 1.84) * MPA * np.exp(-0.022 * test.time_s)
    assert np.abs(test.shear_modulus_pa / expected - 1.0).max() < 5e-3


def test_zero_modulus_terms_are_harmless(device):
    # Table 4-2 shoe S5 has G4 = 0: the term is left out of the Warp struct, not the closed form.
    law = make_prony(shear_moduli=[2.989 * MPA, 23.27, 0.4003 * MPA, 0.0, 0.2885 * MPA], tau1=4450.38)
    assert law.warp_material().term_count == 4
    test = relaxation_test(law, hold_s=10.0, step_count=100, device=device)
    assert np.abs(test.shear_modulus_pa / law.relaxation_modulus(test.time_s) - 1.0).max() < 5e-3


def test_prony_complex_modulus_closed_form():
    # Storage and loss written separately (pyvisco's form) against the law's complex form; 1e-12.
    law = make_prony(**NEOLITE, long_term_shear_modulus=0.5 * MPA)
    omega = np.geomspace(1e-6, 1e4, 50)
    wt = omega[:, None] * law.relaxation_times_s
    g = law.shear_moduli_pa
    storage = 0.5 * MPA + (g * wt**2 / (1 + wt**2)).sum(1)
    loss = (g * wt / (1 + wt**2)).sum(1)
    modulus = law.complex_modulus(omega)
    np.testing.assert_allclose(modulus.real, storage, rtol=1e-12)
    np.testing.assert_allclose(modulus.imag, loss, rtol=1e-12)


def test_standard_linear_solid_loss_peak():
    # G''_max = G_1 / 2 at omega tau = 1, tan(delta)_max = G_1 / (2 sqrt(G_inf G_0)) at
    # omega tau = sqrt(G_inf / G_0) (VALIDATION.md 4); the grid spacing (1e-4 in log10) gives 1e-6.
    law = make_standard_linear_solid(**HARDNESS_HIGH)
    omega = np.geomspace(1e-4, 10.0, 50001)
    modulus = law.complex_modulus(omega)
    g1, g0, ginf = 2.55 * MPA, 4.39 * MPA, 1.84 * MPA
    assert omega[np.argmax(modulus.imag)] == pytest.approx(0.022, rel=1e-3)
    assert modulus.imag.max() == pytest.approx(g1 / 2, rel=1e-6)
    tan_delta = modulus.imag / modulus.real
    assert omega[np.argmax(tan_delta)] == pytest.approx(0.022 * np.sqrt(ginf / g0), rel=1e-3)
    assert tan_delta.max() == pytest.approx(g1 / (2 * np.sqrt(ginf * g0)), rel=1e-6)
    # and the same as one-term Prony series
    prony = make_prony(shear_moduli=[g1], relaxation_times=[1 / 0.022], long_term_shear_modulus=ginf)
    np.testing.assert_allclose(prony.complex_modulus(omega), modulus, rtol=1e-12)


@pytest.mark.parametrize("law_name", ["prony", "standard-linear-solid"])
def test_harmonic_material_point_recovers_the_complex_modulus(device, law_name):
    # Small harmonic shear (1e-3) through the Warp law at frequencies a decade below, at and a
    # decade above a loss peak: G' and G'' within 2 % of the closed form (measured ~3e-4).
    if law_name == "prony":
        law = make_prony(**NEOLITE)
        peak = 1.0 / law.relaxation_times_s[2]
    else:
        law = make_standard_linear_solid(**HARDNESS_HIGH)
        peak = 0.022
    for omega in (0.1 * peak, peak, 10.0 * peak):
        test = harmonic_test(law, omega, 1e-3, device=device)
        expected = law.complex_modulus(omega)
        assert test.storage_modulus_pa == pytest.approx(expected.real, rel=2e-2)
        assert test.loss_modulus_pa == pytest.approx(expected.imag, rel=2e-2)


def test_gent_shore_a_matches_table_5_1():
    # Table 5-1: E = 13.18, 7.44, 4.24 MPa for Shore A 85, 76, 64, and G_0 = E / 3 at nu = 0.499
    # (E / (2 (1 + nu)) = E / 2.998), both within 0.5 %.
    for hardness, youngs_mpa in [(85, 13.18), (76, 7.44), (64, 4.24)]:
        assert gent_youngs_modulus_pa(hardness) / MPA == pytest.approx(youngs_mpa, rel=5e-3)
        law = make_shore_a(hardness=hardness, poisson_ratio=0.499)
        assert law.instantaneous_shear_modulus / MPA == pytest.approx(youngs_mpa / 3.0, rel=5e-3)
        assert law.complex_modulus(1.0).imag == 0.0


@pytest.mark.parametrize("factory, arguments, key", [
    (make_prony, dict(NEOLITE, relaxation_times=[1.0] * 5), "relaxation_times_s"),
    (make_prony, dict(shear_moduli=[1 * MPA] * 5), "relaxation_times_s"),
    (make_prony, dict(shear_moduli=[1 * MPA] * 2, relaxation_times=[1.0]), "relaxation_times_s"),
    (make_prony, dict(shear_moduli=[1 * MPA] * 9, tau1=1.0), "shear_moduli_mpa"),
    (make_prony, dict(shear_moduli=[0.0, 0.0], tau1=1.0), "shear_moduli_mpa"),
    (make_prony, dict(shear_moduli=[-1.0], tau1=1.0), "shear_moduli_mpa"),
    (make_prony, dict(NEOLITE, poisson_ratio=0.5), "poisson_ratio"),
    (make_prony, dict(NEOLITE, density=50.0), "density_kg_m3"),
    (make_standard_linear_solid, dict(HARDNESS_HIGH, ginf=5 * MPA), "ginf_mpa"),
    (make_standard_linear_solid, dict(HARDNESS_HIGH, gamma=0.0), "gamma_per_s"),
    (make_elastic, dict(youngs_modulus=-1.0), "youngs_modulus_mpa"),
    (make_shore_a, dict(hardness=99.0), "hardness_shore_a"),
])
def test_bad_parameters_name_their_key(factory, arguments, key):
    with pytest.raises(ParameterError) as caught:
        factory(**arguments)
    assert caught.value.key == key
    assert caught.value.valid


def test_out_of_range_error_reports_config_units():
    with pytest.raises(ParameterError) as caught:
        make_prony(shear_moduli=[2e11], tau1=1.0)
    assert caught.value.value == pytest.approx(2e5)  # MPa, as written in the config
    assert "MPa" in caught.value.valid


def test_broadband_law_needs_a_band_cut_before_the_kernels():
    from shoetrib.foundation.errors import ParameterError
    from shoetrib.plugins.materials.families import family_material

    tread = family_material("tread-like")
    assert tread.shear_moduli_pa.size > 8
    with pytest.raises(ParameterError, match="cut to a run's band"):
        tread.warp_material()
    # the closed forms keep every arm: G(0) is the glassy modulus, G(inf) the rubbery one
    assert tread.relaxation_modulus(0.0) == pytest.approx(tread.instantaneous_shear_modulus, rel=1e-12)
    assert tread.relaxation_modulus(1e30) == pytest.approx(tread.long_term_shear_modulus, rel=1e-12)


def test_master_curve_config_errors_name_the_problem():
    from shoetrib.foundation.errors import InputError
    from shoetrib.plugins.materials.master_curve import make_master_curve

    f = [1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3]
    storage = [5e6, 6e6, 7e6, 9e6, 12e6, 16e6]
    with pytest.raises(InputError, match="< 0"):
        make_master_curve(frequencies=f, storage_moduli=storage, loss_moduli=[1e6, -1e5, 1e6, 1e6, 1e6, 1e6],
                          wlf_c1=8.86, wlf_c2=101.6)
    with pytest.raises(InputError, match="decades"):
        make_master_curve(frequencies=f[:3], storage_moduli=storage[:3], loss_moduli=[1e6] * 3, wlf_c1=8.86,
                          wlf_c2=101.6)
    with pytest.raises(InputError, match="WLF"):
        make_master_curve(frequencies=f, storage_moduli=storage, loss_moduli=[1e6] * 6)
