"""Writing volume meshes to VTU and XDMF and reading them back."""

from __future__ import annotations

import meshio
import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.export import write_mesh
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel


@pytest.fixture(scope="module")
def small_mesh():
    heel = GeometryParametricHeel(heel_length=0.03, heel_width=0.02, heel_thickness=0.01,
                                  groove_depth=0.002, block_length=0.008, block_width=0.008, groove_width=0.002)
    return heel.volume_mesh(element_size_m=0.004)


@pytest.mark.parametrize("suffix", [".vtu", ".xdmf"])
def test_round_trip_keeps_points_cells_and_data(tmp_path, small_mesh, suffix):
    pressure = np.linspace(0.0, 1.0, small_mesh.element_count)
    path = write_mesh(small_mesh, tmp_path / f"heel{suffix}", cell_data={"pressure_pa": pressure})
    back = meshio.read(path)
    assert np.allclose(back.points, small_mesh.nodes)
    assert np.array_equal(back.cells_dict["hexahedron"], small_mesh.elements)
    assert np.allclose(back.cell_data["pressure_pa"][0], pressure)
    assert np.allclose(back.cell_data["volume_m3"][0].sum(), small_mesh.volume_m3)
    assert back.point_data["top_node"].sum() == small_mesh.top_nodes.size
    assert back.point_data["contact_node"].sum() == small_mesh.contact_nodes.size


def test_unknown_format_and_wrong_lengths_are_refused(tmp_path, small_mesh):
    with pytest.raises(InputError, match="unsupported mesh export format.*valid: .vtu, .xdmf"):
        write_mesh(small_mesh, tmp_path / "heel.stl")
    with pytest.raises(ValueError, match="cell data"):
        write_mesh(small_mesh, tmp_path / "heel.vtu", cell_data={"bad": np.zeros(3)})
