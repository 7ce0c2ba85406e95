"""Adhesion friction: interfacial shear strength times real contact area, weakened by a lubricating film.

    F_adh = sigma_s A_c w,   w = (1 + mu v / (mu_t v_ref))^(-m),   v_ref = 1 m/s

sigma_s is the boundary (dry or thin-film) shear strength of the shoe-floor-contaminant combination,
A_c the real contact area the asperities carry (reduced by a film mechanism's load share in the
composition). The factor w is a Stribeck-type weakening in the product viscosity x speed, the
hydrodynamic part of the Hersey number (the load part comes in through A_c, which grows more slowly
than the load): at mu v << mu_t v_ref the liquid is squeezed out and the boundary shear strength acts
in full; past the transition it falls as (mu_t v_ref / mu v)^m as a film separates more of the
asperity junctions. Why this form: it is 1 on a dry floor (mu = 0) and at m = 0 for any liquid, so
the family nests plain sigma_s A_c (dissertation Eq. 3-5, 7-2) at the default m = 0 and the baseline
without adhesion at sigma_s = 0; its two added parameters read directly (where the weakening starts,
how steep it is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shoetrib.api import FrictionMechanismRecord, OperatingCondition, OperatingPoint, Parameter, ParameterError

REFERENCE_SPEED_M_S = 1.0  # v_ref: mu_t is the viscosity whose film at this speed starts the weakening


@dataclass(frozen=True)
class MechanismAdhesion:
    shear_strength: float  # Pa, sigma_s of the material-floor-contaminant combination
    weakening_exponent: float = 0.0  # m of w = (1 + mu v / (mu_t v_ref))^-m, dimensionless; 0: no weakening
    transition_viscosity: float = 1e-3  # Pa s, mu_t: the film's weakening starts near mu v = mu_t x 1 m/s

    def __post_init__(self) -> None:
        if not (math.isfinite(self.weakening_exponent) and self.weakening_exponent >= 0.0):
            raise ParameterError("must be a non-negative number", key="weakening_exponent",
                                 value=self.weakening_exponent, valid=">= 0")
        if not (math.isfinite(self.transition_viscosity) and self.transition_viscosity > 0.0):
            raise ParameterError("must be a positive number", key="transition_viscosity",
                                 value=self.transition_viscosity, valid="> 0 Pa s")

    def weakening(self, point: OperatingPoint) -> float:
        """w in (0, 1]: the share of the boundary shear strength left by the film (1 when dry or m = 0)."""
        if self.weakening_exponent == 0.0:
            return 1.0
        hersey = abs(point.viscosity * point.sliding_speed) / (self.transition_viscosity * REFERENCE_SPEED_M_S)
        return (1.0 + hersey) ** (-self.weakening_exponent)

    def friction_force_n(self, point: OperatingPoint) -> float:
        force = self.shear_strength * point.real_contact_area
        if self.weakening_exponent == 0.0:
            return force  # the plain sigma_s A_c, bit for bit
        return force * self.weakening(point)


ADHESION = FrictionMechanismRecord(
    name="adhesion",
    description="adhesion friction F = sigma_s * A_c * (1 + mu v / (mu_t 1 m/s))^-m over the real contact area "
                "(dissertation Eq. 3-5, 7-2; m = 0 gives plain sigma_s A_c)",
    parameters=(
        Parameter("sigma_s", "kPa", "interfacial (boundary) shear strength of the shoe-floor-contaminant "
                  "combination", default=100.0, bounds=(0.0, 1e5), free=True),
        Parameter("weakening_exponent", "1", "m of the film's weakening (1 + mu v / (mu_t 1 m/s))^-m; 0 (the "
                  "default) leaves sigma_s A_c unchanged by the liquid", default=0.0, bounds=(0.0, 4.0), free=True),
        Parameter("transition_viscosity", "Pa s", "mu_t: viscosity at which a film at 1 m/s starts to weaken "
                  "the boundary shear strength (mu v = mu_t x 1 m/s)", default=1e-3, bounds=(1e-6, 10.0),
                  free=True),
    ),
    factory=lambda sigma_s, weakening_exponent=0.0, transition_viscosity=1e-3: MechanismAdhesion(
        shear_strength=sigma_s, weakening_exponent=weakening_exponent, transition_viscosity=transition_viscosity),
    depends_on=frozenset({OperatingCondition.REAL_CONTACT_AREA, OperatingCondition.MATERIAL,
                          OperatingCondition.CONTAMINANT_VISCOSITY, OperatingCondition.SLIDING_SPEED}),
)
