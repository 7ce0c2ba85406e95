"""The 3-D solver on a block extruded in y from a 2-D sawtooth set-up (y held: plane strain) against the 2-D
micro solver: pressing (static) and sliding (viscoelastic hysteresis)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.micro import (
    MicroSolver2D,
    SampledFloor,
    SolverOptions,
    graded_lines,
    load_to_pressure,
    run_micro_2d,
    sawtooth_floor,
    structured_block_mesh,
)
from shoetrib.materials.prony import MaterialProny
from shoetrib.solid3d.floor import extruded_height_map
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.micro import press_block, run_micro_3d
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic


# The 2-D quad's hourglass stiffness gives a square its exact plane-strain bending energy (modulus
# E' = E / (1 - nu^2) = 4 G for incompressible rubber), the hex's gives a cube its exact free bending
# energy (E = 3 G); the hex held in y bends in plane strain, so its twin of the quad takes 4/3.
PLANE_STRAIN_HOURGLASS = 4.0 / 3.0


def extruded(x_lines, z_lines, depth):
    """One element deep in y, periodic in x and y, every node held in y: the 3-D twin of the 2-D block.

    Periodic in y with one element makes the element's front and back faces the same nodes, which is
    exact plane strain. With two node layers (not periodic in y) the layers drift apart while sliding
    (by 0.5 um after 10 000 steps in the sliding case below, once one layer's node snaps over a floor
    peak before its twin does): the layers then excite the hourglass patterns that vary in y and the
    3-D block is no longer the 2-D one (sliding contact area -3.9 % at 24 and -6.9 % at 48 elements
    per period, hourglass energy three times the 2-D block's)."""
    mesh = structured_solid_mesh(x_lines, [0.0, depth], z_lines, periodic_x=True, periodic_y=True)
    fixed = np.zeros((mesh.node_count, 3), dtype=bool)
    fixed[:, 1] = True
    return mesh, fixed


def test_pressing_on_a_sawtooth_matches_the_2d_solver(device):
    """Elastic block (nu = 0.49), one period of the dissertation's medium-low floor (Rz 16.6 um, 15.9 deg),
    160 kPa nominal. Force and contact area per metre of depth agree within 1 % (the two discretisations
    are the same in x-z; the 2-D result is averaged over 5000 steps of hold because it rings under load
    control, the 3-D one is relaxed)."""
    floor = sawtooth_floor(rz=16.6e-6, rms_slope_deg=15.9, samples_per_period=256)
    period, cells, pressure = floor.period, 32, 160e3
    x_lines = np.linspace(0.0, period, cells + 1)
    z_lines = np.linspace(0.0, 0.5 * period, cells // 2 + 1) + floor.peak
    depth = period / cells
    law = elastic()

    mesh, fixed = extruded(x_lines, z_lines, depth)
    solver = SolidSolver3D(mesh, law, extruded_height_map(floor, depth),
                           options=Solid3DOptions(mass_scaling_quantile=0.5, contact_rule="nodes",
                                                  hourglass_coefficient=PLANE_STRAIN_HOURGLASS),
                           fixed_directions=fixed, device=device)
    report = press_block(solver, pressure)
    _, face_area = solver.evaluate_contact_faces()
    force_3d = report.contact_normal_force_n / depth
    area_3d = face_area.sum() / depth

    # Nodes on the floor in both (the 2-D floor-corner pass has no 3-D twin yet).
    solver_2d = MicroSolver2D(structured_block_mesh(x_lines, z_lines, periodic=True), law, floor,
                              options=SolverOptions(contact_rule="nodes"), device=device)
    load_to_pressure(solver_2d, pressure, approach_speed=0.05)
    forces, areas = [], []
    for _ in range(10):
        solver_2d.advance(500)
        series = solver_2d.series()
        forces.append(series["normal_force"][-10:].mean())
        areas.append(series["contact_length"][-10:].mean())
    force_2d, area_2d = float(np.mean(forces)), float(np.mean(areas))
    errors = (force_3d / force_2d - 1.0, area_3d / area_2d - 1.0)
    print(f"extruded sawtooth at {pressure / 1e3:.0f} kPa: F_N/depth 3-D {force_3d:.4f} vs 2-D {force_2d:.4f} N/m "
          f"({errors[0]:+.2%}), A_c/depth 3-D {area_3d * 1e6:.4f} vs 2-D {area_2d * 1e6:.4f} um ({errors[1]:+.2%}), "
          f"A_c/A_nom {area_3d / period:.4f}; 3-D {report.step_count} steps")
    assert report.converged
    assert abs(errors[0]) < 0.01
    assert abs(errors[1]) < 0.01


@pytest.mark.slow
def test_sliding_on_a_sawtooth_matches_the_2d_driver(device):
    """The 2-D driver's sawtooth case (Rz 5 um, 20 deg, SLS with its loss peak at the sliding frequency,
    0.5 MPa, 0.1 m/s) run by run_micro_2d and by run_micro_3d on the extruded block, with the same
    windows (two floor periods skipped, four averaged) and the same contact (nodes on the floor: the
    2-D kernel's floor-corner pass has no 3-D twin yet, so it is off here). Tolerance 3 % on COF_hyst
    and on the sliding A_c (measured +1.3 % and -0.8 %; +0.4 % and -0.8 % with 48 elements per period;
    with the hex's own hourglass stiffness, 4/3 softer, -5.8 % and +2.2 % at 48)."""
    speed, pressure = 0.1, 0.5e6
    floor = sawtooth_floor(5e-6, 20.0, samples_per_period=128)
    floor = SampledFloor(floor.heights - floor.peak - 1e-8, floor.spacing, floor.origin)
    period = floor.period
    tau = period / (2.0 * math.pi * speed)
    law = MaterialProny([4e6], [tau], long_term_shear_modulus_pa=1e6, poisson_ratio=0.49, density_kg_m3=1000.0)
    cells = 24
    x_lines = np.linspace(0.0, period, cells + 1)
    z_lines = graded_lines(20e-6, period / cells, 1.25)
    depth = period / cells
    mesh, fixed = extruded(x_lines, z_lines, depth)
    result_3d = run_micro_3d(mesh, law, extruded_height_map(floor, depth), pressure=pressure, sliding_speed=speed,
                             fixed_directions=fixed, steady_skip_periods=2.0, averaging_periods=4,
                             options=Solid3DOptions(mass_scaling_time_step=5e-8, contact_rule="nodes",
                                                    hourglass_coefficient=PLANE_STRAIN_HOURGLASS), device=device)
    result_2d = run_micro_2d(structured_block_mesh(x_lines, z_lines, periodic=True), law, floor, pressure=pressure,
                             sliding_speed=speed, steady_skip_periods=2.0, averaging_periods=4,
                             options=SolverOptions(mass_scaling_time_step=5e-8, contact_rule="nodes"),
                             device=device)
    area_3d = result_3d.contact_area_m2 / depth
    errors = (result_3d.coefficient_of_friction / result_2d.coefficient_of_friction - 1.0,
              area_3d / result_2d.overlap_area - 1.0)  # the node rule's own length in both
    print(f"extruded sliding: COF 3-D {result_3d.coefficient_of_friction:.4f} vs 2-D "
          f"{result_2d.coefficient_of_friction:.4f} ({errors[0]:+.2%}), A_c/A_nom 3-D {area_3d / period:.4f} vs 2-D "
          f"{result_2d.overlap_area / period:.4f} ({errors[1]:+.2%}); 3-D {result_3d.step_count} steps in "
          f"{result_3d.wall_time_s:.1f} s, 2-D {result_2d.step_count} in {result_2d.wall_time:.1f} s")
    assert result_3d.mean_pressure_pa == pytest.approx(pressure, rel=0.02)
    assert abs(errors[0]) < 0.03
    assert abs(errors[1]) < 0.03
