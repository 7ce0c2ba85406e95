"""Hysteresis below the micro mesh: refining the micro mesh moves hysteresis from Persson's sub-mesh term
to the resolved (FE) term, and their sum stays put (issue 16, point 2)."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.inputs.config import resolve_study
from shoetrib.foundation.plugin_registry import PluginRegistry

HERE = Path(__file__).parent

# A coarse, cheap case: the small test heel on a self-affine floor (1 um rms, H 0.8, 100 um box down to
# 2 um) with the broadband S3 compound (tread-like branch above 1 Hz), one micro pressure, 4 and 2 um
# micro elements (the floor filtered at 40 and 20 um), dry, hysteresis alone.
STUDY = {
    **tomllib.loads((HERE / "shoe_small.toml").read_text()),
    "material": {"preset": "S3-tread-branch"},
    "shoe_surface": {"surface": "flat"},
    "floor_surface": {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
                      "short_cutoff_um": 2.0, "seed": 1},
    "contaminant": {"preset": "dry"},
    "micro": {"pressures_kpa": [300.0], "contact_element_um": 4.0, "block_height_um": 100.0},
    "mechanisms": [{"name": "hysteresis"}],
}


def _terms(study: dict, cache: Path) -> dict:
    from shoetrib.studies.shoe_cof import compose

    registry = PluginRegistry.default()
    run, = resolve_study(study, registry).runs
    contact, composed, sub_mesh = compose(run, registry=registry, cache_dir=cache)
    force = run["gait"]["normal_force_n"]
    return {"resolved": composed["forces_n"]["hysteresis"] / force,
            "sub_mesh": composed["forces_n"]["hysteresis_sub_mesh"] / force,
            "cutoff": sub_mesh.cutoff_wavenumber_rad_m}


@pytest.mark.long
def test_refining_the_micro_mesh_moves_hysteresis_between_the_terms_and_keeps_their_sum(tmp_path):
    """The FE case: 4 and 2 um micro elements (one micro run each: about 1 and 5 min of one core; the
    S3-tread-branch band keeps MHz arms, so the time step is 2.6e-10 s)."""
    coarse = _terms(STUDY, tmp_path)
    fine = _terms({**STUDY, "micro": {**STUDY["micro"], "contact_element_um": 2.0}}, tmp_path)
    print(f"coarse {coarse}, fine {fine}")
    # The cutoff is 10 elements: halving the element doubles the cutoff wavenumber (to the FFT's mode grid).
    assert fine["cutoff"] == pytest.approx(2.0 * coarse["cutoff"], rel=0.1)
    assert 0.0 < fine["sub_mesh"] < coarse["sub_mesh"]  # fewer wavelengths left to Persson
    assert fine["resolved"] > coarse["resolved"] > 0.0  # more resolved by the FE model
    total = {name: terms["resolved"] + terms["sub_mesh"] for name, terms in (("coarse", coarse), ("fine", fine))}
    # Issue 16's acceptance: the sum changes by less than 10 % (Persson and the FE model on the moved band).
    assert abs(total["fine"] - total["coarse"]) / total["coarse"] < 0.10, total
    assert math.isfinite(total["fine"])


def _plugins():
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.studies import micro_sweep

    registry = PluginRegistry.default()

    def plugin(spec, values, where):
        return build_plugin(registry, spec.kind, spec.selector,
                            resolve_plugin_table(spec, values, where, registry, base_dir=HERE), where=where)

    return (plugin(micro_sweep.MATERIAL, STUDY["material"], "material"),
            plugin(micro_sweep.FLOOR_SURFACE, STUDY["floor_surface"], "floor_surface"))


def test_moving_the_cutoff_moves_persson_hysteresis_between_the_bands_and_keeps_the_whole():
    """Without FE (seconds): with the resolved band taken from Persson's theory too, the two bands split at
    the micro cutoffs of 4 and 2 um elements add up to the whole spectrum's mu, so the combination rule
    itself neither loses nor counts twice; the FE case above is the same check with the FE model. The 2 um
    cutoff (20 um) falls exactly on the box's fifth mode, which the filter keeps: counted once."""
    from shoetrib.micro.resolution import check_surface, hertz_load
    from shoetrib.multiscale.sub_mesh import sub_mesh_hysteresis
    from shoetrib.plugins.mechanisms.persson import MechanismPersson

    material, floor = _plugins()
    pressure, speed = np.array([1e5, 3e5, 1.5e6]), 1.0
    whole = MechanismPersson(form="line", spectrum_source="samples").bind_study(material, floor, temperature_c=20.0)
    mu_whole = np.ravel(whole.friction(pressure, speed).friction_coefficient)
    sub_terms = []
    for element_m in (4e-6, 2e-6):
        report = check_surface(floor, element_m, where="floor_surface", load=hertz_load(material, 3e5))
        cutoff = report.removed.cutoff_wavenumber_rad_m  # what the micro run stores
        assert cutoff == pytest.approx(2 * np.pi / (10 * element_m), rel=1e-9)  # lambda_c = 10 elements
        sub = sub_mesh_hysteresis(material, floor, cutoff, temperature_c=20.0)
        resolved = dataclasses.replace(whole, q_band_rad_m=(None, cutoff))
        mu_sub = np.ravel(sub.persson.friction(pressure, speed).friction_coefficient)
        mu_resolved = np.ravel(resolved.friction(pressure, speed).friction_coefficient)
        # Band additivity on a line spectrum is exact to rounding (1e-12); 1e-9 leaves room for the sum.
        np.testing.assert_allclose(mu_sub + mu_resolved, mu_whole, rtol=1e-9)
        sub_terms.append(mu_sub)
    assert np.all(sub_terms[1] < sub_terms[0])  # a finer mesh leaves less to the sub-mesh term
    assert np.all(sub_terms[1] > 0.0)


def test_the_area_factor_takes_the_area_to_the_whole_spectrum_band_by_band():
    """Without FE: Persson's area factor P(q_max) / P(q_c) lies in (0, 1], falls as more of the spectrum is cut
    off, and chains: the 4 um mesh's factor is the 2 um mesh's times P(q_c,2um) / P(q_c,4um), so a finer micro
    mesh hands the area over from the factor to the FE model without counting a band twice. Measured on the
    quickstart's micro sweeps (300 kPa, 2 -> 1 um): the FE A_c/F_N -30 %, with the factor -7 %; over
    100-1500 kPa -12 to -30 % and -7 to +13 %."""
    from shoetrib.micro.resolution import check_surface, hertz_load
    from shoetrib.multiscale.sub_mesh import sub_mesh_area

    material, floor = _plugins()
    pressure, speed = np.array([1e5, 3e5, 1.5e6]), 1.0
    factors, cutoffs = [], []
    for element_m in (4e-6, 2e-6):
        cutoff = check_surface(floor, element_m, where="floor_surface",
                               load=hertz_load(material, 3e5)).removed.cutoff_wavenumber_rad_m
        area = sub_mesh_area(material, floor, cutoff, temperature_c=20.0)
        factors.append(area.factor(pressure, speed))
        cutoffs.append(cutoff)
    coarse, fine = factors
    assert np.all((0.0 < coarse) & (coarse < fine) & (fine <= 1.0))
    between = dataclasses.replace(area.persson, q_band_rad_m=(cutoffs[0] * (1 + 1e-9), cutoffs[1]))
    up_to_coarse = dataclasses.replace(area.persson, q_band_rad_m=(None, cutoffs[0]))
    handed_over = (np.ravel(between.friction(pressure, speed).contact_area_ratio)
                   / np.ravel(up_to_coarse.friction(pressure, speed).contact_area_ratio))
    np.testing.assert_allclose(coarse, fine * handed_over, rtol=1e-9)  # rounding only
    # Many face pressures go through a log grid of 32 per decade: within 0.1 % of the exact factor.
    many = np.geomspace(1e5, 1.5e6, 400)
    np.testing.assert_allclose(area.factor(many, speed)[[0, -1]], fine[[0, -1]], rtol=1e-9)
    exact = np.ravel(dataclasses.replace(area.persson, q_band_rad_m=(cutoffs[1] * (1 + 1e-9), None))
                     .friction(many[::37], speed).contact_area_ratio) / np.ravel(
        dataclasses.replace(area.persson, q_band_rad_m=(None, cutoffs[1])).friction(many[::37], speed)
        .contact_area_ratio)
    np.testing.assert_allclose(area.factor(many, speed)[::37], exact, rtol=1e-3)


def test_the_cutoff_is_read_from_the_micro_runs_and_must_agree():
    from types import SimpleNamespace

    from shoetrib.multiscale.sub_mesh import CUTOFF_KEY, floor_cutoff_wavenumber

    def results(*cutoffs):
        return SimpleNamespace(runs=[SimpleNamespace(scalars={} if c is None else {CUTOFF_KEY: (c, "rad/m")})
                                     for c in cutoffs])

    assert floor_cutoff_wavenumber([results(1.5e5, 1.5e5), results(1.5e5)]) == 1.5e5
    assert floor_cutoff_wavenumber([results(None, None)]) is None  # an unfiltered floor: no sub-mesh term
    with pytest.raises(ValueError, match="different cutoffs"):
        floor_cutoff_wavenumber([results(1.5e5), results(3e5)])
