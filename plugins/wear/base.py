"""The input checks, descriptions and worn-volume sum the built-in wear laws share.

The contract a wear-law object follows (`wear_depth`, `volume_removed`, `describe`) is
`shoetrib.contracts.wear_law`, public through `shoetrib.api`; every built-in law is linear in slip, which the
step helpers in `stepping` rely on.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

# WearLaw is still imported from here by tests; new code imports it from shoetrib.api.
from shoetrib.api import InputError, Parameter, ParameterError, WearLaw


def config_value(parameter: Parameter, value_si: Any) -> Any:
    """A value in the parameter's config unit, as the user wrote it."""
    try:
        return value_si / parameter.si_factor
    except TypeError:
        return value_si


def require_in_bounds(parameter: Parameter, value_si: Any) -> float:
    """The SI value as a float if it is finite and inside the declared bounds, else a ParameterError.

    The config layer checks bounds before a factory runs; this repeats the check for objects built
    directly from Python.
    """
    lo, hi = parameter.bounds
    if isinstance(value_si, bool) or not isinstance(value_si, (int, float, np.floating)) \
            or not math.isfinite(value_si) or not _inside(value_si / parameter.si_factor, lo, hi):
        raise ParameterError("out of range", key=parameter.key, value=config_value(parameter, value_si),
                             valid=f"{lo:g} to {hi:g} {parameter.unit}")
    return float(value_si)


def _inside(value: float, lo: float, hi: float) -> bool:
    # The unit round trip (config -> SI -> config) may move a value on a bound by one ulp.
    return lo <= value <= hi or math.isclose(value, lo, rel_tol=1e-12) or math.isclose(value, hi, rel_tol=1e-12)


def describe_parameters(parameters: tuple[Parameter, ...], values_si: dict[str, float]) -> dict[str, Any]:
    return {p.key: {"value": config_value(p, values_si[p.name]), "unit": p.unit} for p in parameters}


def contact_pressure(pressure_pa: Any) -> np.ndarray:
    """Nodal pressure (Pa) as float64, negative (tensile) values set to zero; NaN or inf refused."""
    pressure = np.asarray(pressure_pa, dtype=np.float64)
    if not np.all(np.isfinite(pressure)):
        raise InputError("contact pressure must be finite", key="pressure_pa",
                         value=int(np.count_nonzero(~np.isfinite(pressure))), valid="finite values (Pa)")
    return np.maximum(pressure, 0.0)


def slip_distance(slip_m: Any) -> np.ndarray:
    """Slip distance (m) as float64; negative, NaN or inf refused (slip is a distance, not a displacement)."""
    slip = np.asarray(slip_m, dtype=np.float64)
    if not np.all(np.isfinite(slip)) or np.any(slip < 0.0):
        bad = slip[~(np.isfinite(slip) & (slip >= 0.0))]
        raise InputError("slip distance must be finite and non-negative", key="slip_m",
                         value=float(bad.flat[0]), valid=">= 0 m")
    return slip


def volume_removed(depth_m: Any, area_m2: Any) -> float:
    """Worn volume (m^3): the sum of nodal wear depth (m) times tributary area (m^2)."""
    depth = np.asarray(depth_m, dtype=np.float64)
    area = np.asarray(area_m2, dtype=np.float64)
    if depth.shape != area.shape and area.ndim != 0:
        raise InputError("wear depth and nodal areas differ in shape", key="area_m2",
                         value=list(area.shape), valid=f"shape {list(depth.shape)} or a scalar")
    if not (np.all(np.isfinite(area)) and np.all(area >= 0.0)):
        raise InputError("nodal areas must be finite and non-negative", key="area_m2", valid=">= 0 m^2")
    if not np.all(np.isfinite(depth)):
        raise InputError("wear depth must be finite", key="depth_m", valid="finite values (m)")
    return float(np.sum(np.broadcast_to(area, depth.shape) * depth))
