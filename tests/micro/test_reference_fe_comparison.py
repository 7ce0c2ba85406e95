"""The 2-D FE micro block against the viscoelastic half-plane boundary-element reference (issue point 6).

The cases are those of examples/micro/reference_comparison.py (which prints the full tables); this
test runs a coarse subset by default and the tables behind `-m long`. Both materials are the same
standard linear solid in G(t) at constant K (shoetrib's `prony` law and the reference's
ShearRelaxation).

Tolerances (the issue's): sinusoid in partial contact, FE mu / (k h) and contact fraction within
10 % of the reference on the FE's geometry (periodic one-wavelength layer, thickness one
wavelength, bonded to the rigid plate; the half-plane differs from it by < 0.1 %). Cylinder: FE
mu R / a0 within 10 % of the half-plane reference at every point, the block's finite-size effect
(reference on the FE's geometry against the half-plane) below 2 %, so the block acts as a
half-plane and the wake recovers within the floor period. Load control: the mean normal force in
the window within 1 % of the target (build point 3 of the issue). The cylinder's contact length is
printed, not asserted (the issue sets no tolerance on it). The FE contact fraction is the
edge-fitted length (shoetrib.micro.contact_edges); the facets' overlap it replaced missed the
ratio-10 points at k v tau = 0.1 (-12 to -17 % at 4025635: a penalty on K + 4/3 G0 is hundreds of
times the relaxed contact stiffness, and the overlap of a straight facet on a convex crest shrinks as
the penalty stiffens); the edge-fitted fraction there is -2.4 % and -3.2 %. On the long tables the
coarse cylinder block misses its half-plane check at zeta >= 0.27.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "micro" / "reference_comparison.py"


def comparison():
    if "reference_comparison" in sys.modules:
        return sys.modules["reference_comparison"]
    spec = importlib.util.spec_from_file_location("reference_comparison", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def check_sinusoid(row):
    assert abs(row.friction_error) < 0.10
    assert abs(row.contact_error) < 0.10
    assert abs(row.pressure_error) < 0.01


def check_cylinder(row):
    assert abs(row.geometry_error) < 0.02
    assert abs(row.friction_error) < 0.10
    assert abs(row.pressure_error) < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("load_fraction", [0.25, 0.5])
def test_sinusoid_partial_contact_near_the_loss_peak(device, load_fraction):
    """E_glassy / E_relaxed = 3, k v tau = 1, p_mean 0.25 and 0.5 p*_relaxed, 64 elements per wavelength
    (measured at 666c24b and 4025635: mu -1.6 / -1.3 %, contact fraction -2.5 / -2.3 %)."""
    module = comparison()
    row = module.sinusoid_case(3.0, load_fraction, 1.0, device=device)
    module.print_sinusoid([row])
    check_sinusoid(row)


@pytest.mark.slow
def test_partial_contact_fraction_follows_neither_the_penalty_nor_the_bulk_modulus(device):
    """The long table's worst contact point: E_glassy / E_relaxed = 10 (K / G_relaxed = 497), k v tau = 0.1,
    p_mean 0.25 p*_relaxed. The contact fraction (edge-fitted, shoetrib.micro.contact_edges) within 10 % of
    the reference at penalty 1 and 2, and moved by less than 2 % (the issue's criterion) by the doubling.
    Measured: -2.4 % and -2.0 % (0.4 % apart); the facets' overlap, the former measure, was -16.7 % and
    -32.5 %; mu -4.2 % and -4.1 %."""
    module = comparison()
    rows = [module.sinusoid_case(10.0, 0.25, 0.1, device=device, options={"contact_penalty_scale": scale})
            for scale in (1.0, 2.0)]
    module.print_sinusoid(rows)
    for row in rows:
        check_sinusoid(row)
    assert abs(rows[1].fe_contact_fraction / rows[0].fe_contact_fraction - 1.0) < 0.02


@pytest.mark.slow
def test_cylinder_at_the_friction_peak(device):
    """E_glassy / E_relaxed = 10 at zeta = 0.1 (the peak of mu R / a0 lies at zeta = 0.135), coarse: block
    20 a0 long and 10 a0 thick (its finite-size effect on the reference: -1.1 %), 8 elements per a0."""
    module = comparison()
    row = module.cylinder_case(10.0, 0.1, elements_per_half_width=8, period_half_widths=20.0,
                               thickness_half_widths=10.0, device=device)
    module.print_cylinder([row])
    check_cylinder(row)  # measured at 4025635: mu R / a0 -6.1 % (on the block's own geometry -5.1 %)


@pytest.mark.long
@pytest.mark.parametrize("ratio", [3.0, 10.0])
@pytest.mark.parametrize("load_fraction", [0.25, 0.5])
@pytest.mark.parametrize("omega_tau", [0.1, 0.3, 1.0, 3.0])
def test_sinusoid_table(device, ratio, load_fraction, omega_tau):
    module = comparison()
    row = module.sinusoid_case(ratio, load_fraction, omega_tau, device=device)
    module.print_sinusoid([row])
    check_sinusoid(row)


CYLINDER_POINTS = [(10.0, 0.01), (10.0, 0.0675), (10.0, 0.135), (10.0, 0.27), (10.0, 1.0),
                   (3.0, 0.01), (3.0, 0.19), (3.0, 0.38), (3.0, 0.76)]  # as the example's table


@pytest.mark.long
@pytest.mark.parametrize("ratio, zeta", CYLINDER_POINTS)
def test_cylinder_table(device, ratio, zeta):
    module = comparison()
    elements, period, thickness = module.CYLINDER_BLOCKS["coarse"]
    row = module.cylinder_case(ratio, zeta, elements_per_half_width=elements, period_half_widths=period,
                               thickness_half_widths=thickness, device=device)
    module.print_cylinder([row])
    check_cylinder(row)


@pytest.mark.long
@pytest.mark.parametrize("ratio", [3.0, 10.0])
def test_cylinder_peak_position(device, ratio):
    """The FE's peak of mu R / a0 in zeta within 15 % of the reference's: parabola in log zeta through
    three FE points around the reference peak (zeta 0.135 at ratio 10, 0.38 at ratio 3)."""
    from reference.sliding_cylinder import friction_peak

    module = comparison()
    peak_zeta, _ = friction_peak(module.reference_material(ratio, 1e-4), relaxation_time=1e-4,
                                 elements_per_half_width=50)
    zetas = [peak_zeta / 2.0, peak_zeta, 2.0 * peak_zeta]
    elements, period, thickness = module.CYLINDER_BLOCKS["coarse"]
    rows = [module.cylinder_case(ratio, z, elements_per_half_width=elements, period_half_widths=period,
                                 thickness_half_widths=thickness, device=device) for z in zetas]
    module.print_cylinder(rows)
    import numpy as np

    log_zeta = np.log([r.zeta for r in rows])
    fit = np.polyfit(log_zeta, [r.fe_friction for r in rows], 2)
    fe_peak = math.exp(-fit[1] / (2.0 * fit[0]))
    print(f"ratio {ratio:.0f}: FE peak at zeta {fe_peak:.4f}, reference {peak_zeta:.4f} ({fe_peak / peak_zeta - 1:+.1%})")
    assert fit[0] < 0.0
    assert abs(fe_peak / peak_zeta - 1.0) < 0.15
