"""The `prony` material law: generalized Maxwell solid, G(t) = G_inf + sum_m G_m exp(-t/tau_m)."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from shoetrib.api import (HISTORY_SLOTS, MAX_MAXWELL_TERMS, MaterialLawRecord, MaxwellMaterial, Parameter,
                          ParameterError, maxwell_cauchy_stress, maxwell_dissipation_rate, maxwell_free_energy_density,
                          vec8)

from .parameters import (
    DENSITY,
    POISSON_RATIO,
    check_each_within,
    check_poisson_ratio_and_density,
    check_within,
)


class MaterialProny:
    """A generalized Maxwell solid on a compressible Neo-Hookean base (Warp law in kernels.viscoelastic).

    shear_moduli_pa: G_m, Pa. relaxation_times_s: tau_m, s. long_term_shear_modulus_pa: G_inf, Pa.
    Values are trusted here; the registered factory checks them. Zero-modulus terms are kept in
    the closed forms and left out of the Warp struct, where they would only cost time.
    """

    name = "prony"

    def __init__(self, shear_moduli_pa: Sequence[float], relaxation_times_s: Sequence[float], *,
                 long_term_shear_modulus_pa: float = 0.0, poisson_ratio: float = 0.499,
                 density_kg_m3: float = 1200.0, bulk_modulus_pa: float | None = None):
        self.shear_moduli_pa = np.asarray(shear_moduli_pa, dtype=float)
        self.relaxation_times_s = np.asarray(relaxation_times_s, dtype=float)
        self._long_term_shear_modulus = float(long_term_shear_modulus_pa)
        self._poisson_ratio = float(poisson_ratio)
        self._density = float(density_kg_m3)
        self._bulk_modulus = None if bulk_modulus_pa is None else float(bulk_modulus_pa)

    @property
    def poisson_ratio(self) -> float:
        return self._poisson_ratio

    @property
    def density(self) -> float:
        """Mass density, kg/m^3."""
        return self._density

    @property
    def long_term_shear_modulus(self) -> float:
        """G_inf, Pa."""
        return self._long_term_shear_modulus

    @property
    def instantaneous_shear_modulus(self) -> float:
        """G_0 = G_inf + sum G_m, Pa."""
        return self._long_term_shear_modulus + float(self.shear_moduli_pa.sum())

    @property
    def bulk_modulus(self) -> float:
        """K, Pa: the one given, else 2 G_0 (1 + nu) / (3 (1 - 2 nu)) (the dissertation's form: the
        instantaneous modulus of a relaxation test, a few MPa, at nu = 0.499 gives about 1-2 GPa)."""
        if self._bulk_modulus is not None:
            return self._bulk_modulus
        nu = self._poisson_ratio
        return 2.0 * self.instantaneous_shear_modulus * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu))

    @property
    def youngs_modulus_instantaneous(self) -> float:
        """E_0 = 2 G_0 (1 + nu), Pa."""
        return 2.0 * self.instantaneous_shear_modulus * (1.0 + self._poisson_ratio)

    def relaxation_modulus(self, t_s: Any) -> np.ndarray:
        """G(t) = G_inf + sum G_m exp(-t/tau_m), Pa."""
        t = np.asarray(t_s, dtype=float)[..., None]
        return self._long_term_shear_modulus + (self.shear_moduli_pa * np.exp(-t / self.relaxation_times_s)).sum(-1)

    def complex_modulus(self, omega_rad_s: Any) -> np.ndarray:
        """G*(w) = G_inf + sum G_m i w tau_m / (1 + i w tau_m), Pa."""
        iwt = 1j * np.asarray(omega_rad_s, dtype=float)[..., None] * self.relaxation_times_s
        return self._long_term_shear_modulus + (self.shear_moduli_pa * iwt / (1.0 + iwt)).sum(-1)

    warp_struct_type = MaxwellMaterial
    warp_stress = maxwell_cauchy_stress
    warp_free_energy = maxwell_free_energy_density
    warp_dissipation_rate = maxwell_dissipation_rate
    history_slots = HISTORY_SLOTS

    def warp_material(self) -> MaxwellMaterial:
        active = self.shear_moduli_pa > 0.0
        moduli = np.zeros(MAX_MAXWELL_TERMS)
        times = np.ones(MAX_MAXWELL_TERMS)  # unused slots stay finite
        moduli[: active.sum()] = self.shear_moduli_pa[active]
        times[: active.sum()] = self.relaxation_times_s[active]
        material = MaxwellMaterial()
        material.long_term_shear_modulus = self._long_term_shear_modulus
        material.bulk_modulus = self.bulk_modulus
        material.term_count = int(active.sum())
        material.shear_moduli = vec8(*moduli)
        material.relaxation_times = vec8(*times)
        return material

    def describe(self) -> dict[str, Any]:
        return {
            "law": self.name,
            "shear_moduli_pa": self.shear_moduli_pa.tolist(),
            "relaxation_times_s": self.relaxation_times_s.tolist(),
            "long_term_shear_modulus_pa": self._long_term_shear_modulus,
            "instantaneous_shear_modulus_pa": self.instantaneous_shear_modulus,
            "bulk_modulus_pa": self.bulk_modulus,
            "poisson_ratio": self._poisson_ratio,
            "density_kg_m3": self._density,
        }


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
