"""The generalized Maxwell solid, G(t) = G_inf + sum G_m exp(-t/tau_m), on a compressible Neo-Hookean base.

The law the `prony` material plugin registers (with its parameter checks), and the base of every law
that is a Prony series: elastic, standard linear solid, master curve, and the per-run band cut
(shoetrib.materials.material_band). It lives in the core because the material band and the benchmarks
build Prony series themselves; the plugin registers it like any other law.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from shoetrib.kernels.viscoelastic import (HISTORY_SLOTS, MAX_MAXWELL_TERMS, MaxwellMaterial, maxwell_cauchy_stress,
                                           maxwell_dissipation_rate, maxwell_free_energy_density, vec8)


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
