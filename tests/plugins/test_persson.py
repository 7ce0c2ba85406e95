"""Persson's hysteresis friction: its exact full-contact limit, the contact area laws, a trapezoid reference,
the spectra of every surface plugin, and the `persson` mechanism plugin."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from reference import persson_reference, viscoelastic_sinusoid as closed_form

from shoetrib.inputs.config import build_plugin, resolve_plugin_table
from shoetrib.foundation.errors import InputError
from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.plugins.materials.elastic import MaterialElastic
from shoetrib.plugins.materials.standard_linear_solid import MaterialStandardLinearSolid
from shoetrib.plugins.mechanisms.persson import MechanismPersson
from shoetrib.plugins.mechanisms.persson_spectra import (SpectrumContinuous, SpectrumForm, cosine_series,
                                                         self_affine_areal)
from shoetrib.plugins.mechanisms.persson_surfaces import surface_spectrum
from shoetrib.plugins.mechanisms.persson_theory import contact_modulus, persson_hysteresis
from shoetrib.studies.shoe_cof import MECHANISMS
from shoetrib.plugins.surfaces.measured import SurfaceMeasured
from shoetrib.plugins.surfaces.sawtooth import SurfaceSawtooth
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.plugins.surfaces.sinusoid import SurfaceSinusoid
from shoetrib.foundation.records import PluginKind

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# A fast SLS (loss peak at omega = 1e4 rad/s) in shear: G_inf 1 MPa, G_0 10 MPa, tau 1e-4 s.
SLS = MaterialStandardLinearSolid(10e6, 1e6, 1e4, poisson_ratio=0.499)
SPEEDS_M_S = np.array([1e-3, 1e-2, 0.1592, 1.0, 10.0])


def _sls_shear(omega):
    return closed_form.standard_linear_solid_shear_modulus(omega, 1e6, 9e6, 1e-4)


def _validation_sls(omega):
    """VALIDATION.md 1.4 and 3: E_inf 3 MPa, E_1 27 MPa, tau 1e-4 s, nu = 0.5, as E* = E / (1 - nu^2)."""
    iwt = 1j * np.asarray(omega) * 1e-4
    return (3e6 + 27e6 * iwt / (1.0 + iwt)) / 0.75


# -- the exact limit: one sinusoid in full contact ----------------------------------------------------


def test_one_sinusoid_at_high_pressure_gives_the_full_contact_closed_form():
    """mu = (k h)^2 Im E*(k v) / (4 p) (VALIDATION.md 1.1, its own code in tests/reference)."""
    surface = SurfaceSinusoid(0.5e-6, 100e-6)
    spectrum = surface_spectrum(surface)
    modulus = contact_modulus(SLS)
    amplitude = closed_form.full_contact_pressure(SPEEDS_M_S, 100e-6, 0.5e-6, _sls_shear, SLS.bulk_modulus)
    pressure = 4.0 * amplitude.max()  # erf(4) = 1 - 1.5e-8: P and S are 1 to that
    expected = closed_form.hysteresis_friction_coefficient(SPEEDS_M_S, 100e-6, 0.5e-6, pressure, _sls_shear,
                                                           SLS.bulk_modulus)
    result = persson_hysteresis(spectrum, modulus, pressure, SPEEDS_M_S)
    # Tolerance 1e-7: P, S differ from 1 by < 1e-7 at 4 x the full-contact pressure; the rest is algebra.
    np.testing.assert_allclose(result.friction_coefficient, expected, rtol=1e-7)
    assert np.all(result.contact_area_ratio > 1.0 - 1e-7)
    exact = persson_hysteresis(spectrum, modulus, pressure, SPEEDS_M_S, full_contact=True)
    np.testing.assert_allclose(exact.friction_coefficient, expected, rtol=1e-12)  # rounding only


def test_full_contact_sinusoid_reproduces_the_validation_table():
    """VALIDATION.md 1.4's printed mu(v) (lambda 100 um, amplitude 0.5 um, 1 MPa), 6 digits: rtol 1e-5."""
    spectrum = cosine_series(np.array([2.0 * np.pi / 100e-6]), np.array([0.5e-6]))
    printed = [5.58091e-05, 5.55918e-04, 4.44132e-03, 1.37879e-03, 1.41336e-04]
    result = persson_hysteresis(spectrum, _validation_sls, 1e6, SPEEDS_M_S, full_contact=True)
    np.testing.assert_allclose(result.friction_coefficient, printed, rtol=1e-5)


def test_full_contact_friction_falls_as_one_over_pressure_and_peaks_at_the_loss_peak():
    spectrum = surface_spectrum(SurfaceSinusoid(0.5e-6, 100e-6))
    modulus = contact_modulus(SLS)
    result = persson_hysteresis(spectrum, modulus, [2e6, 4e6, 8e6], SPEEDS_M_S, full_contact=True)
    np.testing.assert_allclose(result.friction_coefficient * [[2e6], [4e6], [8e6]],
                               np.broadcast_to(result.friction_coefficient[0] * 2e6, (3, 5)), rtol=1e-12)
    speeds = np.geomspace(1e-3, 10.0, 801)
    mu = persson_hysteresis(spectrum, modulus, 4e6, speeds, full_contact=True).friction_coefficient
    peak = closed_form.peak_speed(100e-6, _sls_shear, SLS.bulk_modulus)
    assert speeds[np.argmax(mu)] == pytest.approx(peak, rel=0.012)  # one grid step is 1.2 %


# -- limits of the contact area and of the friction ----------------------------------------------------


@pytest.mark.parametrize("form", ["areal", "line"])
def test_elastic_rubber_has_no_hysteresis_and_the_closed_form_contact_area(form):
    surface = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1)
    spectrum = surface_spectrum(surface, form=form)
    rubber = MaterialElastic(6e6, poisson_ratio=0.49)
    result = persson_hysteresis(spectrum, contact_modulus(rubber), [1e4, 1e5, 1e6], [0.0, 0.3, 3.0])
    assert np.all(result.friction_coefficient == 0.0)
    e_star = rubber.youngs_modulus_pa / (1.0 - 0.49 ** 2)
    _, gradient = spectrum.rms_height_and_slope()
    # A/A0 = erf(sqrt(2) sigma0 / (E* g)); the bins' g differs from the fine one by the midpoint rule (< 1e-3).
    expected = [math.erf(math.sqrt(2.0) * p / (e_star * gradient)) for p in (1e4, 1e5, 1e6)]
    np.testing.assert_allclose(result.contact_area_ratio, np.repeat(np.array(expected)[:, None], 3, axis=1),
                               rtol=2e-3)


def test_contact_area_grows_in_proportion_to_load_at_small_loads_and_tends_to_one():
    spectrum = surface_spectrum(SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=2e-6))
    rubber = MaterialElastic(6e6, poisson_ratio=0.49)
    e_star = rubber.youngs_modulus_pa / (1.0 - 0.49 ** 2)
    _, slope = spectrum.rms_height_and_slope()
    small = np.array([1e-4, 3e-4, 1e-3]) * e_star * slope
    area = persson_hysteresis(spectrum, contact_modulus(rubber), small, 0.0).contact_area_ratio
    # A/A0 -> sqrt(8/pi) sigma0 / (E* g); erf's next term is x^2 / 3 < 1e-6 of it here.
    np.testing.assert_allclose(area / small, math.sqrt(8.0 / math.pi) / (e_star * slope), rtol=1e-6)
    large = persson_hysteresis(spectrum, contact_modulus(rubber), np.array([1.0, 10.0, 100.0]) * e_star * slope, 0.0)
    # erf(sqrt(2) sigma0 / (E* g)) at every load; 1 to double precision from 10 E* g up.
    assert large.contact_area_ratio[0] == pytest.approx(math.erf(math.sqrt(2.0)), rel=1e-9)
    assert np.all(np.diff(large.contact_area_ratio) >= 0.0) and large.contact_area_ratio[-1] == 1.0


def test_friction_rises_then_falls_through_the_loss_peak_on_a_self_affine_floor():
    spectrum = surface_spectrum(SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1))
    speeds = np.geomspace(1e-7, 1e3, 41)
    mu = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, speeds).friction_coefficient
    peak = int(np.argmax(mu))
    assert 3 < peak < speeds.size - 4
    assert np.all(np.diff(mu[:peak + 1]) > 0.0) and np.all(np.diff(mu[peak:]) < 0.0)
    assert mu[0] < 0.01 * mu[peak] and mu[-1] < 0.05 * mu[peak]


# -- against the reference written from the equations ---------------------------------------------------


def test_areal_form_reproduces_the_validation_worked_example():
    """VALIDATION.md 3: H 0.8 on 1e4..1e7 rad/m, 10 um rms, 0.2 MPa, S = 1; printed to 3-4 digits."""
    spectrum = self_affine_areal(10e-6, 0.8, q_min_rad_m=1e4, q_roll_off_rad_m=1e4, q_max_rad_m=1e7)
    speeds = [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
    result = persson_hysteresis(spectrum, _validation_sls, 0.2e6, speeds, gamma=1.0)
    # Half a unit of the last printed digit, plus 1e-3 for the default bins against 1201 trapezoid points.
    np.testing.assert_allclose(result.friction_coefficient, [0.0980, 0.5072, 0.5420, 0.3681, 0.1339],
                               rtol=1e-3, atol=5e-5)
    np.testing.assert_allclose(result.contact_area_ratio, [0.0990, 0.0379, 0.0149, 0.0115, 0.0106],
                               rtol=1e-3, atol=5e-5)


@pytest.mark.parametrize("speed", [3e-4, 3e-2, 3.0])
def test_areal_and_line_forms_match_the_trapezoid_reference_with_the_correction(speed):
    """The bins and per-bin means of S P against plain trapezoids (1201 q x 721 phi; 4001 q): rtol 2e-3."""
    areal = self_affine_areal(10e-6, 0.8, q_min_rad_m=1e4, q_roll_off_rad_m=3e4, q_max_rad_m=1e7)
    expected = persson_reference.areal_friction(areal.density, _validation_sls, 0.3e6, speed, 1e4, 1e7, gamma=0.5)
    result = persson_hysteresis(areal, _validation_sls, 0.3e6, speed, gamma=0.5)
    assert result.friction_coefficient == pytest.approx(expected[0], rel=2e-3)
    assert result.contact_area_ratio == pytest.approx(expected[1], rel=2e-3)
    line = SpectrumContinuous(SpectrumForm.LINE, lambda q: 1e-17 * (q / 1e4) ** -2.6, 1e4, 1e7)
    expected = persson_reference.line_friction(line.density, _validation_sls, 0.3e6, speed, 1e4, 1e7, gamma=0.5)
    result = persson_hysteresis(line, _validation_sls, 0.3e6, speed, gamma=0.5)
    assert result.friction_coefficient == pytest.approx(expected[0], rel=2e-3)
    assert result.contact_area_ratio == pytest.approx(expected[1], rel=2e-3)


def test_quadrature_is_converged_at_the_default_resolution():
    spectrum = surface_spectrum(SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1))
    speeds = [1e-4, 1e-2, 1.0]
    coarse = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, speeds).friction_coefficient
    angles = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, speeds, angle_points=96).friction_coefficient
    bins = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, speeds, points_per_decade=160).friction_coefficient
    np.testing.assert_allclose(coarse, angles, rtol=1e-4)
    np.testing.assert_allclose(coarse, bins, rtol=2e-3)


def test_friction_bands_add_up_to_the_whole_spectrum():
    """What a sub-mesh term needs: mu(q0..qc) + mu(qc..q1) = mu(q0..q1), the contact area from q0 in both."""
    lines = surface_spectrum(SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=1e-6))
    continuous = surface_spectrum(SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1))
    for spectrum, rtol in ((lines, 1e-12), (continuous, 2e-3)):  # a new bin edge at qc moves the midpoints
        cut = math.sqrt(spectrum.q_min_rad_m * spectrum.q_max_rad_m)
        whole = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, 0.1).friction_coefficient
        low = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, 0.1, (None, cut)).friction_coefficient
        high = persson_hysteresis(spectrum, contact_modulus(SLS), 3e5, 0.1, (cut, None)).friction_coefficient
        assert low + high == pytest.approx(whole, rel=rtol)
        assert 0.0 < high < whole


# -- spectra of the surface plugins ---------------------------------------------------------------------


@pytest.mark.parametrize("surface, rtol", [
    (SurfaceSinusoid(1e-6, 100e-6), 1e-12),
    # The harmonics beyond n = 4095 carry 1e-4 of the sharp sawtooth's slope^2.
    (SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=0.0), 1e-4),
    (SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=2e-6), 1e-6),
])
def test_ridge_spectra_carry_the_surface_rms_height_and_slope(surface, rtol):
    height, slope = surface_spectrum(surface).rms_height_and_slope()
    assert height == pytest.approx(surface.rms_height_m, rel=1e-9)
    assert slope == pytest.approx(surface.rms_slope, rel=rtol)
    with pytest.raises(InputError, match="line form"):
        surface_spectrum(surface, form="areal")


def test_self_affine_spectra_model_and_samples():
    surface = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1)
    q0, q1 = 2.0 * np.pi / 500e-6, 2.0 * np.pi / 5e-6
    model = surface_spectrum(surface)
    height, gradient = model.rms_height_and_slope()
    assert height == pytest.approx(5e-6, rel=1e-6)
    # Continuous power law with no plateau (box = roll-off):
    # g^2 / h^2 = 2H (q1^(2-2H) - q0^(2-2H)) / ((2-2H) (q0^-2H - q1^-2H)).
    ratio = 1.6 * (q1 ** 0.4 - q0 ** 0.4) / (0.4 * (q0 ** -1.6 - q1 ** -1.6))
    assert gradient == pytest.approx(5e-6 * math.sqrt(ratio), rel=1e-4)
    # A line cut has half the squared gradient along x, less the waves along x longer than the box (1 %).
    _, slope = surface_spectrum(surface, form="line").rms_height_and_slope()
    assert slope == pytest.approx(gradient / math.sqrt(2.0), rel=0.02)
    # The realisation: exact rms; the ring average puts each ring's modes at its mean |q| (1.5 % in g).
    height, gradient = surface_spectrum(surface, source="samples").rms_height_and_slope()
    assert height == pytest.approx(5e-6, rel=1e-9)
    assert gradient == pytest.approx(surface.rms_gradient, rel=0.015)
    x, z = surface.profile(surface.period_m, surface.period_m / 4096)
    height, slope = surface_spectrum(surface, form="line", source="samples").rms_height_and_slope()
    assert height == pytest.approx(np.std(z[:-1]), rel=1e-9)
    assert slope == pytest.approx(np.sqrt(np.mean((np.diff(z) / np.diff(x)) ** 2)), rel=1e-3)  # the difference's error


@pytest.mark.parametrize("name", ["SurfaceTopography_dektak-1.csv", "SurfaceTopography_matrix-2.txt"])
def test_measured_spectra_follow_the_data(shared_data, name):
    surface = SurfaceMeasured(shared_data(f"topography/{name}"))
    described = surface.describe()
    slope_key = "rms_gradient" if surface.heights_m.ndim == 2 else "rms_slope"
    # Without a window the periodogram keeps the rms height (Parseval; the map loses the corners
    # beyond the Nyquist circle, 0.3 %); its slope holds the seam's step, so a window is the default.
    height, _ = surface_spectrum(surface, window="none").rms_height_and_slope()
    assert height == pytest.approx(described["rms_height_m"], rel=0.01)
    # Hann tapers the ends: the slope within 10 % of the data's (the conventions' factors are 2 pi).
    _, slope = surface_spectrum(surface).rms_height_and_slope()
    assert slope == pytest.approx(described[slope_key], rel=0.10)


# -- material interface ---------------------------------------------------------------------------------


def test_contact_modulus_takes_a_temperature_shift_in_any_of_its_forms():
    omega = np.geomspace(1.0, 1e8, 9)
    reference = contact_modulus(SLS)
    shifted = SimpleNamespace(complex_modulus=SLS.complex_modulus, bulk_modulus=SLS.bulk_modulus,
                              shift_factor=lambda t_c: 10.0 ** (-(t_c - 20.0) / 10.0))
    np.testing.assert_allclose(contact_modulus(shifted, temperature_c=0.0)(omega), reference(100.0 * omega))
    keyword = SimpleNamespace(bulk_modulus=SLS.bulk_modulus,
                              complex_modulus=lambda omega, temperature_c=20.0: SLS.complex_modulus(omega * 2.0))
    np.testing.assert_allclose(contact_modulus(keyword, temperature_c=5.0)(omega), reference(2.0 * omega))
    law = SimpleNamespace(at_temperature=lambda t_c: SLS, bulk_modulus=SLS.bulk_modulus)
    np.testing.assert_allclose(contact_modulus(law, temperature_c=5.0)(omega), reference(omega))
    prony_only = SimpleNamespace(shear_moduli_pa=[9e6], relaxation_times_s=[1e-4], long_term_shear_modulus=1e6,
                                 bulk_modulus=SLS.bulk_modulus)
    np.testing.assert_allclose(contact_modulus(prony_only)(omega), reference(omega), rtol=1e-12)
    # E* = E / (1 - nu^2) for an elastic law; a viscoelastic one keeps its glassy K, so nu(0) is nearer 0.5.
    rubber = MaterialElastic(6e6, poisson_ratio=0.49)
    assert contact_modulus(rubber)(np.array([0.0, 1e6])) == pytest.approx(6e6 / (1.0 - 0.49 ** 2), rel=1e-12)
    relaxed = closed_form.plane_strain_modulus(1e6, SLS.bulk_modulus)
    assert contact_modulus(SLS)(np.array([0.0]))[0] == pytest.approx(relaxed, rel=1e-12)


# -- the mechanism plugin ----------------------------------------------------------------------------------


def _mechanism(**values) -> MechanismPersson:
    registry = PluginRegistry.default()
    table = resolve_plugin_table(MECHANISMS, {"name": "persson", **values}, "mechanisms[0]", registry,
                                 base_dir=Path("."))
    return build_plugin(registry, PluginKind.FRICTION_MECHANISM, "name", table, where="mechanisms[0]")


def test_mechanism_sums_persson_friction_over_the_contact_faces():
    floor = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1)
    mechanism = _mechanism(gamma=0.5, short_wavelength_um=10.0).bind_study(SLS, floor)
    assert mechanism.q_band_rad_m == (None, pytest.approx(2.0 * np.pi / 10e-6))
    pressure, area = np.array([0.0, 1e5, 3e5, 6e5]), np.array([1e-4, 2e-4, 1e-4, 0.5e-4])
    field = SimpleNamespace(face_pressure=pressure, face_area=area, normal_force=float(np.sum(pressure * area)))
    point = OperatingPoint(normal_force=0.5 * field.normal_force, sliding_speed=0.3, contact=field)
    mu = persson_hysteresis(surface_spectrum(floor), contact_modulus(SLS), pressure[1:] * 0.5, 0.3,
                            (None, 2.0 * np.pi / 10e-6)).friction_coefficient
    # Under a film carrying half the load every face pressure is halved, as for `hysteresis`.
    assert mechanism.friction_force_n(point) == pytest.approx(np.sum(mu * 0.5 * pressure[1:] * area[1:]), rel=1e-12)
    mean = OperatingPoint(normal_force=30.0, sliding_speed=0.3, nominal_contact_area=1e-4)
    single = persson_hysteresis(surface_spectrum(floor), contact_modulus(SLS), 3e5, 0.3, (None, 2.0 * np.pi / 10e-6))
    assert mechanism.friction_force_n(mean) == pytest.approx(float(single.friction_coefficient) * 30.0, rel=1e-12)


def test_mechanism_needs_its_study_and_checks_its_inputs():
    with pytest.raises(InputError, match="material law and floor surface"):
        _mechanism().friction_force_n(OperatingPoint(normal_force=30.0, sliding_speed=0.3, nominal_contact_area=1e-4))
    with pytest.raises(InputError, match="short wavelength"):
        _mechanism(long_wavelength_um=10.0, short_wavelength_um=20.0)
    with pytest.raises(InputError, match="gamma"):
        _mechanism(gamma=1.5)
    spectrum = surface_spectrum(SurfaceSinusoid(1e-6, 100e-6))
    with pytest.raises(InputError, match="positive nominal pressures"):
        persson_hysteresis(spectrum, contact_modulus(SLS), [1e5, -1.0], 0.1)
    with pytest.raises(InputError, match="holds no wavenumber"):
        persson_hysteresis(spectrum, contact_modulus(SLS), 1e5, 0.1, (1e6, None))


def test_example_prints_friction_against_speed_at_three_pressures(capsys):
    import importlib.util

    spec = importlib.util.spec_from_file_location("persson_curve", EXAMPLES / "mechanisms" / "persson_curve.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    table = module.main(["--speeds", "5"])
    printed = capsys.readouterr().out
    assert "mu @ 1000 kPa" in printed and len(table["rows"]) == 3 * 5  # three materials x five speeds
    assert all(len(row["mu"]) == 3 and all(m >= 0.0 for m in row["mu"]) for row in table["rows"])


def test_removed_spectrum_of_a_low_pass_filter_carries_its_rms():
    from shoetrib.micro.spectrum_filter import low_pass_map, low_pass_profile

    from shoetrib.plugins.mechanisms.persson_surfaces import removed_spectrum

    surface = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1)
    period, z = surface.periodic_profile_samples()
    _, removed = low_pass_profile(z, period, 20e-6)
    height, slope = removed_spectrum(removed).rms_height_and_slope()
    assert (height, slope) == pytest.approx((removed.removed_rms_height_m, removed.removed_rms_slope), rel=1e-9)
    period_x, period_y, heights = surface.periodic_map_samples()
    _, removed = low_pass_map(heights, period_x, period_y, 20e-6)
    height, _ = removed_spectrum(removed).rms_height_and_slope()
    assert height == pytest.approx(removed.removed_rms_height_m, rel=1e-9)


def test_a_shoe_cof_run_binds_its_material_and_floor_to_persson():
    import tomllib

    from shoetrib.inputs.config import resolve_study
    from shoetrib.multiscale.orchestrator import shoe_mechanisms

    raw = tomllib.loads((EXAMPLES / "shoe" / "quickstart_s3_vinyl_sawtooth.toml").read_text())
    raw["mechanisms"] = [{"name": "persson", "form": "line"}, {"name": "adhesion", "sigma_s_kpa": 20.0}]
    registry = PluginRegistry.default()
    run = resolve_study(raw, registry, base_dir=EXAMPLES).runs[0]
    mechanisms = dict(shoe_mechanisms(run, registry))
    persson = mechanisms["persson"]
    floor = build_plugin(registry, PluginKind.SURFACE, "surface", run["floor_surface"], where="floor_surface")
    material = build_plugin(registry, PluginKind.MATERIAL_LAW, "law", run["material"], where="material")
    height, slope = persson.spectrum.rms_height_and_slope()
    assert (height, slope) == pytest.approx((floor.rms_height_m, floor.rms_slope), rel=1e-4)
    omega = np.geomspace(1e-3, 1e6, 7)
    np.testing.assert_allclose(persson.modulus(omega), contact_modulus(material)(omega), rtol=1e-12)
    point = OperatingPoint(normal_force=250.0, sliding_speed=0.3, nominal_contact_area=25e-4)
    assert persson.friction_force_n(point) > 0.0


@pytest.mark.parametrize("floor", [SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=2.5e-6),
                                   SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1)])
def test_many_face_pressures_are_interpolated_from_a_log_grid_within_1e_5(floor):
    mechanism = _mechanism().bind_study(SLS, floor)
    pressure = np.random.default_rng(3).uniform(2e4, 2e6, 400)  # 2 decades: 65 grid points for 400 faces
    interpolated = mechanism.friction_coefficient_at(pressure, 0.3)
    direct = mechanism.friction(pressure, 0.3).friction_coefficient
    np.testing.assert_allclose(interpolated, direct, rtol=1e-5)


def test_a_master_curve_law_shifts_with_temperature_as_its_wlf_factor():
    from shoetrib.plugins.materials.master_curve import make_master_curve

    times = [10.0 ** e for e in range(-9, 4)]
    moduli = [3e6 * 10.0 ** (-((e + 6.0) / 2.5) ** 2) for e in range(-9, 4)]
    law = make_master_curve(shear_moduli=moduli, relaxation_times=times, long_term_shear_modulus=1e6,
                            wlf_c1=8.86, wlf_c2=101.6, reference_temperature=20.0)
    omega = np.geomspace(1.0, 1e8, 9)
    # Colder is faster: E*(w, 0 C) = E*(a_T(0) / a_T(20) w, 20 C).
    factor = 10.0 ** (law.shift_law.log10_shift(0.0) - law.shift_law.log10_shift(20.0))
    np.testing.assert_allclose(contact_modulus(law, temperature_c=0.0)(omega), contact_modulus(law)(factor * omega),
                               rtol=1e-12)
    spectrum = surface_spectrum(SurfaceSelfAffine(10e-6, 0.8, 1e-3, short_cutoff_m=10e-6, seed=0))
    cold, warm = (persson_hysteresis(spectrum, contact_modulus(law, temperature_c=t), 3e5, 0.3).friction_coefficient
                  for t in (0.0, 40.0))
    assert cold != pytest.approx(warm, rel=0.05)


@pytest.mark.long
def test_line_form_against_the_half_plane_boundary_elements(capsys):
    """Persson's line form against the exact periodic partial contact of the boundary-element reference
    (tests/reference/viscoelastic_half_plane.py, 1024 elements per period): SLS tau 1e-4 s, speeds 0.1, 1 and
    10 v* (v* = 1 / (k tau)), pressures 0.03 to 1 x the glassy full-contact pressure. Prints the table; the
    check is where both are exact: in full contact (and Persson's P > 0.99) mu within 1 %."""
    from reference.viscoelastic_half_plane import element_centres, periodic_influence, solve_contact

    modulus = contact_modulus(SLS)
    half_plane = SimpleNamespace(plane_strain_modulus=modulus)
    print("\nsurface   v/v*  p/p*   BEM mu   A/A0 | Persson mu (gamma 0.5, 1)   A/A0")
    for surface, amplitude in ((SurfaceSinusoid(0.5e-6, 100e-6), 0.5e-6),
                               (SurfaceSawtooth(9.1e-6, math.radians(27.8), tip_radius_m=2.5e-6), 9.1e-6 / 2.0)):
        period, spectrum = surface.period_m, surface_spectrum(surface)
        k = 2.0 * math.pi / period
        glassy = 0.5 * k * amplitude * abs(modulus(np.array([1e30]))[0])
        for speed in np.array([0.1, 1.0, 10.0]) / (k * 1e-4):
            for share in (0.03, 0.1, 0.3, 1.0):
                pressure = share * glassy
                x = element_centres(0.0, period, 1024)
                exact = solve_contact(periodic_influence(half_plane, period, 1024, speed), x, surface.heights_m,
                                      pressure * period)
                theory = persson_hysteresis(spectrum, modulus, pressure, speed)
                bare = persson_hysteresis(spectrum, modulus, pressure, speed, gamma=1.0)
                print(f"{type(surface).__name__[7:]:9s} {speed * k * 1e-4:4.2g} {share:5.2g} "
                      f"{exact.friction_coefficient:9.3e} {exact.contact_length / period:6.3f} | "
                      f"{float(theory.friction_coefficient):9.3e} {float(bare.friction_coefficient):9.3e} "
                      f"{float(theory.contact_area_ratio):6.3f}")
                # Persson's P reaches 1 only as p -> infinity (0.95 at the full-contact threshold).
                if exact.contact_length > 0.999 * period and float(theory.contact_area_ratio) > 0.99:
                    assert float(theory.friction_coefficient) == pytest.approx(exact.friction_coefficient, rel=0.01)
    with capsys.disabled():
        print(capsys.readouterr().out)


def test_any_other_surface_gives_its_own_spectrum_or_one_sampled_period():
    from shoetrib.micro.spectrum_filter import low_pass_profile

    period, z = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=5e-6, seed=1).periodic_profile_samples()
    filtered, _ = low_pass_profile(z, period, 20e-6)  # a surface the built-in dispatch does not know
    height, slope = surface_spectrum(filtered).rms_height_and_slope()
    assert (height, slope) == pytest.approx((filtered.rms_height_m, filtered.rms_slope), rel=1e-9)
    own = cosine_series(np.array([1e5]), np.array([1e-6]))
    assert surface_spectrum(SimpleNamespace(power_spectrum=lambda form: own)) is own
    with pytest.raises(InputError, match="no spectrum for this surface"):
        surface_spectrum(SimpleNamespace(period_m=None))


def _broadband_compound():
    """13 Prony arms, one per decade (tau 1e-9 to 1e3 s) on a log-normal bump at 1 us, G_inf 1 MPa, WLF at 20 C
    (the example's illustrative compound)."""
    from shoetrib.plugins.materials.master_curve import make_master_curve

    times = [10.0 ** e for e in range(-9, 4)]
    moduli = [3e6 * 10.0 ** (-((e + 6.0) / 2.5) ** 2) for e in range(-9, 4)]
    return make_master_curve(shear_moduli=moduli, relaxation_times=times, long_term_shear_modulus=1e6,
                             wlf_c1=8.86, wlf_c2=101.6, reference_temperature=20.0)


@pytest.mark.long
def test_line_form_against_the_half_plane_on_a_self_affine_profile(capsys):
    """The analogue of issue 16's 'FE within 30 %', with the exact boundary-element reference in place of FE:
    the profile at y = 0 of a self-affine floor (rms 5 um, H 0.8, 500 um box, 10 um short cutoff, seed 1;
    1024 elements, 20 per shortest wavelength), 3 pressures x 3 speeds, the Persson line form of the same
    realisation (spectrum_source samples). Checked for the broadband compound: within 30 % everywhere.
    The single-arm SLS is printed too: Persson is 1.8-3.3 x high at 50 kPa above its loss peak."""
    from reference.viscoelastic_half_plane import element_centres, periodic_influence, solve_contact

    from shoetrib.micro.spectrum_filter import low_pass_profile

    floor = SurfaceSelfAffine(5e-6, 0.8, 500e-6, short_cutoff_m=10e-6, seed=1)
    period, samples = floor.periodic_profile_samples()
    profile, _ = low_pass_profile(samples, period, 10e-6)  # the same modes, as a function of x
    spectrum = surface_spectrum(floor, form="line", source="samples")
    x = element_centres(0.0, period, 1024)
    print("\nmaterial   v (m/s)  p (kPa)  BEM mu   A/A0 | Persson mu  A/A0  ratio")
    ratios = []
    for name, law in (("broadband", _broadband_compound()), ("SLS", SLS)):
        modulus = contact_modulus(law)
        for speed in (0.01, 0.1, 1.0):
            influence = periodic_influence(SimpleNamespace(plane_strain_modulus=modulus), period, x.size, speed)
            for pressure in (5e4, 3e5, 1e6):
                exact = solve_contact(influence, x, profile.heights_m, pressure * period, max_iterations=2000)
                theory = persson_hysteresis(spectrum, modulus, pressure, speed)
                ratio = float(theory.friction_coefficient) / exact.friction_coefficient
                print(f"{name:9s} {speed:8.2g} {pressure / 1e3:8.0f} {exact.friction_coefficient:9.3e} "
                      f"{exact.contact_length / period:6.3f} | {float(theory.friction_coefficient):9.3e} "
                      f"{float(theory.contact_area_ratio):6.3f} {ratio:6.3f}")
                if name == "broadband":
                    ratios.append(ratio)
    with capsys.disabled():
        print(capsys.readouterr().out)
    assert 0.7 <= min(ratios) and max(ratios) <= 1.3


def test_a_shoe_cof_run_names_the_mechanism_whose_floor_does_not_fit():
    import tomllib

    from shoetrib.inputs.config import resolve_study
    from shoetrib.multiscale.orchestrator import shoe_mechanisms

    raw = tomllib.loads((EXAMPLES / "shoe" / "quickstart_s3_vinyl_sawtooth.toml").read_text())
    raw["mechanisms"] = [{"name": "adhesion"}, {"name": "persson", "form": "areal"}]  # a sawtooth floor: ridges
    registry = PluginRegistry.default()
    run = resolve_study(raw, registry, base_dir=EXAMPLES).runs[0]
    with pytest.raises(InputError, match=r"mechanisms\[1\]\.form: .*line form"):
        shoe_mechanisms(run, registry)
