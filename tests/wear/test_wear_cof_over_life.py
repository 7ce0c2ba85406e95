"""COF over the outsole's life: every wear iteration composes the whole-shoe COF on its worn contact, from
one cached micro sweep, and the summary carries it against distance slid."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study

STUDY = {
    "study": {"kind": "wear", "name": "wear-cof"},
    "geometry": {"source": "parametric-heel", "heel_length_mm": 60.0, "heel_width_mm": 50.0,
                 "heel_thickness_mm": 15.0, "bevel_angle_deg": 10.0, "bevel_length_mm": 15.0},
    "material": {"preset": "hardness-medium"},
    "shoe_surface": {"preset": "hardness-medium", "allow_unresolved": True},  # 50 um micro elements: flagged
    "floor_surface": {"preset": "floor-medium", "allow_unresolved": True},
    "contaminant": {"preset": "canola-oil"},
    "micro": {"pressures_kpa": [100.0, 300.0, 600.0, 1000.0, 1500.0], "contact_element_um": 50.0},
    "mechanisms": [{"name": "hysteresis", "composition": "shear-stress"}, {"name": "hydrodynamic-wedge"}],
    "wear": {"law": "archard", "k_mm3_nm": 0.005},
    "schedule": {"angles_deg": [7.0]},
    "reference": {"normal_force_n": 250.0, "angle_deg": 7.0, "speed_m_s": 0.3},
    "loop": {"iterations": 2},
    "mesh": {"element_size_mm": 6.0},
}


@pytest.mark.slow
def test_every_iteration_has_a_whole_shoe_cof_from_one_cached_micro_sweep(tmp_path):
    results = open_results(run_study(STUDY, output=tmp_path / "wear.h5").path)
    runs = results.runs
    assert len(runs) == 3  # the unworn heel and two iterations
    for run in runs:
        terms = run.scalar("cof_hysteresis") + run.scalar("cof_hydrodynamic-wedge")
        assert run.scalar("cof") == pytest.approx(terms, rel=1e-12)
        assert 0.0 < run.scalar("cof") < 2.0
    assert len(list((tmp_path / "cache").glob("micro-*.h5"))) == 1
    series = results.summary.series("cof")
    np.testing.assert_allclose(series["value"], [run.scalar("cof") for run in runs])
    # The COF follows the worn contact: a change of contact area changes it (no frozen value).
    areas = [run.scalar("contact_area") for run in runs]
    cofs = [run.scalar("cof") for run in runs]
    assert len(set(areas)) > 1 and len(set(cofs)) > 1
