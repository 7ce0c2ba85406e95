"""The mesh-file source on files made in the test: units, axes, crop, repair, rejection and volume meshes."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.meshing.export import write_mesh
from shoetrib.meshing.patches import tread_surface_faces, untreaded_patches
from shoetrib.plugins.geometry.mesh_file import MESH_FILE, GeometryMeshFile
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel

MM = 1e-3


def write_surface(path, mesh: trimesh.Trimesh):
    mesh.export(str(path))
    return str(path)


def box(extents, corner=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    """A closed box from `corner` to `corner + extents`."""
    mesh = trimesh.creation.box(extents=extents)
    mesh.apply_translation(np.asarray(corner) - mesh.bounds[0])
    return mesh


def surface_of(volume_mesh, scale=1.0) -> trimesh.Trimesh:
    """The closed triangle surface of a hexahedral mesh."""
    faces, _ = volume_mesh.boundary_faces()
    triangles = np.concatenate([faces[:, [0, 1, 2]], faces[:, [0, 2, 3]]])
    return trimesh.Trimesh(volume_mesh.nodes * scale, triangles, process=True)


def test_box_in_mm_is_cropped_to_the_heel_slab_exactly(tmp_path):
    # 80 x 60 x 30 mm box, x from 0: the heel window 50 mm, slab 20 mm.
    path = write_surface(tmp_path / "block.stl", box((80, 60, 30)))
    geometry = GeometryMeshFile(path=path, units="mm", up="+z", anterior="+x",
                                posterior_length=50 * MM, slab_height=20 * MM)
    mesh = geometry.volume_mesh(element_size_m=2.5 * MM)
    assert mesh.volume_m3 == pytest.approx(50 * 60 * 20 * MM ** 3, rel=1e-9)
    assert mesh.contact_area_m2() == pytest.approx(50 * 60 * MM ** 2, rel=1e-9)
    assert np.allclose(mesh.contact_face_normals(), [0, 0, -1])
    assert np.allclose(mesh.nodes[mesh.top_nodes, 2], 20 * MM)
    assert mesh.nodes[:, 2].min() == pytest.approx(0.0, abs=1e-15)
    assert mesh.nodes[:, 0].min() == pytest.approx(0.0) and mesh.nodes[:, 0].max() == pytest.approx(50 * MM)
    assert mesh.nodes[:, 1].min() == pytest.approx(-30 * MM) and mesh.quality.inverted_count == 0
    assert geometry.describe()["last_mesh"]["plan_area_m2"] == pytest.approx(50 * 60 * MM ** 2)


def test_units_and_axes_are_applied(tmp_path):
    # The same box in cm, lying with its length along -y and its height along +x.
    mesh = box((3.0, 8.0, 6.0))
    path = write_surface(tmp_path / "block.obj", mesh)
    geometry = GeometryMeshFile(path=path, units="cm", up="+x", anterior="-y",
                                posterior_length=50 * MM, slab_height=20 * MM)
    assert geometry.length_m == pytest.approx(80 * MM)
    volume = geometry.volume_mesh(element_size_m=2.5 * MM)
    assert volume.volume_m3 == pytest.approx(50 * 60 * 20 * MM ** 3, rel=1e-9)


def test_heel_end_is_found_from_the_shape(tmp_path):
    # A sole 260 x 90 x 20 mm with a shaft 100 mm tall over its rear 90 mm, rear at +x in the file:
    # 'auto' must turn the frame so that the shaft end becomes x = 0. The shaft box reaches into
    # the sole, so the two closed boxes make one self-intersecting surface.
    sole = box((260, 90, 20))
    shaft = box((90, 80, 100), corner=(170, 5, 10))
    shoe = trimesh.util.concatenate([sole, shaft])
    path = write_surface(tmp_path / "shoe.stl", shoe)
    with pytest.raises(InputError, match="crosses itself"):
        GeometryMeshFile(path=path, units="mm", posterior_length=80 * MM).volume_mesh(element_size_m=4 * MM)
    geometry = GeometryMeshFile(path=path, units="mm", posterior_length=80 * MM)
    assert geometry.anterior_axis == "-x"
    assert geometry.heel_finding.top_centroid_offset > 0.05


def test_heel_end_of_a_union_shoe(tmp_path):
    # The same shoe as one closed surface (shaft fused on the sole) from a column mesh.
    x = np.linspace(0, 0.26, 27)
    y = np.linspace(-0.045, 0.045, 10)
    z = np.linspace(0, 0.12, 13)
    x_mid = 0.5 * (x[:-1] + x[1:])
    z_mid = 0.5 * (z[:-1] + z[1:])
    active = (z_mid[None, None, :] < 0.02) | (x_mid[:, None, None] < 0.09) & (z_mid[None, None, :] >= 0.0)
    active = np.broadcast_to(active, (26, 9, 12))
    from shoetrib.meshing.hex_structured import extrude_columns
    solid = extrude_columns(x, y, np.broadcast_to(z, (27, 10, 13)), active)
    path = write_surface(tmp_path / "shoe.stl", surface_of(solid, scale=1e3))
    mirrored = surface_of(solid, scale=1e3)
    mirrored.apply_transform(np.diag([-1.0, -1.0, 1.0, 1.0]))
    flipped_path = write_surface(tmp_path / "shoe_flipped.stl", mirrored)
    assert GeometryMeshFile(path=path, units="mm").anterior_axis == "+x"
    assert GeometryMeshFile(path=flipped_path, units="mm").anterior_axis == "-x"
    with pytest.raises(ParameterError, match="cannot tell the heel end") as raised:
        GeometryMeshFile(path=write_surface(tmp_path / "block.stl", box((80, 60, 30))), units="mm")
    assert raised.value.key == "anterior"


def test_grooved_heel_scan_keeps_its_volume_and_lugs(tmp_path):
    design = GeometryParametricHeel(heel_length=80 * MM, heel_width=56 * MM, heel_thickness=20 * MM,
                                    block_length=16 * MM, block_width=16 * MM, groove_width=4 * MM,
                                    groove_depth=3 * MM)
    scan = surface_of(design.volume_mesh(element_size_m=4 * MM), scale=1e3)
    path = write_surface(tmp_path / "heel.ply", scan)
    geometry = GeometryMeshFile(path=path, units="mm", anterior="+x", slab_height=20 * MM)
    mesh = geometry.volume_mesh(element_size_m=1.5 * MM)
    # Groove walls become slopes across one element: the groove volume (6 % of the heel) is
    # resolved to about a quarter, so the total is within 2 %.
    assert mesh.volume_m3 == pytest.approx(design.volume_m3(), rel=0.02)
    assert mesh.quality.inverted_count == 0
    lugs = tread_surface_faces(mesh.nodes, mesh.contact_faces, opening_width_m=10 * MM, depth_tolerance_m=1 * MM)
    patches = untreaded_patches(mesh.nodes, mesh.contact_faces, lugs)
    assert len(patches) == 5 * 3  # every full and partial block of the design
    # Faces straddling a lug edge (on the snapped slope) are not lug faces: each 16 mm block
    # loses about one 1.5 mm face row around it, (14.5 / 16)^2 = 0.82 of its area.
    lug_area = sum(patch.area_m2 for patch in patches)
    assert 0.7 < lug_area / design.footprint_area_m2() < 1.0


def test_volume_mesh_files_are_used_element_for_element(tmp_path):
    design = GeometryParametricHeel(heel_length=60 * MM, heel_width=50 * MM, heel_thickness=15 * MM,
                                    groove_depth=3 * MM)
    original = design.volume_mesh(element_size_m=3 * MM)
    path = write_mesh(original, tmp_path / "heel.vtu")
    geometry = GeometryMeshFile(path=str(path), units="m", anterior="+x", slab_height=100 * MM)
    mesh = geometry.volume_mesh(element_size_m=3 * MM)
    assert mesh.element_count == original.element_count
    assert mesh.volume_m3 == pytest.approx(original.volume_m3, rel=1e-12)
    # Down-facing boundary faces include the groove floors, which the designed contact set leaves out.
    floor = mesh.nodes[mesh.contact_faces][:, :, 2].max(axis=1) < 1e-9
    assert mesh.contact_face_areas_m2()[floor].sum() == pytest.approx(original.contact_area_m2(), rel=1e-12)
    assert mesh.top_nodes.size == original.top_nodes.size
    cropped = GeometryMeshFile(path=str(path), units="m", anterior="+x", posterior_length=30 * MM,
                               slab_height=9 * MM).volume_mesh(element_size_m=3 * MM)
    centroids = cropped.nodes[cropped.elements].mean(axis=1)
    assert centroids[:, 0].max() <= 30 * MM and centroids[:, 2].max() <= 9 * MM


def test_small_holes_are_filled_and_large_ones_refused(tmp_path):
    fine = box((80, 60, 30)).subdivide().subdivide()
    keep = np.ones(len(fine.faces), dtype=bool)
    keep[np.argmax(fine.triangles_center[:, 2] + fine.triangles_center[:, 0])] = False  # one top triangle
    holed = trimesh.Trimesh(fine.vertices, fine.faces[keep], process=True)
    assert not holed.is_watertight
    geometry = GeometryMeshFile(path=write_surface(tmp_path / "holed.stl", holed), units="mm", anterior="+x")
    assert geometry.describe()["repair"]["holes_filled"] == 1
    assert geometry.volume_mesh(element_size_m=4 * MM).volume_m3 == pytest.approx(80 * 60 * 20 * MM ** 3, rel=1e-9)

    open_box = box((80, 60, 30))
    normals = open_box.face_normals
    open_box = trimesh.Trimesh(open_box.vertices, open_box.faces[(normals[:, 2] < 0.5) & (normals[:, 0] < 0.5)])
    with pytest.raises(InputError, match=r"cannot repair: 1 hole\(s\).*% of the surface area") as raised:
        GeometryMeshFile(path=write_surface(tmp_path / "open.stl", open_box), units="mm", anterior="+x")
    assert "open.stl" in str(raised.value)


def test_non_manifold_edges_are_refused(tmp_path):
    # Two boxes sharing one edge: after merging vertices that edge has four triangles.
    pair = trimesh.util.concatenate([box((60, 40, 20)), box((60, 40, 20), corner=(60, 40, 0))])
    with pytest.raises(InputError, match="non-manifold edges"):
        GeometryMeshFile(path=write_surface(tmp_path / "pair.stl", pair), units="mm", anterior="+x")


def test_unit_errors_are_flagged(tmp_path):
    path = write_surface(tmp_path / "block.stl", box((80, 60, 30)))
    with pytest.raises(ParameterError, match="probable unit error.*80000 mm") as raised:
        GeometryMeshFile(path=path, units="m", anterior="+x")
    assert raised.value.key == "units" and raised.value.value == "m"
    tiny = write_surface(tmp_path / "tiny.stl", box((0.08, 0.06, 0.03)))
    with pytest.raises(ParameterError, match="with units 'm' it would be 80 mm"):
        GeometryMeshFile(path=tiny, units="mm", anterior="+x")


@pytest.mark.parametrize("values, key, message", [
    (dict(units="furlong"), "units", "not a valid choice"),
    (dict(up="up"), "up", "not a valid choice"),
    (dict(anterior="+z", up="+z"), "anterior", "runs along the up axis"),
    (dict(posterior_length=-80 * MM), "posterior_length_mm", "out of range"),
    (dict(slab_height=0.0), "slab_height_mm", "out of range"),
    (dict(path=""), "path", "no mesh file"),
])
def test_bad_parameters_name_the_key(tmp_path, values, key, message):
    arguments = dict(path=write_surface(tmp_path / "block.stl", box((80, 60, 30))), units="mm", anterior="+x")
    arguments.update(values)
    with pytest.raises(ParameterError, match=message) as raised:
        GeometryMeshFile(**arguments)
    assert raised.value.key == key and raised.value.valid


def test_unreadable_files_name_the_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        GeometryMeshFile(path=str(tmp_path / "missing.stl"))
    garbage = tmp_path / "garbage.vtu"
    garbage.write_text("not a mesh")
    with pytest.raises(InputError, match="garbage.vtu: cannot read as a volume mesh"):
        GeometryMeshFile(path=str(garbage))
    assert MESH_FILE.parameter("units").default == "mm"
