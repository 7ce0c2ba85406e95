"""The load-weighted numerical share of a whole-shoe hysteresis term, and the sub-mesh term's place."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.multiscale.numerical_share import AuditedSweep, numerical_share
from shoetrib.multiscale.sub_mesh import SUB_MESH_NAME, with_sub_mesh_term
from shoetrib.studies.verify import refined_config


def _sweep(speed: float, shares, physical=(True, True, True)) -> AuditedSweep:
    return AuditedSweep(speed=speed, pressure=np.array([1e5, 2e5, 4e5]), non_material=np.array(shares, dtype=float),
                        physical=np.array(physical, dtype=bool))


def test_share_is_the_load_weighted_mean_of_the_face_shares_by_hand():
    pressure = np.array([0.0, 1e5, 3e5, 8e5])  # an unloaded face, one between runs, one above the last run
    area = np.array([1.0, 2e-4, 1e-4, 5e-5])
    share = numerical_share([_sweep(0.3, [0.01, 0.02, 0.04])], pressure, area, 0.3)
    # Faces: 0.01 at 100 kPa; 0.02 + (0.04 - 0.02) * 0.5 = 0.03 at 300 kPa; held 0.04 above 400 kPa.
    load = np.array([20.0, 30.0, 40.0])
    assert share.share == pytest.approx(np.sum(np.array([0.01, 0.03, 0.04]) * load) / load.sum(), rel=1e-12)
    assert share.runs == 3 and share.not_physical == 0 and share.all_physical


def test_share_between_speeds_is_linear_in_log_speed_and_counts_flagged_runs():
    sweeps = [_sweep(0.1, [0.01] * 3), _sweep(1.0, [0.05] * 3, physical=(True, False, False))]
    share = numerical_share(sweeps, np.array([2e5]), np.array([1e-4]), math.sqrt(0.1))  # halfway in log speed
    assert share.share == pytest.approx(0.03, rel=1e-12)
    assert share.runs == 6 and share.not_physical == 2 and not share.all_physical


def test_without_audits_the_share_is_nan_and_not_called_physical():
    share = numerical_share([], np.array([2e5]), np.array([1e-4]), 0.3)
    assert math.isnan(share.share) and not share.all_physical


def test_sub_mesh_term_follows_the_resolved_hysteresis_and_needs_one():
    mechanisms = [("hysteresis", 1), ("adhesion", 2), ("hydrodynamic-wedge", 3)]
    names = [name for name, _ in with_sub_mesh_term(mechanisms, sub_mesh="sub")]
    assert names == ["hysteresis", SUB_MESH_NAME, "adhesion", "hydrodynamic-wedge"]
    assert with_sub_mesh_term(mechanisms, None) == mechanisms
    assert with_sub_mesh_term([("adhesion", 2)], "sub") == [("adhesion", 2)]


def test_verification_halves_the_micro_and_heel_elements_and_leaves_the_run_alone():
    run = {"micro": {"contact_element_um": 4.0, "pressures_kpa": [300.0]}, "mesh": {"element_size_mm": 3.0}}
    refined = refined_config(run)
    assert refined["micro"]["contact_element_um"] == 2.0 and refined["mesh"]["element_size_mm"] == 1.5
    assert run["micro"]["contact_element_um"] == 4.0 and refined["micro"]["pressures_kpa"] == [300.0]


def test_a_one_pressure_micro_sweep_holds_its_friction_per_load_and_area_per_load():
    from shoetrib.multiscale.orchestrator import MicroResponseMemoised
    from shoetrib.multiscale.response import MicroResponse

    pressure = np.array([1e5, 3e5, 9e5])
    for kind in (MicroResponse, MicroResponseMemoised):
        one = kind(speed=1.0, pressure=np.array([3e5]), shear_stress=np.array([1.5e4]),
                   contact_area_per_normal_force=np.array([2e-7]), cof_fit=None)
        np.testing.assert_allclose(one.shear_stress_at(pressure), 0.05 * pressure, rtol=1e-12)
        np.testing.assert_allclose(one.contact_area_per_normal_force_at(pressure), 2e-7, rtol=1e-12)
