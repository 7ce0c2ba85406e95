"""Plane-strain Hertz: a rigid cylinder (floor z_f = -x^2 / 2R) pressed into an elastic block.

Closed form (tests/reference/hertz.py, VALIDATION.md 2.2): b = sqrt(4 P' R / (pi E*)),
p0 = sqrt(P' E* / (pi R)), evaluated at the normal force P' the floor actually carries. Tolerance 5 %
on both (the block is 20 b wide and 10 b deep on a rigid top, not a half-plane; 10 elements span b).
b comes from the second moment of the nodal contact forces (b = 2 sqrt(<x^2>) for the elliptical
distribution), p0 from the nodal pressure at the centre node; both are averaged over 3000 steps of
hold, because the elastic block keeps ringing under load control by a few per cent.
"""

from __future__ import annotations

import numpy as np
import pytest

from reference import hertz
from shoetrib.micro import (
    MicroSolver2D,
    SolverOptions,
    centred_lines,
    cylinder_floor,
    graded_lines,
    load_to_pressure,
    structured_block_mesh,
)
from shoetrib.micro.driver import solver_edge_fitted_length
from shoetrib.plugins.materials.elastic import MaterialElastic

RADIUS = 1e-3             # m
TARGET_HALF_WIDTH = 50e-6  # m: b / R = 0.05, a small load
ELEMENT = 5e-6            # m, at the contact
SHEAR_MODULUS = 1e6       # Pa


def loaded_cylinder(device, poisson_ratio, options=SolverOptions()):
    """(solver held at the Hertz load of TARGET_HALF_WIDTH, plane-strain contact modulus, load in N/m)."""
    youngs = 2.0 * SHEAR_MODULUS * (1.0 + poisson_ratio)
    modulus = hertz.contact_modulus(youngs, poisson_ratio)
    load = np.pi * modulus * TARGET_HALF_WIDTH ** 2 / (4.0 * RADIUS)  # N/m
    mesh = structured_block_mesh(centred_lines(0.5e-3, 75e-6, ELEMENT, 1.15), graded_lines(0.5e-3, ELEMENT, 1.15))
    material = MaterialElastic(youngs, poisson_ratio=poisson_ratio, density_kg_m3=1000.0)
    floor = cylinder_floor(RADIUS, 1e-3, ELEMENT / 4.0)
    solver = MicroSolver2D(mesh, material, floor, options=options, device=device)
    load_to_pressure(solver, load / mesh.width, approach_speed=0.05)
    return solver, modulus, load


def hertz_errors(device, poisson_ratio):
    solver, modulus, load = loaded_cylinder(device, poisson_ratio)
    pressures = []
    for _ in range(10):
        solver.advance(300)
        x, p = solver.contact_pressure()
        pressures.append(p)
    pressure = np.mean(pressures, axis=0)
    force = pressure * solver.model.contact_reference_length.numpy()
    normal_force = float(force.sum())
    b = hertz.half_width_from_second_moment(x, force)
    b_exact = hertz.half_width(normal_force, RADIUS, modulus)
    p0_exact = hertz.peak_pressure(normal_force, RADIUS, modulus)
    p0 = float(pressure[np.argmin(np.abs(x))])
    errors = (b / b_exact - 1.0, p0 / p0_exact - 1.0)
    print(f"Hertz nu={poisson_ratio}: P'={normal_force:.4f} N/m (target {load:.4f}), b {b * 1e6:.2f} um vs "
          f"{b_exact * 1e6:.2f} um ({errors[0]:+.2%}), p0 {p0:.4e} Pa vs {p0_exact:.4e} Pa ({errors[1]:+.2%})")
    assert normal_force == pytest.approx(load, rel=0.05)
    return errors


def test_hertz_half_width_and_peak_pressure(device):
    b_error, p0_error = hertz_errors(device, 0.49)
    assert abs(b_error) < 0.05
    assert abs(p0_error) < 0.05


@pytest.mark.slow
def test_hertz_nearly_incompressible_does_not_lock(device):
    """nu = 0.499 (K = 500 G): one-point integration keeps the contact as soft as the closed form says."""
    b_error, p0_error = hertz_errors(device, 0.499)
    assert abs(b_error) < 0.05
    assert abs(p0_error) < 0.05


def contact_length_errors(device, poisson_ratio, penalty_scale):
    """(edge-fitted, overlap) contact length against 2 b of Hertz at the carried load, 10 elements per b."""
    solver, modulus, load = loaded_cylinder(device, poisson_ratio, SolverOptions(contact_penalty_scale=penalty_scale))
    fitted, overlap, forces = [], [], []
    for _ in range(10):
        solver.advance(300)
        fitted.append(solver_edge_fitted_length(solver))
        overlap.append(float(solver.contacts.facet_length.numpy().sum()))
        forces.append(float(solver.contacts.node_forces()[:, 1].sum()))
    width = 2.0 * hertz.half_width(float(np.mean(forces)), RADIUS, modulus)
    errors = (float(np.mean(fitted)) / width - 1.0, float(np.mean(overlap)) / width - 1.0)
    print(f"nu {poisson_ratio}, penalty {penalty_scale}: edge-fitted {errors[0]:+.2%}, overlap {errors[1]:+.2%} "
          f"of 2b = {width * 1e6:.2f} um")
    return errors


def test_edge_fitted_contact_length_follows_neither_the_penalty_nor_the_bulk_modulus(device):
    """nu = 0.499: the penalty on K + 4/3 G0 is 125 times the contact modulus over the element, and the
    facets' overlap is -31 % / -44 % of 2b at penalty 1 / 2 (a straight facet touches the arc at a
    point as the penalty stiffens). The edge-fitted length (shoetrib.micro.contact_edges) is within
    3 % of 2b (measured -1.0 % / -0.9 %; the block is 20 b wide and 10 b deep on a rigid top, not a
    half-plane) and moves by less than 2 % (the issue's criterion) when the penalty doubles (measured 0.1 %)."""
    fitted_single, overlap_single = contact_length_errors(device, 0.499, 1.0)
    fitted_double, overlap_double = contact_length_errors(device, 0.499, 2.0)
    assert abs(fitted_single) < 0.03 and abs(fitted_double) < 0.03
    assert abs((1.0 + fitted_double) / (1.0 + fitted_single) - 1.0) < 0.02
    assert overlap_double < overlap_single < -0.2  # the overlap is the penalty's own quantity here
