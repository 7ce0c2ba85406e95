"""Power-law wear: dh = k p_ref (p / p_ref)^n s, the pressure-dependent Archard variant of ch. 6.

Writing the law about a reference pressure keeps k a specific wear rate in mm^3/(N m): it is the
Archard coefficient measured in a test at mean pressure p_ref, and n = 1 gives Archard exactly.
n > 1 concentrates wear where the pressure is high (the generalised Archard form with pressure
exponent m, velocity exponent 1 on the slip distance).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import Parameter, WearLawRecord
from shoetrib.plugins.wear.base import (contact_pressure, describe_parameters, require_in_bounds,
                                        slip_distance, volume_removed)

K = Parameter("k", "mm^3/(N m)", "specific wear rate at the reference pressure p_ref "
              "(measured on shoe outsoles 0.002-0.008)", default=0.005, bounds=(0.0, 1.0), free=True)
EXPONENT = Parameter("n", "1", "pressure exponent; 1 is Archard, above 1 wear concentrates at high pressure",
                     default=1.0, bounds=(0.5, 3.0), free=True)
P_REF = Parameter("p_ref", "MPa", "reference pressure: the mean nominal pressure of the test that measured k "
                  "(a 40 N heel on a few cm^2 gives about 0.2)", default=0.2, bounds=(1e-3, 10.0))
PARAMETERS = (K, EXPONENT, P_REF)


@dataclass(frozen=True)
class WearPowerLaw:
    """dh = k p_ref (p/p_ref)^n s per node."""

    k: float  # m^3/(N m), specific wear rate at p_ref
    n: float  # dimensionless pressure exponent
    p_ref: float  # Pa, reference pressure

    def __post_init__(self) -> None:
        for parameter in PARAMETERS:
            require_in_bounds(parameter, getattr(self, parameter.name))

    @classmethod
    def from_parameters(cls, *, k: float, n: float, p_ref: float) -> "WearPowerLaw":
        """The record factory: SI values keyed by parameter name."""
        return cls(k=k, n=n, p_ref=p_ref)

    def wear_depth(self, pressure_pa: Any, slip_m: Any, *, shear_stress_pa: Any = None) -> np.ndarray:
        """Nodal wear depth (m); the shear stress is not used."""
        pressure = contact_pressure(pressure_pa)
        return self.k * self.p_ref * (pressure / self.p_ref) ** self.n * slip_distance(slip_m)

    volume_removed = staticmethod(volume_removed)

    def describe(self) -> dict[str, Any]:
        return {"name": POWER_LAW.name,
                **describe_parameters(PARAMETERS, {"k": self.k, "n": self.n, "p_ref": self.p_ref})}


POWER_LAW = WearLawRecord(
    name="power-law",
    description="power-law wear dh = k p_ref (p/p_ref)^n s; n = 1 is Archard (dissertation ch. 6 improvement)",
    parameters=PARAMETERS,
    factory=WearPowerLaw.from_parameters,
)
