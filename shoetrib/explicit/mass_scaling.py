"""Mass scaling chosen from the sliding speed: the largest density that keeps a micro run (2-D or 3-D)
quasi-static.

Steady sliding of a viscoelastic block over a rigid floor has two time scales besides the material's:
the time a floor wavelength takes to pass, lambda / v, and the time a shear wave takes to cross it,
lambda / c_s. Their ratio, the Mach number v / c_s, is the only way inertia enters the steady state,
and it enters squared (the inertial stresses are rho v^2 against the elastic G: rho v^2 / G = (v / c_s)^2).
The explicit step, though, follows the bulk wave speed c_p of the smallest element, which for a
nearly incompressible rubber is many times c_s, and c_s itself is many times v at walking speeds.

So the density can be raised, in the elements whose stable step is the shortest, until the sliding
speed is a stated fraction `mach` of their shear wave speed, with the shear modulus taken as the
law's long-term one (the softest it shows in the run, so the slowest shear wave: the bound is
conservative). At mach = 0.05 the inertial stresses are 0.25 % of the elastic ones. Raising every
relaxation time and lowering the speed by one factor (so that k v tau is kept) is the same
transformation seen from the material's side; scaling the mass keeps the user's speed and material.

The step this gives is passed as the options' mass_scaling_time_step (shoetrib.micro.options.SolverOptions,
shoetrib.solid3d.options.Solid3DOptions): the model then raises the density of each element whose stable
step is below it (hourglass and penalty frequencies included) and reports the added mass fraction.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from shoetrib.foundation.errors import InputError


def mach_step(material, sliding_speed: float, mach: float, *, shortest_element_m: float, options,
              densest_density_at: Callable[[float], float]) -> float | None:
    """s: the Mach-limited mass-scaling step of a model (2-D or 3-D) whose smallest element's
    characteristic length is `shortest_element_m` (m); `densest_density_at(step)` builds the model at
    that target step and returns its largest element density (kg/m^3). `options` gives the time step
    safety and the linear bulk viscosity. None where the physical density is already heavy enough.

    A first guess takes the smallest element's bulk-wave step (its characteristic length over
    q + sqrt(q^2 + c_p^2), q the linear bulk viscosity times c_p) at the target density. The model adds
    the hourglass and contact-penalty frequencies of the bottom elements, which raise their density
    further, so the step is then corrected on the model's own densest element (the step goes as the
    square root of the density) until that element is within 2 % of the target, from below in Mach."""
    if not 0.0 < mach < 1.0:
        raise InputError("the mass-scaling Mach number must be a fraction of the shear wave speed",
                         key="mass_scaling_mach", value=mach, valid="0 < mach < 1 (0.05: inertia 0.25 %)")
    if sliding_speed <= 0.0:
        raise InputError("Mach-limited mass scaling needs a sliding speed", key="sliding_speed",
                         value=sliding_speed, valid="> 0 m/s")
    shear_modulus = float(material.long_term_shear_modulus)
    if shear_modulus <= 0.0:
        raise InputError("Mach-limited mass scaling needs a long-term shear modulus", key="material",
                         value=shear_modulus, valid="G_inf > 0 Pa")
    density = shear_modulus * (mach / sliding_speed) ** 2
    if density <= float(material.density):
        return None
    wave_modulus = float(material.bulk_modulus) + 4.0 / 3.0 * float(material.instantaneous_shear_modulus)
    wave_speed = math.sqrt(wave_modulus / density)
    q = options.linear_viscosity * wave_speed
    step = options.time_step_safety * shortest_element_m / (q + math.sqrt(q * q + wave_speed * wave_speed))
    for _ in range(4):
        densest = densest_density_at(step)
        if densest <= density * 1.02:
            break
        step *= math.sqrt(density / densest) / 1.01
    return step
