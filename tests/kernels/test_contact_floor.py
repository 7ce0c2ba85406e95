"""Penalty contact against the sampled rigid floor: interpolation, force direction, energy, area rule."""

from __future__ import annotations

import numpy as np
import pytest
import warp as wp

from shoetrib.kernels.contact_floor import (
    FloorProfile,
    floor_height_and_slope,
    launch_floor_contact,
    launch_floor_corner_contact,
)
from shoetrib.kernels.reductions import SUM_CONTACT_ENERGY, SUM_CONTACT_FORCE_X, SUM_CONTACT_LENGTH, SUM_NORMAL_FORCE
from shoetrib.micro import MicroSolver2D, SampledFloor, SolverOptions, sawtooth_floor, structured_block_mesh
from shoetrib.micro.model import floor_corners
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


def test_contact_force_is_normal_to_the_floor_and_area_counts_half_facets(device):
    """Four bottom facets on a sawtooth flank; the two left nodes pushed into the floor."""
    floor = sawtooth_floor(rz=20e-6, rms_slope_deg=20.0, mean_height=0.0)  # flank slope tan(20 deg)
    slope = np.tan(np.radians(20.0))
    flank_start = 0.5 * floor.period  # the rising flank runs from the valley at period/2 to the peak at period
    x_lines = flank_start + np.linspace(0.0, 8e-6, 5)
    mesh = structured_block_mesh(x_lines, [0.0, 10e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, material, floor, device=device)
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
    launch_floor_contact(model, state, solver.contacts, solver.ledger, device=device)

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


def corner_contact(solver, displacement):
    """Both contact passes at `displacement`; returns (nodal forces, step sums, contact energy)."""
    state = solver.states[0]
    state.displacement.assign(displacement.astype(np.float32))
    state.force.zero_()
    state.contact_force.zero_()
    solver.ledger.step_sums.zero_()
    launch_floor_contact(solver.model, state, solver.contacts, solver.ledger, device=solver.device)
    launch_floor_corner_contact(solver.model, state, solver.contacts, solver.ledger, device=solver.device)
    sums = solver.ledger.step_sums.numpy()
    return state.force.numpy().astype(float), sums, float(sums[SUM_CONTACT_ENERGY])


def test_a_floor_peak_between_two_nodes_pushes_on_the_facet_with_the_gradient_of_its_energy(device):
    """A sawtooth peak pokes 0.2 um into a bottom facet whose nodes both hang clear of the floor.

    Node-on-floor contact sees nothing there; the corner pass must push the facet's two nodes with
    k d (-s, 1) (1 - t) and k d (-s, 1) t, the gradient of k d^2 / 2 (checked by central differences of
    the energy, tolerance 2 % for the float32 energy), and put the whole force into the contact sums.
    The facet is in contact where the peak's flanks (slopes +-s_f) rise above it: d / (s_f - s) +
    d / (s_f + s) along x, times sqrt(1 + s^2) along the facet (tolerance 0.5 %)."""
    floor = sawtooth_floor(rz=20e-6, rms_slope_deg=20.0, mean_height=0.0)
    peak_x = floor.period  # the peak of this sawtooth sits at one period (and at 0)
    x_corners, z_corners, _, _ = floor_corners(floor)
    assert len(x_corners) == 1 and z_corners[0] == pytest.approx(floor.peak)
    cell = 4e-6
    x_lines = peak_x - 0.3 * cell + cell * np.arange(-2, 3)  # the peak lies 30 % into facet 2-3
    mesh = structured_block_mesh(x_lines, [0.0, 10e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, material, floor, device=device)
    bottom = mesh.bottom_nodes
    base = np.zeros((mesh.node_count, 2))
    # Tilt the facets slightly and put the bottom 0.2 um below the peak at its x: nodes 2 and 3 hang at
    # peak - 0.2 um + tilt, well above the falling flanks, so no node is in contact.
    tilt = 0.05
    base[bottom, 1] = floor.peak - 0.2e-6 + tilt * (x_lines - peak_x)
    force, sums, energy = corner_contact(solver, base)
    assert np.all(solver.contacts.penetration.numpy() < 0.0)
    t = 0.3
    depth = 0.2e-6
    stiffness = solver.model.contact_stiffness.numpy()[2:4].mean()
    expected = stiffness * depth * np.array([-tilt, 1.0])
    assert np.allclose(force[bottom[2]], (1.0 - t) * expected, rtol=5e-3)
    assert np.allclose(force[bottom[3]], t * expected, rtol=5e-3)
    assert energy == pytest.approx(0.5 * stiffness * depth ** 2, rel=5e-3)
    assert sums[SUM_NORMAL_FORCE] == pytest.approx(expected[1], rel=5e-3)
    assert sums[SUM_CONTACT_FORCE_X] == pytest.approx(expected[0], rel=5e-3)
    flank = np.tan(np.radians(20.0))
    overlap = depth * (1.0 / (flank - tilt) + 1.0 / (flank + tilt)) * np.hypot(1.0, tilt)
    assert sums[SUM_CONTACT_LENGTH] == pytest.approx(overlap, rel=5e-3)
    assert solver.contacts.length.numpy()[2:4] == pytest.approx([0.5 * overlap] * 2, rel=5e-3)
    step = 1e-9
    for node in (bottom[2], bottom[3]):
        for axis in (0, 1):
            plus, minus = base.copy(), base.copy()
            plus[node, axis] += step
            minus[node, axis] -= step
            gradient = (corner_contact(solver, plus)[2] - corner_contact(solver, minus)[2]) / (2 * step)
            assert -gradient == pytest.approx(force[node, axis], rel=0.02, abs=0.02 * abs(expected[1]))


def test_corner_contact_off_leaves_the_peak_unseen(device):
    floor = sawtooth_floor(rz=20e-6, rms_slope_deg=20.0, mean_height=0.0)
    mesh = structured_block_mesh(floor.period - 1.2e-6 + 4e-6 * np.arange(-2, 3), [0.0, 10e-6])
    material = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, material, floor, options=SolverOptions(floor_corner_contact=False), device=device)
    assert solver.model.floor_corners.positions.shape[0] == 0
