"""The `prony` material law: generalized Maxwell solid, G(t) = G_inf + sum_m G_m exp(-t/tau_m).

The law itself is the core's `MaterialProny` (public in shoetrib.api); this module checks its parameters
and registers it."""

from __future__ import annotations

from typing import Sequence

from shoetrib.api import MAX_MAXWELL_TERMS, MaterialLawRecord, MaterialProny, Parameter, ParameterError

from .parameters import (
    DENSITY,
    POISSON_RATIO,
    check_each_within,
    check_poisson_ratio_and_density,
    check_within,
)

SHEAR_MODULI = Parameter("shear_moduli", "MPa", "Prony shear moduli G_m (1 to 8 terms)", bounds=(0.0, 1e5),
                         length=0, free=True)
RELAXATION_TIMES = Parameter("relaxation_times", "s", "relaxation times tau_m, one per modulus",
                             bounds=(1e-12, 1e30), length=0, required=False)
TAU1 = Parameter("tau1", "s", "first relaxation time; the others are tau_m = 10^-(m-1) tau_1 (Eq. 3-1)",
                 bounds=(1e-9, 1e30), required=False)
LONG_TERM_SHEAR_MODULUS = Parameter("long_term_shear_modulus", "MPa", "equilibrium shear modulus G_inf",
                                    default=0.0, bounds=(0.0, 1e5))


def make_prony(*, shear_moduli: Sequence[float], relaxation_times: Sequence[float] | None = None,
               tau1: float | None = None, long_term_shear_modulus: float = 0.0,
               poisson_ratio: float = 0.499, density: float = 1200.0) -> MaterialProny:
    """The `prony` factory: SI keyword values (Pa, s, kg/m^3), checked for range and consistency."""
    moduli = check_each_within(SHEAR_MODULI, shear_moduli)
    if not 1 <= len(moduli) <= MAX_MAXWELL_TERMS:
        raise ParameterError("wrong number of terms", key=SHEAR_MODULI.key, value=len(moduli),
                             valid=f"1 to {MAX_MAXWELL_TERMS} terms")
    if not any(g > 0.0 for g in moduli):
        raise ParameterError("all Prony moduli are zero", key=SHEAR_MODULI.key, value=moduli,
                             valid="at least one positive term (use law = 'elastic' for an elastic solid)")
    if (relaxation_times is None) == (tau1 is None):
        raise ParameterError(f"give exactly one of {RELAXATION_TIMES.key} and {TAU1.key}", key=RELAXATION_TIMES.key,
                             valid=f"{RELAXATION_TIMES.key} = [...] or {TAU1.key} = value, not both")
    if tau1 is not None:
        times = [check_within(TAU1, tau1) * 10.0 ** -m for m in range(len(moduli))]
    else:
        times = check_each_within(RELAXATION_TIMES, relaxation_times)
        if len(times) != len(moduli):
            raise ParameterError("one relaxation time per shear modulus", key=RELAXATION_TIMES.key,
                                 value=len(times), valid=f"{len(moduli)} values")
    long_term = check_within(LONG_TERM_SHEAR_MODULUS, long_term_shear_modulus)
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    return MaterialProny(moduli, times, long_term_shear_modulus_pa=long_term, poisson_ratio=poisson_ratio,
                         density_kg_m3=density)


RECORD = MaterialLawRecord(
    name="prony",
    description="generalized Maxwell solid, G(t) = G_inf + sum G_m exp(-t/tau_m), finite strain (Simo type)",
    parameters=(SHEAR_MODULI, RELAXATION_TIMES, TAU1, LONG_TERM_SHEAR_MODULUS, POISSON_RATIO, DENSITY),
    factory=make_prony,
)
