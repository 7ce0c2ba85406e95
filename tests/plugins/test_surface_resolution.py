"""The micro resolution check (shoetrib.micro.resolution), the low-pass filter it applies to spectral
surfaces, the sawtooth's default tip radius, and the single-asperity floors. No FE compute here:
the check is a pure function of a surface and an element size."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.inputs.config import resolve_study
from shoetrib.foundation.errors import EXIT_BAD_INPUT, InputError
from shoetrib.micro.resolution import check_surface, hertz_load, require_resolved
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.plugins.surfaces.base import HertzLoad
from shoetrib.plugins.surfaces.sawtooth import STYLUS_TIP_RADIUS_M, SurfaceSawtooth
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.plugins.surfaces.single_asperity import SurfaceCylinder, SurfaceFlat, SurfaceSphere
from shoetrib.plugins.surfaces.sinusoid import SurfaceSinusoid
from shoetrib.foundation.records import PluginKind, PresetKind

UM = 1e-6


def _micro_config(**overrides) -> dict:
    config = {"study": {"kind": "micro-sweep", "name": "resolution"}, "material": {"preset": "rubber"},
              "shoe_surface": {"preset": "shoe-rubber"}, "floor_surface": {"preset": "floor-medium"},
              "loading": {"pressures_kpa": [160.0]}, "block": {"contact_element_um": 20.0}}
    for table, values in overrides.items():
        config[table] = {**config.get(table, {}), **values}
    return config


# -- the sawtooth's tips ---------------------------------------------------------------------------

def test_sawtooth_presets_and_default_round_the_tips_to_the_stylus_radius():
    registry = PluginRegistry.default()
    records = [plugin.record for plugin in registry.plugins()]
    sawtooth_presets = [r for r in records if r.kind is PluginKind.PRESET and r.preset_kind is PresetKind.SURFACE
                        and r.target == "sawtooth"]
    assert len(sawtooth_presets) >= 15
    for preset in sawtooth_presets:
        assert preset.values["tip_radius_um"] == 2.5, preset.name
        assert "2.5 um" in preset.description and "stylus" in preset.description
    assert STYLUS_TIP_RADIUS_M == 2.5e-6
    assert SurfaceSawtooth(24.3 * UM, math.radians(22.6)).tip_radius_m == 2.5e-6
    sharp = SurfaceSawtooth(24.3 * UM, math.radians(22.6), tip_radius_m=0.0)
    assert sharp.describe()["sharp_tips"] and sharp.tip_arc_length_m == 0.0


def test_tip_arc_is_the_radius_times_the_angle_it_turns_through():
    """Tangent to flanks at +-Delta_q, the arc turns through 2 Delta_q: length 2 r Delta_q. Checked
    against the arc length of the sampled profile between the tangent points."""
    surface = SurfaceSawtooth(24.3 * UM, math.radians(22.6))
    half_span = surface.tip_radius_m * math.sin(surface.delta_q_rad)  # the arc's half-width in x
    x = 0.5 * surface.period_m + np.linspace(-half_span, half_span, 200001)
    z = surface.heights_m(x)
    sampled = np.sum(np.hypot(np.diff(x), np.diff(z)))
    assert surface.tip_arc_length_m == pytest.approx(sampled, rel=1e-6)


# -- the rules -------------------------------------------------------------------------------------

def test_tip_arcs_need_five_elements_and_periods_ten():
    surface = SurfaceSawtooth(24.3 * UM, math.radians(22.6))  # floor-medium, 2.5 um tips
    largest = 2.0 * 2.5 * UM * math.radians(22.6) / 5.0  # 0.394 um
    assert check_surface(surface, largest, where="floor_surface").resolved
    coarse = check_surface(surface, 1.01 * largest, where="floor_surface")
    assert not coarse.resolved and coarse.refused and "peak and valley arc" in coarse.reason
    assert coarse.required_element_m == pytest.approx(largest, rel=1e-12)
    # A tip radius that makes the period the binding scale: 10 elements per period.
    blunt = SurfaceSawtooth(24.3 * UM, math.radians(22.6), tip_radius_m=75.0 * UM)
    assert blunt.tip_arc_length_m / 5.0 > blunt.period_m / 10.0
    assert check_surface(blunt, blunt.period_m / 10.0, where="floor_surface").resolved
    assert "period" in check_surface(blunt, blunt.period_m / 9.9, where="floor_surface").reason


def test_a_sharp_tip_is_never_resolved():
    sharp = SurfaceSawtooth(24.3 * UM, math.radians(22.6), tip_radius_m=0.0)
    report = check_surface(sharp, 1e-9, where="floor_surface")
    assert not report.resolved and "sharp" in report.reason


def test_sinusoid_needs_ten_elements_per_wavelength():
    surface = SurfaceSinusoid(1.2 * UM, 150.0 * UM)
    assert check_surface(surface, 15.0 * UM, where="floor_surface").resolved
    assert not check_surface(surface, 15.1 * UM, where="floor_surface").resolved


def test_allow_unresolved_flags_instead_of_refusing():
    surface = SurfaceSawtooth(24.3 * UM, math.radians(22.6), tip_radius_m=0.0, allow_unresolved=True)
    report = check_surface(surface, 20 * UM, where="floor_surface")
    assert not report.resolved and not report.refused
    require_resolved([report], element_key="block.contact_element_um", element_value_um=20.0)  # no error


# -- refusal before any compute --------------------------------------------------------------------

def test_an_unresolved_micro_sweep_is_refused_at_validation_naming_the_element_size(tmp_path):
    from shoetrib.runner.study import run_study

    registry = PluginRegistry.default()
    with pytest.raises(InputError) as raised:
        resolve_study(_micro_config(), registry, path="sweep.toml")
    error = raised.value
    assert error.exit_code == EXIT_BAD_INPUT and error.file == "sweep.toml"
    assert error.key == "block.contact_element_um" and error.value == 20.0
    # floor-medium's 2.5 um arcs (1.97 um long) are the finest scale: 5 elements of 0.394 um.
    assert "<= 0.3944 um" in error.valid and "allow_unresolved" in error.valid
    output = tmp_path / "never.h5"
    with pytest.raises(InputError):
        run_study(_micro_config(), output=output)
    assert not output.exists()  # refused before the results file or any run


def test_a_whole_shoe_study_refuses_its_micro_mesh_before_any_compute():
    import tomllib
    from pathlib import Path

    quickstart = Path(__file__).resolve().parents[2] / "examples" / "shoe" / "quickstart_s3_vinyl_sawtooth.toml"
    raw = tomllib.loads(quickstart.read_text())
    for table in ("shoe_surface", "floor_surface"):
        raw[table].pop("allow_unresolved")
    with pytest.raises(InputError) as raised:
        resolve_study(raw, PluginRegistry.default())
    assert raised.value.key == "micro.contact_element_um" and "<= 0.2007 um" in raised.value.valid


def test_sharp_tips_are_refused_naming_the_surface_and_allowed_on_request():
    registry = PluginRegistry.default()
    sharp = {"tip_radius_um": 0.0}
    with pytest.raises(InputError) as raised:
        resolve_study(_micro_config(shoe_surface=sharp, floor_surface=sharp), registry)
    assert raised.value.key == "shoe_surface" and "sharp" in str(raised.value)
    allowed = {"tip_radius_um": 0.0, "allow_unresolved": True}
    study = resolve_study(_micro_config(shoe_surface=allowed, floor_surface=allowed), registry)
    assert study.runs[0]["floor_surface"]["allow_unresolved"] is True


# -- the low-pass filter ---------------------------------------------------------------------------

class _TwoWaves:
    """A measured-like periodic profile of two cosines: closed-form rms height and slope per band."""

    def __init__(self, long_m, long_amplitude_m, short_m, short_amplitude_m, period_m, count):
        self.period_m, self.count = period_m, count
        self.waves = ((long_m, long_amplitude_m), (short_m, short_amplitude_m))
        self.shortest_wavelength_m = short_m

    def periodic_profile_samples(self):
        x = np.arange(self.count) * self.period_m / self.count
        return self.period_m, sum(a * np.cos(2 * np.pi * x / w) for w, a in self.waves)

    def resolution_scales(self, load=None):
        return [("shortest wavelength", self.shortest_wavelength_m, "wavelength")]

    def describe(self):
        return {"name": "two-waves"}


def test_low_pass_removes_exactly_the_short_wave():
    """Long wave 100 um (amplitude 2 um), short 8 um (0.3 um) on a 400 um period; 2 um elements filter
    at 20 um. Closed forms: removed rms A/sqrt 2 and slope 2 pi A / (lambda sqrt 2) of the short wave."""
    surface = _TwoWaves(100 * UM, 2 * UM, 8 * UM, 0.3 * UM, 400 * UM, 4000)
    report = check_surface(surface, 2 * UM, where="floor_surface")
    assert report.resolved and report.filtered
    removed = report.removed
    assert removed.cutoff_wavelength_m == pytest.approx(20 * UM)
    assert removed.cutoff_wavenumber_rad_m == pytest.approx(2 * np.pi / (20 * UM))
    assert removed.removed_rms_height_m == pytest.approx(0.3 * UM / math.sqrt(2), rel=1e-9)
    assert removed.removed_rms_slope == pytest.approx(2 * np.pi * 0.3 * UM / (8 * UM * math.sqrt(2)), rel=1e-9)
    assert removed.kept_rms_height_m == pytest.approx(2 * UM / math.sqrt(2), rel=1e-9)
    dq = 2 * np.pi / (400 * UM)
    assert np.sum(removed.psd) * dq == pytest.approx(removed.removed_rms_height_m ** 2, rel=1e-9)
    assert removed.wavenumber_rad_m.min() > removed.cutoff_wavenumber_rad_m
    x = np.linspace(0.0, 400 * UM, 1601)
    np.testing.assert_allclose(report.surface.heights_m(x), 2 * UM * np.cos(2 * np.pi * x / (100 * UM)),
                               atol=1e-12 * UM)
    # A mesh that resolves the short wave leaves the surface alone.
    fine = check_surface(surface, 0.8 * UM, where="floor_surface")
    assert fine.resolved and not fine.filtered and fine.surface is surface


def test_self_affine_profile_filter_keeps_parseval():
    """kept^2 + removed^2 = the whole profile's mean-square height and slope (the profile sampled
    densely and differenced independently of the filter)."""
    surface = SurfaceSelfAffine(1 * UM, 0.8, 100 * UM, short_cutoff_m=2 * UM, seed=3)
    report = check_surface(surface, 1 * UM, where="floor_surface")
    assert report.filtered and report.resolved
    x, z = surface.profile(surface.period_m, 0.01 * UM)
    total_height = np.sqrt(np.mean((z[:-1] - z[:-1].mean()) ** 2))
    total_slope = np.sqrt(np.mean((np.diff(z) / np.diff(x)) ** 2))
    removed = report.removed
    assert math.hypot(removed.kept_rms_height_m, removed.removed_rms_height_m) == pytest.approx(total_height, rel=1e-6)
    # The forward difference at 0.01 um under-reads the 2 um modes' slope by (pi 0.01 / 2)^2 / 6, 4e-5.
    assert math.hypot(removed.kept_rms_slope, removed.removed_rms_slope) == pytest.approx(total_slope, rel=1e-4)
    assert 0.0 < removed.removed_rms_height_m < total_height


def test_height_map_filter_for_3d_meshes():
    """The map filter keeps |q| <= q_c, its removed isotropic spectrum integrates (2 pi sum q C dq) to
    the removed variance, and the filtered map is the unfiltered one minus modes of shorter wavelength."""
    surface = SurfaceSelfAffine(1 * UM, 0.8, 100 * UM, short_cutoff_m=5 * UM, seed=1)
    report = check_surface(surface, 2 * UM, where="floor_surface", dimension=3)
    assert report.filtered and report.removed.removed_rms_gradient > 0.0
    removed = report.removed
    ring = 2 * np.pi / surface.period_m
    assert 2 * np.pi * np.sum(removed.wavenumber_rad_m * removed.psd * ring) == pytest.approx(
        removed.removed_rms_height_m ** 2, rel=1e-9)
    assert math.hypot(removed.kept_rms_height_m, removed.removed_rms_height_m) == pytest.approx(1 * UM, rel=1e-9)
    _, _, z = report.surface.height_map(surface.period_m, surface.period_m, 0.5 * UM)
    spectrum = np.fft.fft2(z[:-1, :-1])
    q = 2 * np.pi * np.fft.fftfreq(z.shape[0] - 1, d=0.5 * UM)
    magnitude = np.hypot(q[np.newaxis, :], q[:, np.newaxis])
    beyond = np.sum(np.abs(spectrum[magnitude > 1.001 * removed.cutoff_wavenumber_rad_m]) ** 2)
    assert beyond < 1e-20 * np.sum(np.abs(spectrum) ** 2)


def test_measured_line_scan_is_filtered_at_the_mesh_wavelength(shared_data):
    from shoetrib.plugins.surfaces.measured import SurfaceMeasured

    surface = SurfaceMeasured(shared_data("topography/SurfaceTopography_dektak-1.csv"))
    assert surface.shortest_wavelength_m == pytest.approx(2 * surface.spacing_x_m)
    report = check_surface(surface, 1 * UM, where="floor_surface")
    assert report.resolved and report.filtered
    period, heights = surface.periodic_profile_samples()
    total = np.sqrt(np.mean((heights - heights.mean()) ** 2))
    removed = report.removed
    assert math.hypot(removed.kept_rms_height_m, removed.removed_rms_height_m) == pytest.approx(total, rel=1e-9)


# -- single asperities -----------------------------------------------------------------------------

def test_cylinder_is_a_circular_cap_on_a_flat_with_zero_mean():
    cylinder = SurfaceCylinder(1e-3, 4e-3)
    x, z = cylinder.profile(4e-3, 0.5 * UM)
    assert np.mean(z[:-1]) == pytest.approx(0.0, abs=1e-10)  # 1e-6 of the cap: the sampled edge kinks
    apex = np.argmax(z)
    assert x[apex] == pytest.approx(2e-3)
    near = np.abs(x - 2e-3) < 20 * UM  # Hertz's parabola x^2 / 2R near the apex, to (x/R)^2 relative
    np.testing.assert_allclose(z[apex] - z[near], (x[near] - 2e-3) ** 2 / 2e-3, rtol=1e-3, atol=1e-15)
    flat = np.abs(x - 2e-3) > cylinder.cap_half_width_m
    assert np.ptp(z[flat]) == 0.0 and cylinder.cap_half_width_m == pytest.approx(0.5e-3)


def test_cylinder_contact_is_sized_by_hertz_and_its_period_by_the_wake():
    """a = sqrt(4 P R / (pi E*)) (Johnson, Contact Mechanics, eq. 4.43) with P = p x period."""
    cylinder = SurfaceCylinder(1e-3, 5e-3)
    load = HertzLoad(200.0, 10e6, 2.5e6)
    a_glassy = math.sqrt(4 * 200.0 * 5e-3 * 1e-3 / (math.pi * 10e6))  # 11.3 um (relaxed 22.6 um: 100 widths 4.5 mm)
    report = check_surface(cylinder, a_glassy / 5, where="floor_surface", load=load)
    assert report.resolved, report.reason
    contact = [s for s in report.scales if s.kind == "contact"][0]
    assert contact.length_m == pytest.approx(a_glassy, rel=1e-12)
    assert not check_surface(cylinder, a_glassy / 4.9, where="floor_surface", load=load).resolved
    # A short period: at 0.24 N/m, 100 relaxed contact widths (2 a0 = 22 um) need 2.2 mm.
    short = SurfaceCylinder(1e-3, 1.2e-3, cap_height_m=50 * UM)
    issues = check_surface(short, 0.1 * UM, where="floor_surface", load=load).reason
    assert "wake" in issues
    assert "single asperity needs the load" in check_surface(cylinder, 0.1 * UM, where="floor_surface").reason


def test_hertz_load_uses_the_plane_strain_moduli_of_the_law():
    registry = PluginRegistry.default()
    material = registry.get(PluginKind.MATERIAL_LAW, "standard-linear-solid").factory(
        g0=2.6e6, ginf=0.65e6, gamma=5000.0, poisson_ratio=0.49)
    load = hertz_load(material, 1e5)
    assert load.plane_strain_modulus_instantaneous_pa == pytest.approx(2 * 2.6e6 / 0.51, rel=1e-9)
    assert load.plane_strain_modulus_relaxed_pa == pytest.approx(2 * 0.65e6 / 0.51, rel=1e-9)


def test_a_cylinder_on_a_flat_block_is_an_ordinary_micro_sweep_config():
    registry = PluginRegistry.default()
    config = {"study": {"kind": "micro-sweep", "name": "cylinder"},
              "material": {"law": "standard-linear-solid", "g0_mpa": 2.6, "ginf_mpa": 0.65, "gamma_per_s": 5000.0},
              "shoe_surface": {"surface": "flat"},
              "floor_surface": {"surface": "cylinder", "radius_um": 1000.0, "period_um": 5000.0},
              "loading": {"pressures_kpa": [0.2]},
              "block": {"length_um": 5000.0, "height_um": 2000.0, "contact_element_um": 2.0}}
    # 1 N/m on R = 1 mm: a = 11.1 um at E*_0 = 10.4 MPa (elements <= 2.21 um), a0 = 22.1 um relaxed.
    assert resolve_study(config, registry).runs
    config["block"]["contact_element_um"] = 2.5
    with pytest.raises(InputError) as raised:
        resolve_study(config, registry)
    assert raised.value.key == "block.contact_element_um" and "contact half-width" in str(raised.value)


def test_sphere_is_a_3d_floor_and_the_flat_has_nothing_to_resolve():
    sphere = SurfaceSphere(1e-3, 4e-3)
    x, y, z = sphere.height_map(4e-3, 4e-3, 20 * UM)
    assert np.mean(z[:-1, :-1]) == pytest.approx(0.0, abs=5e-8)  # the cap's volume on a 20 um grid
    j, i = np.unravel_index(np.argmax(z), z.shape)
    assert (x[i], y[j]) == (pytest.approx(2e-3), pytest.approx(2e-3))
    pressed = HertzLoad(1e3, 10e6, 2.5e6, sliding=False)
    a = (3 * 1e3 * 16e-6 * 1e-3 / (4 * 10e6)) ** (1 / 3)  # Hertz: (3 F R / 4 E*)^(1/3), F = p x period^2
    report = check_surface(sphere, a / 5, where="floor_surface", load=pressed, dimension=3)
    assert report.resolved, report.reason
    assert not check_surface(sphere, a / 5.1, where="floor_surface", load=pressed, dimension=3).refused
    assert check_surface(sphere, a / 4.9, where="floor_surface", load=pressed, dimension=3).refused
    # Sliding, the lattice would need 100 relaxed contact widths (2 x 169 um) per period.
    load = HertzLoad(1e3, 10e6, 2.5e6)
    assert "wake" in check_surface(sphere, a / 5, where="floor_surface", load=load, dimension=3).reason
    with pytest.raises(InputError):
        check_surface(sphere, a / 5, where="floor_surface", load=load, dimension=2)
    assert check_surface(SurfaceFlat(), 1.0, where="shoe_surface").resolved


def test_measured_height_map_is_filtered_for_a_3d_mesh(shared_data):
    from shoetrib.plugins.surfaces.measured import SurfaceMeasured

    surface = SurfaceMeasured(shared_data("topography/SurfaceTopography_matrix-3.txt"))
    element = 4.0 * surface.spacing_x_m  # the mesh resolves 40 spacings: everything shorter is cut
    report = check_surface(surface, element, where="floor_surface", dimension=3)
    assert report.resolved and report.filtered
    total = np.sqrt(np.mean(surface.heights_m ** 2))  # detrended: mean zero
    removed = report.removed
    assert math.hypot(removed.kept_rms_height_m, removed.removed_rms_height_m) == pytest.approx(total, rel=1e-9)
    _, _, z = report.surface.height_map(surface.period_m, surface.period_m, element / 4.0)
    assert np.sqrt(np.mean(z[:-1, :-1] ** 2)) == pytest.approx(removed.kept_rms_height_m, rel=1e-6)


def test_a_filtered_surface_passes_the_check_unchanged():
    surface = SurfaceSelfAffine(1 * UM, 0.8, 100 * UM, short_cutoff_m=5 * UM, seed=1)
    for dimension in (2, 3):
        filtered = check_surface(surface, 2 * UM, where="floor_surface", dimension=dimension).surface
        again = check_surface(filtered, 2 * UM, where="floor_surface", dimension=dimension)
        assert again.resolved and not again.filtered and again.surface is filtered
    _, _, heights = filtered.periodic_map_samples()  # Parseval on exact samples of the kept modes
    assert np.sqrt(np.mean(heights ** 2)) == pytest.approx(filtered.rms_height_m, rel=1e-9)


def _micro_contact(floor_surface: dict, element_um: float) -> dict:
    return {"study": {"kind": "micro-contact", "name": "resolution-3d"},
            "material": {"law": "standard-linear-solid", "g0_mpa": 2.6, "ginf_mpa": 0.65, "gamma_per_s": 5000.0},
            "floor_surface": floor_surface, "loading": {"pressures_kpa": [1.0, 10.0]},
            "block": {"contact_element_um": element_um, "height_um": 400.0}}


def test_the_3d_micro_contact_floor_is_low_pass_filtered_before_any_compute():
    from shoetrib.studies import micro_contact

    registry = PluginRegistry.default()
    floor_surface = {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
                     "short_cutoff_um": 5.0, "box_size_um": 100.0, "seed": 1}
    from shoetrib.inputs.config import build_plugin

    run = resolve_study(_micro_contact(floor_surface, 2.0), registry).runs[0]
    surface = build_plugin(registry, PluginKind.SURFACE, "surface", run["floor_surface"], where="floor_surface")
    floor, rule, element, _, report = micro_contact.floor_and_mesh_sizes(run, surface, registry)
    assert report.filtered and report.resolved and "low-pass filtered at 20 um" in rule
    spectrum = np.fft.fft2(floor.heights)
    qx = 2 * np.pi * np.fft.fftfreq(floor.heights.shape[0], d=floor.spacing_x)
    qy = 2 * np.pi * np.fft.fftfreq(floor.heights.shape[1], d=floor.spacing_y)
    magnitude = np.hypot(qx[:, np.newaxis], qy[np.newaxis, :])
    beyond = np.sum(np.abs(spectrum[magnitude > 1.001 * 2 * np.pi / 20e-6]) ** 2)
    assert beyond < 1e-20 * np.sum(np.abs(spectrum) ** 2)
    assert np.sqrt(np.mean(floor.heights ** 2)) == pytest.approx(report.removed.kept_rms_height_m, rel=1e-9)


def test_a_sphere_floor_for_3d_normal_contact_is_sized_by_hertz_at_every_pressure():
    registry = PluginRegistry.default()
    sphere = {"surface": "sphere", "radius_um": 1000.0, "period_um": 400.0, "cap_height_um": 20.0}
    # E* = 2 G_inf / (1 - nu) of the relaxed block: 2.595 MPa; at 1 kPa F = 0.16 mN and a = 39 um.
    a_low = (3 * 1e3 * 400e-6 ** 2 * 1e-3 / (4 * 2 * 0.65e6 / 0.501)) ** (1 / 3)
    assert resolve_study(_micro_contact(sphere, 0.99 * a_low / 5 * 1e6), registry).runs
    with pytest.raises(InputError) as raised:
        resolve_study(_micro_contact(sphere, 1.02 * a_low / 5 * 1e6), registry)
    assert raised.value.key == "block.contact_element_um" and "contact radius" in str(raised.value)


def test_allow_unresolved_runs_a_spectral_surface_as_given():
    surface = SurfaceSelfAffine(1 * UM, 0.8, 100 * UM, short_cutoff_m=5 * UM, seed=1, allow_unresolved=True)
    report = check_surface(surface, 2 * UM, where="floor_surface")
    assert report.surface is surface and not report.filtered and not report.resolved and not report.refused
    assert "unfiltered on request" in report.reason


def test_ten_elements_spanning_exactly_the_longest_wavelength_keep_it():
    """The filter keeps a mode at its cutoff, so elements of a tenth of the box still resolve the box's
    longest mode (the boundary the refusal message names as valid), in 2-D and 3-D; 1 % coarser, nothing
    of the surface would reach the mesh."""
    surface = SurfaceSelfAffine(1 * UM, 0.8, 200 * UM, short_cutoff_m=5 * UM, seed=2)
    for dimension in (2, 3):
        assert check_surface(surface, 20 * UM, where="floor_surface", dimension=dimension).resolved
        assert not check_surface(surface, 20.2 * UM, where="floor_surface", dimension=dimension).resolved
