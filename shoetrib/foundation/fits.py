"""Curve fits the studies report: exponential decay (Eq. 4-7, 5-2), power law (Eq. 5-3), with R^2 and
standard errors of the parameters, and shape-preserving interpolants."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CurveFit:
    """Fitted parameters with their standard errors (from the covariance) and the fit quality."""

    model: str
    names: tuple[str, ...]
    values: tuple[float, ...]
    standard_errors: tuple[float, ...]
    r_squared: float
    rms_residual: float

    def value(self, name: str) -> float:
        return self.values[self.names.index(name)]

    def error(self, name: str) -> float:
        return self.standard_errors[self.names.index(name)]


def r_squared(observed: np.ndarray, predicted: np.ndarray) -> float:
    residual = np.sum((observed - predicted) ** 2)
    total = np.sum((observed - np.mean(observed)) ** 2)
    return float(1.0 - residual / total) if total > 0 else float("nan")


def _fit(function, x, y, initial, names, model, bounds) -> CurveFit:
    from scipy.optimize import curve_fit

    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(x) < len(names) + 1:
        raise ValueError(f"{model}: {len(x)} points cannot fit {len(names)} parameters with an error estimate")
    values, covariance = curve_fit(function, x, y, p0=initial, bounds=bounds, maxfev=20000)
    errors = np.sqrt(np.clip(np.diag(covariance), 0.0, np.inf))
    predicted = function(x, *values)
    return CurveFit(model=model, names=names, values=tuple(float(v) for v in values),
                    standard_errors=tuple(float(e) for e in errors), r_squared=r_squared(y, predicted),
                    rms_residual=float(np.sqrt(np.mean((y - predicted) ** 2))))


def exponential_decay(x, value_inf, value_0, rate):
    return value_inf + (value_0 - value_inf) * np.exp(-rate * x)


def fit_exponential_decay(x, y, *, model: str = "y = y_inf + (y_0 - y_inf) exp(-rate x)") -> CurveFit:
    """Fit y = y_inf + (y_0 - y_inf) exp(-rate x): COF_micro(p) (Eq. 4-7) and COF(F) (Eq. 5-2)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    span = max(np.ptp(x), np.finfo(float).tiny)
    initial = (float(y[np.argmax(x)]), float(y[np.argmin(x)]), 3.0 / span)
    return _fit(exponential_decay, x, y, initial, ("value_inf", "value_0", "rate"), model,
                bounds=([-np.inf, -np.inf, 0.0], [np.inf, np.inf, np.inf]))


def power_law(x, coefficient, exponent):
    return coefficient * np.power(x, exponent)


def fit_power_law(x, y, *, model: str = "y = a x^b") -> CurveFit:
    """Fit y = a x^b (contact area against load, Eq. 5-3); started from the log-log line."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    slope, intercept = np.polyfit(np.log(x), np.log(y), 1)
    return _fit(power_law, x, y, (float(np.exp(intercept)), float(slope)), ("a", "b"), model,
                bounds=([0.0, -np.inf], [np.inf, np.inf]))


def shape_preserving_interpolant(x, y):
    """A monotone piecewise-cubic (PCHIP) interpolant through (x, y): no overshoot between points."""
    from scipy.interpolate import PchipInterpolator

    order = np.argsort(x)
    return PchipInterpolator(np.asarray(x, dtype=float)[order], np.asarray(y, dtype=float)[order],
                             extrapolate=False)
