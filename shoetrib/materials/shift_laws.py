"""Time-temperature shift laws: log10 a_T(T), the factor every relaxation time is multiplied by at T.

A thermorheologically simple material relaxes at temperature T as it does at the reference
temperature, with every relaxation time scaled: tau(T) = a_T tau(T_ref). A modulus measured at
frequency f and temperature T therefore lies on the reference master curve at the reduced
frequency f a_T. Cold (T < T_ref) gives a_T > 1: slower relaxation, the loss peak at lower f.

WLF (Williams, Landel and Ferry 1955): log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref), valid
above T_ref - C2 (where it diverges). Arrhenius: log10 a_T = E_a / (R ln 10) (1/T - 1/T_ref),
T in kelvin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from shoetrib.foundation.errors import InputError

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
