"""The hex8 force kernel: hourglass vectors, uniform-strain patch test on a distorted mesh, energy conservation,
stable time step."""

from __future__ import annotations

import math

import numpy as np
import pytest
import warp as wp

from shoetrib.kernels.element_hex import launch_hex_forces
from shoetrib.kernels.reductions3d import SUM_FREE_ENERGY, SUM_HOURGLASS_ENERGY
from shoetrib.contracts.material import drive_material_point
from shoetrib.plugins.materials.elastic import MaterialElastic
from shoetrib.solid3d.floor import PlaneFloor
from shoetrib.solid3d.geometry import HOURGLASS_BASE, hex_geometry
from shoetrib.solid3d.mesh import SolidMesh, structured_solid_mesh
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.solver import SolidSolver3D


def elastic(*, youngs_modulus=5e6, poisson_ratio=0.49, density=1200.0):
    return MaterialElastic(youngs_modulus, poisson_ratio=poisson_ratio, density_kg_m3=density)


def distorted_block(cells=3, size=0.01, amplitude=0.2, seed=0) -> SolidMesh:
    """A cells^3 block of side `size` (m) centred on the origin, every node moved randomly by up to
    `amplitude` of a cell (the elements stay valid for amplitude < 0.25)."""
    lines = np.linspace(-0.5 * size, 0.5 * size, cells + 1)
    mesh = structured_solid_mesh(lines, lines, lines)
    shift = np.random.default_rng(seed).uniform(-amplitude, amplitude, mesh.node_positions.shape) * (size / cells)
    nodes = mesh.node_positions + shift
    return SolidMesh(nodes, mesh.element_nodes, nodes[mesh.element_nodes], mesh.contact_faces,
                     nodes[mesh.contact_faces], mesh.contact_face_elements, mesh.top_nodes)

FAR_FLOOR = PlaneFloor(np.array([0.0, 0.0, -1.0]), np.array([0.0, 0.0, 1.0]))  # never touched


def free_body(mesh: SolidMesh) -> SolidMesh:
    """The same mesh with no nodes held by the last."""
    return SolidMesh(mesh.node_positions, mesh.element_nodes, mesh.element_node_positions, mesh.contact_faces,
                     mesh.contact_face_positions, mesh.contact_face_elements, np.zeros(0, dtype=np.int64))


def test_hourglass_vectors_are_orthogonal_to_linear_fields():
    """gamma_a . X_j = 0 and gamma_a . 1 = 0 on random distorted hexes; sum_I X_I (x) b_I = I (float64)."""
    x = distorted_block(cells=3, amplitude=0.24, seed=3).element_node_positions
    geometry = hex_geometry(x)
    gamma = geometry.hourglass_shape  # (elements, 8, 4)
    scale = np.abs(x).max()
    on_coordinates = np.abs(np.einsum("eia,eij->eaj", gamma, x)).max() / scale
    on_constants = np.abs(gamma.sum(axis=1)).max()
    identity = np.abs(np.einsum("eia,eib->eab", x, geometry.gradient) - np.eye(3)).max()
    # gamma spans the hourglass base: its projection on h_a is not degenerate.
    projection = np.abs(np.einsum("eia,ai->ea", gamma, HOURGLASS_BASE)).min()
    print(f"hourglass orthogonality: |gamma.X|/|X| {on_coordinates:.1e}, |gamma.1| {on_constants:.1e}, "
          f"|sum X (x) b - I| {identity:.1e}, min h.gamma {projection:.3f}")
    assert on_coordinates < 1e-12 and on_constants < 1e-12 and identity < 1e-12  # float64 round-off
    assert projection > 0.5


def test_uniform_strain_patch_test_on_a_distorted_mesh(device):
    """Any affine displacement u = (F - I) X, here a finite rotation times a stretch and shear, gives every
    element the exact F: its Cauchy stress equals the material point's sigma(F), interior nodes carry no
    force and no hourglass energy appears. Tolerance 1e-5 relative: float32 round-off of the strains is
    ~1e-7, amplified ~K/G by the volumetric stress, so nu = 0.3 keeps the check at round-off level."""
    mesh = free_body(distorted_block(cells=3, amplitude=0.2, seed=1))
    law = elastic(poisson_ratio=0.3)
    solver = SolidSolver3D(mesh, law, FAR_FLOOR, options=Solid3DOptions(bulk_viscosity=False), device=device)
    angle = math.radians(25.0)
    rotation = np.array([[math.cos(angle), -math.sin(angle), 0.0], [math.sin(angle), math.cos(angle), 0.0],
                         [0.0, 0.0, 1.0]])
    stretch = np.array([[1.08, 0.03, 0.0], [0.0, 0.96, 0.02], [0.01, 0.0, 1.03]])
    deformation = rotation @ stretch
    state = solver.states[0]
    state.displacement.assign((mesh.node_positions @ (deformation - np.eye(3)).T).astype(np.float32))
    state.force.zero_()
    solver.ledger.step_sums.zero_()
    launch_hex_forces(solver.element_kernel, solver.model, state, solver.element_parameters, solver.states[1],
                      solver.ledger, device=device)

    stress = solver.states[1].stress.numpy().astype(np.float64)
    expected = drive_material_point(law, deformation[None], 0.0, device=device)[0]
    stress_error = np.abs(stress - expected).max() / np.abs(expected).max()
    force = state.force.numpy().astype(np.float64)
    positions = mesh.node_positions
    interior = np.all(np.abs(positions) < 0.5 * 0.01 - 0.4 * 0.01 / 3, axis=1)
    boundary_force = np.linalg.norm(force[~interior], axis=1).max()
    force_error = np.linalg.norm(force[interior], axis=1).max() / boundary_force
    sums = solver.ledger.step_sums.numpy()
    hourglass_ratio = sums[SUM_HOURGLASS_ENERGY] / sums[SUM_FREE_ENERGY]
    print(f"patch test ({interior.sum()} interior nodes): stress error {stress_error:.2e}, interior force "
          f"{force_error:.2e} of the boundary force, hourglass/free energy {hourglass_ratio:.1e}")
    assert interior.sum() == 8
    assert stress_error < 1e-5
    assert force_error < 1e-5
    assert hourglass_ratio < 1e-10


def test_undamped_elastic_block_conserves_energy(device):
    """A free 4 x 4 x 4 block (nu = 0.49, bulk viscosity off, no contact) set vibrating: kinetic + free +
    hourglass energy stays within 0.5 % of its start over 1e4 steps (leapfrog form of the kinetic energy)."""
    size = 0.01
    lines = np.linspace(0.0, size, 5)
    mesh = free_body(structured_solid_mesh(lines, lines, lines))
    solver = SolidSolver3D(mesh, elastic(), FAR_FLOOR, options=Solid3DOptions(bulk_viscosity=False,
                                                                              record_interval=100), device=device)
    x = mesh.node_positions
    velocity = np.zeros_like(x)
    velocity[:, 0] = 0.1 * np.sin(math.pi * x[:, 2] / size)
    velocity[:, 2] = 0.05 * np.cos(math.pi * x[:, 0] / size)
    solver.set_initial_velocity(velocity)
    solver.advance(10_000)
    series = solver.series()
    energy = series["kinetic_energy"] + series["free_energy"] + series["hourglass_energy"]
    drift = float(np.abs(energy - energy[0]).max() / energy[0])
    hourglass = float(series["hourglass_energy"].max() / series["free_energy"].max())
    print(f"energy conservation over {solver.step_count} steps of {solver.time_step:.3e} s: max drift "
          f"{drift:.3e}, hourglass/free energy up to {hourglass:.2f}")
    assert solver.step_count == 10_000
    assert drift < 5e-3


def test_stable_time_step_of_a_regular_mesh_is_the_wave_transit():
    """For a regular cube mesh Delta t_crit = h / c_d (VALIDATION.md 9.5); the element bound adds the
    hourglass stiffness, so the model's stable step lies a little below h / c_d (the contact penalty,
    which would lower it further at the bottom nodes, is made negligible here), and the step taken is
    time_step_safety times it."""
    h = 1e-3
    lines = np.arange(5) * h
    law = elastic(youngs_modulus=5e6, poisson_ratio=0.49, density=1100.0)
    solver = SolidSolver3D(free_body(structured_solid_mesh(lines, lines, lines)), law, FAR_FLOOR,
                           options=Solid3DOptions(bulk_viscosity=False, contact_penalty_scale=1e-9))
    wave_speed = math.sqrt((law.bulk_modulus + 4.0 / 3.0 * law.instantaneous_shear_modulus) / law.density)
    ratio = solver.model.stable_time_step / (h / wave_speed)
    print(f"stable step {solver.model.stable_time_step:.4e} s = {ratio:.4f} h/c_d (c_d {wave_speed:.2f} m/s)")
    assert 0.95 < ratio <= 1.0
    assert solver.time_step == pytest.approx(0.9 * solver.model.stable_time_step)


def test_a_compressed_element_shrinks_the_time_step(device):
    """update_time_step follows the smallest principal stretch: compressing a block by 20 % in z cuts
    the dilatational bound by 20 % (hourglass and penalty terms, which do not change, made negligible)."""
    lines = np.linspace(0.0, 0.004, 3)
    mesh = free_body(structured_solid_mesh(lines, lines, lines))
    options = Solid3DOptions(bulk_viscosity=False, hourglass_coefficient=0.0, contact_penalty_scale=1e-9)
    solver = SolidSolver3D(mesh, elastic(), FAR_FLOOR, options=options, device=device)
    initial = solver.time_step
    displacement = np.zeros_like(mesh.node_positions)
    displacement[:, 2] = -0.2 * mesh.node_positions[:, 2]
    solver.state.displacement.assign(displacement.astype(np.float32))
    assert solver.update_time_step() == pytest.approx(0.8 * initial, rel=1e-4)
    wp.synchronize()


def test_hex_throughput_is_measured(device):
    from shoetrib.solid3d.benchmark import hex_throughput

    result = hex_throughput(6, elastic(), steps=50, repeats=1, device=device)
    print(f"{result.element_count} hexes: {result.element_kernel:.3e} element-steps/s (force kernel), "
          f"{result.full_step:.3e} (whole steps)")
    # Speed itself belongs to `shoetrib bench`; here only that both rates are measured.
    assert result.element_count == 216
    assert result.element_kernel > 0.0 and result.full_step > 0.0
