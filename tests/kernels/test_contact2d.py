"""Penalty contact against the sampled rigid floor: interpolation, the node rule, and the facet rule against a
NumPy reference of the same energy (dense quadrature, not the kernel's closed form) and its finite-difference
gradient."""

from __future__ import annotations

import numpy as np
import pytest
import warp as wp

from shoetrib.foundation.errors import InputError
from shoetrib.kernels.contact2d import (
    FloorProfile,
    floor_height_and_slope,
    launch_floor_facet_contact,
    launch_floor_node_contact,
)
from shoetrib.kernels.reductions2d import SUM_CONTACT_ENERGY, SUM_CONTACT_FORCE_X, SUM_CONTACT_LENGTH, SUM_NORMAL_FORCE
from shoetrib.micro import MicroSolver2D, SampledFloor, SolverOptions, sawtooth_floor, structured_block_mesh
from shoetrib.plugins.materials.elastic import MaterialElastic


@wp.kernel
def sample_floor_kernel(floor: FloorProfile, x: wp.array(dtype=float), out: wp.array(dtype=wp.vec2)):
    i = wp.tid()
    out[i] = floor_height_and_slope(floor, x[i])


def test_floor_interpolation_is_periodic_and_linear(device):
    rng = np.random.default_rng(0)
    samples = SampledFloor(rng.uniform(-1e-6, 1e-6, 16), 2e-6, origin=-5e-6)
    floor = FloorProfile()
    floor.heights = wp.array(samples.heights.astype(np.float32), dtype=float, device=device)
    floor.spacing = samples.spacing
    floor.origin = samples.origin
    x = np.concatenate([rng.uniform(-1e-4, 1e-4, 200), samples.origin + samples.spacing * np.arange(16)])
    out = wp.zeros(len(x), dtype=wp.vec2, device=device)
    wp.launch(sample_floor_kernel, dim=len(x), inputs=[floor, wp.array(x.astype(np.float32), dtype=float,
                                                                          device=device), out], device=device)
    height, slope = out.numpy().T
    assert np.allclose(height, samples.height(x.astype(np.float32)), atol=1e-11)
    cell = np.floor((x.astype(np.float32) - samples.origin) / samples.spacing).astype(int) % 16
    expected_slope = (samples.heights[(cell + 1) % 16] - samples.heights[cell]) / samples.spacing
    assert np.allclose(slope, expected_slope, rtol=1e-4, atol=1e-6)


def test_node_rule_force_is_normal_to_the_floor_and_area_counts_half_facets(device):
    """Node rule: four bottom facets on a sawtooth flank; the two left nodes pushed into the floor."""
    floor = sawtooth_floor(rz=20e-6, rms_slope_deg=20.0, mean_height=0.0)  # flank slope tan(20 deg)
    slope = np.tan(np.radians(20.0))
    flank_start = 0.5 * floor.period  # the rising flank runs from the valley at period/2 to the peak at period
    x_lines = flank_start + np.linspace(0.0, 8e-6, 5)
    mesh = structured_block_mesh(x_lines, [0.0, 10e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, material, floor, options=SolverOptions(contact_rule="nodes"), device=device)
    model = solver.model
    state = solver.states[0]

    bottom_x = mesh.node_positions[mesh.bottom_nodes, 0]
    floor_z = floor.height(bottom_x)
    penetration = np.array([1e-7, 2e-7, -1e-7, -2e-7, -3e-7])
    displacement = np.zeros((mesh.node_count, 2))
    displacement[mesh.bottom_nodes, 1] = floor_z - penetration  # reference z of the bottom is 0
    state.displacement.assign(displacement.astype(np.float32))
    state.force.zero_()
    solver.ledger.step_sums.zero_()
    launch_floor_node_contact(model, state, solver.control.frame_offset, solver.contacts, solver.ledger, device=device)

    stiffness = model.contact_stiffness.numpy()
    force = solver.contacts.force.numpy()
    expected = np.where(penetration[:, None] > 0.0, stiffness[:, None] * penetration[:, None] * [-slope, 1.0], 0.0)
    assert np.allclose(force, expected, rtol=2e-3, atol=1e-9 * stiffness.max())
    # Frictionless: the force is along the floor normal (-slope, 1), so its x part is -slope times its z part.
    assert np.allclose(force[:2, 0], -slope * force[:2, 1], rtol=2e-3)
    sums = solver.ledger.step_sums.numpy()
    assert sums[SUM_NORMAL_FORCE] == pytest.approx(expected[:, 1].sum(), rel=2e-3)
    assert sums[SUM_CONTACT_FORCE_X] == pytest.approx(expected[:, 0].sum(), rel=2e-3)
    energy = 0.5 * (stiffness * np.clip(penetration, 0.0, None) ** 2).sum()
    assert sums[SUM_CONTACT_ENERGY] == pytest.approx(energy, rel=2e-3)
    # Area rule: facet 0-1 has both nodes in contact (full), facet 1-2 one node (half), the rest none.
    position = mesh.node_positions[mesh.bottom_nodes] + displacement[mesh.bottom_nodes]
    facet = np.linalg.norm(np.diff(position, axis=0), axis=1)
    assert sums[SUM_CONTACT_LENGTH] == pytest.approx(facet[0] + 0.5 * facet[1], rel=1e-5)
    # The net force landed on the contact nodes only.
    nodal = state.force.numpy()
    assert np.allclose(nodal[mesh.bottom_nodes], force, rtol=1e-6, atol=0.0)


def facet_energy_reference(positions, floor: SampledFloor, stiffness, samples=4001):
    """Penalty energy (J/m) of the facets between consecutive rows of `positions` (m): k/2 L int <d>^2 dt
    by the trapezoidal rule over `samples` points per facet, d the vertical gap to floor.height (not the
    kernel's closed form). With 4000 intervals per facet its error is ~1e-7 of the energy."""
    t = np.linspace(0.0, 1.0, samples)
    energy = 0.0
    for a, b, k in zip(positions[:-1], positions[1:], stiffness):
        p = a[None, :] + t[:, None] * (b - a)[None, :]
        d = np.clip(floor.height(p[:, 0]) - p[:, 1], 0.0, None)
        energy += 0.5 * k * np.linalg.norm(b - a) * np.trapezoid(d * d, t)
    return energy


def facet_contact(solver, displacement, frame_offset=0.0):
    """The facet rule at `displacement` (relative to the frame at `frame_offset`, m); returns
    (nodal forces (nodes, 2), step sums)."""
    state = solver.states[0]
    state.displacement.assign(displacement.astype(np.float32))
    state.force.zero_()
    state.contact_force.zero_()
    solver.ledger.step_sums.zero_()
    solver.control.frame_offset.assign(np.array([frame_offset], dtype=np.float64))
    launch_floor_facet_contact(solver.model, state, solver.control.frame_offset, solver.contacts, solver.ledger,
                               device=solver.device)
    return state.force.numpy().astype(float), solver.ledger.step_sums.numpy().astype(float)


def rough_case(device):
    """Five bottom facets, 3 um wide, over a random floor sampled every 0.7 um (several floor kinks under
    each facet), the bottom placed so that facets are partly in contact, partly clear."""
    rng = np.random.default_rng(3)
    floor = SampledFloor(rng.uniform(-0.4e-6, 0.4e-6, 40), 0.7e-6)
    x_lines = 1.1e-6 + 3e-6 * np.arange(6)
    mesh = structured_block_mesh(x_lines, [0.0, 6e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, material, floor, device=device)
    displacement = np.zeros((mesh.node_count, 2))
    bottom = mesh.bottom_nodes
    displacement[bottom] = rng.uniform(-0.3e-6, 0.3e-6, (len(bottom), 2))
    displacement[bottom, 1] += 0.1e-6
    return solver, mesh, floor, displacement


def test_facet_rule_energy_and_forces_match_a_numpy_reference_and_its_gradient(device):
    """Energy within 0.3 % of the dense-quadrature reference (the float32 kernel: gaps of 1e-7 m formed
    from coordinates of 1e-5 m carry ~1e-4 relative round-off); forces within 1 % of the largest force
    of the central-difference gradient of the reference energy (step 2e-10 m; truncation and the
    reference's quadrature error are below 1e-4 of a force); the sums equal the nodal forces' sums;
    the contact length is the measure of d > 0 along the facets (1 %, the sampled measure's own error)."""
    solver, mesh, floor, displacement = rough_case(device)
    bottom = mesh.bottom_nodes
    stiffness = solver.model.facet_stiffness.numpy().astype(float)[:-1]
    positions = mesh.node_positions[bottom] + displacement[bottom]
    force, sums = facet_contact(solver, displacement)
    energy = facet_energy_reference(positions, floor, stiffness)
    assert energy > 0.0
    assert sums[SUM_CONTACT_ENERGY] == pytest.approx(energy, rel=3e-3)
    step = 2e-10
    gradient = np.zeros((len(bottom), 2))
    for i in range(len(bottom)):
        for axis in (0, 1):
            plus, minus = positions.copy(), positions.copy()
            plus[i, axis] += step
            minus[i, axis] -= step
            gradient[i, axis] = (facet_energy_reference(plus, floor, stiffness)
                                 - facet_energy_reference(minus, floor, stiffness)) / (2.0 * step)
    scale = np.abs(gradient).max()
    error = np.abs(force[bottom] + gradient).max() / scale
    print(f"facet forces vs -grad of the reference energy: max error {error:.2e} of the largest force")
    assert error < 0.01
    assert sums[SUM_NORMAL_FORCE] == pytest.approx(force[bottom, 1].sum(), rel=1e-4)
    assert sums[SUM_CONTACT_FORCE_X] == pytest.approx(force[bottom, 0].sum(), rel=1e-4, abs=1e-4 * scale)
    t = np.linspace(0.0, 1.0, 20001)
    measured = 0.0
    for a, b in zip(positions[:-1], positions[1:]):
        p = a[None, :] + t[:, None] * (b - a)[None, :]
        measured += np.linalg.norm(b - a) * np.mean(floor.height(p[:, 0]) > p[:, 1])
    assert sums[SUM_CONTACT_LENGTH] == pytest.approx(measured, rel=0.01)
    assert solver.contacts.node_lengths().sum() == pytest.approx(sums[SUM_CONTACT_LENGTH], rel=1e-5)
    assert np.allclose(solver.contacts.node_forces(), force[bottom], rtol=1e-5, atol=1e-6 * scale)


def test_facet_rule_sees_a_sharp_peak_between_two_nodes(device):
    """A sawtooth peak pokes d = 0.2 um into a facet whose two nodes hang clear of the floor. The node rule
    feels nothing; the facet rule pushes with the closed form of the triangle of gap under the facet,
    k sqrt(1 + s^2) d b / 2 with base b = d (1/(s_f - s) + 1/(s_f + s)) along x (flank slope s_f, facet
    slope s), split between the two nodes by the lever rule at the triangle's centroid; its contact
    length is b along the facet. Tolerance 0.5 % (float32 gaps of 1e-7 m)."""
    floor = sawtooth_floor(rz=20e-6, rms_slope_deg=20.0, mean_height=0.0)
    peak_x = floor.period  # the peak of this sawtooth sits at one period (and at 0)
    cell = 4e-6
    x_lines = peak_x - 0.3 * cell + cell * np.arange(-2, 3)  # the peak lies 30 % into facet 2-3
    mesh = structured_block_mesh(x_lines, [0.0, 10e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    bottom = mesh.bottom_nodes
    tilt = 0.05
    depth = 0.2e-6
    base = np.zeros((mesh.node_count, 2))
    base[bottom, 1] = floor.peak - depth + tilt * (x_lines - peak_x)

    nodes_only = MicroSolver2D(mesh, material, floor, options=SolverOptions(contact_rule="nodes"), device=device)
    state = nodes_only.states[0]
    state.displacement.assign(base.astype(np.float32))
    nodes_only.ledger.step_sums.zero_()
    launch_floor_node_contact(nodes_only.model, state, nodes_only.control.frame_offset, nodes_only.contacts,
                              nodes_only.ledger, device=device)
    assert nodes_only.ledger.step_sums.numpy()[SUM_NORMAL_FORCE] == 0.0  # the peak passes unseen

    solver = MicroSolver2D(mesh, material, floor, device=device)
    force, sums = facet_contact(solver, base)
    assert np.all(solver.contacts.penetration.numpy() < 0.0)
    flank = np.tan(np.radians(20.0))
    k = solver.model.facet_stiffness.numpy()[2]
    base_x = depth * (1.0 / (flank - tilt) + 1.0 / (flank + tilt))
    push = k * np.hypot(1.0, tilt) * 0.5 * depth * base_x
    assert sums[SUM_NORMAL_FORCE] == pytest.approx(push, rel=5e-3)
    left, right = depth / (flank - tilt), depth / (flank + tilt)  # the triangle's reach either side of the peak
    centroid = 0.3 + (right - left) / (3.0 * cell)  # along the facet, from node 2
    assert force[bottom[2], 1] == pytest.approx((1.0 - centroid) * push, rel=5e-3)
    assert force[bottom[3], 1] == pytest.approx(centroid * push, rel=5e-3)
    assert sums[SUM_CONTACT_LENGTH] == pytest.approx(base_x * np.hypot(1.0, tilt), rel=5e-3)


def test_facet_rule_sees_the_same_floor_after_any_sliding_offset(device):
    """The sliding offset is added in float64, modulo the period: after 5 mm plus a fraction of a period
    the forces equal those of the fraction alone, to the float32 round-off of the frame coordinates
    (1e-3 of the largest force)."""
    solver, mesh, floor, displacement = rough_case(device)
    fraction = 0.37 * floor.period
    near, _ = facet_contact(solver, displacement, fraction)
    turns = np.ceil(5e-3 / floor.period)
    far, _ = facet_contact(solver, displacement, turns * floor.period + fraction)
    scale = np.abs(near).max()
    assert scale > 0.0
    assert np.abs(far - near).max() < 1e-3 * scale


def test_the_old_corner_switch_is_refused_with_its_replacement_named():
    with pytest.raises(InputError, match="contact_rule"):
        SolverOptions(floor_corner_contact=True)
    with pytest.raises(InputError, match="'facet', 'nodes'"):
        SolverOptions(contact_rule="corners")
