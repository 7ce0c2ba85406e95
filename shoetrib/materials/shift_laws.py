"""Time-temperature shift laws: log10 a_T(T), the factor every relaxation time is multiplied by at T.

A thermorheologically simple material relaxes at temperature T as it does at the reference
temperature, with every relaxation time scaled: tau(T) = a_T tau(T_ref). A modulus measured at
frequency f and temperature T therefore lies on the reference master curve at the reduced
frequency f a_T. Cold (T < T_ref) gives a_T > 1: slower relaxation, the loss peak at lower f.

WLF (Williams, Landel and Ferry 1955): log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref), valid
above T_ref - C2 (where it diverges). Arrhenius: log10 a_T = E_a / (R ln 10) (1/T - 1/T_ref),
T in kelvin. A table: log10 a_T piecewise linear in T through measured (T, log10 a_T) points,
for a set whose shifts no two-constant law follows (measured shifts from raw sweeps); it refuses
temperatures outside the measured ones rather than extrapolate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from shoetrib.foundation.errors import InputError, ParameterError

GAS_CONSTANT_J_MOL_K = 8.314462618
KELVIN_OFFSET = 273.15


@dataclass(frozen=True)
class WLFShift:
    """WLF shift: c1 (1), c2_k (K), reference_temperature_c (C)."""

    c1: float
    c2_k: float
    reference_temperature_c: float

    name = "wlf"

    def log10_shift(self, temperature_c: float) -> float:
        """log10 a_T at `temperature_c` (C); InputError at or below T_ref - C2, where WLF diverges."""
        difference = float(temperature_c) - self.reference_temperature_c
        if self.c2_k + difference <= 0.0:
            raise InputError("temperature at or below the WLF divergence T_ref - C2", key="temperature_c",
                             value=temperature_c,
                             valid=f"> {self.reference_temperature_c - self.c2_k:g} C for this material")
        return -self.c1 * difference / (self.c2_k + difference)

    def describe(self) -> dict[str, Any]:
        return {"shift_law": "wlf", "wlf_c1": self.c1, "wlf_c2_k": self.c2_k,
                "reference_temperature_c": self.reference_temperature_c}


@dataclass(frozen=True)
class ArrheniusShift:
    """Arrhenius shift: activation_energy_j_mol (J/mol), reference_temperature_c (C)."""

    activation_energy_j_mol: float
    reference_temperature_c: float

    name = "arrhenius"

    def log10_shift(self, temperature_c: float) -> float:
        """log10 a_T at `temperature_c` (C); InputError at or below absolute zero."""
        kelvin = float(temperature_c) + KELVIN_OFFSET
        if kelvin <= 0.0:
            raise InputError("temperature at or below absolute zero", key="temperature_c", value=temperature_c,
                             valid=f"> {-KELVIN_OFFSET} C")
        reference = self.reference_temperature_c + KELVIN_OFFSET
        return self.activation_energy_j_mol / (GAS_CONSTANT_J_MOL_K * math.log(10.0)) * (1.0 / kelvin - 1.0 / reference)

    def describe(self) -> dict[str, Any]:
        return {"shift_law": "arrhenius", "activation_energy_j_mol": self.activation_energy_j_mol,
                "reference_temperature_c": self.reference_temperature_c}


TABLE_TEMPERATURES_KEY = "shift_temperatures_c"
TABLE_FACTORS_KEY = "shift_log10_factors"


def check_shift_table(temperatures_c, log10_factors, reference_temperature_c: float) -> None:
    """ParameterError unless the table is a valid shift law: equal lengths, two points or more, temperatures
    strictly increasing, log10 a_T strictly decreasing (warmer is always faster), the reference inside it."""
    temperatures = [float(t) for t in temperatures_c]
    factors = [float(s) for s in log10_factors]
    if len(temperatures) != len(factors):
        raise ParameterError("one log10 shift factor per temperature", key=TABLE_FACTORS_KEY, value=len(factors),
                             valid=f"{len(temperatures)} values (as many as {TABLE_TEMPERATURES_KEY})")
    if len(temperatures) < 2:
        raise ParameterError("a shift table needs two points or more", key=TABLE_TEMPERATURES_KEY,
                             value=len(temperatures), valid=">= 2 temperatures")
    for values, key in ((temperatures, TABLE_TEMPERATURES_KEY), (factors, TABLE_FACTORS_KEY)):
        if not all(math.isfinite(v) for v in values):
            raise ParameterError("not a finite number", key=key, value=values, valid="finite values")
    for index in range(1, len(temperatures)):
        if not temperatures[index] > temperatures[index - 1]:
            raise ParameterError(f"temperatures not strictly increasing at entry {index}", key=TABLE_TEMPERATURES_KEY,
                                 value=[temperatures[index - 1], temperatures[index]],
                                 valid="strictly increasing temperatures (C)")
        if not factors[index] < factors[index - 1]:
            raise ParameterError(f"log10 a_T not strictly decreasing with temperature at entry {index} "
                                 f"({temperatures[index - 1]:g} C -> {temperatures[index]:g} C)",
                                 key=TABLE_FACTORS_KEY, value=[factors[index - 1], factors[index]],
                                 valid="strictly decreasing log10 a_T (a warmer rubber relaxes faster)")
    if not temperatures[0] <= float(reference_temperature_c) <= temperatures[-1]:
        raise ParameterError("reference temperature outside the shift table", key="reference_temperature_c",
                             value=float(reference_temperature_c),
                             valid=f"{temperatures[0]:g} to {temperatures[-1]:g} C (the table's temperatures)")


@dataclass(frozen=True)
class TabulatedShift:
    """A measured shift table: log10 a_T piecewise linear in T (C) through (temperatures_c, log10_factors).

    The values are relative: the law is zeroed at `reference_temperature_c` (log10 a_T(T_ref) = 0, exactly
    the table's own value where T_ref is one of its temperatures and the table is 0 there). Outside the
    table's temperatures it refuses (InputError naming the range): no extrapolation, since a measured
    set says nothing about the shifts beyond it and the end segments' slopes are its least certain part.
    """

    temperatures_c: tuple[float, ...]
    log10_factors: tuple[float, ...]
    reference_temperature_c: float

    name = "table"

    def __post_init__(self) -> None:
        check_shift_table(self.temperatures_c, self.log10_factors, self.reference_temperature_c)
        object.__setattr__(self, "temperatures_c", tuple(float(t) for t in self.temperatures_c))
        object.__setattr__(self, "log10_factors", tuple(float(s) for s in self.log10_factors))
        object.__setattr__(self, "reference_temperature_c", float(self.reference_temperature_c))

    def _interpolate(self, temperature_c: float) -> float:
        import numpy as np

        return float(np.interp(temperature_c, self.temperatures_c, self.log10_factors))

    def log10_shift(self, temperature_c: float) -> float:
        """log10 a_T at `temperature_c` (C), linear between the table's points; InputError outside them."""
        temperature = float(temperature_c)
        low, high = self.temperatures_c[0], self.temperatures_c[-1]
        if not low <= temperature <= high:
            raise InputError("temperature outside the material's measured shift table (no extrapolation)",
                             key="temperature_c", value=temperature_c,
                             valid=f"{low:g} to {high:g} C for this material")
        return self._interpolate(temperature) - self._interpolate(self.reference_temperature_c)

    def describe(self) -> dict[str, Any]:
        return {"shift_law": "table", TABLE_TEMPERATURES_KEY: list(self.temperatures_c),
                TABLE_FACTORS_KEY: list(self.log10_factors), "reference_temperature_c": self.reference_temperature_c}


def fit_wlf(temperatures_c, log10_shifts, reference_temperature_c: float) -> WLFShift:
    """Least-squares WLF constants through measured shifts (log10 a_T = 0 at the reference).

    Linearised start: (T - T_ref) / log a_T = -C2/C1 - (T - T_ref)/C1, then a nonlinear polish.
    """
    import numpy as np
    from scipy.optimize import least_squares

    difference = np.asarray(temperatures_c, dtype=float) - reference_temperature_c
    shifts = np.asarray(log10_shifts, dtype=float)
    keep = (np.abs(difference) > 1e-9) & (np.abs(shifts) > 1e-9)
    slope, intercept = np.polyfit(difference[keep], difference[keep] / shifts[keep], 1)
    c1_start = -1.0 / slope if slope < 0 else 17.44
    c2_start = intercept * -c1_start if intercept * -c1_start > 0 else 51.6
    lowest = float(difference.min())

    def residual(parameters):
        c1, c2 = parameters
        return -c1 * difference / (c2 + difference) - shifts

    lower_c2 = max(1e-3, -lowest + 1e-3)  # the fit must not diverge inside the measured temperatures
    start = np.clip([c1_start, max(c2_start, lower_c2 * 1.5)], [2e-3, lower_c2 * 1.01], [999.0, 9999.0])
    solution = least_squares(residual, start, bounds=([1e-3, lower_c2], [1e3, 1e4]))
    return WLFShift(float(solution.x[0]), float(solution.x[1]), float(reference_temperature_c))
