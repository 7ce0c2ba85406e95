"""Warm start of the heel contact: begun from a converged state, the relaxation stops at the cold start's answer
to within its own tolerances (1 % force balance), in fewer steps when the mesh is the same."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.meshing.elements import ElementType
from shoetrib.meshing.volume_mesh import VolumeMesh
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel
from shoetrib.solid3d.heel import run_heel_contact
from solid3d_cases import elastic

LOAD = 250.0  # N
ANGLE = math.radians(7.0)
AREA_TOLERANCE = 0.01  # relative: the contact area of two solves that both pass the 1 % force balance


def with_nodes(mesh: VolumeMesh, nodes: np.ndarray) -> VolumeMesh:
    return VolumeMesh.assemble(nodes, mesh.elements, ElementType.HEX8, contact_faces=mesh.contact_faces,
                               contact_face_elements=mesh.contact_face_elements, top_nodes=mesh.top_nodes)


@pytest.fixture(scope="module")
def heel():
    """The default parametric heel at 8 mm elements, its cold 250 N / 7 deg contact, and a worn copy: the
    posterior bottom raised by up to 50 um, fading out over 30 mm (a wear-like move of the contact surface)."""
    mesh = GeometryParametricHeel().volume_mesh(element_size_m=8e-3)
    nodes = mesh.nodes.copy()
    bottom = nodes[:, 2] < nodes[:, 2].min() + 1e-9
    lift = 5e-5 * np.clip(1.0 - (nodes[:, 0] - nodes[:, 0].min()) / 0.03, 0.0, 1.0)
    nodes[bottom, 2] += lift[bottom]
    cold = run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE)
    return mesh, with_nodes(mesh, nodes), cold


def report(name, result):
    print(f"{name}: area {result.contact_area_m2 * 1e4:.4f} cm^2, balance {result.force_balance_error:.1e}, push "
          f"{result.last_push_m * 1e3:.4f} mm, {result.step_count} steps, warm {result.warm_started}")


def test_warm_start_on_the_same_mesh_gives_the_cold_answer_in_fewer_steps(heel):
    mesh, _, cold = heel
    warm = run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, start=cold.start)
    report("cold", cold)
    report("warm, same mesh", warm)
    assert warm.warm_started and not cold.warm_started
    assert warm.converged and warm.force_balance_error < 0.01
    assert abs(warm.contact_area_m2 / cold.contact_area_m2 - 1.0) < AREA_TOLERANCE
    assert warm.step_count < cold.step_count  # step counts are deterministic, not timings


def test_warm_start_on_a_worn_mesh_gives_the_cold_answer(heel):
    _, worn, cold = heel
    cold_worn = run_heel_contact(worn, elastic(), normal_force_n=LOAD, angle_rad=ANGLE)
    warm_worn = run_heel_contact(worn, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, start=cold.start)
    report("cold, worn", cold_worn)
    report("warm, worn", warm_worn)
    assert warm_worn.warm_started
    assert warm_worn.force_balance_error < 0.01 and cold_worn.force_balance_error < 0.01
    assert abs(warm_worn.contact_area_m2 / cold_worn.contact_area_m2 - 1.0) < AREA_TOLERANCE
    assert np.abs(warm_worn.face_pressure_pa - cold_worn.face_pressure_pa).max() \
        < 0.05 * cold_worn.peak_pressure_pa  # same pressure map to 5 % of the peak


def test_a_start_from_another_mesh_or_angle_is_a_cold_start(heel):
    _, _, cold = heel
    small = GeometryParametricHeel(heel_length=0.03, heel_width=0.03, heel_thickness=0.01).volume_mesh(
        element_size_m=6e-3)
    other_mesh = run_heel_contact(small, elastic(), normal_force_n=40.0, angle_rad=ANGLE, start=cold.start)
    assert not other_mesh.warm_started
    other_angle = run_heel_contact(small, elastic(), normal_force_n=40.0, angle_rad=0.0, start=other_mesh.start)
    assert not other_angle.warm_started
