"""The vectorised NumPy hex step (the benchmark reference of the hex kernel) computes the kernel's forces: checked
on a distorted block under a random finite deformation and velocity (bulk viscosity on), elastic law."""

from __future__ import annotations

import numpy as np
import warp as wp

from shoetrib.kernels.element_hex import launch_hex_forces
from shoetrib.solid3d.floor import PlaneFloor
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.numpy_reference import HexElementArrays, hex_forces_neo_hookean
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic


def test_numpy_hex_step_matches_the_kernel(device):
    lines = np.linspace(0.0, 4e-3, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, 3e-3, 4))
    material = elastic()
    solver = SolidSolver3D(mesh, material, PlaneFloor(np.array([0.0, 0.0, -1e-3]), np.array([0.0, 0.0, 1.0])),
                           device=device)
    rng = np.random.default_rng(1)
    # A homogeneous stretch and shear plus nodal noise (hourglass modes excited), velocities in compression.
    gradient = np.array([[0.05, 0.03, 0.0], [0.0, -0.04, 0.02], [0.01, 0.0, -0.06]])
    displacement = mesh.node_positions @ gradient.T + rng.uniform(-2e-5, 2e-5, (mesh.node_count, 3))
    velocity = -0.5 * mesh.node_positions + rng.uniform(-1e-3, 1e-3, (mesh.node_count, 3))
    state = solver.states[0]
    state.displacement.assign(displacement.astype(np.float32))
    state.velocity.assign(velocity.astype(np.float32))
    state.force.zero_()
    launch_hex_forces(solver.element_kernel, solver.model, state, solver.element_parameters, solver.states[1],
                      solver.ledger, device=device)
    wp.synchronize_device(device)
    kernel_force = state.force.numpy().astype(np.float64)
    reference = hex_forces_neo_hookean(
        HexElementArrays.from_model(solver.model), displacement.astype(np.float32).astype(np.float64),
        velocity.astype(np.float32).astype(np.float64), shear_modulus=material.long_term_shear_modulus,
        bulk_modulus=material.bulk_modulus, bulk_viscosity_linear=solver.element_parameters.bulk_viscosity_linear,
        bulk_viscosity_quadratic=solver.element_parameters.bulk_viscosity_quadratic)
    error = np.abs(kernel_force - reference.force).max() / np.abs(reference.force).max()
    print(f"numpy hex step against the kernel: max force error {error:.1e} of the largest nodal force")
    assert np.abs(reference.force).max() > 0.0
    assert error < 1e-4  # float32 kernel against float64 numpy: round-off of a K/G ~ 50 pressure
