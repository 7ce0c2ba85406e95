"""The `elastic` and `shore-a` material laws: a Neo-Hookean solid from Young's modulus or hardness."""

from __future__ import annotations

from typing import Any

import numpy as np

from shoetrib.api import MaterialLawRecord, MaterialProny, Parameter

from .parameters import DENSITY, POISSON_RATIO, check_poisson_ratio_and_density, check_within


def gent_youngs_modulus_pa(hardness_shore_a: Any) -> np.ndarray:
    """Gent (1958): E[MPa] = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S)); returns Pa.

    An empirical quasi-static modulus (indentation over about 1-15 s).
    """
    s = np.asarray(hardness_shore_a, dtype=float)
    return 1e6 * 0.0981 * (56.0 + 7.62336 * s) / (0.137505 * (254.0 - 2.54 * s))


class MaterialElastic(MaterialProny):
    """A compressible Neo-Hookean solid: G = E / (2 (1 + nu)), K from G and nu. youngs_modulus_pa in Pa."""

    name = "elastic"

    def __init__(self, youngs_modulus_pa: float, *, poisson_ratio: float = 0.499, density_kg_m3: float = 1200.0):
        shear_modulus = youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio))
        super().__init__([], [], long_term_shear_modulus_pa=shear_modulus, poisson_ratio=poisson_ratio,
                         density_kg_m3=density_kg_m3)
        self.youngs_modulus_pa = float(youngs_modulus_pa)

    def relaxation_modulus(self, t_s: Any) -> np.ndarray:
        """G(t) = G, constant, Pa."""
        return np.full(np.shape(t_s), self.long_term_shear_modulus)

    def complex_modulus(self, omega_rad_s: Any) -> np.ndarray:
        """G*(w) = G, real, Pa."""
        return np.full(np.shape(omega_rad_s), self.long_term_shear_modulus, dtype=complex)

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "youngs_modulus_pa": self.youngs_modulus_pa}


class MaterialShoreA(MaterialElastic):
    """An elastic solid whose Young's modulus comes from Shore A hardness by Gent's relation."""

    name = "shore-a"

    def __init__(self, hardness_shore_a: float, *, poisson_ratio: float = 0.499, density_kg_m3: float = 1200.0):
        super().__init__(float(gent_youngs_modulus_pa(hardness_shore_a)), poisson_ratio=poisson_ratio,
                         density_kg_m3=density_kg_m3)
        self.hardness_shore_a = float(hardness_shore_a)

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "hardness_shore_a": self.hardness_shore_a}


YOUNGS_MODULUS = Parameter("youngs_modulus", "MPa", "Young's modulus E", bounds=(1e-6, 3e5), free=True)
HARDNESS = Parameter("hardness", "Shore A", "Shore A durometer hardness (Gent's relation)", bounds=(10.0, 95.0))


def make_elastic(*, youngs_modulus: float, poisson_ratio: float = 0.499, density: float = 1200.0) -> MaterialElastic:
    """The `elastic` factory: SI keyword values (Pa, kg/m^3)."""
    youngs_modulus = check_within(YOUNGS_MODULUS, youngs_modulus)
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    return MaterialElastic(youngs_modulus, poisson_ratio=poisson_ratio, density_kg_m3=density)


def make_shore_a(*, hardness: float, poisson_ratio: float = 0.499, density: float = 1200.0) -> MaterialShoreA:
    """The `shore-a` factory: hardness in Shore A, density in kg/m^3."""
    hardness = check_within(HARDNESS, hardness)
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    return MaterialShoreA(hardness, poisson_ratio=poisson_ratio, density_kg_m3=density)


ELASTIC_RECORD = MaterialLawRecord(
    name="elastic",
    description="compressible Neo-Hookean solid from Young's modulus and Poisson ratio",
    parameters=(YOUNGS_MODULUS, POISSON_RATIO, DENSITY),
    factory=make_elastic,
)

SHORE_A_RECORD = MaterialLawRecord(
    name="shore-a",
    description="Neo-Hookean solid with E from Shore A hardness by Gent's relation (1958)",
    parameters=(HARDNESS, POISSON_RATIO, DENSITY),
    factory=make_shore_a,
)
