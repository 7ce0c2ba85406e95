"""A micro sweep on a self-affine floor finer than its mesh: the FE floor is the low-pass filtered surface,
and the cut-off part of the spectrum is stored with the run."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.inputs.config import build_plugin, resolve_study
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.studies import micro_sweep
from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

# 0.5 um rms, modes from 100 um down to 5 um; 4 um elements resolve 40 um: the filter removes 5-40 um.
SELF_AFFINE_SWEEP = {
    "study": {"kind": "micro-sweep", "name": "self-affine-filtered"},
    "material": {"law": "standard-linear-solid", "g0_mpa": 2.6, "ginf_mpa": 0.65, "gamma_per_s": 5000.0},
    "shoe_surface": {"surface": "flat"},
    "floor_surface": {"surface": "self-affine", "rms_height_um": 0.5, "hurst": 0.8, "long_cutoff_um": 100.0,
                      "short_cutoff_um": 5.0, "seed": 2},
    "loading": {"speed_m_s": 1.0, "pressures_kpa": [200.0]},
    "block": {"length_um": 100.0, "height_um": 100.0, "contact_element_um": 4.0},
}


class _Context:
    """What build_problem asks of a run context: the plugin objects of the run's tables."""

    device = "cpu"

    def __init__(self, registry):
        self.registry = registry

    def plugin(self, table, run_config):
        spec = micro_sweep.MICRO_SWEEP_STUDY.schema[table]
        return build_plugin(self.registry, spec.kind, spec.selector, run_config[table], where=table)


def test_the_fe_floor_holds_no_wavelength_the_mesh_cannot_resolve():
    registry = PluginRegistry.default()
    run_config = resolve_study(SELF_AFFINE_SWEEP, registry).runs[0]
    _, _, floor, scale = micro_sweep.build_problem(run_config, _Context(registry))
    assert scale == 1.0  # a flat shoe lets the block take the floor's period exactly
    heights = floor.heights - floor.heights.mean()
    power = np.abs(np.fft.rfft(heights)) ** 2
    q = 2 * np.pi * np.arange(power.size) / floor.period
    # Nothing beyond 2 pi / 40 um but the sampling's round-off (1e-20 of the power, in float64).
    assert np.sum(power[q > 1.001 * 2 * np.pi / 40e-6]) < 1e-20 * np.sum(power)
    surface = _Context(registry).plugin("floor_surface", run_config)
    kept = micro_sweep.surface_reports(run_config, _Context(registry).plugin("material", run_config),
                                       _Context(registry).plugin("shoe_surface", run_config), surface)[1]
    # The sampled floor's rms matches the filter's exact kept rms (linear sampling at 0.5 um: 1e-4).
    assert np.sqrt(np.mean(heights ** 2)) == pytest.approx(kept.removed.kept_rms_height_m, rel=1e-4)


def test_the_cut_off_spectrum_is_stored_with_the_run(tmp_path):
    path = run_study(SELF_AFFINE_SWEEP, output=tmp_path / "filtered.h5").path
    assert validate(path) == []
    run = open_results(path).runs[0]
    assert run.scalar("surface_resolved") == 1.0
    assert run.scalar("floor_surface_cutoff_wavelength") == pytest.approx(40e-6)
    removed, kept = run.scalar("floor_surface_removed_rms_height"), run.scalar("floor_surface_kept_rms_height")
    assert removed > 0.0 and kept > 0.0
    q, psd = run.field("floor_surface_removed_psd_wavenumber"), run.field("floor_surface_removed_psd")
    assert q.min() > 2 * np.pi / 40e-6 and psd.shape == q.shape
    # The stored one-sided profile PSD integrates to the removed variance (dq = 2 pi / 100 um).
    assert np.sum(psd) * 2 * np.pi / 100e-6 == pytest.approx(removed ** 2, rel=1e-9)
    assert "low-pass filtered: floor_surface at 40 um" in run.fits["surface_resolution"]["model"]


def test_a_3d_micro_sweep_filters_its_floor_as_a_height_map():
    """With [block].model = "3d" the floor is filtered isotropically as a map (not as the y = 0 profile,
    which would turn it into ridges), and sampled at 20 points per cutoff wavelength for the bilinear floor."""
    from shoetrib.micro.spectrum_filter import FilteredMap

    registry = PluginRegistry.default()
    config = {**SELF_AFFINE_SWEEP, "block": {**SELF_AFFINE_SWEEP["block"], "model": "3d"}}
    run_config = resolve_study(config, registry).runs[0]
    context = _Context(registry)
    shoe, floor = micro_sweep.surface_reports(run_config, context.plugin("material", run_config),
                                              context.plugin("shoe_surface", run_config),
                                              context.plugin("floor_surface", run_config))
    assert isinstance(floor.surface, FilteredMap) and floor.filtered and floor.removed.removed_rms_gradient > 0.0
    period_x, period_y, heights = floor.surface.periodic_map_samples()
    assert heights.shape[1] >= 20 * period_x / 40e-6 and heights.shape[0] >= 20 * period_y / 40e-6
