"""How well a 2-D micro run's mesh resolved its contact: the edge-fitted contact's patch count and its
elements per contact half-width (shoetrib.micro.contact_edges), and the run's flag (shoetrib.micro.driver).

Reference: the consistent nodal forces of exact Hertz pressures (test_micro_contact_edges), whose half-width
b and node spacing h are known: the elements per half-width must be b / h. The fit's own length error is
below 0.4 % from 5 elements per half-width (test_micro_contact_edges), so 10 % is loose for the fit and
tight enough to catch a wrong element size (a graded or a whole-bottom mean) or a wrong patch count
(a factor 2).
"""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.micro import SolverOptions, run_micro_2d
from shoetrib.micro.contact_edges import edge_fitted_contact
from shoetrib.micro.resolution import RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH
from test_micro_contact_edges import hertz_nodal_forces
from test_micro_driver import SPEED, sawtooth_case


def _contact(x, force, *, period=0.0):
    right = np.arange(1, len(x) + 1)
    right[-1] = 0 if period > 0.0 else -1
    return edge_fitted_contact(x, force, right, np.zeros(len(x)), period)


@pytest.mark.parametrize("elements_per_half_width", [2, 5, 10])
def test_one_hertz_patch_spans_b_over_h_elements(elements_per_half_width):
    """Tolerance 10 % of b / h (see the module docstring); the offsets place the edges anywhere between nodes."""
    for offset in np.linspace(0.0, 0.1, 4)[:-1]:
        spacing = 0.1
        x, force, _ = hertz_nodal_forces(elements_per_half_width * spacing, spacing, offset * spacing)
        contact = _contact(x, force)
        assert contact.patches == 1 and not contact.full
        assert contact.element_size == pytest.approx(spacing, rel=1e-9)
        assert contact.elements_per_half_width == pytest.approx(elements_per_half_width, rel=0.10)


def test_two_hertz_patches_are_counted_and_their_mean_half_width_measured():
    """b = 1 and 0.5 at h = 0.1: two patches, mean half-width 0.75, so 7.5 elements (10 %)."""
    spacing = 0.1
    x1, f1, _ = hertz_nodal_forces(1.0, spacing, 0.03)
    x2, f2, _ = hertz_nodal_forces(0.5, spacing, 0.0)
    contact = _contact(np.concatenate([x1, x2 + 10.0]), np.concatenate([f1, f2]))
    assert contact.patches == 2
    assert contact.elements_per_half_width == pytest.approx(7.5, rel=0.10)


def test_a_mesh_graded_away_from_the_contact_is_measured_where_it_touches():
    """Nodes 0.1 apart over the contact (b = 1), 0.4 apart outside it: b / h = 10, not b over the mean spacing."""
    inner = np.arange(-1.5, 1.5 + 1e-9, 0.1)
    x = np.concatenate([np.arange(-5.5, -1.5, 0.4), inner, np.arange(1.9, 5.6, 0.4)])
    fine = np.linspace(-1.0, 1.0, 200_001)
    pressure = np.sqrt(1.0 - fine ** 2)
    force = np.zeros(len(x))
    for i in range(1, len(x) - 1):  # consistent forces on the hat functions of the nonuniform nodes
        hat = np.interp(fine, x[i - 1:i + 2], [0.0, 1.0, 0.0])
        force[i] = np.sum(pressure * hat) * (fine[1] - fine[0])
    contact = _contact(x, force)
    assert contact.patches == 1
    assert contact.elements_per_half_width == pytest.approx(10.0, rel=0.10)


def test_full_contact_on_a_periodic_block_has_no_edges():
    x = np.linspace(0.0, 1.0, 10, endpoint=False)
    contact = _contact(x, np.ones(10), period=1.0)
    assert contact.full and contact.patches == 1
    assert contact.length == pytest.approx(1.0)
    assert contact.elements_per_half_width == pytest.approx(5.0)


@pytest.mark.parametrize("pressure, resolved", [(0.5e6, False), (2e6, True)])
def test_a_run_on_few_contact_elements_is_flagged_and_a_resolved_one_is_not(device, pressure, resolved):
    """The sharp sawtooth of test_micro_driver, 24 elements per period: at 0.5 MPa only the tips touch
    (A_c / A_nom 0.15, measured 1.4 / 1.8 elements per half-width, min / mean), at 2 MPa more than half of
    it does (0.56, measured 6.3 / 6.8). The flag follows the mean against the threshold, and the mean
    agrees with the run's own area: A_c / 2 / patches over the element size (5 %: a mean of ratios
    against a ratio of means)."""
    mesh, material, floor, tau = sawtooth_case()
    result = run_micro_2d(mesh, material, floor, pressure=pressure, sliding_speed=SPEED,
                          steady_skip_time=3.0 * tau, options=SolverOptions(mass_scaling_time_step=5e-8),
                          device=device)
    print(f"{pressure / 1e6:g} MPa: A_c/A_nom {result.contact_area / result.nominal_area:.3f}, elements per "
          f"half-width {result.contact_elements_per_half_width_min:.2f} / "
          f"{result.contact_elements_per_half_width_mean:.2f} (min / mean), patches {result.contact_patches_mean:.2f}")
    assert result.contact_resolved is resolved
    assert (result.contact_elements_per_half_width_mean >= RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH) is resolved
    assert not result.full_contact
    assert result.contact_elements_per_half_width_min <= result.contact_elements_per_half_width_mean
    element = floor.period / 24
    expected = result.contact_area / (2.0 * result.contact_patches_mean) / element
    assert result.contact_elements_per_half_width_mean == pytest.approx(expected, rel=0.05)
