"""Steady viscoelastic sliding in full contact over a rigid sinusoid against the closed form.

Closed form (tests/reference/viscoelastic_sinusoid.py, VALIDATION.md 1.1-1.2):
mu(v) = (k Delta)^2 Im[E(w)/(1 - nu(w)^2) S(kd, nu(w))] / (4 p_mean) at w = k v, with the exact
correspondence form 4G(3K + G)/(3K + 4G) of the plane-strain modulus and the bonded-layer factor S
(the block's top is the rigid plate). Standard linear solid G_inf = 1 MPa, G_1 = 9 MPa, tau = 1e-4 s;
K from nu = 0.49 at the glassy modulus. One wavelength lambda = 100 um, periodic; layer d = lambda / 2
(kd = pi, S = 1.10); k Delta = 0.1; p_mean = 3 MPa, above the full-contact pressure at every speed.

Mass scaling to a 3e-8 s step (density x ~100 at the surface) keeps the runs cheap: the motion is
quasi-static, the fastest speed (0.48 m/s) stays below a fifth of the slowest scaled shear-wave speed
and the excitation frequency k v below a tenth of the layer's first resonance; an unscaled run at the
fastest speed (ten times the steps) gives the same COF to 0.3 %.
Tolerances: COF within 10 % at each speed (measured errors ~1 %, of second order in the element size:
the test checks the rate), the speed of the friction peak within 15 %, energy account within 2 %.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from reference import viscoelastic_sinusoid as closed_form
from shoetrib.micro import SolverOptions, graded_lines, run_micro_2d, sinusoid_floor, structured_block_mesh
from shoetrib.materials.prony import MaterialProny

LONG_TERM, ARM, TAU = 1e6, 9e6, 1e-4  # Pa, Pa, s
WAVELENGTH = 100e-6                   # m
WAVENUMBER = 2.0 * math.pi / WAVELENGTH
AMPLITUDE = 0.1 / WAVENUMBER          # m, k Delta = 0.1
THICKNESS = 0.5 * WAVELENGTH          # m
PRESSURE = 3e6                        # Pa
MASS_SCALING_STEP = 3e-8              # s


def shear_modulus(omega):
    return closed_form.standard_linear_solid_shear_modulus(omega, LONG_TERM, ARM, TAU)


def material():
    return MaterialProny([ARM], [TAU], long_term_shear_modulus_pa=LONG_TERM, poisson_ratio=0.49,
                         density_kg_m3=1000.0)


@functools.lru_cache(maxsize=None)
def slide(omega_tau, cells, device):
    law = material()
    speed = omega_tau / (WAVENUMBER * TAU)
    element = WAVELENGTH / cells
    mesh = structured_block_mesh(np.linspace(0.0, WAVELENGTH, cells + 1), graded_lines(THICKNESS, element, 1.2),
                                 periodic=True)
    floor = sinusoid_floor(WAVELENGTH, AMPLITUDE, mean_height=-1.02 * AMPLITUDE)
    result = run_micro_2d(mesh, law, floor, pressure=PRESSURE, sliding_speed=speed, steady_skip_time=5.0 * TAU,
                          options=SolverOptions(mass_scaling_time_step=MASS_SCALING_STEP), device=device)
    expected = closed_form.hysteresis_friction_coefficient(speed, WAVELENGTH, AMPLITUDE, result.mean_pressure,
                                                           shear_modulus, law.bulk_modulus, THICKNESS)
    full_contact = closed_form.full_contact_pressure(speed, WAVELENGTH, AMPLITUDE, shear_modulus, law.bulk_modulus,
                                                     THICKNESS)
    assert result.mean_pressure > 1.2 * full_contact
    assert result.contact_area == pytest.approx(WAVELENGTH, rel=0.01)  # full contact
    return speed, result, float(expected)


@pytest.mark.slow
def test_hysteresis_friction_follows_the_closed_form_across_the_loss_peak(device):
    omega_taus = [1.0 / 3.0, 0.6, 1.0, 1.0 / 0.6, 3.0]
    speeds, measured, expected = [], [], []
    for omega_tau in omega_taus:
        speed, result, mu = slide(omega_tau, 32, device)
        error = result.coefficient_of_friction / mu - 1.0
        energy = result.energy
        print(f"w tau={omega_tau:.3f} v={speed:.4f} m/s: COF {result.coefficient_of_friction:.5e} vs {mu:.5e} "
              f"({error:+.2%}); closure {energy.closure_error:.2e}; KE/IE {energy.kinetic_to_internal_ratio:.2e}; "
              f"hourglass/free {energy.hourglass_energy / energy.free_energy:.2e}; bulk viscous/viscous "
              f"{energy.bulk_viscous_dissipation / energy.viscous_dissipation:.2e}; {result.step_count} steps, "
              f"{result.wall_time:.1f} s")
        assert abs(error) < 0.10
        assert energy.closure_error < 0.02
        speeds.append(speed)
        measured.append(result.coefficient_of_friction)
        expected.append(mu)

    # Peak speed: vertex of the parabola through the three central points in log(speed).
    log_speed = np.log(speeds[1:4])
    vertex = math.exp(-np.polyfit(log_speed, measured[1:4], 2)[1] / (2.0 * np.polyfit(log_speed, measured[1:4], 2)[0]))
    peak = closed_form.peak_speed(WAVELENGTH, shear_modulus, material().bulk_modulus, THICKNESS)
    print(f"peak speed {vertex:.4f} m/s vs closed form {peak:.4f} m/s ({vertex / peak - 1.0:+.2%}; tolerance 15 %)")
    assert abs(vertex / peak - 1.0) < 0.15
    assert measured[2] > max(measured[0], measured[4])


@pytest.mark.slow
def test_hysteresis_friction_converges_at_second_order_in_the_element_size(device):
    _, coarse, mu = slide(1.0, 16, device)
    _, fine, _ = slide(1.0, 32, device)
    coarse_error = coarse.coefficient_of_friction / mu - 1.0
    fine_error = fine.coefficient_of_friction / mu - 1.0
    rate = math.log2(abs(coarse_error) / abs(fine_error))
    print(f"COF error with 16 / 32 elements per wavelength: {coarse_error:+.2%} / {fine_error:+.2%}, rate {rate:.2f}")
    assert rate > 1.5
