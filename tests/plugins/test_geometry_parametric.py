"""The parametric heel against the designed solid: volumes, footprints, normals, layers and bad values.

Volumes and areas of flat, grooved, straight-beveled and textured heels are exact for the mesh
(groove walls on grid lines, the bevel linear in x, bilinear hexahedra integrated exactly), so
they are compared at 1e-9 relative, tighter than the 1e-6 asked; only rounding separates them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import ParameterError
from shoetrib.plugins.geometry.base import Geometry
from shoetrib.plugins.geometry.parametric import PARAMETRIC_HEEL, GeometryParametricHeel

MM = 1e-3
EXACT = 1e-9


def heel(**values_mm_deg):
    """A heel from values in mm and deg, through the record's factory as a study would build it."""
    si = {name: value * PARAMETRIC_HEEL.parameter(name).si_factor for name, value in values_mm_deg.items()}
    return PARAMETRIC_HEEL.factory(**si)


# A treaded heel whose block layout is worked out by hand: 80 x 56 mm, 16 mm blocks, 4 mm grooves,
# pattern centred on (40, 0). In x the blocks cover [0,8] [12,28] [32,48] [52,68] [72,80] = 64 mm;
# in y [-28,-12] [-8,8] [12,28] = 48 mm. Block (footprint) area 64 x 48 = 3072 mm^2 of 4480.
TREADED = dict(heel_length=80, heel_width=56, heel_thickness=20, block_length=16, block_width=16,
               groove_width=4, groove_depth=3)


def test_flat_heel_volume_footprint_normals_and_top():
    geometry = heel(heel_length=80, heel_width=56, heel_thickness=20)
    assert isinstance(geometry, Geometry)
    mesh = geometry.volume_mesh(element_size_m=2 * MM)
    assert mesh.volume_m3 == pytest.approx(80 * 56 * 20 * MM ** 3, rel=EXACT)
    assert mesh.contact_area_m2() == pytest.approx(80 * 56 * MM ** 2, rel=EXACT)
    assert np.allclose(mesh.contact_face_normals(), [0.0, 0.0, -1.0])
    assert np.allclose(mesh.nodes[mesh.contact_nodes, 2], 0.0)
    assert mesh.nodes[:, 2].min() == 0.0
    assert np.allclose(mesh.nodes[mesh.top_nodes, 2], 20 * MM)
    assert mesh.top_nodes.size == 41 * 29
    report = mesh.quality
    assert report.inverted_count == 0
    assert report.scaled_jacobian_min == pytest.approx(1.0) and report.scaled_jacobian_max == pytest.approx(1.0)
    assert report.element_count == mesh.element_count == 40 * 28 * (mesh.element_count // (40 * 28))
    assert report.volume_min_m3 > 0.0 and report.aspect_ratio_max >= 1.0
    assert geometry.describe()["volume_m3"] == pytest.approx(mesh.volume_m3, rel=EXACT)


def test_grooves_remove_their_volume_and_footprint_exactly():
    geometry = heel(**TREADED)
    mesh = geometry.volume_mesh(element_size_m=2 * MM)
    groove_area_mm2 = 80 * 56 - 3072
    assert mesh.volume_m3 == pytest.approx((80 * 56 * 20 - groove_area_mm2 * 3) * MM ** 3, rel=EXACT)
    assert mesh.contact_area_m2() == pytest.approx(3072 * MM ** 2, rel=EXACT)
    assert geometry.footprint_area_m2() == pytest.approx(3072 * MM ** 2, rel=EXACT)
    assert np.allclose(mesh.contact_face_normals(), [0.0, 0.0, -1.0])
    assert mesh.quality.inverted_count == 0 and mesh.quality.scaled_jacobian_min > 0.99


def test_straight_bevel_removes_the_wedge_and_its_faces_point_down():
    angle = math.radians(10.0)
    geometry = heel(heel_length=80, heel_width=56, heel_thickness=20, bevel_angle=10, bevel_length=20)
    mesh = geometry.volume_mesh(element_size_m=2 * MM)
    wedge_mm3 = 56 * 0.5 * 20 * 20 * math.tan(angle)
    assert mesh.volume_m3 == pytest.approx((80 * 56 * 20 - wedge_mm3) * MM ** 3, rel=EXACT)
    normals = mesh.contact_face_normals()
    assert np.all(normals[:, 2] < 0.0)
    on_bevel = mesh.nodes[mesh.contact_faces][:, :, 0].mean(axis=1) < 20 * MM
    assert np.allclose(normals[on_bevel], [-math.sin(angle), 0.0, -math.cos(angle)])
    assert mesh.contact_area_m2() == pytest.approx((60 * 56 + 20 * 56 / math.cos(angle)) * MM ** 2, rel=EXACT)
    assert mesh.nodes[:, 2].min() == 0.0
    assert mesh.quality.inverted_count == 0


def test_bevel_with_grooves_and_texture_matches_the_design_volume():
    geometry = heel(**TREADED, bevel_angle=8, bevel_length=24, texture=1, texture_pitch=4, texture_width=1,
                    texture_depth=0.5)
    mesh = geometry.volume_mesh(element_size_m=2 * MM)
    # Texture: grooves 1 mm wide every 4 mm, on the blocks only: 16 of the 64 mm of block rows.
    texture_area_mm2 = 16 * 48
    wedge_mm3 = 56 * 0.5 * 24 * 24 * math.tan(math.radians(8))
    expected = 80 * 56 * 20 - wedge_mm3 - (80 * 56 - 3072) * 3 - texture_area_mm2 * 0.5
    assert mesh.volume_m3 == pytest.approx(expected * MM ** 3, rel=EXACT)
    assert geometry.volume_m3() == pytest.approx(expected * MM ** 3, rel=EXACT)
    assert mesh.quality.inverted_count == 0


def test_texture_switch_changes_contact_area_by_the_groove_fraction():
    textured = dict(TREADED, texture_pitch=4, texture_width=1, texture_depth=0.5)
    with_texture = heel(**textured, texture=1).volume_mesh(element_size_m=2 * MM)
    without = heel(**textured, texture=0).volume_mesh(element_size_m=2 * MM)
    assert with_texture.contact_area_m2() / without.contact_area_m2() == pytest.approx(1.0 - 1.0 / 4.0, rel=EXACT)
    assert without.volume_m3 - with_texture.volume_m3 == pytest.approx(16 * 48 * 0.5 * MM ** 3, rel=1e-6)


def test_contact_refinement_sets_the_bottom_layer():
    mesh = heel(heel_length=40, heel_width=30, heel_thickness=10).volume_mesh(element_size_m=2 * MM,
                                                                               contact_refinement=8)
    levels = np.unique(np.round(mesh.nodes[:, 2], 12))
    assert levels[1] == pytest.approx(0.25 * MM, rel=0.05)
    assert np.diff(levels).max() <= 2 * MM * (1 + 1e-9)


def test_rounded_bevel_converges_at_second_order():
    geometry = heel(heel_length=40, heel_width=20, heel_thickness=20, bevel_radius=10)
    exact = (40 * 20 - 10 ** 2 * (1 - math.pi / 4)) * 20 * MM ** 3
    assert geometry.volume_m3() == pytest.approx(exact, rel=EXACT)
    errors = []
    for size_mm in (4, 2, 1):
        mesh = geometry.volume_mesh(element_size_m=size_mm * MM)
        assert mesh.quality.inverted_count == 0
        errors.append(abs(mesh.volume_m3 - exact) / exact)
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 1.8), rates
    assert errors[-1] < 5e-4


def test_turned_tread_is_staircased_and_converges():
    # Thin heel and uniform layers keep the finest mesh small; only the plan view matters here.
    geometry = heel(heel_length=40, heel_width=30, heel_thickness=4, block_length=8, block_width=8,
                    groove_width=3, groove_depth=2, tread_angle=30)
    assert geometry.volume_m3() is None and geometry.describe()["tread_exact"] is False
    # Reference footprint from midpoint sampling of the design on a 4000 x 4000 grid.
    x = (np.arange(4000) + 0.5) / 4000 * 40 * MM
    y = (np.arange(4000) + 0.5) / 4000 * 30 * MM - 15 * MM
    footprint = (~geometry.tread.in_groove(x[:, None], y[None, :])).mean() * 40 * 30 * MM ** 2
    errors = []
    for size_mm in (2, 1, 0.5):
        mesh = geometry.volume_mesh(element_size_m=size_mm * MM, contact_refinement=1)
        assert mesh.quality.inverted_count == 0
        errors.append(abs(mesh.contact_area_m2() - footprint) / footprint)
    # Cell-centre staircasing: an O(h) error with partial cancellation, so not monotone in h.
    assert max(errors) < 0.02 and errors[-1] < 0.005, errors


@pytest.mark.parametrize("values, key", [
    (dict(heel_length=-80), "heel_length_mm"),
    (dict(heel_thickness=0), "heel_thickness_mm"),
    (dict(bevel_angle=10, bevel_radius=5), "bevel_radius_mm"),
    (dict(bevel_angle=30, bevel_length=40, heel_thickness=20), "bevel_angle_deg"),
    (dict(groove_depth=25, heel_thickness=20), "groove_depth_mm"),
    (dict(texture=1, texture_pitch=2, texture_width=2), "texture_width_mm"),
    (dict(texture=1, groove_depth=0.4, texture_depth=0.5), "texture_depth_mm"),
    (dict(texture=0.5), "texture"),
])
def test_bad_values_name_key_value_and_range(values, key):
    with pytest.raises(ParameterError) as raised:
        heel(**values)
    assert raised.value.key == key
    assert raised.value.valid
    assert key in str(raised.value)


def test_bad_mesh_sizes_are_refused():
    geometry = GeometryParametricHeel()
    with pytest.raises(ParameterError, match="element_size_mm: element size out of range"):
        geometry.volume_mesh(element_size_m=-1.0)
    with pytest.raises(ParameterError, match="contact_refinement"):
        geometry.volume_mesh(element_size_m=2 * MM, contact_refinement=0.5)
    with pytest.raises(ParameterError, match="more than"):
        geometry.volume_mesh(element_size_m=0.05 * MM)
