"""The closed set of units that config keys may carry, and their conversion to SI."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Unit:
    """A unit as written in documentation (`symbol`), in config keys (`suffix`) and its SI factor."""

    symbol: str
    suffix: str
    si_factor: float
    si_symbol: str


_UNITS = [
    Unit("1", "", 1.0, "1"),
    Unit("Pa", "pa", 1.0, "Pa"),
    Unit("kPa", "kpa", 1e3, "Pa"),
    Unit("MPa", "mpa", 1e6, "Pa"),
    Unit("1/kPa", "per_kpa", 1e-3, "1/Pa"),
    Unit("s", "s", 1.0, "s"),
    Unit("1/s", "per_s", 1.0, "1/s"),
    Unit("Hz", "hz", 1.0, "Hz"),
    Unit("m", "m", 1.0, "m"),
    Unit("mm", "mm", 1e-3, "m"),
    Unit("um", "um", 1e-6, "m"),
    Unit("mm^2", "mm2", 1e-6, "m^2"),
    Unit("cm^2", "cm2", 1e-4, "m^2"),
    Unit("m/s", "m_s", 1.0, "m/s"),
    Unit("N", "n", 1.0, "N"),
    Unit("deg", "deg", math.pi / 180.0, "rad"),
    Unit("Pa s", "pa_s", 1.0, "Pa s"),
    Unit("kg/m^3", "kg_m3", 1.0, "kg/m^3"),
    Unit("mm^3/(N m)", "mm3_nm", 1e-9, "m^3/(N m)"),
    Unit("mg/kJ", "mg_kj", 1e-9, "kg/J"),
    Unit("Shore A", "shore_a", 1.0, "Shore A"),
    Unit("C", "c", 1.0, "C"),  # temperatures stay in Celsius (shift laws convert to kelvin where they need it)
    Unit("K", "k", 1.0, "K"),  # temperature differences (WLF C2)
    Unit("kJ/mol", "kj_mol", 1e3, "J/mol"),
]

UNITS: dict[str, Unit] = {unit.symbol: unit for unit in _UNITS}


def unit(symbol: str) -> Unit:
    """Look a unit up by its symbol; an unknown symbol is a developer error."""
    try:
        return UNITS[symbol]
    except KeyError:
        raise KeyError(f"unknown unit {symbol!r}; known: {sorted(UNITS)}") from None


def config_key(name: str, symbol: str) -> str:
    """The config key of a quantity: its name followed by the unit suffix (`speed` + m/s -> `speed_m_s`)."""
    suffix = unit(symbol).suffix
    if not suffix or name.endswith("_" + suffix):
        return name
    return f"{name}_{suffix}"
