"""run_micro_2d on the dissertation's geometry type: a viscoelastic block pressed onto a rigid sawtooth and slid."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError, SimulationError
from shoetrib.micro import (
    SampledFloor,
    SolverOptions,
    graded_lines,
    run_micro_2d,
    sawtooth_floor,
    structured_block_mesh,
)
from shoetrib.materials.prony import MaterialProny

SPEED = 0.1       # m/s
PRESSURE = 0.5e6  # Pa


def sawtooth_case(*, gap=1e-8):
    """Floor Rz 5 um, slope 20 deg (period 27.5 um); one period of periodic block 20 um thick; SLS with its
    loss peak at the sliding frequency."""
    floor = sawtooth_floor(5e-6, 20.0, samples_per_period=128)
    floor = SampledFloor(floor.heights - floor.peak - gap, floor.spacing, floor.origin)
    period = floor.period
    tau = period / (2.0 * math.pi * SPEED)
    material = MaterialProny([4e6], [tau], long_term_shear_modulus_pa=1e6, poisson_ratio=0.49, density_kg_m3=1000.0)
    cells = 24
    mesh = structured_block_mesh(np.linspace(0.0, period, cells + 1), graded_lines(20e-6, period / cells, 1.25),
                                 periodic=True)
    return mesh, material, floor, tau


def test_sliding_on_a_sawtooth_reports_friction_area_and_a_closed_energy_account(device):
    mesh, material, floor, tau = sawtooth_case()
    result = run_micro_2d(mesh, material, floor, pressure=PRESSURE, sliding_speed=SPEED, steady_skip_time=3.0 * tau,
                          options=SolverOptions(mass_scaling_time_step=5e-8), device=device)
    energy = result.energy
    print(f"sawtooth: COF {result.coefficient_of_friction:.4f}, "
          f"A_c/A_nom {result.contact_area / result.nominal_area:.3f}, "
          f"A_c/F_N {result.contact_area_per_normal_force:.3e} m^2/N, sigma_f {result.shear_stress:.4e} Pa, "
          f"closure {energy.closure_error:.2e}, KE/IE {energy.kinetic_to_internal_ratio:.2e}, "
          f"{result.step_count} steps of {result.time_step:.2e} s in {result.wall_time:.1f} s")
    assert result.mean_pressure == pytest.approx(PRESSURE, rel=0.02)
    assert 0.02 < result.coefficient_of_friction < 0.5
    assert 0.0 < result.contact_area < result.nominal_area
    assert result.coefficient_of_friction == pytest.approx(result.tangential_force / result.normal_force)
    assert result.shear_stress == pytest.approx(result.tangential_force / result.nominal_area)
    assert result.contact_area_per_normal_force == pytest.approx(result.contact_area / result.normal_force)
    assert result.loaded_time < result.window[0] < result.window[1] <= result.series["time"][-1]
    assert (result.window[1] - result.window[0]) * SPEED == pytest.approx(floor.period, rel=1e-6)
    assert energy.closure_error < 0.02
    assert energy.viscous_dissipation > 0.5 * energy.external_work  # sliding work ends up as hysteresis
    assert energy.bulk_viscous_dissipation >= 0.0 and energy.hourglass_energy >= 0.0
    assert result.added_mass_fraction > 0.0
    for name in ("normal_force", "contact_force_x", "contact_length", "kinetic_energy", "free_energy",
                 "external_work", "viscous_dissipation"):
        assert len(result.series[name]) == len(result.series["time"])


def test_a_pressure_not_reached_in_the_allowed_time_raises_with_a_remedy(device):
    mesh, material, floor, _ = sawtooth_case(gap=20e-6)  # 20 um above the floor, 1 us allowed
    with pytest.raises(SimulationError, match="did not reach the target mean pressure.*remedy"):
        run_micro_2d(mesh, material, floor, pressure=PRESSURE, sliding_speed=SPEED, loading_time_limit=1e-6,
                     options=SolverOptions(mass_scaling_time_step=5e-8), device=device)


def test_bad_run_parameters_are_input_errors():
    mesh, material, floor, _ = sawtooth_case()
    with pytest.raises(InputError, match="sliding_speed"):
        run_micro_2d(mesh, material, floor, pressure=PRESSURE, sliding_speed=-1.0)
    with pytest.raises(InputError, match="time_step_safety"):
        SolverOptions(time_step_safety=1.5)
    short_floor = SampledFloor(floor.heights[:100], floor.spacing)
    with pytest.raises(InputError, match="whole number of floor periods"):
        run_micro_2d(mesh, material, short_floor, pressure=PRESSURE, sliding_speed=SPEED)
