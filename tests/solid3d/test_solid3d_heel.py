"""The macro heel contact: a parametric heel on the floor at the shoe-floor angle, relaxed to 250 N; bad input."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError, SimulationError
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel
from shoetrib.solid3d.heel import run_heel_contact
from shoetrib.solid3d.relaxation import RelaxationOptions
from solid3d_cases import elastic

LOAD = 250.0  # N (SCIENCE.md 2)
ANGLE = math.radians(7.0)


@pytest.fixture(scope="module")
def heel_mesh():
    """The default parametric heel (80 x 70 x 20 mm, flat), 4 mm elements, bottom layer 1 mm."""
    return GeometryParametricHeel().volume_mesh(element_size_m=4e-3)


def test_heel_contact_at_250_n_and_7_degrees(device, heel_mesh):
    """Converged to the 1 % force balance; the contact sits at the posterior edge, symmetric across the heel,
    with an area in the range the dissertation's heel models give (1.4-9.3 cm^2, SCIENCE.md 2)."""
    result = run_heel_contact(heel_mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, device=device)
    contact = result.face_area_m2 > 0.0
    print(f"heel 250 N / 7 deg ({heel_mesh.element_count} elements): area {result.contact_area_m2 * 1e4:.3f} cm^2, "
          f"mean {result.mean_pressure_pa / 1e3:.1f} kPa, peak {result.peak_pressure_pa / 1e3:.1f} kPa, CoP "
          f"{np.round(result.centre_of_pressure_m * 1e3, 2)} mm, balance {result.force_balance_error:.2e}, KE ratio "
          f"{result.kinetic_energy_ratio:.1e}, hourglass/internal {result.hourglass_energy_ratio:.3f}, "
          f"{result.step_count} steps in {result.wall_time_s:.2f} s ({result.element_steps_per_second:.3g} "
          f"element-steps/s), added mass {result.added_mass_fraction:.2f}")
    assert result.converged and result.force_balance_error < 0.01
    assert abs(result.last_force_n / LOAD - 1.0) < 0.01
    assert 1e-4 < result.contact_area_m2 < 1.5e-3
    assert result.contact_force_n == pytest.approx((result.face_pressure_pa * result.face_area_m2).sum())
    assert result.mean_pressure_pa == pytest.approx(result.contact_force_n / result.contact_area_m2)
    assert result.peak_pressure_pa > result.mean_pressure_pa
    assert result.centre_of_pressure_m[0] < 0.25 * 0.08 and abs(result.centre_of_pressure_m[1]) < 1e-4
    assert result.face_centroid_m[contact, 0].max() < 0.5 * 0.08
    assert result.hourglass_energy_ratio < 0.1  # LS-DYNA practice: hourglass below 10 % of internal energy
    assert result.floor_normal == pytest.approx([math.sin(ANGLE), 0.0, math.cos(ANGLE)])


def test_lateral_tilt_moves_the_centre_of_pressure(device):
    """A positive lateral angle raises the floor on the +y side, so the contact moves to +y."""
    mesh = GeometryParametricHeel().volume_mesh(element_size_m=8e-3)
    result = run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE,
                              lateral_angle_rad=math.radians(5.0), device=device)
    print(f"lateral 5 deg: CoP {np.round(result.centre_of_pressure_m * 1e3, 2)} mm, area "
          f"{result.contact_area_m2 * 1e4:.3f} cm^2")
    assert result.centre_of_pressure_m[1] > 0.01


@pytest.mark.parametrize("angle_deg", [-1.0, 45.5, 90.0])
def test_shoe_floor_angle_outside_0_to_45_degrees_is_refused(heel_mesh, angle_deg):
    with pytest.raises(InputError, match=r"angle_deg.*0 to 45 deg"):
        run_heel_contact(heel_mesh, elastic(), normal_force_n=LOAD, angle_rad=math.radians(angle_deg))


@pytest.mark.parametrize("load", [0.0, -10.0, float("nan")])
def test_non_positive_load_is_refused(heel_mesh, load):
    with pytest.raises(InputError, match="normal_force_n"):
        run_heel_contact(heel_mesh, elastic(), normal_force_n=load, angle_rad=ANGLE)


def test_a_load_the_heel_cannot_carry_in_the_allowed_steps_raises_with_a_remedy(device):
    mesh = GeometryParametricHeel().volume_mesh(element_size_m=8e-3)
    # 100 kN on a 56 cm^2 heel of 5 MPa rubber: elements invert (or the last runs out of travel) long
    # before the floor carries it.
    with pytest.raises(SimulationError, match=r"pressing to 100000 N failed.*remedy: lower the load"):
        run_heel_contact(mesh, elastic(), normal_force_n=1e5, angle_rad=ANGLE, device=device,
                         options=RelaxationOptions(max_steps=2000))
    with pytest.raises(SimulationError, match=r"did not converge.*remedy"):
        run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, device=device,
                         options=RelaxationOptions(max_steps=200))


def test_a_tetrahedral_mesh_is_refused(heel_mesh):
    tets = SimpleNamespace(element_type="tet4", nodes=heel_mesh.nodes, elements=heel_mesh.elements[:, :4],
                           contact_faces=heel_mesh.contact_faces[:, :3], contact_face_elements=np.zeros(1),
                           top_nodes=heel_mesh.top_nodes)
    with pytest.raises(InputError, match="mesh.element_type.*hex8"):
        run_heel_contact(tets, elastic(), normal_force_n=LOAD, angle_rad=ANGLE)
