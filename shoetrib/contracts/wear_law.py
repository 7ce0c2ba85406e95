"""The contract every wear-law object follows.

A wear-law object, as a wear-law record's factory returns it, offers:

- ``wear_depth(pressure_pa, slip_m, *, shear_stress_pa=None) -> ndarray``: nodal wear depth (m)
  for nodal contact pressure (Pa) and slip distance (m, one value or one per node), broadcast
  together. Tensile (negative) pressure means no contact and wears nothing. Every built-in law
  is linear in slip, which the wear iteration's step helpers rely on.
- ``volume_removed(depth_m, area_m2) -> float``: worn volume (m^3) of nodal depths over their
  tributary areas (m^2).
- ``describe() -> dict``: the record name and the parameters in their config units.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class WearLaw(Protocol):
    """What the wear iteration may rely on from any wear-law plugin."""

    def wear_depth(self, pressure_pa: np.ndarray, slip_m: np.ndarray | float, *,
                   shear_stress_pa: np.ndarray | None = None) -> np.ndarray: ...

    def volume_removed(self, depth_m: np.ndarray, area_m2: np.ndarray) -> float: ...

    def describe(self) -> dict[str, Any]: ...
