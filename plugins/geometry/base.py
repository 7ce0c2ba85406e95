"""The parameter checks and descriptions the built-in geometry sources share, and their element-count guard.

The contract a geometry object follows (`volume_mesh`, `describe`, the default contact refinement) is
`shoetrib.contracts.geometry`, public through `shoetrib.api`.
"""

from __future__ import annotations

import enum
import math
from typing import Any

# Geometry is still imported from here by tests; new code imports it from shoetrib.api.
from shoetrib.api import Geometry, Parameter, ParameterError

# Guards against an element size that would take minutes and gigabytes to mesh by mistake.
MAX_ELEMENT_COUNT = 2_000_000


def config_value(parameter: Parameter, value_si: Any) -> Any:
    """A value back in its config unit, as a user wrote it (for messages and descriptions)."""
    if isinstance(value_si, (int, float)) and not isinstance(value_si, bool):
        return value_si / parameter.si_factor
    return value_si


def parameter_error(parameter: Parameter, value_si: Any, message: str, valid: str) -> ParameterError:
    return ParameterError(message, key=parameter.key, value=config_value(parameter, value_si), valid=valid)


def _bounds_text(parameter: Parameter) -> str:
    lo, hi = parameter.bounds
    unit = "" if parameter.unit == "1" else f" {parameter.unit}"
    if math.isinf(hi):
        return f">= {lo:g}{unit}"
    return f"{lo:g} to {hi:g}{unit}"


def checked_number(parameter: Parameter, value_si: Any) -> float:
    """The SI value as a float if it is finite and within the parameter's bounds (in config units)."""
    if isinstance(value_si, bool) or not isinstance(value_si, (int, float)) or not math.isfinite(value_si):
        raise parameter_error(parameter, value_si, "must be a finite number", _bounds_text(parameter))
    lo, hi = parameter.bounds
    if not lo <= config_value(parameter, value_si) <= hi:
        raise parameter_error(parameter, value_si, "out of range", _bounds_text(parameter))
    return float(value_si)


def checked_switch(parameter: Parameter, value: Any) -> bool:
    """A 0/1 switch given as a number (the config has no boolean plugin parameters)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)) and value in (0, 1):
        return bool(value)
    raise parameter_error(parameter, value, "must be 0 (off) or 1 (on)", "0 or 1")


def checked_choice(parameter: Parameter, value: Any, choices: type[enum.Enum]) -> Any:
    """The enum member whose value is the string given, else a ParameterError listing the choices."""
    valid = ", ".join(repr(member.value) for member in choices)
    if not isinstance(value, str):
        raise parameter_error(parameter, value, "expected a string", valid)
    try:
        return choices(value.strip())
    except ValueError:
        raise parameter_error(parameter, value, "not a valid choice", valid) from None


def checked_mesh_size(element_size_m: Any, contact_refinement: Any) -> tuple[float, float]:
    """The element size (m) and contact refinement if usable, else a ParameterError."""
    if isinstance(element_size_m, bool) or not isinstance(element_size_m, (int, float)) \
            or not math.isfinite(element_size_m) or not 1e-6 <= element_size_m <= 0.1:
        value = element_size_m * 1e3 if isinstance(element_size_m, (int, float)) else element_size_m
        raise ParameterError("element size out of range", key="element_size_mm", value=value,
                             valid="0.001 to 100 mm")
    if isinstance(contact_refinement, bool) or not isinstance(contact_refinement, (int, float)) \
            or not math.isfinite(contact_refinement) or not 1.0 <= contact_refinement <= 100.0:
        raise ParameterError("contact refinement out of range", key="contact_refinement",
                             value=contact_refinement, valid="1 to 100 (bottom layer this many times thinner)")
    return float(element_size_m), float(contact_refinement)


def check_element_count(estimate: int, element_size_m: float) -> None:
    if estimate > MAX_ELEMENT_COUNT:
        raise ParameterError(f"would make about {estimate} elements, more than {MAX_ELEMENT_COUNT}",
                             key="element_size_mm", value=element_size_m * 1e3,
                             valid="a larger element size")


def describe_parameters(parameters: tuple[Parameter, ...], values_si: dict[str, Any]) -> dict[str, Any]:
    """Parameter values keyed by config key, each with its value in the config unit and the unit."""
    described = {}
    for parameter in parameters:
        value = values_si.get(parameter.name)
        if value is not None:
            described[parameter.key] = {"value": config_value(parameter, value), "unit": parameter.unit}
    return described
