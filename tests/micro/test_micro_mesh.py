"""Block meshes: graded lines, periodic joining, rough bottom edge; model assembly from them."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.micro import (
    build_model,
    centred_lines,
    graded_lines,
    sawtooth_floor,
    sinusoid_floor,
    structured_block_mesh,
)
from shoetrib.micro.model import element_geometry
from shoetrib.plugins.materials.elastic import MaterialElastic


def test_graded_lines_start_fine_grow_by_the_ratio_and_end_on_the_length():
    lines = graded_lines(50e-6, 2e-6, 1.2)
    sizes = np.diff(lines)
    assert lines[0] == 0.0 and lines[-1] == pytest.approx(50e-6, rel=1e-12)
    assert np.allclose(sizes[1:] / sizes[:-1], 1.2)
    assert sizes[0] == pytest.approx(2e-6, rel=0.2)
    centred = centred_lines(0.5e-3, 75e-6, 5e-6, 1.15)
    assert np.allclose(centred, -centred[::-1]) and 0.0 in centred
    assert np.allclose(np.diff(centred)[np.abs(centred[:-1]) < 70e-6], 5e-6)
    with pytest.raises(InputError):
        graded_lines(1.0, 0.1, 0.9)


def test_periodic_mesh_joins_the_right_column_to_the_left():
    length = 100e-6
    mesh = structured_block_mesh(np.linspace(0.0, length, 9), np.linspace(0.0, 20e-6, 3), periodic=True)
    assert mesh.node_count == 8 * 3 and mesh.element_count == 8 * 2 and mesh.periodic_length == length
    last = mesh.element_node_positions[7]  # the element across the seam sees its right nodes shifted by +length
    assert np.allclose(last[1, 0] - last[0, 0], length / 8)
    assert set(mesh.element_nodes[7]) & set(mesh.element_nodes[0])
    geometry = element_geometry(mesh.element_node_positions)
    assert np.allclose(geometry.area, length / 8 * 10e-6)


def test_rough_bottom_follows_the_profile_and_fades_to_a_flat_top():
    floor = sawtooth_floor(4e-6, 30.0)
    period = floor.period
    mesh = structured_block_mesh(np.linspace(0.0, period, 33), graded_lines(30e-6, 1e-6, 1.2),
                                 bottom_profile=lambda x: -floor.height(x), periodic=True)
    bottom = mesh.node_positions[mesh.bottom_nodes]
    assert np.allclose(bottom[:, 1], -floor.height(bottom[:, 0]))
    assert np.ptp(mesh.node_positions[mesh.top_nodes, 1]) == 0.0
    assert np.all(element_geometry(mesh.element_node_positions).area > 0.0)
    with pytest.raises(InputError, match="repeat"):
        structured_block_mesh(np.linspace(0.0, 0.7 * period, 9), [0.0, 1e-5],
                              bottom_profile=lambda x: -floor.height(x), periodic=True)


def test_model_masses_contact_sets_and_penalty():
    mesh = structured_block_mesh(np.linspace(0.0, 100e-6, 11), np.linspace(0.0, 50e-6, 6), periodic=True)
    material = MaterialElastic(3e6, poisson_ratio=0.49, density_kg_m3=1100.0)
    model = build_model(mesh, material, sinusoid_floor(50e-6, 1e-6))
    assert model.node_mass.numpy().sum() == pytest.approx(1100.0 * 100e-6 * 50e-6, rel=1e-6)
    assert model.added_mass_fraction == 0.0
    assert model.contact_node_count == 10 and model.boundary_node_count == 10
    assert np.allclose(model.contact_reference_length.numpy(), 10e-6)  # periodic: every node has two half facets
    neighbors = model.contact_neighbors.numpy()
    assert neighbors[0, 0] == mesh.bottom_nodes[-1] and neighbors[-1, 1] == mesh.bottom_nodes[0]
    assert np.allclose(model.contact_offset_left.numpy()[0], [-10e-6, 0.0])
    wave_modulus = material.bulk_modulus + 4.0 / 3.0 * material.instantaneous_shear_modulus
    assert np.allclose(model.contact_stiffness.numpy(), wave_modulus, rtol=1e-6)  # square elements: l / L_e = 1
    with pytest.raises(InputError, match="whole number of floor periods"):
        build_model(mesh, material, sinusoid_floor(30e-6, 1e-6))
