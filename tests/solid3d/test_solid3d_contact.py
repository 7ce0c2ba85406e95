"""Rigid-floor contact kernels: periodic bilinear height map, plane penalty force, per-face pressure/area rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
import warp as wp

from shoetrib.foundation.errors import InputError
from shoetrib.kernels.contact3d import HeightMap, height_map_sample
from shoetrib.solid3d.floor import HeightMapFloor, PlaneFloor, height_map_from_function, tilted_floor_normal
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic


@wp.kernel
def sample_kernel(floor: HeightMap, points: wp.array(dtype=wp.vec2), out: wp.array(dtype=wp.vec3)):
    i = wp.tid()
    out[i] = height_map_sample(floor, points[i][0], points[i][1])


def test_height_map_is_periodic_and_bilinear(device):
    """The kernel's z_f equals the host's bilinear interpolation anywhere (wrapping in x and y), and its
    slopes equal finite differences inside a cell. Tolerance 1e-5 of the relief: float32 coordinates up to
    25 cells from the origin place a point to ~2e-6 of a cell."""
    rng = np.random.default_rng(2)
    floor = HeightMapFloor(rng.uniform(-1e-6, 1e-6, (8, 5)), 2e-6, 3e-6, origin_x=-4e-6, origin_y=1e-6)
    struct = HeightMap()
    struct.heights = wp.array(floor.heights.astype(np.float32), dtype=float, device=device)
    struct.spacing_x, struct.spacing_y, struct.origin_x, struct.origin_y = 2e-6, 3e-6, -4e-6, 1e-6
    points = np.column_stack([rng.uniform(-5e-5, 5e-5, 300), rng.uniform(-5e-5, 5e-5, 300)]).astype(np.float32)
    out = wp.zeros(len(points), dtype=wp.vec3, device=device)
    wp.launch(sample_kernel, dim=len(points), inputs=[struct, wp.array(points, dtype=wp.vec2, device=device), out],
              device=device)
    sample = out.numpy().astype(float)
    x, y = points[:, 0].astype(float), points[:, 1].astype(float)
    height_error = np.abs(sample[:, 0] - floor.height(x, y)).max() / 2e-6
    step = 1e-9
    slope_x = (floor.height(x + step, y) - floor.height(x - step, y)) / (2 * step)
    slope_y = (floor.height(x, y + step) - floor.height(x, y - step)) / (2 * step)
    slope_error = max(np.median(np.abs(sample[:, 1] - slope_x)), np.median(np.abs(sample[:, 2] - slope_y)))
    print(f"height map: height error {height_error:.1e} of the relief, median slope error {slope_error:.1e}")
    assert height_error < 1e-5
    assert slope_error < 1e-4
    assert floor.height(x + floor.period_x, y - 2 * floor.period_y) == pytest.approx(floor.height(x, y), abs=1e-15)


def test_largest_slope_of_a_height_map_is_found_at_cell_corners():
    """max_slope_sq (which sets the penalty's normal stiffness in the stable step) equals the largest
    |grad z_f|^2 found by finite differences of the host interpolation just inside every corner of every
    cell, and no point in between exceeds it (relative tolerance 1e-4: the corners are probed 5e-6 of a
    cell inside, where the slope has moved by about that fraction)."""
    rng = np.random.default_rng(4)
    floor = HeightMapFloor(rng.uniform(-1e-6, 1e-6, (6, 5)), 2e-6, 3e-6, origin_x=-4e-6, origin_y=1e-6)
    step, inside = 1e-13, 1e-11
    corners = []
    for i in range(6):
        for j in range(5):
            x0, y0 = floor.origin_x + i * floor.spacing_x, floor.origin_y + j * floor.spacing_y
            for dx in (inside, floor.spacing_x - inside):
                for dy in (inside, floor.spacing_y - inside):
                    corners.append((x0 + dx, y0 + dy))
    x, y = np.array(corners).T

    def slope_sq(x, y):
        gx = (floor.height(x + step, y) - floor.height(x - step, y)) / (2 * step)
        gy = (floor.height(x, y + step) - floor.height(x, y - step)) / (2 * step)
        return gx * gx + gy * gy

    inner = rng.uniform(0.0, 1.0, (2, 2000)) * np.array([[floor.period_x], [floor.period_y]])
    assert floor.max_slope_sq == pytest.approx(float(slope_sq(x, y).max()), rel=1e-4)
    assert float(slope_sq(*inner).max()) <= floor.max_slope_sq * (1 + 1e-6)


def test_face_rule_on_a_tilted_plane(device):
    """A 2 x 2 patch of bottom faces on a plane tilted 7 deg; three nodes pushed in. The force is along the
    plane normal with k x penetration; faces get A_i = (nodes in contact)/4 x face area and p_i = the mean
    nodal pressure over those nodes; sum p_i A_i equals the total normal force to round-off."""
    lines = np.linspace(0.0, 2e-3, 3)
    mesh = structured_solid_mesh(lines, lines, [0.0, 1e-3])
    normal = tilted_floor_normal(math.radians(7.0))
    floor = PlaneFloor.touching(mesh.node_positions, normal)
    solver = SolidSolver3D(mesh, elastic(), floor, device=device)
    model = solver.model
    contact_nodes = mesh.contact_nodes
    depth = np.zeros(len(contact_nodes))
    depth[[0, 1, 4]] = [2e-6, 1e-6, 3e-6]  # nodes (0, 0), (0, 1), (1, 1) of the 3 x 3 bottom grid
    gap = floor.gap(mesh.node_positions[contact_nodes])
    displacement = np.zeros((mesh.node_count, 3))
    displacement[contact_nodes] = -(gap + depth)[:, None] * normal[None, :]
    solver.state.displacement.assign(displacement.astype(np.float32))
    pressure, area = solver.evaluate_contact_faces()
    force = solver.contacts.force.numpy().astype(float)
    stiffness = model.contact_stiffness.numpy().astype(float)
    expected_force = (stiffness * depth)[:, None] * normal[None, :]
    assert np.allclose(force, expected_force, rtol=1e-4, atol=1e-9 * np.abs(expected_force).max())
    face_area = solver.contacts.face_area.numpy().astype(float)  # current areas, on the plane
    tributary = solver.contacts.tributary_area.numpy().astype(float)
    nodal_pressure = np.where(depth > 0.0, stiffness * depth / tributary, 0.0)
    slot = {int(n): i for i, n in enumerate(contact_nodes)}
    for face, nodes in enumerate(mesh.contact_faces):
        slots = [slot[int(n)] for n in nodes]
        touching = [s for s in slots if depth[s] > 0.0]
        assert area[face] == pytest.approx(len(touching) / 4.0 * face_area[face], rel=1e-6)
        assert pressure[face] == pytest.approx(np.mean(nodal_pressure[touching]) if touching else 0.0, rel=1e-5)
    total = float((stiffness * depth).sum())
    balance = abs((pressure * area).sum() / total - 1.0)
    print(f"face rule: sum p A = {(pressure * area).sum():.6e} N vs {total:.6e} N ({balance:.1e}); area "
          f"{area.sum() * 1e6:.4f} mm^2")
    assert balance < 1e-5
    assert area.sum() == pytest.approx(tributary[depth > 0.0].sum(), rel=1e-6)


def test_floor_input_errors():
    with pytest.raises(InputError, match="floor.normal"):
        PlaneFloor(np.zeros(3), np.zeros(3))
    with pytest.raises(InputError, match="height map"):
        HeightMapFloor(np.zeros((1, 4)), 1e-6, 1e-6)
    floor = height_map_from_function(lambda x, y: 0.0 * x, 1e-4, 1e-4, 8, 8)
    mesh = structured_solid_mesh(np.linspace(0.0, 1.5e-4, 4), np.linspace(0.0, 1e-4, 3), [0.0, 5e-5],
                                 periodic_x=True)
    with pytest.raises(InputError, match="whole number of floor periods"):
        SolidSolver3D(mesh, elastic(), floor)
