"""Mass scaling from the sliding speed on the 3-D micro block (shoetrib.solid3d.mass_scaling): the density it
sets gives the stated Mach number, and the 3-D micro sweep's friction does not depend on it.

The friction check is the 3-D sweep test's case (tests/solid3d/test_micro_sweep_3d.py) at a tenth of its
speed with ten times its relaxation time, so that k v tau is kept and the physical shear wave (31.6 m/s) is
158 times the speed: Mach 0.05 and 0.025 put the inertial stresses at 0.25 % and 0.06 % of the elastic
ones, so COF_hyst and A_c/F_N may differ by no more than 1 % between the two.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.materials.prony import MaterialProny
from shoetrib.results.reader import open_results
from shoetrib.solid3d.floor import HeightMapFloor
from shoetrib.solid3d.mass_scaling import mach_limited_time_step_3d
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.model import build_model
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.runner.study import run_study
from test_micro_sweep_3d import PERIOD, SPEED, SWEEP_3D

LONG_TERM = 1e6  # Pa


def block_on_floor():
    cells, size = 8, 100e-6
    lines = np.linspace(0.0, size, cells + 1)
    mesh = structured_solid_mesh(lines, lines, np.linspace(-50e-6, 0.0, 5), periodic_x=True, periodic_y=True)
    x = np.arange(16) * size / 16
    heights = 1e-6 * np.sin(2 * np.pi * x / size)[:, None] * np.cos(2 * np.pi * x / size)[None, :] - 52e-6
    law = MaterialProny([3e6], [1e-4], long_term_shear_modulus_pa=LONG_TERM, poisson_ratio=0.45,
                        density_kg_m3=1000.0)
    return mesh, law, HeightMapFloor(heights, size / 16, size / 16)


def test_the_scaled_density_gives_the_stated_mach_number():
    mesh, law, floor = block_on_floor()
    speed, mach = 0.2, 0.05
    step = mach_limited_time_step_3d(mesh, law, floor, speed, mach)
    model = build_model(mesh, law, floor, options=Solid3DOptions(mass_scaling_time_step=step))
    densest = float(model.element_density.numpy().max())
    # The densest (bottom) element within 2 % of the target density, penalty and hourglass frequencies
    # included: its Mach number within 1 % of the stated one.
    assert speed / math.sqrt(LONG_TERM / densest) == pytest.approx(mach, rel=0.01)
    assert model.time_step == pytest.approx(step, rel=1e-6)
    # At 2 m/s the physical shear wave speed (31.6 m/s) is already below v / Mach: no scaling.
    assert mach_limited_time_step_3d(mesh, law, floor, 2.0, mach) is None
    with pytest.raises(InputError, match="mass_scaling_mach"):
        mach_limited_time_step_3d(mesh, law, floor, speed, 1.0)


def test_3d_sweep_friction_does_not_depend_on_the_mach_number(tmp_path):
    results = {}
    for mach in (0.05, 0.025):
        config = copy.deepcopy(SWEEP_3D)
        config["loading"]["speed_m_s"] = SPEED / 10.0
        config["material"]["relaxation_times_s"] = [PERIOD / (2 * math.pi * SPEED / 10.0)]
        config["solver"]["mass_scaling_mach"] = mach
        run = open_results(run_study(config, output=tmp_path / f"mach-{mach}.h5", quiet=True).path).runs[0]
        results[mach] = run
        print(f"Mach {mach}: step {run.scalar('time_step'):.3e} s, {run.scalar('step_count'):.0f} steps, "
              f"COF {run.scalar('cof_hysteresis'):.5f}, A_c/F_N {run.scalar('contact_area_per_normal_force'):.4e}, "
              f"physical {run.scalar('physical'):.0f}, non-material {run.scalar('audit_non_material'):+.2%}")
        assert run.scalar("mass_scaling_mach") == mach
        assert run.scalar("physical") == 1.0
    fast, slow = results[0.05], results[0.025]
    assert fast.scalar("step_count") < 0.6 * slow.scalar("step_count")  # the step goes as 1 / Mach
    for name in ("cof_hysteresis", "contact_area_per_normal_force"):
        assert fast.scalar(name) == pytest.approx(slow.scalar(name), rel=0.01)
