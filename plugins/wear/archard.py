"""Archard wear: nodal depth dh = k p s (dissertation Eq. 6-1), k the specific wear rate."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import Parameter, WearLawRecord
from shoetrib.plugins.wear.base import (contact_pressure, describe_parameters, require_in_bounds,
                                        slip_distance, volume_removed)

K = Parameter("k", "mm^3/(N m)", "specific wear rate: worn volume per normal load and sliding distance "
              "(measured on shoe outsoles 0.002-0.008)", default=0.005, bounds=(0.0, 1.0), free=True)


@dataclass(frozen=True)
class WearArchard:
    """dh = k p s per node: worn volume k F s for any pressure field carrying the load F."""

    k: float  # m^3/(N m) = 1/Pa, specific wear rate

    def __post_init__(self) -> None:
        require_in_bounds(K, self.k)

    @classmethod
    def from_parameters(cls, *, k: float) -> "WearArchard":
        """The record factory: SI values keyed by parameter name."""
        return cls(k=k)

    def wear_depth(self, pressure_pa: Any, slip_m: Any, *, shear_stress_pa: Any = None) -> np.ndarray:
        """Nodal wear depth (m); the shear stress is not used."""
        return self.k * contact_pressure(pressure_pa) * slip_distance(slip_m)

    volume_removed = staticmethod(volume_removed)

    def describe(self) -> dict[str, Any]:
        return {"name": ARCHARD.name, **describe_parameters((K,), {"k": self.k})}


ARCHARD = WearLawRecord(
    name="archard",
    description="Archard wear dh = k p s per surface node (dissertation Eq. 6-1)",
    parameters=(K,),
    factory=WearArchard.from_parameters,
)
