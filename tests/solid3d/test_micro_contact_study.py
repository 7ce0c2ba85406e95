"""The micro-contact study kind end to end on a small map, its report, and its refusals of bad input."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.report.page import make_report
from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

SMALL = {
    "study": {"kind": "micro-contact", "name": "contact-small"},
    "material": {"preset": "rubber"},
    # 2 elements per 25 um shortest wavelength: below the resolution check's 10 (its filter would leave
    # nothing of a 100 um box), so the map runs as given and is flagged resolved = false.
    "floor_surface": {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
                      "short_cutoff_um": 25.0, "box_size_um": 100.0, "seed": 2, "allow_unresolved": True},
    "loading": {"pressures_kpa": [30.0, 100.0, 300.0], "modulus": "at-contact-time", "contact_time_s": 1.0},
    "block": {"contact_element_um": 100.0 / 8, "height_um": 50.0},
}


def test_micro_contact_stores_area_gap_and_pressure_map_and_reports_them(tmp_path):
    """Three pressures on an 8 x 8-element block (about 20 s, most of it set-up): the load is held within the relaxation's 0.5 %, the
    contact fraction rises and the mean gap falls with the load, the pressure map carries the load
    (sum of p_i A_i = F_N within 1e-3), and the report draws area-against-load and one map per run."""
    path = run_study(SMALL, output=tmp_path / "contact.h5").path
    assert validate(path) == []
    results = open_results(path)
    assert len(results.runs) == 3
    fractions, gaps = [], []
    for run in results.runs:
        assert run.scalar("mean_pressure") == pytest.approx(run.scalar("target_pressure"), rel=0.006)
        force = float(np.sum(run.field("face_pressure") * run.field("face_area")))
        assert force == pytest.approx(run.scalar("normal_force"), rel=1e-3)
        assert run.field("pressure_map").shape == (8, 8)
        assert "exact periodic samples" in run.fits["floor_map"]["model"]
        assert run.scalar("surface_resolved") == 0.0 and "unfiltered" in run.fits["surface_resolution"]["model"]
        fractions.append(run.scalar("real_contact_fraction"))
        gaps.append(run.scalar("mean_gap"))
    order = np.argsort([run.scalar("target_pressure") for run in results.runs])
    assert np.all(np.diff(np.array(fractions)[order]) > 0.0) and 0.0 < min(fractions) and max(fractions) < 1.0
    assert np.all(np.diff(np.array(gaps)[order]) < 0.0)
    assert results.summary.field("real_contact_fraction").shape == (3,)
    assert "contact_fraction_power_law" in results.summary.fits
    written = make_report(path, tmp_path / "report")
    names = {p.name for p in written}
    assert "contact-area-against-load.png" in names
    assert sum(name.startswith("pressure-map-") for name in names) == 3


@pytest.mark.parametrize("section, key, value", [
    ("block", "contact_element_um", 60.0),       # over half the 100 um period
    ("block", "height_um", 10.0),                # thinner than 4 elements
    ("floor", "edges", "tiled"),                 # not a choice
    ("loading", "pressures_kpa", [-5.0]),        # below the bound
    ("loading", "modulus", "relaxed"),           # the rubber preset has no long-term modulus
])
def test_bad_micro_contact_input_is_refused_before_compute(tmp_path, section, key, value):
    config = {name: dict(table) for name, table in SMALL.items()}
    config.setdefault(section, {})[key] = value
    with pytest.raises(InputError, match=key):
        run_study(config, output=tmp_path / "bad.h5")
    assert not (tmp_path / "bad.h5").exists()


class MeasuredMap:
    """A stand-in for SurfaceMeasured: heights (ny, nx) as the instrument wrote them, and their spacings."""

    def __init__(self, heights, spacing_x, spacing_y):
        from types import SimpleNamespace

        self.heights_m = np.asarray(heights, dtype=float)
        self.topography = SimpleNamespace(spacing_m=(spacing_x, spacing_y))


def test_a_measured_map_is_taken_as_it_comes_and_made_periodic_as_stated():
    """(ny, nx) = (3, 4) samples at 2 x 1 um: 'periodic' keeps every sample (x first, nothing trimmed,
    periods 8 x 3 um), 'mirror' tiles it with its mirror images (period 2 (n - 1) samples, continuous
    at the seam), 'window' fades it to its mean over the border so that opposite edges agree."""
    from shoetrib.solid3d.floor import height_map_from_surface

    rng = np.random.default_rng(0)
    heights = rng.standard_normal((3, 4)) * 1e-6
    surface = MeasuredMap(heights, 2e-6, 1e-6)
    floor, rule = height_map_from_surface(surface, edges="periodic")
    assert np.array_equal(floor.heights, heights.T)
    assert (floor.period_x, floor.period_y) == pytest.approx((8e-6, 3e-6))
    assert "one period" in rule
    mirrored, rule = height_map_from_surface(surface, edges="mirror")
    assert mirrored.heights.shape == (6, 4) and np.array_equal(mirrored.heights[:4, :3], heights.T)
    assert np.array_equal(mirrored.heights[4, :3], heights.T[2])  # row 4 mirrors row 2 about row 3
    assert np.array_equal(mirrored.heights[:, 3], mirrored.heights[:, 1])
    assert "mirrored" in rule
    big = MeasuredMap(rng.standard_normal((40, 50)), 1e-6, 1e-6)
    windowed, _ = height_map_from_surface(big, edges="window")
    assert np.abs(windowed.heights[0] - windowed.heights[-1]).max() < 0.05 * np.abs(big.heights_m).max()
    with pytest.raises(InputError, match="edges"):
        height_map_from_surface(surface, edges="stretch")
