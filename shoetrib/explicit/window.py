"""The averaging window's checks every micro run (2-D and 3-D) makes: how steady the window was, whether
the load was held, and the creep time that can set how much sliding is skipped before it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

STATIONARITY_LIMIT = 0.02  # window means of F_N, F_T, A_c may change this much from the window before
LOAD_LIMIT = 0.01          # the window mean of F_N within this of the target


def creep_time(law) -> float:
    """s: the law's mean relaxation time int (G(t) - G_inf) dt / (G_0 - G_inf) times G_0 / G_inf (0 for an
    elastic law). The second factor turns relaxation into creep under a held load; G_inf is floored at
    1e-3 G_0 so a law without a long-term modulus gets a finite (long) time."""
    g0 = float(law.instantaneous_shear_modulus)
    g_inf = max(float(law.long_term_shear_modulus), 1e-3 * g0)
    if g0 - float(law.long_term_shear_modulus) <= 1e-9 * g0:
        return 0.0
    t = np.geomspace(1e-12, 1e6, 3601)
    excess = np.asarray(law.relaxation_modulus(t), dtype=float) - float(law.long_term_shear_modulus)
    mean_time = float(np.trapezoid(excess, t)) / (g0 - float(law.long_term_shear_modulus))
    return mean_time * g0 / g_inf


@dataclass(frozen=True)
class WindowCheck:
    """How the averaging window was chosen and how steady it was.

    rule: the skip rule that set the start, in words. skip_distance: m of sliding skipped.
    stationarity: max over F_N, F_T, A_c of |mean(window) - mean(window before)| / |mean(window)|, 1.
    stationary: stationarity <= STATIONARITY_LIMIT. load_error: F_N window mean / target - 1.
    load_held: |load_error| <= LOAD_LIMIT. creep_time: s, of the law (see creep_time).
    """

    rule: str
    skip_distance: float
    stationarity: float
    stationary: bool
    load_error: float
    load_held: bool
    creep_time: float
