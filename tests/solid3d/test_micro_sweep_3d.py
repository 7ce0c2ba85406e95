"""The micro sweep's 3-D option ([block].model = "3d"): a viscoelastic block sliding on a self-affine height
map, with the dissipation audit and the window check of its window stored and printed."""

from __future__ import annotations

import copy
import math

import pytest

from shoetrib.studies.micro_sweep import MICRO_SWEEP_STUDY
from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

SPEED = 2.0      # m/s
PERIOD = 100e-6  # m, the floor's box
SWEEP_3D = {
    "study": {"kind": "micro-sweep", "name": "sweep-3d"},
    # A standard linear solid with its loss peak at the floor's longest wavelength at this speed.
    "material": {"law": "prony", "shear_moduli_mpa": [3.0], "relaxation_times_s": [PERIOD / (2 * math.pi * SPEED)],
                 "long_term_shear_modulus_mpa": 1.0, "poisson_ratio": 0.45, "density_kg_m3": 1000.0},
    "shoe_surface": {"surface": "flat"},
    "floor_surface": {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
                      "short_cutoff_um": 50.0, "box_size_um": 100.0, "seed": 2, "allow_unresolved": True},
    "loading": {"speed_m_s": SPEED, "pressures_kpa": [200.0], "steady_skip_periods": 2.0, "averaging_periods": 1},
    "block": {"model": "3d", "length_um": 100.0, "height_um": 50.0, "contact_element_um": 12.5},
    "solver": {"contact_penalty_scale": 4.0},
}


def test_3d_micro_sweep_slides_on_a_height_map_and_audits_its_window(tmp_path):
    """8 x 8 x 4 elements, one pressure: the load held within 2 %, a positive COF_hyst, and the audit of the
    window: the material takes over 95 % of the friction work (measured 98.9 % at 1 m/s; bulk viscosity
    0.1 %, hourglass 0.1 %, contact 0.0 %, kinetic -0.4 %), so the run is physical, in the file and in
    its printed line. Two floor periods are skipped: after one, the material's creep (4 tau = 32 us against
    50 us per period) still moves the means by 16.8 % from the period before (the next test).
    The window check (the 2-D rule): means of F_N, F_T, A_c within 2 % of the window before (measured 0.65 %),
    load within 1 % of the target (measured -0.00 %)."""
    path = run_study(SWEEP_3D, output=tmp_path / "sweep3d.h5").path
    assert validate(path) == []
    run = open_results(path).runs[0]
    print(MICRO_SWEEP_STUDY.headline(run))
    assert run.scalar("mean_pressure") == pytest.approx(run.scalar("target_pressure"), rel=0.02)
    assert 0.0 < run.scalar("cof_hysteresis") < 0.2
    assert 0.0 < run.scalar("real_contact_fraction") < 1.0
    assert run.scalars["audit_friction_work"][1] == "J" and run.scalars["normal_force"][1] == "N"
    assert run.scalar("audit_material") > 0.95
    assert run.scalar("physical") == 1.0 and run.fits["dissipation_audit"]["model"] == "physical"
    assert MICRO_SWEEP_STUDY.headline(run).endswith("physical")
    assert 0.0 <= run.scalar("window_stationarity") < 0.02
    assert abs(run.scalar("window_load_error")) < 0.01
    assert run.scalars["creep_time"][1] == "s" and run.scalar("creep_time") > 0.0
    assert "floor periods" in run.fits["averaging_window"]["model"]


def test_3d_micro_sweep_flags_a_window_that_is_not_stationary(tmp_path):
    """One skipped period leaves the creep transient in the window before: its means differ from the window's
    by more than 2 % (measured 16.8 %), so the run is flagged not physical, with the reason, in the file and
    in its printed headline, though the audit's shares alone pass."""
    config = copy.deepcopy(SWEEP_3D)
    config["loading"]["steady_skip_periods"] = 1.0
    path = run_study(config, output=tmp_path / "sweep3d-short.h5").path
    run = open_results(path).runs[0]
    print(MICRO_SWEEP_STUDY.headline(run))
    assert run.scalar("audit_material") > 0.95
    assert run.scalar("window_stationarity") > 0.02
    assert run.scalar("physical") == 0.0
    assert "window not stationary" in run.fits["dissipation_audit"]["model"]
    assert "window not stationary" in MICRO_SWEEP_STUDY.headline(run)
