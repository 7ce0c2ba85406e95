"""The parameter checks and descriptions the built-in surfaces share, and their `allow_unresolved` key.

The contract a surface object follows (its profile, height map, period and description, the
sampling grid, `RidgeProfile` for ridges across x, `HertzLoad` for a single asperity's check) is
`shoetrib.contracts.surface`, public through `shoetrib.api`.
"""

from __future__ import annotations

import math
from typing import Any

# The contract's names, still imported from here by shoetrib.micro.resolution, the micro-contact study and
# tests; new code imports them from shoetrib.api.
from shoetrib.api import HertzLoad, Parameter, ParameterError, Surface, sample_axis_m

ALLOW_UNRESOLVED = Parameter("allow_unresolved", "1", "run a micro model whose mesh does not resolve this surface "
                             "(sharp tips, too coarse elements); its results are flagged resolved = false",
                             default=False, required=False)


def config_value(parameter: Parameter, value_si: Any) -> Any:
    """A value back in its config unit, as a user wrote it (for messages and descriptions)."""
    if isinstance(value_si, bool) or not isinstance(value_si, (int, float)):
        return value_si
    if parameter.si_factor == 1.0:
        return value_si
    return float(f"{value_si / parameter.si_factor:.12g}")  # drop the rounding noise of the SI round trip


def parameter_error(parameter: Parameter, value_si: Any, message: str, valid: str) -> ParameterError:
    """A ParameterError that names the config key and the value in its config unit."""
    return ParameterError(message, key=parameter.key, value=config_value(parameter, value_si), valid=valid)


def require_positive(parameter: Parameter, value_si: float) -> float:
    """The value as a float if it is finite and above zero, else a ParameterError for its key."""
    if not isinstance(value_si, (int, float)) or isinstance(value_si, bool) \
            or not math.isfinite(value_si) or value_si <= 0.0:
        raise parameter_error(parameter, value_si, "must be a positive number",
                              f"{parameter.key} > 0 {parameter.unit}")
    return float(value_si)


def require_finite(parameter: Parameter, value_si: float) -> float:
    """The value as a float if it is a finite number, else a ParameterError for its key."""
    if not isinstance(value_si, (int, float)) or isinstance(value_si, bool) or not math.isfinite(value_si):
        raise parameter_error(parameter, value_si, "must be a finite number", f"a number in {parameter.unit}")
    return float(value_si)


def describe_parameters(parameters: tuple[Parameter, ...], values_si: dict[str, Any]) -> dict[str, Any]:
    """Parameter values keyed by config key, each with its value in the config unit and the unit."""
    described = {}
    for parameter in parameters:
        if parameter.name in values_si and values_si[parameter.name] is not None:
            described[parameter.key] = {"value": config_value(parameter, values_si[parameter.name]),
                                        "unit": parameter.unit}
    return described
