"""The hourglass stiffness on the modulus at the run's duration: the micro friction of a broadband compound
stops depending on the hourglass coefficient.

On the quickstart's compound (S3 with a tread-like branch) the band-cut law's G0 is about 70 times G(t) at
the run's duration. Scaled on G0, the hourglass stiffness stiffened the surface elements: at 2 um elements
COF_hyst moved +13 % / -16 % for the coefficient x0.5 / x2 and A_c/F_N +44 % / -12 %. On G(run duration)
the same doubling moved them +0.4 / -0.7 % and +1.5 / -1.2 %. This coarse case (4 um) checks the criterion
of the issue, COF_hyst within 3 % for the coefficient x0.5 to x2 (it fails on G0), on the micro sweep's default.
"""

from __future__ import annotations

import copy

import pytest

from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study

CASE = {
    "study": {"kind": "micro-sweep", "name": "hourglass-modulus"},
    "material": {"preset": "S3-tread-branch"},
    "shoe_surface": {"surface": "flat"},
    "floor_surface": {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
                      "short_cutoff_um": 2.0, "seed": 1},
    "loading": {"pressures_kpa": [300.0], "speed_m_s": 0.3, "steady_skip_creep_times": 1.0},
    "block": {"contact_element_um": 4.0, "length_um": 100.0, "height_um": 100.0},
    "solver": {"mass_scaling_mach": 0.05},  # hourglass_modulus = "run-duration", the default
}


def cof(tmp_path, coefficient: float) -> tuple[float, float, float]:
    config = copy.deepcopy(CASE)
    config["solver"]["hourglass_coefficient"] = coefficient
    run = open_results(run_study(config, output=tmp_path / f"hg-{coefficient}.h5").path).runs[0]
    return run.scalar("cof_hysteresis"), run.scalar("hourglass_shear_modulus"), run.scalar("audit_non_material")


def test_friction_does_not_follow_the_hourglass_coefficient(tmp_path):
    soft, modulus, share = cof(tmp_path, 0.5)
    stiff, _, _ = cof(tmp_path, 2.0)
    print(f"COF {soft:.5f} / {stiff:.5f} at hourglass x0.5 / x2 on G = {modulus:.4g} Pa ({stiff / soft - 1:+.2%})")
    assert 1e6 < modulus < 2e7  # G at the run's duration: MPa, not the band cut's glassy 2.7e8 Pa
    assert share < 0.05
    assert stiff == pytest.approx(soft, rel=0.03)
