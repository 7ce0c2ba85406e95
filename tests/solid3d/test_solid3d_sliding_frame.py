"""The 3-D micro model's sliding frame: nodal state relative to a frame moving with the last, its float64
offset added only where the height map is looked up (the 2-D model's rule, tests/kernels/test_contact2d.py
and tests/micro/test_micro_facet_contact.py)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import warp as wp

from shoetrib.kernels.contact3d import launch_height_map_contact, launch_height_map_face_contact
from shoetrib.materials.prony import MaterialProny
from shoetrib.solid3d.floor import HeightMapFloor, height_map_from_function
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.micro import run_micro_3d
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic

CELL = 10e-6  # m, element size of the kernel checks
WAVELENGTH = 100e-6  # m, egg-box period of the sliding run
AMPLITUDE = 1e-6  # m
SPEED = 2.0  # m/s


def contact_forces(solver, launch, displacement, offset):
    """(nodes, 3) float64 forces of one contact rule at `displacement` (relative to the frame at `offset`, m)."""
    model = solver.model
    state = SimpleNamespace(displacement=wp.array(displacement.astype(np.float32), dtype=wp.vec3,
                                                  device=solver.device),
                            force=wp.zeros(model.node_count, dtype=wp.vec3, device=solver.device))
    ledger = SimpleNamespace(step_sums=wp.zeros_like(solver.ledger.step_sums))
    solver.control.frame_offset.assign(np.asarray(offset, dtype=np.float64))
    launch(model, state, solver.contacts, model.floor, ledger, solver.control.frame_offset, device=solver.device)
    return state.force.numpy().astype(np.float64)


@pytest.mark.parametrize("rule", ["facet", "nodes"])
def test_the_floor_is_the_same_after_any_sliding_offset(device, rule):
    """The offset is reduced modulo the floor's periods in float64: after 5 mm (x) and 3 mm (y) plus a fraction
    of a period the forces equal those of the fraction alone, to the float32 round-off of positions within one
    period: within 2e-5 of the largest force (measured 3.0e-6 facet, 5.8e-6 nodes on the CPU). The same offset
    carried in float32 displacements, as before the frame, is off by 3.8e-5 (facet) and 8.0e-5 (nodes)."""
    rng = np.random.default_rng(7)
    floor = HeightMapFloor(1e-6 * rng.standard_normal((12, 12)), CELL / 3, CELL / 3)
    lines = np.linspace(0.0, 4 * CELL, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, 2 * CELL, 3), periodic_x=True, periodic_y=True)
    solver = SolidSolver3D(mesh, elastic(), floor, options=Solid3DOptions(contact_rule=rule), device=device)
    launch = launch_height_map_face_contact if rule == "facet" else launch_height_map_contact
    displacement = 0.3e-6 * rng.standard_normal((mesh.node_count, 3))
    fraction = np.array([0.37 * floor.period_x, 0.81 * floor.period_y])
    near = contact_forces(solver, launch, displacement, fraction)
    turns = np.array([np.ceil(5e-3 / floor.period_x), np.ceil(3e-3 / floor.period_y)])
    far = contact_forces(solver, launch, displacement, turns * np.array([floor.period_x, floor.period_y]) + fraction)
    scale = np.abs(near).max()
    assert scale > 0.0
    error = np.abs(far - near).max() / scale
    print(f"{rule}: forces after 5 mm / 3 mm of frame offset vs the fraction alone: {error:.1e} of the largest")
    assert error < 2e-5


def test_positions_read_back_include_the_frame_offset(device):
    """current_positions = X + u + offset: the host read-outs are absolute."""
    floor = HeightMapFloor(np.zeros((4, 4)), CELL, CELL)
    lines = np.linspace(0.0, 4 * CELL, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, CELL, 2), periodic_x=True, periodic_y=True)
    solver = SolidSolver3D(mesh, elastic(), floor, device=device)
    solver.control.frame_offset.assign(np.array([5e-3, -2e-3]))
    moved = solver.current_positions() - mesh.node_positions
    assert np.allclose(moved, [5e-3, -2e-3, 0.0], rtol=0, atol=1e-15)


def long_sliding_run(device, skip_periods):
    """A standard linear solid (omega tau = 1 at the egg box's wavelength and 2 m/s) slid over an egg box on a
    coarse periodic block (4 x 4 x 2 hexes of 25 um), 200 kPa."""
    floor = height_map_from_function(
        lambda x, y: AMPLITUDE * (np.cos(2 * math.pi * x / WAVELENGTH) * np.cos(2 * math.pi * y / WAVELENGTH) - 1.0)
        - 1e-8, WAVELENGTH, WAVELENGTH, 16, 16)
    lines = np.linspace(0.0, WAVELENGTH, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, 0.5 * WAVELENGTH, 3), periodic_x=True,
                                 periodic_y=True)
    law = MaterialProny([3e6], [WAVELENGTH / (2 * math.pi * SPEED)], long_term_shear_modulus_pa=1e6,
                        poisson_ratio=0.45, density_kg_m3=1000.0)
    return run_micro_3d(mesh, law, floor, pressure=200e3, sliding_speed=SPEED, steady_skip_periods=skip_periods,
                        options=Solid3DOptions(contact_penalty_scale=4), device=device)


def last_millimetre(result):
    """(bulk-viscous loss, friction work) over the last millimetre slid, J."""
    series = result.series
    slid = series["last_displacement_x"]
    first = int(np.argmax(slid > slid[-1] - 1e-3))
    bulk = series["bulk_viscous_dissipation"][-1] - series["bulk_viscous_dissipation"][first]
    friction = -(series["contact_x_impulse"][-1] - series["contact_x_impulse"][first]) * SPEED
    return bulk, friction


def test_the_3d_account_closes_after_five_millimetres_of_sliding_at_two_metres_per_second(device):
    """Relative to the float64 sliding frame the account closes within 2 % after 5 mm (the issue's criterion)
    and within 1e-4 (measured 4.0e-6; with the slide carried in float32 displacements, before the frame,
    5.2e-4, so this bound guards the frame), the bulk viscosity takes under 1 % of the last millimetre's
    friction work (measured 3.2e-4), and the window means after 5 mm equal those after one period within
    2 % (COF, measured -0.2 %; -1.1 % before the frame) and 1 % (F_N, measured 0.0 %)."""
    short = long_sliding_run(device, 1)
    long = long_sliding_run(device, 49)
    assert long.series["last_displacement_x"][-1] > 5e-3
    bulk, friction = last_millimetre(long)
    print(f"5 mm: closure {long.energy.closure_error:.1e}, last mm bulk viscosity {bulk / friction:.2e} of the "
          f"friction work, COF {long.coefficient_of_friction:.5f} (after one period {short.coefficient_of_friction:.5f}), "
          f"F_N {long.normal_force_n:.5e} ({short.normal_force_n:.5e}) N")
    print(long.audit_line())
    assert long.energy.closure_error < 0.02
    assert long.energy.closure_error < 1e-4
    assert bulk < 1e-2 * friction
    assert long.coefficient_of_friction == pytest.approx(short.coefficient_of_friction, rel=0.02)
    assert long.normal_force_n == pytest.approx(short.normal_force_n, rel=0.01)
