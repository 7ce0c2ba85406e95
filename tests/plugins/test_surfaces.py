"""Surface plugins: registration, the surface contract, the generators' closed-form statistics, bad input."""

from __future__ import annotations

import json
import math
from importlib import metadata

import numpy as np
import pluggy
import pytest

from shoetrib.foundation import hookspecs
from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.foundation.records import SurfaceRecord
from shoetrib.plugins import surfaces
from shoetrib.plugins.surfaces import statistics
from shoetrib.plugins.surfaces.base import Surface, sample_axis_m
from shoetrib.plugins.surfaces.sawtooth import SurfaceSawtooth
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.plugins.surfaces.sinusoid import SurfaceSinusoid

UM = 1e-6
DEG = math.pi / 180.0


def registered_records() -> dict[str, SurfaceRecord]:
    manager = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    manager.add_hookspecs(hookspecs)
    manager.register(surfaces)
    records = [record for result in manager.hook.shoetrib_surfaces() for record in result]
    return {record.name: record for record in records}


def test_builtin_surfaces_are_registered_through_the_hook():
    records = registered_records()
    assert sorted(records) == ["cylinder", "flat", "measured", "sawtooth", "self-affine", "sinusoid", "sphere"]
    assert all(isinstance(record, SurfaceRecord) and record.factory for record in records.values())
    assert [p.key for p in records["sawtooth"].parameters] == ["rz_um", "delta_q_deg", "offset_um", "tip_radius_um",
                                                               "allow_unresolved"]
    assert all("allow_unresolved" in [p.key for p in record.parameters] for record in records.values())


def test_surfaces_entry_point_is_declared():
    points = {point.name: point.value for point in metadata.entry_points(group=hookspecs.PROJECT_NAME)}
    assert points.get("surfaces") == "shoetrib.plugins.surfaces"


GENERATED = {
    "sawtooth": {"rz": 6.7 * UM, "delta_q": 28.0 * DEG},
    "sinusoid": {"amplitude": 2.0 * UM, "wavelength": 40.0 * UM},
    "self-affine": {"rms_height": 1.0 * UM, "hurst": 0.8, "long_cutoff": 100.0 * UM, "short_cutoff": 5.0 * UM},
    "cylinder": {"radius": 100.0 * UM, "period": 150.0 * UM},
    "flat": {},
}


@pytest.mark.parametrize("name", sorted(GENERATED))
def test_generated_surfaces_follow_the_contract(name):
    surface = registered_records()[name].factory(**GENERATED[name])
    assert isinstance(surface, Surface)
    x, z = surface.profile(210.0 * UM, 0.7 * UM)
    assert x.dtype == z.dtype == np.float64 and x.shape == z.shape
    assert x[0] == 0.0 and x[-1] == pytest.approx(210.0 * UM, rel=1e-15)
    assert np.all(np.diff(x) <= 0.7 * UM * (1 + 1e-12))
    x_map, y_map, z_map = surface.height_map(60.0 * UM, 30.0 * UM, 1.0 * UM)
    assert z_map.shape == (y_map.size, x_map.size) == (31, 61)
    np.testing.assert_allclose(z_map[0], surface.profile(60.0 * UM, 1.0 * UM)[1], rtol=0, atol=1e-18)
    summary = json.loads(json.dumps(surface.describe()))
    assert summary["name"] == name
    assert {"parameters", "rms_height_m", "rms_slope", "period_m"} <= set(summary)
    assert surface.period_m > 0.0


def test_sample_axis_spans_the_length_with_at_most_the_spacing():
    np.testing.assert_allclose(sample_axis_m(1.0, 0.25), [0.0, 0.25, 0.5, 0.75, 1.0])
    x = sample_axis_m(1.0, 0.3)
    assert x.size == 5 and x[-1] == 1.0  # ceil(1 / 0.3) = 4 intervals of 0.25
    assert sample_axis_m(0.3, 0.1).size == 4  # 0.3 / 0.1 is 2.9999999999999996 and rounds to 3


@pytest.mark.parametrize("rz_um, delta_q_deg", [(6.7, 28.0), (51.2, 36.7), (16.6, 15.9), (35.1, 26.3)])
def test_sawtooth_period_slope_and_rz_follow_from_rz_and_delta_q(rz_um, delta_q_deg):
    surface = SurfaceSawtooth(rz_um * UM, delta_q_deg * DEG, tip_radius_m=0.0)  # the sharp closed forms
    flank_m = rz_um * UM / math.tan(delta_q_deg * DEG)
    assert surface.period_m == pytest.approx(2.0 * rz_um * UM / math.tan(delta_q_deg * DEG), rel=1e-15)
    # A spacing that divides the flank puts samples on every peak and valley, so each forward
    # difference lies on one flank and the sampled rms slope is tan(Delta_q) to rounding.
    x, z = surface.profile(5.0 * surface.period_m, flank_m / 50.0)
    assert statistics.rms_slope_profile(z, x[1] - x[0]) == pytest.approx(math.tan(delta_q_deg * DEG), rel=1e-10)
    assert surface.rms_slope == math.tan(delta_q_deg * DEG)
    assert statistics.delta_q_rad(z, x[1] - x[0]) == pytest.approx(delta_q_deg * DEG, rel=1e-10)
    assert statistics.rz(z, segment_count=5) == pytest.approx(rz_um * UM, rel=1e-12)
    assert z.max() == pytest.approx(rz_um * UM / 2.0, rel=1e-12)
    assert z.min() == pytest.approx(-rz_um * UM / 2.0, rel=1e-12)
    assert np.mean(z[:-1]) == pytest.approx(0.0, abs=1e-12 * rz_um * UM)  # mean line over whole periods
    assert statistics.rms_height_profile(z[:-1]) == pytest.approx(rz_um * UM / (2 * math.sqrt(3)), rel=1e-3)


def test_sawtooth_ridges_run_across_sliding_and_the_offset_shifts_them():
    surface = SurfaceSawtooth(10.0 * UM, 30.0 * DEG, offset_m=3.0 * UM, tip_radius_m=0.0)
    _, _, z = surface.height_map(50.0 * UM, 20.0 * UM, 0.5 * UM)
    assert np.all(z == z[0])
    assert surface.heights_m(np.array([3.0 * UM]))[0] == pytest.approx(-5.0 * UM)  # the valley moved to x = 3 um
    assert surface.heights_m(np.array([3.0 * UM + surface.flank_length_m]))[0] == pytest.approx(5.0 * UM)


def test_a_rounded_sawtooth_has_tangent_arcs_at_its_peaks_and_valleys():
    """Arcs of radius r tangent to both flanks: the slope is continuous (largest jump between samples
    0.1 um apart is the arc's 0.1 um / (r cos^3), not the sharp profile's 2 tan(Delta_q)), the apex is lowered
    by r (1 / cos(Delta_q) - 1), the curvature on the arc is 1 / r and the flanks are untouched."""
    sharp = SurfaceSawtooth(51.2 * UM, 36.7 * DEG, tip_radius_m=0.0)
    radius = 20.0 * UM
    rounded = SurfaceSawtooth(51.2 * UM, 36.7 * DEG, tip_radius_m=radius)
    spacing = 0.1 * UM
    x = np.arange(0.0, rounded.period_m, spacing)
    z = rounded.heights_m(x)
    slope = np.diff(z) / spacing
    assert np.abs(np.diff(slope)).max() < 1.05 * spacing / (radius * math.cos(36.7 * DEG) ** 3)
    drop = radius * (1.0 / math.cos(36.7 * DEG) - 1.0)
    assert z.max() == pytest.approx(0.5 * 51.2 * UM - drop, rel=1e-6)
    assert z.min() == pytest.approx(-0.5 * 51.2 * UM + drop, rel=1e-6)
    peak_x = 0.5 * rounded.period_m
    near = np.abs(x - peak_x) < 0.5 * radius * math.sin(36.7 * DEG)
    arc = z[near]
    first = (arc[2:] - arc[:-2]) / (2.0 * spacing)
    curvature = -np.diff(arc, 2) / spacing ** 2 / (1.0 + first ** 2) ** 1.5
    assert np.allclose(curvature, 1.0 / radius, rtol=0.01)
    flank = np.abs(x - 0.25 * rounded.period_m) < 0.2 * rounded.flank_length_m
    assert np.array_equal(z[flank], sharp.heights_m(x[flank]))
    assert rounded.rms_slope < sharp.rms_slope and rounded.rms_height_m < sharp.rms_height_m
    assert SurfaceSawtooth(51.2 * UM, 36.7 * DEG, tip_radius_m=0.0).rms_slope == sharp.rms_slope


def test_sinusoid_rms_height_and_slope():
    amplitude, wavelength = 2.0 * UM, 40.0 * UM
    surface = SurfaceSinusoid(amplitude, wavelength)
    assert surface.rms_height_m == pytest.approx(amplitude / math.sqrt(2.0), rel=1e-15)
    assert surface.rms_slope == pytest.approx(2 * math.pi * amplitude / wavelength / math.sqrt(2.0), rel=1e-15)
    spacing = wavelength / 1000.0
    x, z = surface.profile(3.0 * wavelength, spacing)
    periodic = z[:-1]  # three whole periods
    assert statistics.rms_height_profile(periodic) == pytest.approx(amplitude / math.sqrt(2.0), rel=1e-12)
    # Forward differences of a sampled cosine shrink the slope by sin(k d / 2) / (k d / 2), exactly.
    k = 2.0 * math.pi / wavelength
    discrete = surface.rms_slope * math.sin(k * spacing / 2.0) / (k * spacing / 2.0)
    assert statistics.rms_slope_profile(periodic, spacing, periodic=True) == pytest.approx(discrete, rel=1e-12)
    assert discrete == pytest.approx(surface.rms_slope, rel=2e-6)


def test_line_psd_of_a_sinusoid_has_its_peak_and_parseval_holds():
    amplitude, wavelength = 1.5 * UM, 25.0 * UM
    x, z = SurfaceSinusoid(amplitude, wavelength).profile(8 * wavelength, wavelength / 64)
    z, spacing = z[:-1], x[1] - x[0]
    q, c = statistics.psd_profile(z, spacing)
    peak = np.argmax(c)
    assert q[peak] == pytest.approx(2 * math.pi / wavelength, rel=1e-12)
    assert c[peak] == pytest.approx(z.size * spacing * amplitude ** 2 / 4.0, rel=1e-10)
    # Two-sided sum: every q > 0 but Nyquist appears twice.
    dq = q[0]
    assert (2.0 * c[:-1].sum() + c[-1]) * dq / (2 * math.pi) == pytest.approx(np.mean(z ** 2), rel=1e-10)


def test_rms_gradient_of_a_plane_wave_counts_both_directions():
    x = np.arange(64) * 0.1
    y = np.arange(32) * 0.2
    z = np.sin(2 * np.pi * (x[np.newaxis, :] / 6.4 + y[:, np.newaxis] / 6.4))
    gradient = statistics.rms_gradient(z, 0.1, 0.2, periodic=True)
    slope_x = statistics.rms_slope_profile(z, 0.1, periodic=True)
    slope_y = statistics.rms_slope_profile(z.T, 0.2, periodic=True)
    assert gradient == pytest.approx(math.hypot(slope_x, slope_y), rel=1e-12)
    assert statistics.rms_gradient(z, 0.1, 0.2) < gradient * 1.05  # non-periodic: edge cells dropped


@pytest.fixture(scope="module")
def self_affine_map():
    """A 1 mm box with wavelengths from 1 mm down to 5 um, sampled at 1.25 um (periodic, 800 x 800)."""
    surface = SurfaceSelfAffine(1.0 * UM, 0.8, 1000.0 * UM, short_cutoff_m=5.0 * UM, seed=7)
    box = surface.box_size_m
    _, _, z = surface.height_map(box, box, box / 800)
    return surface, z[:-1, :-1], box / 800


def test_self_affine_rms_height_matches_the_target(self_affine_map):
    surface, z, spacing = self_affine_map
    assert statistics.rms_height_area(z) == pytest.approx(1.0 * UM, rel=1e-2)
    assert statistics.rms_height_area(z) == pytest.approx(1.0 * UM, rel=1e-10)  # a sum over modes, exact
    assert surface.describe()["rms_height_m"] == pytest.approx(1.0 * UM)
    # Forward differences at 1/4 of the short cutoff lose a few per cent at the top of the spectrum.
    assert statistics.rms_slope_profile(z, spacing, periodic=True) == pytest.approx(surface.rms_slope, rel=0.05)


def test_self_affine_psd_falls_as_q_to_the_minus_two_one_plus_h(self_affine_map):
    surface, z, spacing = self_affine_map
    q, c = statistics.psd_area_radial(z, spacing, spacing)
    q_long, q_short = 2 * math.pi / surface.long_cutoff_m, 2 * math.pi / surface.short_cutoff_m
    middle = math.sqrt(q_long * q_short)
    decade = (q > middle / math.sqrt(10.0)) & (q < middle * math.sqrt(10.0))
    exponent = np.polyfit(np.log(q[decade]), np.log(c[decade]), 1)[0]
    assert exponent == pytest.approx(-2.0 * (1.0 + surface.hurst), abs=0.1)


def test_self_affine_is_periodic_and_seeded():
    first = SurfaceSelfAffine(0.5 * UM, 0.6, 50.0 * UM, short_cutoff_m=2.0 * UM, seed=11)
    again = SurfaceSelfAffine(0.5 * UM, 0.6, 50.0 * UM, short_cutoff_m=2.0 * UM, seed=11)
    other = SurfaceSelfAffine(0.5 * UM, 0.6, 50.0 * UM, short_cutoff_m=2.0 * UM, seed=12)
    _, _, z = first.height_map(100.0 * UM, 100.0 * UM, 0.5 * UM)
    np.testing.assert_array_equal(z, again.height_map(100.0 * UM, 100.0 * UM, 0.5 * UM)[2])
    assert not np.allclose(z, other.height_map(100.0 * UM, 100.0 * UM, 0.5 * UM)[2])
    assert first.period_m == 50.0 * UM
    np.testing.assert_allclose(z[:, :100], z[:, 100:200], rtol=0, atol=1e-9 * UM)  # 100 samples = one box
    np.testing.assert_allclose(z[:100, :], z[100:200, :], rtol=0, atol=1e-9 * UM)


def test_self_affine_slope_target_is_met_exactly():
    surface = SurfaceSelfAffine(1.0 * UM, 0.7, 100.0 * UM, rms_slope=0.2, seed=3)
    assert surface.rms_slope == pytest.approx(0.2, rel=1e-12)
    assert 1.0 * UM < surface.short_cutoff_m < 2.0 * UM
    _, _, z = surface.height_map(100.0 * UM, 100.0 * UM, 0.1 * UM)
    z = z[:-1, :-1]
    assert statistics.rms_height_area(z) == pytest.approx(1.0 * UM, rel=1e-10)
    assert statistics.rms_slope_profile(z, 0.1 * UM, periodic=True) == pytest.approx(0.2, rel=1e-2)
    assert statistics.rms_gradient(z, 0.1 * UM, 0.1 * UM, periodic=True) == pytest.approx(0.2 * math.sqrt(2), rel=0.1)


BAD_PARAMETERS = [
    ("sawtooth", {"rz": -1.0 * UM, "delta_q": 20 * DEG}, "rz_um", -1.0),
    ("sawtooth", {"rz": 5.0 * UM, "delta_q": 90 * DEG}, "delta_q_deg", 90.0),
    ("sawtooth", {"rz": 5.0 * UM, "delta_q": 120 * DEG}, "delta_q_deg", 120.0),
    ("sawtooth", {"rz": 5.0 * UM, "delta_q": 0.0}, "delta_q_deg", 0.0),
    ("sawtooth", {"rz": 5.0 * UM, "delta_q": 20 * DEG, "tip_radius": -1.0 * UM}, "tip_radius_um", -1.0),
    ("sawtooth", {"rz": 5.0 * UM, "delta_q": 20 * DEG, "tip_radius": 30.0 * UM}, "tip_radius_um", 30.0),
    ("sawtooth", {"rz": 0.5 * UM, "delta_q": 20 * DEG}, "tip_radius_um", 2.5),  # the default arc does not fit
    ("sinusoid", {"amplitude": 1.0 * UM, "wavelength": 0.0}, "wavelength_um", 0.0),
    ("cylinder", {"radius": 100.0 * UM, "period": 150.0 * UM, "cap_height": 200.0 * UM}, "cap_height_um", 200.0),
    ("cylinder", {"radius": 100.0 * UM, "period": 150.0 * UM, "cap_height": 90.0 * UM}, "period_um", 150.0),
    ("sphere", {"radius": -1.0 * UM, "period": 150.0 * UM}, "radius_um", -1.0),
    ("self-affine", {"rms_height": UM, "hurst": 0.0, "long_cutoff": 50 * UM, "short_cutoff": UM}, "hurst", 0.0),
    ("self-affine", {"rms_height": UM, "hurst": 1.2, "long_cutoff": 50 * UM, "short_cutoff": UM}, "hurst", 1.2),
    ("self-affine", {"rms_height": -UM, "hurst": 0.5, "long_cutoff": 50 * UM, "short_cutoff": UM},
     "rms_height_um", -1.0),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM}, "short_cutoff_um", None),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM, "short_cutoff": UM, "rms_slope": 0.1},
     "short_cutoff_um", 1.0),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM, "short_cutoff": 60 * UM},
     "short_cutoff_um", 60.0),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM, "short_cutoff": 0.05 * UM},
     "short_cutoff_um", 0.05),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM, "box_size": 40 * UM,
                     "short_cutoff": UM}, "long_cutoff_um", 50.0),
    ("self-affine", {"rms_height": UM, "hurst": 0.5, "long_cutoff": 50 * UM, "rms_slope": 1e-4},
     "rms_slope", 1e-4),
    ("measured", {"path": "no/such/topography.x3p"}, "path", "no/such/topography.x3p"),
    ("measured", {}, "path", ""),
]


@pytest.mark.parametrize("name, values, key, given", BAD_PARAMETERS,
                         ids=[f"{name}-{key}-{given}" for name, _, key, given in BAD_PARAMETERS])
def test_bad_parameters_raise_a_parameter_error_naming_the_key(name, values, key, given):
    with pytest.raises(ParameterError) as raised:
        registered_records()[name].factory(**values)
    assert raised.value.key == key
    assert raised.value.valid
    if isinstance(given, float):
        assert raised.value.value == pytest.approx(given)
    else:
        assert raised.value.value == given
    assert isinstance(raised.value, InputError) and key in str(raised.value)
