"""Wear steps that stay stable: cap the largest nodal wear per iteration, in location and physical mode.

Location mode (the dissertation's ch. 6 scheme): only where the outsole wears matters, so each
iteration takes the slip that makes the largest nodal wear equal a cap (0.2 mm there); k drops
out. Physical mode: a given slip distance is split into equal sub-steps, each removing at most the
cap anywhere, with contact recomputed between them. Both rely on the wear law being linear in
slip, as every built-in law is. The cap should stay below the local elastic compression p/k_w of
the worn layer (see the wear-iteration stability rule); 0.2 mm is the dissertation's value.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from shoetrib.api import InputError, WearLaw

DEPTH_CAP_M = 2e-4  # the dissertation's largest nodal wear per iteration, 0.2 mm


class WearIncrement(NamedTuple):
    """One wear iteration: nodal depth (m) and the slip distance (m) that produced it."""

    depth_m: np.ndarray
    slip_m: float


def _check_cap(cap_m: float) -> float:
    if not (isinstance(cap_m, (int, float)) and math.isfinite(cap_m) and cap_m > 0.0):
        raise InputError("the wear depth cap must be a positive length", key="depth_cap_m", value=cap_m,
                         valid="> 0 m")
    return float(cap_m)


def _unit_slip_depth(law: WearLaw, pressure_pa: Any, shear_stress_pa: Any) -> np.ndarray:
    return np.asarray(law.wear_depth(pressure_pa, 1.0, shear_stress_pa=shear_stress_pa), dtype=np.float64)


def slip_schedule(slip_m: Any, *, key: str = "slip_schedule_m") -> np.ndarray:
    """A schedule of slip distances (m) per wear iteration, each finite and above zero."""
    schedule = np.atleast_1d(np.asarray(slip_m, dtype=np.float64))
    if schedule.ndim != 1 or schedule.size == 0:
        raise InputError("a slip schedule is a non-empty list of distances", key=key, valid="[s_1, s_2, ...] m")
    for index, value in enumerate(schedule):
        if not (math.isfinite(value) and value > 0.0):
            raise InputError("every sliding distance in a schedule must be positive", key=f"{key}[{index}]",
                             value=float(value), valid="> 0 m")
    return schedule


def location_mode_increment(law: WearLaw, pressure_pa: Any, *, cap_m: float = DEPTH_CAP_M,
                            shear_stress_pa: Any = None) -> WearIncrement:
    """The wear of one location-mode iteration: the slip that makes the largest nodal depth `cap_m`."""
    cap_m = _check_cap(cap_m)
    per_slip = _unit_slip_depth(law, pressure_pa, shear_stress_pa)
    largest = float(per_slip.max(initial=0.0))
    if not largest > 0.0:
        raise InputError("no node wears (no contact pressure, or a zero wear coefficient), so there is "
                         "no slip to scale to the depth cap", key="pressure_pa",
                         valid="some node in contact with a positive wear rate")
    slip = cap_m / largest
    return WearIncrement(depth_m=per_slip * slip, slip_m=slip)


def split_slip(law: WearLaw, pressure_pa: Any, slip_m: float, *, cap_m: float = DEPTH_CAP_M,
               shear_stress_pa: Any = None) -> np.ndarray:
    """Equal slip sub-steps (m) summing to `slip_m`, none removing more than `cap_m` at any node.

    The pressure (and shear) field is held over the split; the caller recomputes contact between
    sub-steps. With no wear anywhere the whole distance is one step.
    """
    cap_m = _check_cap(cap_m)
    if np.ndim(slip_m) != 0:
        raise InputError("split one slip distance at a time", key="slip_m", valid="a positive number (m)")
    slip = float(slip_schedule(slip_m, key="slip_m")[0])
    largest = float(_unit_slip_depth(law, pressure_pa, shear_stress_pa).max(initial=0.0)) * slip
    # Tolerate rounding so a distance that removes exactly the cap stays one step.
    step_count = max(1, math.ceil(largest / cap_m * (1.0 - 1e-12)))
    return np.full(step_count, slip / step_count)
