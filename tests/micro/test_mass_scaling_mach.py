"""Mass scaling from the sliding speed (shoetrib.micro.mass_scaling): the density it sets gives the
stated Mach number, and the friction it gives does not depend on it (inertia enters as Mach^2).

The friction check is the full-contact sinusoid of test_micro_sinusoid.py at omega tau = 1 (its
closed form is the independent reference): at Mach 0.05 and 0.025 the inertial stresses are 0.25 % and
0.06 % of the elastic ones, so the COF may differ by no more than 0.5 % between the two (measured
below 0.1 %), and each stays within 5 % of the closed form (measured about -3 % at 16 elements per
wavelength, the mesh error of that test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference import viscoelastic_sinusoid as closed_form
from shoetrib.foundation.errors import InputError
from shoetrib.micro import SolverOptions, graded_lines, run_micro_2d, sinusoid_floor, structured_block_mesh
from shoetrib.micro.mass_scaling import mach_limited_time_step
from shoetrib.micro.model import build_model
from shoetrib.materials.prony import MaterialProny

LONG_TERM, ARM, TAU = 1e6, 9e6, 1e-4  # Pa, Pa, s
WAVELENGTH = 100e-6                   # m
AMPLITUDE = 0.1 * WAVELENGTH / (2.0 * math.pi)
PRESSURE = 3e6                        # Pa
SPEED = 1.0 / (2.0 * math.pi / WAVELENGTH * TAU)  # omega tau = 1


def material():
    return MaterialProny([ARM], [TAU], long_term_shear_modulus_pa=LONG_TERM, poisson_ratio=0.49,
                         density_kg_m3=1000.0)


def problem(cells=16):
    element = WAVELENGTH / cells
    mesh = structured_block_mesh(np.linspace(0.0, WAVELENGTH, cells + 1),
                                 graded_lines(0.5 * WAVELENGTH, element, 1.2), periodic=True)
    return mesh, sinusoid_floor(WAVELENGTH, AMPLITUDE, mean_height=-1.02 * AMPLITUDE)


def test_the_scaled_density_gives_the_stated_mach_number():
    mesh, floor = problem()
    law = material()
    mach = 0.05
    step = mach_limited_time_step(mesh, law, floor, SPEED, mach)
    model = build_model(mesh, law, floor, options=SolverOptions(mass_scaling_time_step=step))
    densest = float(model.element_density.numpy().max())
    realised = SPEED / math.sqrt(LONG_TERM / densest)
    # The densest (bottom) element sits within 2 % of the target density, hourglass and penalty
    # frequencies included: its Mach number within 1 % of the stated one.
    assert realised == pytest.approx(mach, rel=0.01)
    assert model.time_step == pytest.approx(step, rel=1e-6)
    # At 5 m/s the physical shear wave speed (31.6 m/s) is already below v / Mach: no scaling.
    assert mach_limited_time_step(mesh, law, floor, 5.0, mach) is None


def test_bad_mach_numbers_are_refused():
    mesh, floor = problem()
    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(InputError, match="mass_scaling_mach"):
            mach_limited_time_step(mesh, material(), floor, SPEED, bad)


def test_friction_does_not_depend_on_the_mach_number(device):
    mesh, floor = problem()
    law = material()
    cof = {}
    for mach in (0.05, 0.025):
        options = SolverOptions(mass_scaling_time_step=mach_limited_time_step(mesh, law, floor, SPEED, mach))
        result = run_micro_2d(mesh, law, floor, pressure=PRESSURE, sliding_speed=SPEED, steady_skip_time=5.0 * TAU,
                              options=options, device=device)
        shear = lambda omega: closed_form.standard_linear_solid_shear_modulus(omega, LONG_TERM, ARM, TAU)  # noqa: E731
        expected = closed_form.hysteresis_friction_coefficient(SPEED, WAVELENGTH, AMPLITUDE, result.mean_pressure,
                                                               shear, law.bulk_modulus, 0.5 * WAVELENGTH)
        cof[mach] = result.coefficient_of_friction
        print(f"Mach {mach}: step {result.time_step:.3e} s, {result.step_count} steps, added mass "
              f"{result.added_mass_fraction:.1f}, COF {cof[mach]:.5e} vs closed form {float(expected):.5e}")
        assert cof[mach] == pytest.approx(float(expected), rel=0.05)
    assert cof[0.05] == pytest.approx(cof[0.025], rel=0.005)
