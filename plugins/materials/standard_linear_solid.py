"""The `standard-linear-solid` material law: G(t) = G_inf + (G_0 - G_inf) exp(-gamma t) (Eq. 5-1)."""

from __future__ import annotations

from typing import Any

import numpy as np

from shoetrib.api import MaterialLawRecord, MaterialProny, Parameter, ParameterError

from .parameters import DENSITY, POISSON_RATIO, check_poisson_ratio_and_density, check_within


class MaterialStandardLinearSolid(MaterialProny):
    """One Maxwell arm on an equilibrium spring: g0_pa = G_0, ginf_pa = G_inf (Pa), gamma_per_s = 1/tau."""

    name = "standard-linear-solid"

    def __init__(self, g0_pa: float, ginf_pa: float, gamma_per_s: float, *, poisson_ratio: float = 0.499,
                 density_kg_m3: float = 1200.0):
        super().__init__([g0_pa - ginf_pa], [1.0 / gamma_per_s], long_term_shear_modulus_pa=ginf_pa,
                         poisson_ratio=poisson_ratio, density_kg_m3=density_kg_m3)
        self.g0_pa = float(g0_pa)
        self.ginf_pa = float(ginf_pa)
        self.gamma_per_s = float(gamma_per_s)

    def relaxation_modulus(self, t_s: Any) -> np.ndarray:
        """G(t) = G_inf + (G_0 - G_inf) exp(-gamma t), Pa."""
        return self.ginf_pa + (self.g0_pa - self.ginf_pa) * np.exp(-self.gamma_per_s * np.asarray(t_s, dtype=float))

    def complex_modulus(self, omega_rad_s: Any) -> np.ndarray:
        """G*(w) = G_inf + (G_0 - G_inf) i w / (gamma + i w), Pa; the loss peak is at w = gamma."""
        iw = 1j * np.asarray(omega_rad_s, dtype=float)
        return self.ginf_pa + (self.g0_pa - self.ginf_pa) * iw / (self.gamma_per_s + iw)

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "g0_pa": self.g0_pa, "ginf_pa": self.ginf_pa, "gamma_per_s": self.gamma_per_s}


G0 = Parameter("g0", "MPa", "instantaneous shear modulus G_0", bounds=(1e-6, 1e5), free=True)
GINF = Parameter("ginf", "MPa", "long-term shear modulus G_inf (below G_0)", bounds=(0.0, 1e5), free=True)
GAMMA = Parameter("gamma", "1/s", "relaxation rate gamma = 1/tau", bounds=(1e-12, 1e12), free=True)


def make_standard_linear_solid(*, g0: float, ginf: float, gamma: float, poisson_ratio: float = 0.499,
                               density: float = 1200.0) -> MaterialStandardLinearSolid:
    """The `standard-linear-solid` factory: SI keyword values (Pa, 1/s, kg/m^3)."""
    g0, ginf, gamma = check_within(G0, g0), check_within(GINF, ginf), check_within(GAMMA, gamma)
    if not ginf < g0:
        raise ParameterError("must be below g0_mpa", key=GINF.key, value=ginf / GINF.si_factor,
                             valid=f"< {g0 / G0.si_factor:g} (g0_mpa)")
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    return MaterialStandardLinearSolid(g0, ginf, gamma, poisson_ratio=poisson_ratio, density_kg_m3=density)


RECORD = MaterialLawRecord(
    name="standard-linear-solid",
    description="standard linear solid, G(t) = G_inf + (G_0 - G_inf) exp(-gamma t) (Eq. 5-1)",
    parameters=(G0, GINF, GAMMA, POISSON_RATIO, DENSITY),
    factory=make_standard_linear_solid,
)
