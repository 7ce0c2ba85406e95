"""Parameters shared by the built-in material laws, and the bound checks their factories apply."""

from __future__ import annotations

from typing import Iterable

from shoetrib.api import Parameter, ParameterError

POISSON_RATIO = Parameter("poisson_ratio", "1", "Poisson ratio (0.499 in the dissertation)", default=0.499,
                          bounds=(0.0, 0.4999))
DENSITY = Parameter("density", "kg/m^3", "mass density", default=1200.0, bounds=(100.0, 20000.0))


def _valid_range(parameter: Parameter) -> str:
    lo, hi = parameter.bounds
    unit = "" if parameter.unit == "1" else f" {parameter.unit}"
    return f"{lo:g} to {hi:g}{unit}"


def check_within(parameter: Parameter, value_si: float) -> float:
    """Return `value_si` if it lies within the parameter's bounds, else raise a ParameterError.

    The error reports the value in the parameter's config unit, as the user wrote it.
    """
    value = value_si / parameter.si_factor
    lo, hi = parameter.bounds
    if not lo <= value <= hi:
        raise ParameterError("out of range", key=parameter.key, value=value, valid=_valid_range(parameter))
    return float(value_si)


def check_each_within(parameter: Parameter, values_si: Iterable[float]) -> list[float]:
    """Check every entry of a list parameter; the error names the offending index."""
    checked = []
    for index, value_si in enumerate(values_si):
        value = value_si / parameter.si_factor
        lo, hi = parameter.bounds
        if not lo <= value <= hi:
            raise ParameterError(f"entry {index} out of range", key=parameter.key, value=value,
                                 valid=_valid_range(parameter))
        checked.append(float(value_si))
    return checked


def check_poisson_ratio_and_density(poisson_ratio: float, density: float) -> tuple[float, float]:
    """The Poisson ratio and density every built-in law takes."""
    return check_within(POISSON_RATIO, poisson_ratio), check_within(DENSITY, density)
