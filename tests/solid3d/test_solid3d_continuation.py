"""Coarse-to-fine start of the heel: trilinear interpolation inside the coarse hexahedra (exact for the fields a
trilinear element holds), the nearest element's clamped value outside them, and bad input refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.solid3d.continuation import (
    interpolated_displacement,
    interpolated_start,
    locate_in_hexahedra,
    run_heel_continuation,
    trilinear_weights,
)
from shoetrib.solid3d.heel import HeelStart
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.relaxation import RelaxedState


def bumped(x, y):
    """A smooth bottom profile (m) that distorts every coarse element (non-parallel faces)."""
    return 4e-4 * np.sin(2.0 * math.pi * x / 0.01) * np.cos(2.0 * math.pi * y / 0.012)


@pytest.fixture(scope="module")
def meshes():
    coarse = structured_solid_mesh(np.linspace(0, 0.01, 4), np.linspace(0, 0.012, 4), np.linspace(0, 0.006, 3),
                                   bottom_profile=bumped)
    fine = structured_solid_mesh(np.linspace(0, 0.01, 10), np.linspace(0, 0.012, 9), np.linspace(0, 0.006, 7),
                                 bottom_profile=bumped)
    return coarse, fine


def test_a_trilinear_field_of_the_coarse_mesh_is_reproduced_inside_it(meshes):
    coarse, _ = meshes
    rng = np.random.default_rng(3)
    nodal = rng.normal(size=(coarse.node_count, 3)) * 1e-4  # any nodal field: trilinear in each element
    natural = rng.uniform(-1.0, 1.0, (200, 3))
    element = rng.integers(0, coarse.element_count, 200)
    weights = trilinear_weights(natural)
    points = np.einsum("ni,nij->nj", weights, coarse.element_node_positions[element])
    expected = np.einsum("ni,nij->nj", weights, nodal[coarse.element_nodes[element]])
    value, image = interpolated_displacement(coarse, nodal, points)
    # Tolerance: Newton's round-off on m-scale coordinates (1e-12 m) times the field's slope.
    assert np.abs(value - expected).max() < 1e-10
    assert np.abs(image - points).max() < 1e-12


def test_an_affine_field_is_exact_inside_the_coarse_body_and_bounded_outside(meshes):
    coarse, fine = meshes
    gradient = np.array([[0.01, 0.02, 0.0], [0.0, -0.03, 0.01], [0.02, 0.0, -0.05]])
    value, _ = interpolated_displacement(coarse, coarse.node_positions @ gradient.T, fine.node_positions)
    _, _, distance = locate_in_hexahedra(fine.node_positions, coarse.element_node_positions)
    inside = distance < 1e-12
    # The fine bumps are sampled finer than the coarse ones, so some fine bottom nodes lie outside the
    # coarse body; inside it the affine field is exact (tolerance: round-off of the Newton inversion).
    assert inside.sum() > 0.8 * fine.node_count
    assert np.abs(value[inside] - fine.node_positions[inside] @ gradient.T).max() < 1e-12
    # Outside, the value is taken at the nearest point of the coarse body: off by the slope times that distance.
    slope = np.linalg.norm(gradient, 2)
    assert np.all(np.linalg.norm(value - fine.node_positions @ gradient.T, axis=1) <= slope * distance + 1e-12)


def test_a_point_outside_takes_the_nearest_elements_clamped_value(meshes):
    coarse, _ = meshes
    nodal = coarse.node_positions.copy()  # u = X: the value is the image point's position
    point = np.array([[0.011, 0.006, 0.003]])  # 1 mm beyond the x = 10 mm face
    value, image = interpolated_displacement(coarse, nodal, point)
    assert image[0] == pytest.approx([0.01, 0.006, 0.003], abs=1e-12)
    assert value[0] == pytest.approx(image[0], abs=1e-12)


def test_the_start_keeps_a_uniform_field_and_refuses_a_start_of_another_mesh(meshes):
    coarse, fine = meshes
    relaxed = RelaxedState(node_displacement_m=np.tile([0.0, 0.0, -1e-5], (coarse.node_count, 1)),
                           last_displacement_m=np.array([0.0, 0.0, -1e-5]), damping_rate=10.0)
    start = HeelStart(relaxed, coarse.node_positions, np.array([0.0, 0.0, -5e-4]), np.array([0.0, 0.0, 1.0]))
    fine_start = interpolated_start(start, coarse, fine)  # nothing touches this floor: no lift
    assert fine_start.relaxed.node_displacement_m == pytest.approx(np.tile([0.0, 0.0, -1e-5], (fine.node_count, 1)))
    assert fine_start.node_position_m.shape == (fine.node_count, 3)
    with pytest.raises(InputError, match="coarse_start"):
        interpolated_start(start, fine, coarse)


def _heel_contact_pair(coarse_size_m, fine_size_m, heel, load_n):
    """The fine heel cold and started from the converged coarse heel, at load_n / 7 deg."""
    from shoetrib.solid3d.heel import run_heel_contact
    from solid3d_cases import elastic

    coarse_mesh = heel.volume_mesh(element_size_m=coarse_size_m)
    fine_mesh = heel.volume_mesh(element_size_m=fine_size_m)
    angle = math.radians(7.0)
    chain = run_heel_continuation([coarse_mesh, fine_mesh], elastic(), normal_force_n=load_n, angle_rad=angle)
    coarse, warm = chain.levels
    cold = run_heel_contact(fine_mesh, elastic(), normal_force_n=load_n, angle_rad=angle)
    assert chain.finest is warm
    assert chain.equivalent_steps == pytest.approx(
        warm.step_count + coarse.step_count * coarse_mesh.element_count / fine_mesh.element_count)
    print(f"coarse {coarse.step_count} steps ({coarse_mesh.element_count} hex), fine warm {warm.step_count} "
          f"(warm {warm.warm_started}), fine cold {cold.step_count} ({fine_mesh.element_count} hex); area "
          f"{warm.contact_area_m2 * 1e4:.4f} / {cold.contact_area_m2 * 1e4:.4f} cm^2")
    return warm, cold


def _assert_same_answer(warm, cold):
    assert warm.warm_started and warm.converged  # the start did not invert an element (no cold redo)
    # The acceptance: area within 0.5 %, pressure field L2 within 1 %, of the cold answer.
    assert abs(warm.contact_area_m2 / cold.contact_area_m2 - 1.0) < 0.005
    assert np.linalg.norm(warm.face_pressure_pa - cold.face_pressure_pa) < 0.01 * np.linalg.norm(cold.face_pressure_pa)


def test_a_small_treaded_heel_started_from_its_coarse_mesh_gives_the_cold_answer():
    from shoetrib.plugins.geometry.parametric import GeometryParametricHeel

    heel = GeometryParametricHeel(heel_length=0.03, heel_width=0.03, heel_thickness=0.01)
    warm, cold = _heel_contact_pair(6e-3, 3e-3, heel, 40.0)
    _assert_same_answer(warm, cold)


def test_the_default_heel_started_from_8_mm_gives_the_4_mm_cold_answer():
    """The default parametric heel (80 x 70 x 20 mm) at 250 N: the start must not strike, and the warm answer
    is the cold one (measured: 1 600 warm steps against 2 200 cold, about 8 s in all)."""
    from shoetrib.plugins.geometry.parametric import GeometryParametricHeel

    warm, cold = _heel_contact_pair(8e-3, 4e-3, GeometryParametricHeel(), 250.0)
    _assert_same_answer(warm, cold)


def test_the_macro_bench_refuses_a_continuation_that_is_not_a_bool_before_any_run():
    from shoetrib.bench.macro import heel_convergence

    with pytest.raises(InputError, match="continuation"):
        heel_convergence(continuation="yes", element_sizes_mm=(8.0,))


def test_the_continuation_refuses_no_meshes_before_any_solve():
    with pytest.raises(InputError, match="volume_meshes"):
        run_heel_continuation([], None, normal_force_n=10.0, angle_rad=0.0)


def test_the_start_lifts_the_fine_surface_to_the_coarse_penetration(meshes):
    """The fine bumps stand out of the coarse chords. Pressed as deep as the coarse body, each fine bottom node
    may end as deep in the floor as the coarse surface at its image (0 where that is clear of the floor) and
    no deeper, and the node that set the lift sits exactly there (tolerance: round-off, 1e-12 m)."""
    coarse, fine = meshes
    floor_z = coarse.node_positions[coarse.contact_nodes, 2].min() + 5e-5  # 50 um into the coarse bottom
    relaxed = RelaxedState(node_displacement_m=np.zeros((coarse.node_count, 3)), last_displacement_m=np.zeros(3),
                           damping_rate=0.0)
    start = HeelStart(relaxed, coarse.node_positions, np.array([0.0, 0.0, floor_z]), np.array([0.0, 0.0, 1.0]))
    lifted = interpolated_start(start, coarse, fine)
    bottom = fine.contact_nodes
    _, image = interpolated_displacement(coarse, relaxed.node_displacement_m, fine.node_positions[bottom])
    allowed = np.maximum(floor_z - image[:, 2], 0.0)
    depth = floor_z - (fine.node_positions[bottom, 2] + lifted.relaxed.node_displacement_m[bottom, 2])
    assert lifted.relaxed.last_displacement_m[2] > 0.0  # it did lift
    assert np.all(depth <= allowed + 1e-12)
    assert np.max(depth - allowed) == pytest.approx(0.0, abs=1e-12)
    assert lifted.relaxed.node_displacement_m[:, 2] == pytest.approx(lifted.relaxed.last_displacement_m[2])
