"""Explicit dynamics of the micro block: stable time step, energy conservation, blow-up detection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import SimulationError
from shoetrib.micro import MicroSolver2D, SolverOptions, sinusoid_floor, structured_block_mesh
from shoetrib.plugins.materials.elastic import MaterialElastic

SIZE = 1e-4  # m
CELLS = 10


def elastic_block(device, **options):
    mesh = structured_block_mesh(np.linspace(0.0, SIZE, CELLS + 1), np.linspace(0.0, SIZE, CELLS + 1))
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    far_floor = sinusoid_floor(SIZE, 1e-6, mean_height=-SIZE)
    return MicroSolver2D(mesh, material, far_floor, options=SolverOptions(**options), device=device), mesh, material


def swirl_velocity(mesh, speed):
    """A smooth velocity field vanishing on the top (the plate holds x; z is left free)."""
    x, z = mesh.node_positions.T
    velocity = np.stack([speed * np.sin(math.pi * z / SIZE) * np.cos(math.pi * x / SIZE),
                         speed * np.sin(2.0 * math.pi * x / SIZE) * z / SIZE], axis=1)
    velocity[mesh.top_nodes] = 0.0
    return velocity


def test_time_step_follows_the_dilatational_wave_speed(device):
    """Regular mesh: dt = safety x 2 / omega_max with omega_max from h / c_d (bulk viscosity included) and the
    penalty springs of the bottom nodes (kernels.contact2d); mass scaling reaches a requested step."""
    solver, mesh, material = elastic_block(device, bulk_viscosity=False, contact_penalty_scale=1e-9)
    h = SIZE / CELLS
    wave_speed = math.sqrt((material.bulk_modulus + 4.0 / 3.0 * material.instantaneous_shear_modulus) / 1000.0)
    hourglass = (16.0 / 3.0) * material.instantaneous_shear_modulus / (1000.0 * h * h)
    expected = 0.9 * 2.0 / math.sqrt((2.0 * wave_speed / h) ** 2 + hourglass)
    assert solver.time_step == pytest.approx(expected, rel=1e-6)

    viscous, _, _ = elastic_block(device, contact_penalty_scale=1e-9)
    q = 0.06
    element_step = h / (wave_speed * (q + math.sqrt(q * q + 1.0)))
    assert viscous.time_step == pytest.approx(0.9 * 2.0 / math.sqrt((2.0 / element_step) ** 2 + hourglass), rel=1e-6)

    target = 4.0 * solver.time_step
    scaled, _, _ = elastic_block(device, bulk_viscosity=False, mass_scaling_time_step=target)
    assert scaled.time_step == pytest.approx(target, rel=0.05)
    assert scaled.model.added_mass_fraction > 10.0


def test_undamped_elastic_block_conserves_energy_over_ten_thousand_steps(device):
    """Free vibration, bulk viscosity off: kinetic + free + hourglass energy stays within 0.5 % of the initial
    kinetic energy over 1e4 steps (the leapfrog energy 1/2 m v(n-1/2).v(n+1/2) + U(u(n)) is conserved by the
    scheme up to the nonlinearity of the finite-strain response; strains reach ~5 % here)."""
    solver, mesh, _ = elastic_block(device, bulk_viscosity=False, energy_interval=10, record_interval=100)
    solver.set_plate_load(0.0, damping=0.0)
    velocity = swirl_velocity(mesh, 2.0)
    solver.set_initial_velocity(velocity)
    initial = 0.5 * float((solver.model.node_mass.numpy() * (velocity ** 2).sum(axis=1)).sum())
    solver.advance(10_000)
    series = solver.series()
    total = series["kinetic_energy"] + series["free_energy"] + series["hourglass_energy"] + series["contact_energy"]
    drift = float(np.abs(total / initial - 1.0).max())
    print(f"energy drift over {solver.step_count} steps: {drift:.2e} (tolerance 5e-3); "
          f"peak strain energy fraction {series['free_energy'].max() / initial:.2f}")
    assert solver.step_count >= 10_000
    assert series["free_energy"].max() > 0.3 * initial  # the energy really is exchanged
    assert drift < 5e-3
    assert abs(series["external_work"][-1]) < 1e-6 * initial


def test_a_time_step_beyond_the_stability_limit_raises_a_simulation_error(device):
    solver, mesh, _ = elastic_block(device, bulk_viscosity=False)
    solver.set_plate_load(0.0, damping=0.0)
    solver.set_initial_velocity(swirl_velocity(mesh, 0.1))
    unstable = 1.6 * solver.time_step / 0.9  # well above 2 / omega_max
    solver.time_step = unstable
    solver.element_parameters.time_step = unstable
    solver._energy_parameters.time_step = unstable
    with pytest.raises(SimulationError, match="remedy.*time_step_safety"):
        solver.advance(20_000)
