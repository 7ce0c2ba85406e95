"""The contact state a friction mechanism sees, and the contract of a mechanism object."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol


@dataclass(frozen=True)
class OperatingPoint:
    """Operating conditions and contact state of a shoe on a floor, in SI units.

    Attributes: normal_force (N), sliding_speed (m/s), viscosity (Pa s, 0 for a dry floor),
    angle (rad, shoe-floor angle), nominal_contact_area (m^2, macroscopic footprint),
    real_contact_area (m^2, asperity contact), untreaded_length (m, side of the largest
    untreaded contact patch), composite_roughness (m, rms of shoe and floor together).
    """

    normal_force: float
    sliding_speed: float = 0.0
    viscosity: float = 0.0
    angle: float = 0.0
    nominal_contact_area: float = 0.0
    real_contact_area: float = 0.0
    untreaded_length: float = 0.0
    composite_roughness: float = 0.0
    contact: Any = None

    @property
    def mean_pressure(self) -> float:
        """Mean nominal contact pressure (Pa)."""
        return self.normal_force / self.nominal_contact_area if self.nominal_contact_area > 0 else 0.0


class FrictionMechanism(Protocol):
    """What a friction-mechanism plugin's factory returns."""

    def friction_force_n(self, point: OperatingPoint) -> float:
        """Tangential force (N) this mechanism contributes at the operating point."""
