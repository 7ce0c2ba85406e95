"""run_micro_3d on a genuinely 3-D floor: a block periodic in x and y sliding on an egg-box height map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.micro import SampledFloor, graded_lines, sawtooth_floor
from shoetrib.solid3d.floor import extruded_height_map, height_map_from_function
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.micro import run_micro_3d
from shoetrib.solid3d.options import Solid3DOptions
from solid3d_cases import elastic

WAVELENGTH = 100e-6  # m
AMPLITUDE = 2e-6     # m


def egg_box_case():
    floor = height_map_from_function(
        lambda x, y: AMPLITUDE * (np.cos(2 * math.pi * x / WAVELENGTH) * np.cos(2 * math.pi * y / WAVELENGTH) - 1.0)
        - 1e-8, WAVELENGTH, WAVELENGTH, 32, 32)
    lines = np.linspace(0.0, WAVELENGTH, 9)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, 0.5 * WAVELENGTH, 5), periodic_x=True,
                                 periodic_y=True)
    return mesh, floor


def test_elastic_block_slides_on_an_egg_box_without_hysteresis(device):
    """Elastic and slow against the wave speeds: the tangential force averages out over a period
    (|COF| < 0.02), the normal force holds the nominal pressure (2 %), and some but not all of the
    nominal area is in contact."""
    mesh, floor = egg_box_case()
    pressure = 100e3
    result = run_micro_3d(mesh, elastic(), floor, pressure=pressure, sliding_speed=0.5, device=device)
    fraction = result.contact_area_m2 / result.nominal_area_m2
    print(f"egg box: COF {result.coefficient_of_friction:+.4f}, p {result.mean_pressure_pa / 1e3:.2f} kPa, "
          f"A_c/A_nom {fraction:.3f}, {result.step_count} steps ({result.pressing.step_count} pressing) in "
          f"{result.wall_time_s:.1f} s")
    assert abs(result.coefficient_of_friction) < 0.02
    print(result.audit_line())
    # Elastic: no material loss, and the friction work averages to about zero, so the audit cannot call
    # the run physical (its shares are of a vanishing W_f) and must say so.
    assert not result.physical and result.flags
    assert result.energy.closure_error < 0.02  # measured 0.02 %
    assert result.mean_pressure_pa == pytest.approx(pressure, rel=0.02)
    assert 0.0 < fraction < 1.0
    assert result.nominal_area_m2 == pytest.approx(WAVELENGTH ** 2)
    assert (result.window_s[1] - result.window_s[0]) * 0.5 == pytest.approx(WAVELENGTH, rel=1e-9)


def snapping_run(time_step_safety: float, contact_rule: str = "nodes"):
    """An elastic block, one element deep and held in y, sliding at 1 m/s over a sharp extruded sawtooth
    (Rz 10 um, 20 deg) with 8 elements per period: under the node rule its nodes drop off the floor's
    peaks and ring (the facet rule, the default, feels the peaks between the nodes: contact loss
    -0.54 % and -0.41 % at the two steps, measured)."""
    floor = sawtooth_floor(10e-6, 20.0, samples_per_period=64)
    floor = SampledFloor(floor.heights - floor.peak - 1e-8, floor.spacing, floor.origin)
    cells = 8
    depth = floor.period / cells
    mesh = structured_solid_mesh(np.linspace(0.0, floor.period, cells + 1), [0.0, depth],
                                 graded_lines(0.5 * floor.period, depth, 1.25), periodic_x=True)
    fixed = np.zeros((mesh.node_count, 3), dtype=bool)
    fixed[:, 1] = True
    return run_micro_3d(mesh, elastic(), extruded_height_map(floor, depth), pressure=0.3e6, sliding_speed=1.0,
                        fixed_directions=fixed, options=Solid3DOptions(time_step_safety=time_step_safety, contact_rule=contact_rule),
                        averaging_periods=2)


def test_a_snapping_3d_run_closes_its_account_and_books_the_contact_loss_on_its_own():
    """The 3-D twin of the 2-D account test (tests/micro/test_micro_energy_account.py): closure within 2 %
    of the work in a run whose kinetic energy rivals its internal energy; the contact's discretisation
    loss is over 2 % at the default step, so dropping it would break the closure (the account before
    it was booked missed 5.4 % here), and it shrinks when the time step is halved."""
    losses = {}
    for safety in (0.9, 0.45):
        energy = snapping_run(safety).energy
        losses[safety] = energy.contact_discretisation_loss / energy.external_work
        print(f"safety {safety}: KE/IE {energy.kinetic_to_internal_ratio:.2f}, closure {energy.closure_error:.2e}, "
              f"contact loss {losses[safety]:.3%}, bulk viscosity "
              f"{energy.bulk_viscous_dissipation / energy.external_work:.3f}, pressing damping "
              f"{energy.damping_dissipation / energy.external_work:.3f} of the work")
        assert energy.kinetic_to_internal_ratio > 0.2
        assert energy.closure_error < 0.02
    assert abs(losses[0.9]) > 0.02
    assert abs(losses[0.45]) < 0.6 * abs(losses[0.9])


def test_bad_micro_parameters_are_input_errors():
    mesh, floor = egg_box_case()
    with pytest.raises(InputError, match="sliding_speed"):
        run_micro_3d(mesh, elastic(), floor, pressure=1e5, sliding_speed=0.0)
    with pytest.raises(InputError, match="sliding_direction"):
        run_micro_3d(mesh, elastic(), floor, pressure=1e5, sliding_speed=0.1, sliding_direction=(0.0, 0.0, 1.0))


def test_contact_summary_places_the_faces_of_a_periodic_block_where_they_are(device):
    """On a block periodic in x and y, the faces across the seam see the merged nodes shifted by the period;
    their centroids (and so the centre of pressure) must come from the corners as each face sees them, not
    from the merged nodes (which put 7 of the 16 faces of a 4 x 4 block in the middle of the box). Exact:
    at rest the centroids are the face centres, and a uniform pressure's centre is the box centre."""
    from shoetrib.solid3d.heel import contact_summary
    from shoetrib.solid3d.solver import SolidSolver3D

    box = 1e-3
    lines = np.linspace(0.0, box, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, box / 2, 3), periodic_x=True, periodic_y=True)
    floor = height_map_from_function(lambda x, y: 0.0 * x - 1e-6, box, box, 8, 8)
    summary = contact_summary(SolidSolver3D(mesh, elastic(), floor, options=Solid3DOptions(), device=device))
    centres = (np.arange(4) + 0.5) * box / 4
    assert sorted(set(np.round(summary["face_centroid_m"][:, 0] / box, 9))) == list(np.round(centres / box, 9))
    assert sorted(set(np.round(summary["face_centroid_m"][:, 1] / box, 9))) == list(np.round(centres / box, 9))
