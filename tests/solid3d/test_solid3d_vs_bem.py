"""Frictionless normal contact on a random self-affine surface: the 3-D explicit solver's real contact area
against the FFT boundary-element solver of ContactMechanics (an optional test extra)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from shoetrib.micro import graded_lines
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.solid3d.floor import HeightMapFloor
from shoetrib.solid3d.heel import contact_summary
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.relaxation import RelaxationOptions, relax_to_normal_force
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic

BOX = 100e-6               # m, side of the periodic box
THICKNESS = 0.5 * BOX      # m, elastic layer between the rough floor and the rigid platen
YOUNGS_MODULUS = 5e6       # Pa
POISSON_RATIO = 0.3
CONTACT_MODULUS = YOUNGS_MODULUS / (1.0 - POISSON_RATIO ** 2)  # E*, Pa
RMS_GRADIENT = 0.07        # rms |grad h|: small slopes, where both solvers solve the same linear problem
HURST = 0.8
LONG_CUTOFF = 0.5 * BOX    # m: the spectrum rolls off (is flat) for longer wavelengths
SHORT_CUTOFF = 0.25 * BOX  # m: the shortest wavelength spans 16 element columns
SEED = 1
COLUMNS = 64               # element columns (and BEM grid points) per box side
# Loads as p / (E* rms gradient); they give contact fractions of about 2 % to 13 %.
REDUCED_PRESSURES = (0.01, 0.02, 0.04, 0.06)
# The nodal penalty k = s M t / L_e at s = 1 is as compliant as the element above the node, and the
# penetration it allows spreads the contact: at p / (E* g) = 0.02 the area is +25 % from the BEM's
# with s = 1 and +7 % with s = 4. At 32 columns s = 16 changed the area by 0-2 % from s = 4 at three
# loads of four (9 % at the third), for about twice the steps.
PENALTY_SCALE = 4.0
TOLERANCE = 0.10           # the acceptance criterion of the issue


def rough_surface() -> SurfaceSelfAffine:
    """The seeded surface, its heights scaled to the target rms gradient."""
    unit = SurfaceSelfAffine(1e-6, HURST, LONG_CUTOFF, short_cutoff_m=SHORT_CUTOFF, box_size_m=BOX, seed=SEED)
    return SurfaceSelfAffine(1e-6 * RMS_GRADIENT / unit.rms_gradient, HURST, LONG_CUTOFF,
                             short_cutoff_m=SHORT_CUTOFF, box_size_m=BOX, seed=SEED)


def sampled_heights(surface: SurfaceSelfAffine, count: int) -> np.ndarray:
    """(count, count) heights (m), indexed [x, y], at i BOX / count."""
    axis = BOX / count * np.arange(count)
    return surface.heights_m(axis, axis).T


def bem_contact_fractions(heights: np.ndarray, pressures) -> list[float]:
    """Fraction of the grid points carrying a repulsive force, per mean pressure (Pa), from ContactMechanics'
    constrained conjugate gradients on its periodic layer of THICKNESS bonded to a rigid base."""
    from ContactMechanics import PeriodicFFTElasticHalfSpace, make_system
    from SurfaceTopography import Topography

    count = heights.shape[0]
    substrate = PeriodicFFTElasticHalfSpace((count, count), YOUNGS_MODULUS, (BOX, BOX), thickness=THICKNESS,
                                            poisson=POISSON_RATIO)
    system = make_system(substrate=substrate, surface=Topography(heights, (BOX, BOX), periodic=True))
    fractions = []
    for pressure in pressures:
        result = system.minimize_proxy(external_force=pressure * BOX * BOX, pentol=1e-6 * heights.std(),
                                       maxiter=10_000)
        assert result.success, result.message
        fractions.append(float(system.compute_nb_contact_pts()) / heights.size)
    return fractions


@pytest.mark.slow
def test_real_contact_area_matches_boundary_elements(device):
    """A(p) of the explicit solver within 10 % of ContactMechanics' BEM at contact fractions of 2-13 %.

    The problem both solve: a linear-elastic layer (E = 5 MPa, nu = 0.3) of thickness BOX / 2, bonded
    to a rigid platen (the FE's rigid last, TopConstraint.FULL; the BEM's finite-thickness Green's
    function, Carbone & Mangialardi 2008 eq. A.30, whose mean stiffness E (1 - nu) / ((1 + nu)(1 - 2 nu) d)
    is that of a layer bonded to a rigid base), pressed
    frictionlessly and without adhesion at a mean pressure p onto a rigid periodic self-affine floor
    (H = 0.8, wavelengths BOX / 4 to BOX, rms gradient 0.07, small enough that the FE's finite strain
    and sloped-floor normal stay within the BEM's linear, small-slope problem).

    What is compared: the FE contact area is the solver's per-face contact area summed over the
    bottom (kernels.contact3d; here within 2 % of the tributary area of the nodes in contact,
    both printed), over the nominal area; the BEM's is the fraction of its grid points carrying force.
    Both live on the same 64 x 64 grid (the FE's bottom nodes sit on the BEM points and the FE floor
    is the same surface), so both count the same collocation points; counting whole points
    overestimates the area of a coarse grid in both (BEM: +3 % to +6 % at 64 x 64 against 512 x 512)
    and the same-grid comparison cancels that part. What is left is the difference of the two elastic
    discretisations: the BEM's Green's function is exact on the grid, the FE's
    one-point hexahedra with hourglass control are softer under the few-node loads of small contact
    spots, so the FE area comes out larger: +6 % to +9 % at 64 columns, +12 % to +30 % at 32 columns
    (where hourglass coefficients 0.25 and 4 move it by +10 % and -27 % from the default 1). The
    10 % criterion therefore needs 64 columns; it is not loosened.
    """
    pytest.importorskip("ContactMechanics")
    started = time.perf_counter()
    surface = rough_surface()
    pressures = [ratio * CONTACT_MODULUS * RMS_GRADIENT for ratio in REDUCED_PRESSURES]
    bem = bem_contact_fractions(sampled_heights(surface, COLUMNS), pressures)
    bem_seconds = time.perf_counter() - started

    # The floor sampled twice as finely as the nodes (its bilinear interpolation then follows the
    # surface between them), lowered so that its highest point just misses the flat block.
    floor_heights = sampled_heights(surface, 2 * COLUMNS)
    floor = HeightMapFloor(floor_heights - floor_heights.max() - 1e-9, 0.5 * BOX / COLUMNS, 0.5 * BOX / COLUMNS)
    lines = np.linspace(0.0, BOX, COLUMNS + 1)
    mesh = structured_solid_mesh(lines, lines, graded_lines(THICKNESS, BOX / COLUMNS, 1.3), periodic_x=True,
                                 periodic_y=True)
    # The node rule this comparison was measured with (the facet rule's own comparison is
    # test_solid3d_vs_contact_mechanics.py).
    options = RelaxationOptions(solver=Solid3DOptions(mass_scaling_quantile=0.5, contact_rule="nodes",
                                                      contact_penalty_scale=PENALTY_SCALE))
    solver = SolidSolver3D(mesh, elastic(YOUNGS_MODULUS, POISSON_RATIO), floor, options=options.solver,
                           device=device)
    errors = []
    for ratio, pressure, bem_fraction in zip(REDUCED_PRESSURES, pressures, bem):
        # Each load starts from the equilibrium of the one before (the loads rise).
        report = relax_to_normal_force(solver, pressure * mesh.nominal_area, options=options)
        summary = contact_summary(solver)
        fraction = summary["contact_area_m2"] / mesh.nominal_area
        node_fraction = float(np.mean(solver.contacts.normal_force.numpy() > 0.0))
        errors.append(fraction / bem_fraction - 1.0)
        print(f"p/(E* g) = {ratio:.3f} (p = {pressure:.4g} Pa): A/A0 FE {fraction:.4f} (nodes {node_fraction:.4f}), "
              f"BEM {bem_fraction:.4f}, error {errors[-1]:+.1%}; {report.step_count} steps, "
              f"force balance {summary['contact_force_n'] / (pressure * mesh.nominal_area) - 1.0:+.2%}")
    print(f"{mesh.element_count} elements; BEM {bem_seconds:.1f} s, total {time.perf_counter() - started:.1f} s")
    assert all(0.015 < f < 0.15 for f in bem), bem  # the small contact fractions the criterion is about
    assert max(abs(e) for e in errors) < TOLERANCE, errors
