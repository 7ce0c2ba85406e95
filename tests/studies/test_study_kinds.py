"""The micro-sweep and heel-contact study kinds end to end on small meshes, and their reports."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.report.page import make_report
from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study
from shoetrib.studies.micro_sweep import MICRO_SWEEP_STUDY

MICRO = {
    "study": {"kind": "micro-sweep", "name": "micro-small"},
    "material": {"preset": "rubber"},
    # The dissertation's sharp tips, allowed unresolved (no mesh resolves them): the runs are flagged.
    "shoe_surface": {"preset": "shoe-rubber", "tip_radius_um": 0.0, "allow_unresolved": True},
    "floor_surface": {"preset": "floor-medium", "tip_radius_um": 0.0, "allow_unresolved": True},
    "loading": {"speed_m_s": 1.0, "pressures_kpa": [100.0, 300.0]},
    "block": {"contact_element_um": 60.0},
}

FLAT_HEEL = {
    "study": {"kind": "heel-contact", "name": "flat-heel"},
    "geometry": {"source": "parametric-heel", "heel_length_mm": 60.0, "heel_width_mm": 50.0,
                 "heel_thickness_mm": 15.0},
    "material": {"preset": "hardness-medium"},
    "loading": {"normal_force_n": 100.0, "angle_deg": 0.0},
    "mesh": {"element_size_mm": 5.0, "contact_refinement": 2.0},
}


def test_micro_sweep_stores_each_pressure_and_the_summary(tmp_path):
    path = run_study(MICRO, output=tmp_path / "micro.h5").path
    assert validate(path) == []
    results = open_results(path)
    assert len(results.runs) == 2
    for run in results.runs:
        # The pressure controller holds the target within its 2 % tolerance over the steady window.
        assert run.scalar("mean_pressure") == pytest.approx(run.scalar("target_pressure"), rel=0.03)
        assert 0.0 < run.scalar("cof_hysteresis") < 1.0
        assert 0.0 < run.scalar("real_contact_fraction") <= 1.0
        assert run.series("normal_force")["unit"] == "N/m"
        # Sharp tips, allowed unresolved: flagged in the file with the reason, and in the printed line.
        assert run.scalar("surface_resolved") == 0.0
        assert run.fits["surface_resolution"]["model"].startswith("resolved = false")
        assert "sharp" in run.fits["surface_resolution"]["model"]
        assert "surfaces resolved = false" in MICRO_SWEEP_STUDY.headline(run)
        # The window's dissipation audit: its shares and verdict in the file, the verdict in the printed line.
        verdict = run.fits["dissipation_audit"]["model"]
        assert (run.scalar("physical") == 1.0) == (verdict == "physical")
        assert verdict in MICRO_SWEEP_STUDY.headline(run)
        assert run.scalar("audit_material") == pytest.approx(run.fits["dissipation_audit"]["material"][0])
    summary = results.summary
    assert summary.field("mean_pressure").shape == (2,)
    assert list(summary.field("surface_resolved")) == [0.0, 0.0]
    assert "cof_micro" not in summary.fits  # two pressures cannot carry a three-parameter fit
    assert [p.suffix for p in make_report(path, tmp_path / "report")] == [".png", ".png", ".html"]  # + material


def test_flat_heel_on_a_flat_floor_carries_the_load_over_its_footprint(tmp_path):
    path = run_study(FLAT_HEEL, output=tmp_path / "heel.h5").path
    assert validate(path) == []
    run = open_results(path).runs[0]
    # Force balance sum(p_i A_i) = F_N within 1 % (the relaxation's convergence criterion).
    assert run.scalar("force_balance_error") < 0.01
    pressure, area = run.field("face_pressure"), run.field("face_area")
    assert np.sum(pressure * area) == pytest.approx(100.0, rel=0.01)
    # A flat heel at 0 degrees touches over its whole 60 x 50 mm footprint.
    assert run.scalar("contact_area") == pytest.approx(60e-3 * 50e-3, rel=0.02)
    assert run.scalar("untreaded_patch_count") == 1
    assert run.scalar("largest_patch_ap_length") == pytest.approx(0.06, rel=0.01)
    assert [p.suffix for p in make_report(path, tmp_path / "report")] == [".png", ".png", ".html"]  # + material
