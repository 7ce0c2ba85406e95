"""Frictionless normal contact of an elastic layer on a rigid self-affine height map: the facet rule's real
contact area against ContactMechanics' FFT boundary-element solution, converged on its own grid first.

The problem both solve: a linear-elastic layer (E = 5 MPa, nu = 0.3 or 0.49) of thickness BOX / 2 bonded to a
rigid platen (the FE's rigid last; ContactMechanics' finite-thickness periodic half-space), pressed
frictionlessly and without adhesion at a mean pressure p onto a rigid periodic floor. The floor is a
self-affine map sampled on MAP x MAP points over the box (H = 0.8, wavelengths BOX / 16 to BOX / 2,
rms slope 0.15) and bilinear between its samples: the FE contact sees exactly that function, and the
BEM is given the same function resampled on grids 1x, 2x, 4x (and 8x) finer than the map, so that
its own discretisation error can be driven out before it serves as the reference (its contact
fraction, the share of its grid points carrying force, converges from above as the grid refines).

What is compared: the FE contact fraction is the measure of the block's bottom in contact (the
facet rule's Gauss points in contact, weighted by area) over the nominal area, at the default
penalty (on the contact modulus E*, so that its ratio to the layer's contact stiffness is the same
at nu 0.3 and at the rubber's 0.49); the reference is the finest BEM grid's fraction.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from shoetrib.micro import graded_lines
from shoetrib.plugins.materials.elastic import MaterialElastic
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.solid3d.floor import HeightMapFloor
from shoetrib.solid3d.heel import contact_summary
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.relaxation import RelaxationOptions, relax_to_normal_force
from shoetrib.solid3d.solver import SolidSolver3D

YOUNGS_MODULUS = 5e6       # Pa
POISSON_RATIO = 0.3
RMS_SLOPE = 0.15           # rms |grad h| of the map
HURST = 0.8
SEED = 1
TOLERANCE = 0.10           # the acceptance criterion on the contact fraction


def self_affine_map(box: float, count: int) -> np.ndarray:
    """(count, count) heights (m), indexed [x, y], at i box / count; wavelengths box / 16 to box / 2."""
    def surface(rms_height):
        return SurfaceSelfAffine(rms_height, HURST, box / 2, short_cutoff_m=box / 16, box_size_m=box, seed=SEED)

    unit = surface(1e-6)
    axis = box / count * np.arange(count)
    return surface(1e-6 * RMS_SLOPE / unit.rms_gradient).heights_m(axis, axis).T


def contact_modulus(poisson_ratio: float) -> float:
    """E* = E / (1 - nu^2), Pa."""
    return YOUNGS_MODULUS / (1.0 - poisson_ratio ** 2)


def bem_fractions(heights: np.ndarray, box: float, pressure_ratios, refinement: int,
                  poisson_ratio: float = POISSON_RATIO) -> list[float]:
    """ContactMechanics' contact fraction per p / E* on the bilinear map resampled `refinement` times finer."""
    from ContactMechanics import PeriodicFFTElasticHalfSpace, make_system
    from SurfaceTopography import Topography

    count = heights.shape[0] * refinement
    axis = box / count * np.arange(count)
    gx, gy = np.meshgrid(axis, axis, indexing="ij")
    fine = HeightMapFloor(heights, box / heights.shape[0], box / heights.shape[1]).height(gx, gy)
    substrate = PeriodicFFTElasticHalfSpace((count, count), YOUNGS_MODULUS, (box, box), thickness=box / 2,
                                            poisson=poisson_ratio)
    system = make_system(substrate=substrate, surface=Topography(fine, (box, box), periodic=True))
    fractions = []
    for ratio in pressure_ratios:
        result = system.minimize_proxy(external_force=ratio * contact_modulus(poisson_ratio) * box * box,
                                       pentol=1e-6 * fine.std(),
                                       maxiter=20_000)
        assert result.success, result.message
        fractions.append(float(system.compute_nb_contact_pts()) / fine.size)
    return fractions


def fe_fractions(heights: np.ndarray, box: float, pressure_ratios, columns: int, *, device="cpu",
                 poisson_ratio: float = POISSON_RATIO, **options) -> list[float]:
    """The facet rule's contact fraction per p / E*, loads in rising order, each from the last's equilibrium."""
    count = heights.shape[0]
    floor = HeightMapFloor(heights - heights.max() - 1e-9, box / count, box / count)
    lines = np.linspace(0.0, box, columns + 1)
    mesh = structured_solid_mesh(lines, lines, graded_lines(box / 2, box / columns, 1.3), periodic_x=True,
                                 periodic_y=True)
    relaxation = RelaxationOptions(solver=Solid3DOptions(mass_scaling_quantile=0.5, **options))
    solver = SolidSolver3D(mesh, MaterialElastic(YOUNGS_MODULUS, poisson_ratio=poisson_ratio), floor,
                           options=relaxation.solver, device=device)
    fractions = []
    for ratio in pressure_ratios:
        relax_to_normal_force(solver, ratio * contact_modulus(poisson_ratio) * mesh.nominal_area, options=relaxation)
        fractions.append(contact_summary(solver)["contact_area_m2"] / mesh.nominal_area)
    return fractions


def compare(box, count, columns, ratios, refinements, device, poisson_ratio=POISSON_RATIO):
    pytest.importorskip("ContactMechanics")
    started = time.perf_counter()
    heights = self_affine_map(box, count)
    bem = {r: bem_fractions(heights, box, ratios, r, poisson_ratio) for r in refinements}
    fe = fe_fractions(heights, box, ratios, columns, device=device, poisson_ratio=poisson_ratio)
    reference = bem[refinements[-1]]
    for i, ratio in enumerate(ratios):
        grid = ", ".join(f"{r}x {bem[r][i]:.4f}" for r in refinements)
        print(f"nu {poisson_ratio}, p/E* {ratio:.3f}: BEM {grid}; FE {fe[i]:.4f} ({fe[i] / reference[i] - 1.0:+.1%})")
    print(f"{time.perf_counter() - started:.0f} s")
    return bem, fe


@pytest.mark.parametrize("poisson_ratio", [0.3, 0.49])
def test_contact_fraction_matches_boundary_elements_coarse(device, poisson_ratio):
    """The default-run case, small: a 32 x 32 map over 0.25 mm (the long table's statistics at half the
    box), 32 element columns, two loads; BEM on grids 2x and 4x the map. The BEM fraction converges
    slowly on this kinked (bilinear) floor: 0.1074, 0.0989, 0.0966, 0.0943 on grids 1x, 2x, 4x, 8x at
    p/E* = 0.005, 0.3018, 0.3054, 0.3030, 0.3004 at 0.02 (measured, nu 0.3); the 4x grid, within 3 % of
    the 2x one, is the reference here (the 8x would double the test's time), and the FE fraction is
    within 10 % of it at the default penalty (measured -4.7 % and -3.7 % at nu 0.3, -0.6 % and +2.8 %
    at nu 0.49). nu 0.49 is the rubber case: with the penalty on K + 4/3 G0 (the former rule, s = 4)
    it gave -37 % and -25 %."""
    ratios = (0.005, 0.02)
    bem, fe = compare(0.25e-3, 32, 32, ratios, (2, 4), device, poisson_ratio)
    for i in range(len(ratios)):
        assert abs(bem[4][i] / bem[2][i] - 1.0) < 0.03
        assert abs(fe[i] / bem[4][i] - 1.0) < TOLERANCE


@pytest.mark.long
@pytest.mark.parametrize("poisson_ratio", [0.3, 0.49])
def test_contact_fraction_matches_boundary_elements_five_loads(device, poisson_ratio):
    """The issue's case: a 64 x 64 map over 0.5 mm, rms slope 0.15, five loads p/E* 0.002-0.04, 64 element
    columns at the default settings; BEM on grids 1x to 8x the map (the 8x grid within 2 % of the 4x),
    the FE fraction within 10 % of the 8x grid at every load. Measured at the default s = 5 (on E*):
    BEM 8x 0.0371, 0.0864, 0.1553, 0.2701, 0.4782 (8x vs 4x -1.8 % to -0.5 %); FE -1.6, -2.5, -2.1, -2.4,
    -2.6 % at nu 0.3 and +4.8, +3.0, +2.5, +3.7, +3.5 % at nu 0.49 (about 2.5 min of FE a material on
    two CPU cores). At the former default (4 on M, the same penalty at nu 0.3) nu 0.3 gave -1.1 to -2.4 %,
    and 128 columns -1.4, -1.3, -2.9 % at p/E* 0.002, 0.01, 0.04; the node rule at s = 1 +75 % to +27 %."""
    ratios = (0.002, 0.005, 0.01, 0.02, 0.04)
    bem, fe = compare(0.5e-3, 64, 64, ratios, (1, 2, 4, 8), device, poisson_ratio)
    for i in range(len(ratios)):
        assert abs(bem[8][i] / bem[4][i] - 1.0) < 0.02
        assert abs(fe[i] / bem[8][i] - 1.0) < TOLERANCE
