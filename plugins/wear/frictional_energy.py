"""Frictional-energy wear: worn mass per frictional work, dh = (alpha / rho) |tau| s.

alpha is the abrasion coefficient (mass lost per energy dissipated by friction, mg/kJ = g/MJ) as
tyre-wear data report it (Cenek et al. 1997: 1.8-11 mg/kJ for tread rubber on road surfaces), rho
the rubber density, tau the nodal frictional shear stress and s the slip distance, so tau s is the
frictional work per area. alpha / rho is the volume worn per frictional energy (m^3/J); for shoe
outsoles with Archard k = 0.002-0.008 mm^3/(N m) and a COF of about 0.3-0.5 it is k / COF, i.e.
alpha of roughly 5-30 mg/kJ at 1200 kg/m^3, overlapping the tyre range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import InputError, Parameter, WearLawRecord
from shoetrib.plugins.wear.base import (contact_pressure, describe_parameters, require_in_bounds,
                                        slip_distance, volume_removed)

ALPHA = Parameter("alpha", "mg/kJ", "abrasion coefficient in mg/kJ: mass worn per frictional energy "
                  "(tyre tread 1.8-11)", default=5.0, bounds=(0.0, 1000.0), free=True)
DENSITY = Parameter("density", "kg/m^3", "outsole rubber density (filled rubbers 1100-1300)",
                    default=1200.0, bounds=(500.0, 3000.0))
PARAMETERS = (ALPHA, DENSITY)


@dataclass(frozen=True)
class WearFrictionalEnergy:
    """dh = (alpha / rho) |tau| s per node in contact."""

    abrasion_coefficient: float  # kg/J, alpha: mass worn per frictional energy
    density: float  # kg/m^3, rho of the worn rubber

    def __post_init__(self) -> None:
        require_in_bounds(ALPHA, self.abrasion_coefficient)
        require_in_bounds(DENSITY, self.density)

    @classmethod
    def from_parameters(cls, *, alpha: float, density: float) -> "WearFrictionalEnergy":
        """The record factory: parameter values keyed by name, in SI (alpha in kg/J, density in kg/m^3)."""
        return cls(abrasion_coefficient=alpha, density=density)

    @property
    def volume_per_energy_m3_j(self) -> float:
        """Worn volume per frictional energy, alpha / rho (m^3/J = m^3/(N m))."""
        return self.abrasion_coefficient / self.density

    def wear_depth(self, pressure_pa: Any, slip_m: Any, *, shear_stress_pa: Any = None) -> np.ndarray:
        """Nodal wear depth (m); needs the nodal frictional shear stress (Pa). Nodes out of contact
        (pressure <= 0) do no frictional work and wear nothing."""
        if shear_stress_pa is None:
            raise InputError("the frictional-energy wear law needs the nodal frictional shear stress",
                             key="shear_stress_pa", valid="an array of shear stress (Pa), one per node")
        shear = np.asarray(shear_stress_pa, dtype=np.float64)
        if not np.all(np.isfinite(shear)):
            raise InputError("shear stress must be finite", key="shear_stress_pa", valid="finite values (Pa)")
        in_contact = contact_pressure(pressure_pa) > 0.0
        return self.volume_per_energy_m3_j * np.abs(shear) * in_contact * slip_distance(slip_m)

    volume_removed = staticmethod(volume_removed)

    def describe(self) -> dict[str, Any]:
        return {"name": FRICTIONAL_ENERGY.name, **describe_parameters(
            PARAMETERS, {"alpha": self.abrasion_coefficient, "density": self.density})}


FRICTIONAL_ENERGY = WearLawRecord(
    name="frictional-energy",
    description="frictional-energy wear dh = (alpha/rho) tau s: mass worn per frictional work, as in tyre "
                "abrasion models",
    parameters=PARAMETERS,
    factory=WearFrictionalEnergy.from_parameters,
)
