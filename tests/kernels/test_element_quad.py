"""The plane-strain quad kernel: patch test, NumPy oracle, hourglass vectors, a third-party law."""

from __future__ import annotations

import numpy as np
import pytest
import warp as wp

from shoetrib.kernels.element_quad import ElementParameters, launch_element_forces, make_element_force_kernel
from shoetrib.kernels.reductions2d import SUM_FREE_ENERGY, SUM_HOURGLASS_ENERGY
from shoetrib.micro import MicroSolver2D, SolverOptions, sinusoid_floor, structured_block_mesh
from shoetrib.micro.mesh import BlockMesh
from shoetrib.micro.model import element_geometry
from shoetrib.micro.numpy_reference import ElementArrays, element_forces_neo_hookean
from shoetrib.plugins.materials.elastic import MaterialElastic

SIZE = 1e-4  # m
FLOAT32_EPS = float(np.finfo(np.float32).eps)


def distorted_mesh(cells: int = 5, distortion: float = 0.3, seed: int = 1) -> tuple[BlockMesh, np.ndarray]:
    """A square block of cells x cells quads with interior nodes moved by up to `distortion` cells, and the
    mask of those interior nodes."""
    regular = structured_block_mesh(np.linspace(0.0, SIZE, cells + 1), np.linspace(0.0, SIZE, cells + 1))
    positions = regular.node_positions.copy()
    x, z = positions.T
    interior = (x > 0.0) & (x < SIZE) & (z > 0.0) & (z < SIZE)
    rng = np.random.default_rng(seed)
    positions[interior] += rng.uniform(-distortion, distortion, (interior.sum(), 2)) * SIZE / cells
    return BlockMesh(positions, regular.element_nodes, positions[regular.element_nodes], regular.bottom_nodes,
                     regular.top_nodes), interior


def solver_for(mesh, material, device, **options):
    far_floor = sinusoid_floor(SIZE, 1e-6, mean_height=-SIZE)
    return MicroSolver2D(mesh, material, far_floor, options=SolverOptions(**options), device=device)


def element_step(solver, displacement, velocity=None):
    """One launch of the element kernel at the given nodal fields; returns (force, stress, sums)."""
    state_in, state_out = solver.states
    state_in.displacement.assign(np.asarray(displacement, dtype=np.float32))
    state_in.velocity.assign(np.zeros_like(displacement, dtype=np.float32) if velocity is None
                             else np.asarray(velocity, dtype=np.float32))
    state_in.force.zero_()
    state_in.viscous_force.zero_()
    solver.ledger.step_sums.zero_()
    parameters = ElementParameters()
    parameters.time_step = solver.time_step
    parameters.bulk_viscosity_linear = solver.element_parameters.bulk_viscosity_linear
    parameters.bulk_viscosity_quadratic = solver.element_parameters.bulk_viscosity_quadratic
    parameters.energy_step = 1
    launch_element_forces(solver.element_kernel, solver.model, state_in, parameters, state_out, solver.ledger,
                          device=solver.device)
    return state_in.force.numpy(), state_out.stress.numpy(), solver.ledger.step_sums.numpy()


@pytest.mark.parametrize("poisson_ratio, deformation", [
    (0.3, [[1.05, 0.03], [-0.02, 0.96]]),
    # Nearly incompressible: the pressure K/2 (J - 1/J) amplifies the float32 rounding of det F by
    # 1/|J - 1|, so the strain is chosen with |J - 1| = 0.05 to keep that round-off below 1e-5.
    (0.499, [[1.08, 0.03], [-0.02, 0.975]]),
])
def test_uniform_strain_patch_is_exact_to_float32_round_off(device, poisson_ratio, deformation):
    """An affine displacement on a distorted mesh: every element has the exact stress of F, interior
    nodes carry no force. Tolerance 1e-5 relative (float32 round-off, eps = 1.2e-7, times the few
    hundred operations of the stress update)."""
    mesh, interior = distorted_mesh()
    material = MaterialElastic(3e6, poisson_ratio=poisson_ratio, density_kg_m3=1000.0)
    solver = solver_for(mesh, material, device, bulk_viscosity=False)
    deformation = np.asarray(deformation)
    displacement = mesh.node_positions @ (deformation - np.eye(2)).T
    force, stress, sums = element_step(solver, displacement)

    exact = element_forces_neo_hookean(ElementArrays.from_model(solver.model), displacement, 0.0 * displacement,
                                       shear_modulus=material.long_term_shear_modulus,
                                       bulk_modulus=material.bulk_modulus)
    stress_scale = np.abs(exact.stress).max()
    stress_error = np.abs(stress - exact.stress[0]).max() / stress_scale
    force_scale = stress_scale * SIZE / 5
    interior_error = np.abs(force[interior]).max() / force_scale
    print(f"patch nu={poisson_ratio}: stress error {stress_error:.2e}, interior force {interior_error:.2e} "
          f"(relative; tolerance 1e-5)")
    # the float64 oracle sees one uniform stress (up to the float32 rounding of the stored geometry)
    assert np.ptp(exact.stress, axis=0).max() < 1e-6 * stress_scale
    assert stress_error < 1e-5
    assert interior_error < 1e-5
    assert abs(sums[SUM_HOURGLASS_ENERGY]) < 1e-12 * abs(sums[SUM_FREE_ENERGY])


def test_matches_numpy_oracle_on_a_tiny_mesh(device):
    """Random finite displacements and compressive velocities (bulk viscosity active).

    Tolerance 2e-5 of the largest nodal force: both sides do the same operations, one in float32;
    strains of a few per cent carry ~1e-7/1e-2 = 1e-5 relative error after the stress update.
    """
    mesh, _ = distorted_mesh(cells=4, distortion=0.2, seed=3)
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = solver_for(mesh, material, device)
    rng = np.random.default_rng(7)
    displacement = rng.uniform(-0.02, 0.02, (mesh.node_count, 2)) * SIZE / 4
    velocity = -mesh.node_positions * 50.0 + rng.uniform(-0.5, 0.5, (mesh.node_count, 2))
    force, stress, sums = element_step(solver, displacement, velocity)
    viscous_force = solver.states[0].viscous_force.numpy()
    reference = element_forces_neo_hookean(
        ElementArrays.from_model(solver.model), displacement.astype(np.float32).astype(float),
        velocity.astype(np.float32).astype(float), shear_modulus=material.long_term_shear_modulus,
        bulk_modulus=material.bulk_modulus, bulk_viscosity_linear=0.06, bulk_viscosity_quadratic=1.5)
    force_error = np.abs(force - reference.force).max() / np.abs(reference.force).max()
    stress_error = np.abs(stress - reference.stress).max() / np.abs(reference.stress).max()
    print(f"oracle: force error {force_error:.2e}, stress error {stress_error:.2e} (tolerance 2e-5)")
    assert force_error < 2e-5
    assert stress_error < 2e-5
    assert sums[SUM_FREE_ENERGY] == pytest.approx(reference.free_energy, rel=1e-4)
    assert sums[SUM_HOURGLASS_ENERGY] == pytest.approx(reference.hourglass_energy, rel=1e-4)
    assert reference.bulk_viscous_power > 0.0
    # The kernel hands the bulk-viscous nodal forces to the integrator; at the element's own velocity
    # their power is the element's -q_b d J A0 (sum_I F^-T b_I . v_I = tr(F' F^-1) = d).
    power = -float((viscous_force.astype(float) * velocity.astype(np.float32)).sum())
    assert power == pytest.approx(reference.bulk_viscous_power, rel=1e-4)


def test_hourglass_vectors_are_orthogonal_to_linear_fields():
    rng = np.random.default_rng(0)
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    quads = square[None] + rng.uniform(-0.2, 0.2, (50, 4, 2))
    geometry = element_geometry(quads)
    gamma = geometry.hourglass_shape
    assert np.abs(gamma.sum(axis=1)).max() < 1e-14
    assert np.abs(np.einsum("ei,eia->ea", gamma, quads)).max() < 1e-14
    # The one-point gradients reproduce a linear field exactly: sum_I X_I (x) b_I = identity.
    assert np.allclose(np.einsum("eia,eib->eab", quads, geometry.gradient), np.eye(2), atol=1e-13)
    assert np.allclose(np.einsum("ei,i->e", gamma, [1.0, -1.0, 1.0, -1.0]), 1.0, atol=0.2)


def test_hourglass_mode_is_resisted_with_its_spring_energy(device):
    """A pure hourglass pattern u = a h on one square element: no stress, energy k a^2 / 2, restoring force."""
    mesh = structured_block_mesh([0.0, SIZE], [0.0, SIZE])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = solver_for(mesh, material, device, bulk_viscosity=False)
    amplitude = 1e-3 * SIZE
    pattern = np.array([1.0, -1.0, 1.0, -1.0])
    displacement = np.zeros((4, 2))
    displacement[mesh.element_nodes[0], 0] = amplitude * pattern
    force, stress, sums = element_step(solver, displacement)
    stiffness = float(solver.model.element_hourglass_stiffness.numpy()[0])
    assert stiffness == pytest.approx(16.0 / 3.0 * material.instantaneous_shear_modulus, rel=1e-6)
    assert sums[SUM_HOURGLASS_ENERGY] == pytest.approx(0.5 * stiffness * amplitude ** 2, rel=1e-5)
    assert np.abs(stress).max() < 1e-6 * stiffness * amplitude / SIZE
    assert np.all(force[mesh.element_nodes[0], 0] * pattern < 0.0)


@wp.struct
class LinearIsotropic:
    """A third-party law for the factory test: small-strain Hooke, lame (Pa), shear (Pa)."""

    lame: float
    shear: float


@wp.func
def linear_stress(material: LinearIsotropic, deformation_gradient: wp.mat33, time_step: float, point: int,
                  history_in: wp.array2d(dtype=wp.mat33), history_out: wp.array2d(dtype=wp.mat33)) -> wp.mat33:
    strain = 0.5 * (deformation_gradient + wp.transpose(deformation_gradient)) - wp.identity(n=3, dtype=float)
    return wp.identity(n=3, dtype=float) * (material.lame * wp.trace(strain)) + strain * (2.0 * material.shear)


class LinearLaw:
    """Just the attributes the micro model reads from a material law."""

    warp_struct_type = LinearIsotropic
    warp_stress = linear_stress
    warp_free_energy = None
    warp_dissipation_rate = None
    history_slots = 1
    density = 1000.0
    instantaneous_shear_modulus = 1e6
    long_term_shear_modulus = 1e6
    bulk_modulus = 3e6

    def warp_material(self):
        material = LinearIsotropic()
        material.lame = self.bulk_modulus - 2.0 / 3.0 * self.instantaneous_shear_modulus
        material.shear = self.instantaneous_shear_modulus
        return material


def test_a_third_party_law_composes_into_the_element_kernel(device):
    mesh, interior = distorted_mesh()
    law = LinearLaw()
    solver = solver_for(mesh, law, device, bulk_viscosity=False)
    assert solver.element_kernel is make_element_force_kernel(LinearIsotropic, linear_stress, None, None)
    strain = 1e-2  # the stand-in law forms F - I by cancellation, so a small strain would only test rounding
    force, stress, _ = element_step(solver, mesh.node_positions * np.array([strain, 0.0]))
    lame, shear = law.warp_material().lame, law.warp_material().shear
    assert np.allclose(stress[:, 0, 0], (lame + 2 * shear) * strain, rtol=1e-4)
    assert np.allclose(stress[:, 1, 1], lame * strain, rtol=1e-4)
    assert np.abs(force[interior]).max() < 1e-5 * (lame + 2 * shear) * strain * SIZE / 5
