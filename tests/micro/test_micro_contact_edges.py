"""The edge-fitted contact length (shoetrib.micro.contact_edges) against closed forms, without the FE model.

Reference: the consistent nodal forces F_i = int p N_i dx of a Hertz pressure p0 sqrt(1 - x^2 / b^2)
(VALIDATION.md 2.2), integrated here by dense quadrature on hat functions of
spacing h, with the contact placed at several offsets against the nodes. The fit assumes only a
square-root edge, so its error is that of the Hertz pressure's departure from one over the last
two elements: measured +0.14 to +0.38 % at b/h = 5, +0.03 to +0.09 % at 10, +0.008 to +0.022 % at 20
(second order in h / b). The touching measure (every loaded node's tributary) errs by up to one
element per edge: up to +10 % at b/h = 5.
"""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.micro.contact_edges import edge_fitted_contact_length, edge_position


def hertz_nodal_forces(half_width, spacing, offset, *, periodic_length=0.0):
    """Nodes at offset + i h over +-3 b, their consistent forces of a unit-p0 Hertz pressure (N/m per Pa)."""
    nodes = np.arange(-3.0 * half_width, 3.0 * half_width + 0.5 * spacing, spacing) + offset
    fine = np.linspace(nodes[0] - spacing, nodes[-1] + spacing, 100_001)
    pressure = np.sqrt(np.clip(1.0 - (fine / half_width) ** 2, 0.0, None))  # p / p0 of the Hertz profile
    step = fine[1] - fine[0]
    forces = np.array([np.sum(pressure * np.clip(1.0 - np.abs(fine - x) / spacing, 0.0, None)) * step for x in nodes])
    right = np.arange(1, len(nodes) + 1)
    right[-1] = 0 if periodic_length > 0.0 else -1
    return nodes, forces, right


@pytest.mark.parametrize("elements_per_half_width, tolerance", [(5, 0.005), (10, 0.0015), (20, 0.0005)])
def test_the_fit_recovers_the_hertz_width_to_second_order(elements_per_half_width, tolerance):
    """Tolerances: 1.3x the largest error measured over the offsets (see the module docstring)."""
    half_width = 1.0
    spacing = half_width / elements_per_half_width
    errors = []
    for offset in np.linspace(0.0, spacing, 7)[:-1]:
        x, force, right = hertz_nodal_forces(half_width, spacing, offset)
        length = edge_fitted_contact_length(x, force, right, np.zeros(len(x)))
        errors.append(length / (2.0 * half_width) - 1.0)
    print(f"b/h {elements_per_half_width}: errors {min(errors):+.3%} .. {max(errors):+.3%}")
    assert max(abs(e) for e in errors) < tolerance


def test_edge_position_inverts_the_square_root_edge():
    """An edge exactly on the outer node (xi = 0) and one a half element beyond it, from the closed-form moments."""
    for xi in (-0.6, 0.0, 0.5, 0.95):
        x = np.array([-2.0, -1.0, 0.0, 1.0])
        fine = np.linspace(-3.0, 2.0, 200_001)
        pressure = np.sqrt(np.clip(xi - fine, 0.0, None))
        forces = [np.sum(pressure * np.clip(1.0 - np.abs(fine - node), 0.0, None)) for node in x]
        assert edge_position(forces[2] / forces[1]) == pytest.approx(xi, abs=2e-3)


def test_full_contact_on_a_periodic_block_is_its_whole_length_and_patches_add():
    """Every node loaded on a periodic bottom: the period. Two separate Hertz patches: the sum of their widths."""
    x = np.linspace(0.0, 1.0, 10, endpoint=False)
    right = np.roll(np.arange(10), -1)
    assert edge_fitted_contact_length(x, np.ones(10), right, np.zeros(10), period=1.0) == pytest.approx(1.0)
    spacing = 0.1
    x1, f1, _ = hertz_nodal_forces(1.0, spacing, 0.03)
    x2, f2, _ = hertz_nodal_forces(0.5, spacing, 0.0)
    x = np.concatenate([x1, x2 + 10.0])
    force = np.concatenate([f1, f2])
    right = np.arange(1, len(x) + 1)
    right[-1] = -1
    length = edge_fitted_contact_length(x, force, right, np.zeros(len(x)))
    assert length == pytest.approx(3.0, rel=0.01)
