"""The 3-D facet rule's real contact area on a map the mesh resolves: against ContactMechanics, under a
mesh refinement, and under a doubled penalty (the issue's criterion, which it does not meet yet).

The problem: the layer of tests/solid3d/test_solid3d_vs_contact_mechanics.py (E = 5 MPa, thickness
BOX / 2, bonded to the rigid last, frictionless, rms slope 0.15) on a random periodic map whose
shortest wavelength is BOX / 3.2, i.e. 10 elements at 32 element columns (the resolution rule of the
micro runs, shoetrib/micro/resolution.py) and 20 at 64. The map has 4 samples per element at 32
columns (2 at 64), so its bilinear interpolation is smooth at the element scale, and the BEM's
contact fraction on it converges fast (grid 2x the map's against 4x: within 1.2 % at every load;
the map's own grid: within 3.4 %).

What the measurements show (nu 0.3 unless said; BEM 4x grid 0.0328, 0.0688, 0.1296, 0.2746, 0.5228 at
p/E* 0.002, 0.005, 0.01, 0.02, 0.04; FE contact fraction = Gauss points of the facet rule in contact,
weighted by their current area):
- At the default s = 5 the FE is within 10 % of the BEM at every load: 32 columns -7.6, -4.9, -6.2,
  -5.4, -3.6 % (nu 0.3), -3.1, 0.0, +1.1, +2.0, +1.0 % (nu 0.49); 64 columns -2.8 / -4.1 % at
  p/E* 0.005 / 0.02. Refining the mesh at fixed s (the penalty k = s E* / L_e stiffens with it) moves
  the fraction by +2.3 / +1.3 % from 32 to 64 columns.
- A doubled penalty at a fixed mesh moves it by far more than the issue's 2 %: at 32 columns, from
  s = 2.5 to 5 to 10 to 20, -11 / -11 / -23 % at p/E* 0.005 and -6 / -5 / -8 % at 0.04 (nu 0.3;
  similar at nu 0.49). From s = 5 to 10 at p/E* 0.005: -11.5 / -5.1 / -3.0 % at 32 / 64 / 128
  columns, where the mean contact spot's equivalent radius a is 2.7 / 5.4 / 10.8 elements; at 0.02:
  -8.2 / -4.0 / -2.2 % (a = 3.8 / 7.6 / about 15 elements). The change per doubling is about 0.3 L_e / a,
  first order in the element size: under 2 % needs spots of about 15 elements in radius. Why: two
  errors of the penalty, both first order in L_e / a. Its compliance L_e / (s E*) spreads the
  contact (area too large at small s); and a bilinear face over a convex floor touches it only
  inside the face as the penalty stiffens, its nodes lifted off by the floor's sag between them
  (about kappa L_e^2 / 8 for a floor curvature kappa), so the penetrated area, the facet rule's
  measure, shrinks at a fixed mesh as s grows (at s = 20 almost no node of the 32-column mesh
  penetrates, though 4-20 % of the area does), as the 2-D facet overlap does (tests/micro/
  test_micro_hertz.py). Only the joint limit, s fixed and L_e -> 0, converges. The penalty stores
  little energy all the same: 4.9 / 3.0 / 2.0 % of the stored energy at s = 5 / 10 / 20 (p/E*
  0.005, 32 columns).
"""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from test_solid3d_vs_contact_mechanics import HURST, RMS_SLOPE, SEED, bem_fractions, fe_fractions

BOX = 0.5e-3               # m, the block's period in x and y
SHORTEST = BOX / 3.2       # m, the map's shortest wavelength: 10 elements at 32 columns
MAP = 128                  # map samples per side: 4 per element at 32 columns
TOLERANCE = 0.10           # the acceptance criterion on the contact fraction against the BEM


def resolved_map() -> np.ndarray:
    """(MAP, MAP) heights (m), indexed [x, y]: wavelengths BOX / 3.2 to BOX / 2, rms slope 0.15."""
    def surface(rms_height):
        return SurfaceSelfAffine(rms_height, HURST, BOX / 2, short_cutoff_m=SHORTEST, box_size_m=BOX, seed=SEED)

    unit = surface(1e-6)
    axis = BOX / MAP * np.arange(MAP)
    return surface(1e-6 * RMS_SLOPE / unit.rms_gradient).heights_m(axis, axis).T


@pytest.mark.parametrize("poisson_ratio", [0.3, 0.49])
def test_resolved_map_contact_fraction_matches_boundary_elements(device, poisson_ratio):
    """32 columns (10 elements per shortest wavelength), default penalty, p/E* 0.005 and 0.02. The BEM on
    the map's grid and on one 2x finer agree within 2 % (measured 0.0699 / 0.0692, 0.2782 / 0.2756 at
    nu 0.3; 0.0698 / 0.0692, 0.2757 / 0.2733 at nu 0.49), and the FE is within 10 % of the 2x grid
    (measured -5.6 / -5.7 % at nu 0.3, -0.8 / +1.6 % at nu 0.49; 12-19 s of FE a material on two
    loaded CPU cores)."""
    pytest.importorskip("ContactMechanics")
    ratios = (0.005, 0.02)
    heights = resolved_map()
    coarse, fine = (bem_fractions(heights, BOX, ratios, r, poisson_ratio) for r in (1, 2))
    fe = fe_fractions(heights, BOX, ratios, 32, device=device, poisson_ratio=poisson_ratio)
    for i, ratio in enumerate(ratios):
        print(f"nu {poisson_ratio}, p/E* {ratio}: BEM 1x {coarse[i]:.4f}, 2x {fine[i]:.4f}; "
              f"FE {fe[i]:.4f} ({fe[i] / fine[i] - 1.0:+.1%})")
        assert abs(fine[i] / coarse[i] - 1.0) < 0.02
        assert abs(fe[i] / fine[i] - 1.0) < TOLERANCE


@pytest.mark.long
def test_resolved_map_contact_fraction_converges_with_the_mesh_at_the_default_penalty(device):
    """32 -> 64 columns (10 -> 20 elements per shortest wavelength) at the default s, nu 0.3, p/E* 0.005
    and 0.02: the fraction moves by under 3 % (measured +2.3 / +1.3 %) and both meshes stay within
    10 % of the BEM's 4x grid (measured -4.9 / -5.4 % and -2.8 / -4.1 %; 128 columns, not run here:
    -1.7 / -3.8 %, +1.0 / +0.3 % from 64). About 50 s on two CPU cores."""
    pytest.importorskip("ContactMechanics")
    ratios = (0.005, 0.02)
    heights = resolved_map()
    reference = bem_fractions(heights, BOX, ratios, 4)
    coarse, fine = (fe_fractions(heights, BOX, ratios, columns, device=device) for columns in (32, 64))
    for i, ratio in enumerate(ratios):
        print(f"p/E* {ratio}: BEM 4x {reference[i]:.4f}; FE 32 {coarse[i]:.4f}, 64 {fine[i]:.4f} "
              f"({fine[i] / coarse[i] - 1.0:+.1%})")
        assert abs(fine[i] / coarse[i] - 1.0) < 0.03
        assert abs(coarse[i] / reference[i] - 1.0) < TOLERANCE
        assert abs(fine[i] / reference[i] - 1.0) < TOLERANCE


@pytest.mark.long
@pytest.mark.xfail(strict=True, reason="the facet rule's penetrated area moves 4-11 % per penalty doubling at "
                                       "10-20 elements per shortest wavelength (about 0.3 L_e / spot radius)")
def test_resolved_map_contact_fraction_moves_less_than_two_percent_when_the_penalty_doubles(device):
    """The issue's criterion at the default s = 5 against s = 10, 32 columns, nu 0.3, p/E* 0.005 and 0.02.
    Measured -11.4 / -8.1 % (64 columns: -5.1 / -4.0 %; 128: -3.0 / -2.2 %): it fails, and strict xfail turns it into a
    failure once it holds, so that this marker is then removed. About 20 s on two CPU cores."""
    ratios = (0.005, 0.02)
    heights = resolved_map()
    default, doubled = (fe_fractions(heights, BOX, ratios, 32, device=device, contact_penalty_scale=s)
                        for s in (5.0, 10.0))
    changes = [doubled[i] / default[i] - 1.0 for i in range(len(ratios))]
    print("penalty x2: " + ", ".join(f"p/E* {r}: {c:+.1%}" for r, c in zip(ratios, changes)))
    assert all(abs(c) < 0.02 for c in changes)
