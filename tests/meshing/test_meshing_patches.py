"""Untreaded patches on hand-made face sets with known regions, and lug faces on a grooved height field."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.meshing.patches import (largest_patch, rectangular_untreaded_area_m2, tread_surface_faces,
                                      untreaded_patches)


def quad_grid(nx: int, ny: int, spacing_m: float, height=None):
    """Nodes and quad faces (downward normals) of an nx x ny grid; face f = i * ny + j."""
    x, y = np.meshgrid(np.arange(nx + 1) * spacing_m, np.arange(ny + 1) * spacing_m, indexing="ij")
    z = np.zeros_like(x) if height is None else height(x, y)
    nodes = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    index = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    faces = np.stack([index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]], axis=-1).reshape(-1, 4)
    return nodes, faces


def test_two_blocks_split_by_a_groove():
    # 10 x 4 faces of 1 mm; the faces with i = 5 are a groove across the heel.
    nodes, faces = quad_grid(10, 4, 1e-3)
    in_contact = np.ones(40, dtype=bool)
    in_contact[5 * 4:6 * 4] = False
    patches = untreaded_patches(nodes, faces, in_contact)
    assert len(patches) == 2
    first, second = patches
    assert first.area_m2 == pytest.approx(20e-6) and second.area_m2 == pytest.approx(16e-6)
    assert (first.x_min_m, first.x_max_m) == pytest.approx((0.0, 5e-3))
    assert (second.x_min_m, second.x_max_m) == pytest.approx((6e-3, 10e-3))
    assert first.ml_length_m == pytest.approx(4e-3) and second.ap_length_m == pytest.approx(4e-3)
    assert largest_patch(patches) is first
    assert rectangular_untreaded_area_m2(patches) == pytest.approx(20e-6)
    assert set(first.face_indices) | set(second.face_indices) == set(np.nonzero(in_contact)[0])


def test_faces_touching_at_a_corner_only_are_separate_and_pressure_selects():
    nodes, faces = quad_grid(2, 2, 1e-3)
    pressure = np.array([1.5e5, 0.0, 0.0, 2.0e5])  # faces (0, 0) and (1, 1): a diagonal pair
    patches = untreaded_patches(nodes, faces, pressure)
    assert [len(patch.face_indices) for patch in patches] == [1, 1]
    assert untreaded_patches(nodes, faces, np.zeros(4)) == []
    assert rectangular_untreaded_area_m2([]) == 0.0 and largest_patch([]) is None


def test_l_shaped_patch_reports_its_extents():
    nodes, faces = quad_grid(4, 4, 2e-3)
    in_contact = np.zeros(16, dtype=bool)
    in_contact[[0, 1, 2, 3, 4, 8, 12]] = True  # row j = 0..3 at i = 0, and i = 1..3 at j = 0
    (patch,) = untreaded_patches(nodes, faces, in_contact)
    assert patch.area_m2 == pytest.approx(7 * 4e-6)
    assert patch.rectangle_area_m2 == pytest.approx(8e-3 * 8e-3)


@pytest.mark.parametrize("shift", [0.0, 0.3, 0.6])
def test_contact_areas_measure_a_disc_where_whole_faces_overcount(shift):
    # A disc of radius 10 mm in contact on 1.5 mm faces (6.7 elements across its radius), its centre
    # shifted by a fraction of an element; each face carries a quarter of its area per corner in contact,
    # as the heel's node rule does. Measured over 7 shifts: the quarters -1.9 to +0.3 % of pi R^2
    # (+0.3 to +6.0 % at 3 mm, -1.0 to +0.6 % at 0.75 mm); the whole faces +17 to +20 % (+40 to +49 %,
    # +9 to +10 %). Tolerance 3 % on the quarters, and the whole faces at least 10 % over.
    radius, spacing = 10e-3, 1.5e-3
    nodes, faces = quad_grid(20, 20, spacing)
    centre = np.array([15e-3, 15e-3]) + spacing * shift * np.array([1.0, 0.37])
    touching = np.hypot(*(nodes[:, :2] - centre).T) < radius
    corners = touching[faces].sum(axis=1)
    disc = np.pi * radius ** 2
    quarters = largest_patch(untreaded_patches(nodes, faces, corners > 0, spacing ** 2 * corners / 4)).area_m2
    whole = largest_patch(untreaded_patches(nodes, faces, corners > 0)).area_m2
    assert abs(quarters / disc - 1.0) < 0.03
    assert whole / disc - 1.0 > 0.10


def test_tread_faces_follow_lugs_on_a_slope_and_skip_grooves():
    # 4 mm wide grooves, 3 mm deep, every 16 mm in x, on a bottom rising 0.1 mm per mm (a bevel).
    def height(x, y):
        in_groove = np.mod(x, 16e-3) >= 12e-3
        return 0.1 * x + 3e-3 * in_groove

    nodes, faces = quad_grid(64, 10, 1e-3, height)
    # Face heights are centroid means, so the groove edges are recognised per face.
    lug = tread_surface_faces(nodes, faces, opening_width_m=10e-3, depth_tolerance_m=1e-3)
    x_centre = nodes[faces][:, :, 0].mean(axis=1)
    fully_in_groove = (np.mod(x_centre, 16e-3) > 12.5e-3) & (np.mod(x_centre, 16e-3) < 15.5e-3)
    fully_on_lug = np.mod(x_centre, 16e-3) < 11.5e-3
    assert not lug[fully_in_groove].any()
    assert lug[fully_on_lug].all()
    assert len(untreaded_patches(nodes, faces, lug)) == 4
