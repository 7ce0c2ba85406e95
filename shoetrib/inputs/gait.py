"""The gait quantities, each declared once: key (with its unit suffix), unit, meaning and range.

A study kind's table and the diagnosis data's columns build their gait keys from these declarations
(`NORMAL_FORCE.field(default=250.0, within=HEEL_FORCE_N)`), so a key has one unit everywhere and one
range. The range of a quantity is every value some model of shoetrib takes. A model that takes less
names its narrower range here, with the reason, and the tables that feed that model use it:

| quantity | range | narrower, where a model needs it |
|---|---|---|
| `normal_force_n` | > 0 and <= 1e5 N | `HEEL_FORCE_N`: 1 to 5000 N, the heel contact model |
| `speed_m_s` | 0 to 10 m/s | `SLIDING_SPEED_M_S`: 0.001 to 10 m/s, a micro sliding run; `MEASURED_SPEED_M_S`: > 0, a measured COF |
| `angle_deg` | >= 0 and < 90 deg | `HEEL_ANGLE_DEG`: 0 to 45 deg, the heel contact model |
| `lateral_angle_deg` | -45 to 45 deg | |
| `temperature_c` | -100 to 200 C | |

Defaults are the study's, not the quantity's: a wear trial slides at 2.4 m/s, a shoe-cof gait at 0.3 m/s.
Each table says which defaults it uses and why they differ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from shoetrib.inputs.config import NUMBER, Field


@dataclass(frozen=True)
class ValueRange:
    """The values a quantity may take, in its unit: `low` to `high`, each end excluded when it is open."""

    low: float = -math.inf
    high: float = math.inf
    lower_open: bool = False
    upper_open: bool = False
    reason: str = ""

    def within(self, outer: ValueRange) -> bool:
        """Whether every value of this range is also in `outer`."""
        lower = self.low > outer.low or (self.low == outer.low and (self.lower_open or not outer.lower_open))
        upper = self.high < outer.high or (self.high == outer.high and (self.upper_open or not outer.upper_open))
        return lower and upper


@dataclass(frozen=True)
class GaitQuantity:
    """One gait quantity: its study-file key (unit suffix included), unit, meaning and range."""

    key: str
    unit: str
    description: str
    range: ValueRange

    def range_in(self, within: ValueRange | None = None) -> ValueRange:
        """The quantity's range, or `within` (a named narrower range) once checked to lie inside it."""
        if within is None:
            return self.range
        if not within.within(self.range):
            raise ValueError(f"{self.key}: the narrower range {within} is not inside {self.range}")
        return within

    def field(self, default: Any = None, *, required: bool = False, description: str | None = None,
              within: ValueRange | None = None) -> Field:
        """The study-table Field of this quantity with a study's default; `description` says what the value
        means in that table, and `within` is a named narrower range (one declared in this module) of the
        model the table feeds."""
        bounds = self.range_in(within)
        return Field(self.key, NUMBER, description or self.description, default=default, required=required,
                     bounds=(bounds.low, bounds.high), unit=self.unit, lower_open=bounds.lower_open,
                     upper_open=bounds.upper_open)


NORMAL_FORCE = GaitQuantity("normal_force_n", "N", "normal force",
                            ValueRange(0.0, 1e5, lower_open=True, reason="a contact carries a positive force"))
SPEED = GaitQuantity("speed_m_s", "m/s", "sliding speed",
                     ValueRange(0.0, 10.0, reason="0 is a contact at rest (the operating point's default); a heel "
                                "slips at under about 3 m/s, and 10 m/s bounds the micro speeds a whole-shoe "
                                "study can interpolate between ([micro] speeds_m_s)"))
ANGLE = GaitQuantity("angle_deg", "deg", "shoe-floor angle",
                     ValueRange(0.0, 90.0, upper_open=True, reason="a floor at 90 deg is a wall"))
LATERAL_ANGLE = GaitQuantity("lateral_angle_deg", "deg", "lateral tilt about the anteroposterior axis",
                             ValueRange(-45.0, 45.0, reason="the heel contact model's tilt "
                                        "(shoetrib.solid3d.heel.MAX_LATERAL_ANGLE_DEG)"))
TEMPERATURE = GaitQuantity("temperature_c", "C", "rubber temperature", ValueRange(-100.0, 200.0))

GAIT_QUANTITIES: tuple[GaitQuantity, ...] = (NORMAL_FORCE, SPEED, ANGLE, LATERAL_ANGLE, TEMPERATURE)
GAIT_BY_KEY = {quantity.key: quantity for quantity in GAIT_QUANTITIES}

HEEL_FORCE_N = ValueRange(1.0, 5000.0, reason="the loads the heel contact model is offered for; the diagnosis "
                          "multiscale model refuses a measured condition outside them rather than extrapolate")
HEEL_ANGLE_DEG = ValueRange(0.0, 45.0, reason="the heel contact model tilts the floor by at most 45 deg "
                            "(shoetrib.solid3d.heel.MAX_SHOE_FLOOR_ANGLE_DEG)")
SLIDING_SPEED_M_S = ValueRange(0.001, 10.0, reason="a micro sliding run lasts its sliding distance over the speed: "
                               "below 1 mm/s it would run for hours")
MEASURED_SPEED_M_S = ValueRange(0.0, 10.0, lower_open=True, reason="a measured row is a sliding trial")
NARROWER_RANGES: dict[str, tuple[ValueRange, ...]] = {
    NORMAL_FORCE.key: (HEEL_FORCE_N,), SPEED.key: (SLIDING_SPEED_M_S, MEASURED_SPEED_M_S), ANGLE.key: (HEEL_ANGLE_DEG,),
}
"""The named narrower ranges of each quantity: a table's bounds are its quantity's range or one of these."""
