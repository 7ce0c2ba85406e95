"""Broadband master curves: reading and checking E'(f), E''(f), and a non-negative Prony series over all decades.

The fit places relaxation times on a log grid (about one per decade of the data, plus one
decade beyond each end), solves non-negative least squares (NNLS) on relative residuals of the
storage and loss moduli (every decade counts alike), then polishes moduli and times by least
squares on ln(M'_fit/M') and ln(tan_fit/tan), each time free to move half a grid step (so the
arms stay ordered, about one per decade, and the series can be shifted in temperature and cut to
a run's band); the moduli stay >= 0 (they are fitted as logarithms).

Errors are reported per decade of frequency: the rms relative error of the storage modulus,
(M'_fit - M'_data) / M'_data, and of the loss tangent, (tan_fit - tan_data) / tan_data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.materials.viscoelastic_csv import DataKind, read_viscoelastic_csv

MAX_POLISH_EVALUATIONS = 400  # bounds the polish on flat directions (each step is cheap with lsmr)
MIN_DECADES = 3.0  # a master curve narrower than this is a frequency sweep, not a master curve
# E' of a passive material rises with frequency (Kramers-Kronig); measured points scatter, so a
# decade's median may fall this far below an earlier decade's before the curve counts as non-monotone.
MONOTONE_TOLERANCE = 0.05


@dataclass(frozen=True)
class MasterCurve:
    """Storage and loss modulus (Pa) against frequency (Hz) at one reference temperature.

    modulus: "E" (Young's) or "G" (shear). source: where the numbers came from (a file or a preset).
    """

    frequency_hz: np.ndarray
    storage_pa: np.ndarray
    loss_pa: np.ndarray
    modulus: str = "E"
    source: str = ""

    @property
    def decades(self) -> float:
        return float(np.log10(self.frequency_hz.max() / self.frequency_hz.min()))


def decade_medians(frequency_hz: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(decade index floor(log10 f), median of values in that decade) for every decade holding data."""
    decade = np.floor(np.log10(frequency_hz)).astype(int)
    indices = np.unique(decade)
    return indices, np.array([np.median(values[decade == k]) for k in indices])


def check_master_curve(curve: MasterCurve, *, where: str | None = None, file: str | None = None) -> MasterCurve:
    """Raise InputError naming the problem for a curve no passive material can have; return it sorted.

    Checks: finite frequencies > 0; storage > 0; loss >= 0 (E'' < 0 would generate energy);
    E' non-decreasing with frequency (per-decade medians, MONOTONE_TOLERANCE for scatter); at
    least MIN_DECADES decades of frequency.
    """
    f = np.asarray(curve.frequency_hz, dtype=float)
    storage = np.asarray(curve.storage_pa, dtype=float)
    loss = np.asarray(curve.loss_pa, dtype=float)
    name = curve.modulus
    if not (f.shape == storage.shape == loss.shape) or f.ndim != 1:
        raise InputError("frequency, storage and loss lists differ in length", file=file, key=where,
                         value=(f.size, storage.size, loss.size), valid="one storage and one loss value per frequency")
    if not np.all(np.isfinite(f) & (f > 0.0)):
        raise InputError("frequencies must be finite and > 0", file=file, key=where,
                         value=float(f[~(np.isfinite(f) & (f > 0.0))][0]), valid="f > 0 Hz")
    bad = ~np.isfinite(loss) | (loss < 0.0)
    if bad.any():
        index = int(np.argmax(bad))
        raise InputError(f"{name}'' < 0 at f = {f[index]:.4g} Hz: a negative loss modulus generates energy",
                         file=file, key=where, value=float(loss[index]), valid=f"{name}'' >= 0")
    bad = ~np.isfinite(storage) | (storage <= 0.0)
    if bad.any():
        index = int(np.argmax(bad))
        raise InputError(f"{name}' <= 0 at f = {f[index]:.4g} Hz", file=file, key=where,
                         value=float(storage[index]), valid=f"{name}' > 0")
    order = np.argsort(f)
    f, storage, loss = f[order], storage[order], loss[order]
    decades = float(np.log10(f[-1] / f[0]))
    if decades < MIN_DECADES:
        raise InputError(f"the curve spans {decades:.2f} decades of frequency, too few for a master curve",
                         file=file, key=where, value=[float(f[0]), float(f[-1])],
                         valid=f"at least {MIN_DECADES:g} decades (shift multi-temperature sweeps into one first)")
    indices, medians = decade_medians(f, storage)
    running = np.maximum.accumulate(medians)
    falls = medians < (1.0 - MONOTONE_TOLERANCE) * running
    if falls.any():
        k = int(np.argmax(falls))
        raise InputError(f"{name}' falls with frequency: its median in 1e{indices[k]}-1e{indices[k] + 1} Hz is "
                         f"{100 * (1 - medians[k] / running[k]):.0f} % below an earlier decade's "
                         "(a passive material's storage modulus cannot fall as frequency rises)",
                         file=file, key=where, value=float(medians[k]),
                         valid=f"per-decade medians non-decreasing within {100 * MONOTONE_TOLERANCE:g} %")
    return MasterCurve(f, storage, loss, curve.modulus, curve.source)


def read_master_curve(path: str | Path) -> MasterCurve:
    """A master curve from a CSV file (f, E_stor, E_loss or G_...; units on line 2) or a whitespace table.

    The whitespace form is three columns f (Hz), storage, loss, with `#` comment lines; the
    modulus unit is read from the comments ("(MPa)", "(GPa)", "(kPa)" or "(Pa)", MPa if none) and
    the modulus kind from them too (G if a comment names G', else E). The curve is not checked here.
    """
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except OSError as error:
        raise InputError(f"cannot read master-curve file: {error.strerror}", file=file) from None
    first = text.lstrip().splitlines()[0] if text.strip() else ""
    if "," in first and not first.startswith("#"):
        data = read_viscoelastic_csv(path)
        if data.kind is not DataKind.FREQUENCY:
            raise InputError("not a frequency master curve", file=file,
                             valid="columns f, E_stor, E_loss (or G_stor, G_loss)")
        return MasterCurve(data.abscissa, data.values[0], data.values[1], data.modulus, file)
    comments = " ".join(line for line in text.splitlines() if line.lstrip().startswith("#"))
    factor = 1e6
    for unit, value in (("(GPa)", 1e9), ("(MPa)", 1e6), ("(kPa)", 1e3), ("(Pa)", 1.0)):
        if unit in comments:
            factor = value
            break
    modulus = "G" if "G'" in comments else "E"
    rows = []
    for line_number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        cells = stripped.replace(",", " ").split()
        try:
            values = [float(cell) for cell in cells[:3]]
        except ValueError:
            raise InputError("not a number", file=file, line=line_number, value=stripped,
                             valid="three numbers: f (Hz), storage, loss") from None
        if len(values) < 3:
            raise InputError("fewer than three columns", file=file, line=line_number, value=stripped,
                             valid="three numbers: f (Hz), storage, loss")
        rows.append(values)
    if len(rows) < 3:
        raise InputError("fewer than three data rows", file=file, valid="at least three rows")
    data = np.array(rows)
    return MasterCurve(data[:, 0], data[:, 1] * factor, data[:, 2] * factor, modulus, file)


@dataclass(frozen=True)
class DecadeErrors:
    """Fit errors per decade: decade k covers 10^k to 10^(k+1) Hz; rms relative errors, 1."""

    decade: np.ndarray
    point_count: np.ndarray
    storage_rms: np.ndarray
    loss_tangent_rms: np.ndarray

    def rows(self) -> list[dict]:
        return [{"decade_hz": f"1e{k}-1e{k + 1}", "points": int(n), "storage_rms": float(s),
                 "loss_tangent_rms": float(t)}
                for k, n, s, t in zip(self.decade, self.point_count, self.storage_rms, self.loss_tangent_rms)]


def decade_errors(frequency_hz, storage_data, loss_data, storage_model, loss_model) -> DecadeErrors:
    f = np.asarray(frequency_hz, dtype=float)
    storage_error = np.asarray(storage_model) / np.asarray(storage_data) - 1.0
    tangent_error = (np.asarray(loss_model) / np.asarray(storage_model)) / (
        np.asarray(loss_data) / np.asarray(storage_data)) - 1.0
    decade = np.floor(np.log10(f)).astype(int)
    indices = np.unique(decade)
    counts, storage_rms, tangent_rms = [], [], []
    for k in indices:
        mask = decade == k
        counts.append(int(mask.sum()))
        storage_rms.append(float(np.sqrt(np.mean(storage_error[mask] ** 2))))
        tangent_rms.append(float(np.sqrt(np.mean(tangent_error[mask] ** 2))))
    return DecadeErrors(indices, np.array(counts), np.array(storage_rms), np.array(tangent_rms))


@dataclass(frozen=True)
class BroadbandFit:
    """M(t) = long_term_modulus_pa + sum moduli_pa exp(-t / relaxation_times_s) over all the data's decades.

    Moduli in the data's modulus (E or G), Pa; times in s, longest first; zero-modulus arms dropped.
    storage_rms, loss_tangent_rms: rms relative errors over all points; per_decade: the same by decade.
    """

    long_term_modulus_pa: float
    moduli_pa: np.ndarray
    relaxation_times_s: np.ndarray
    storage_rms: float
    loss_rms: float
    loss_tangent_rms: float
    per_decade: DecadeErrors

    @property
    def term_count(self) -> int:
        return int(self.moduli_pa.size)

    def complex_modulus(self, omega_rad_s) -> np.ndarray:
        return prony_complex_modulus(self.long_term_modulus_pa, self.moduli_pa, self.relaxation_times_s,
                                     omega_rad_s)


def prony_complex_modulus(long_term_pa: float, moduli_pa, times_s, omega_rad_s) -> np.ndarray:
    """M*(w) = M_inf + sum M_m i w tau_m / (1 + i w tau_m), Pa."""
    iwt = 1j * np.asarray(omega_rad_s, dtype=float)[..., None] * np.asarray(times_s, dtype=float)
    return long_term_pa + (np.asarray(moduli_pa, dtype=float) * iwt / (1.0 + iwt)).sum(-1)


def relaxation_time_grid(frequency_min_hz: float, frequency_max_hz: float, *, arms_per_decade: float = 1.0,
                         margin_decades: float = 1.0) -> np.ndarray:
    """Log-even relaxation times covering 1/(2 pi f) over the band plus `margin_decades` each side."""
    low = math.log10(1.0 / (2.0 * math.pi * frequency_max_hz)) - margin_decades
    high = math.log10(1.0 / (2.0 * math.pi * frequency_min_hz)) + margin_decades
    count = max(2, int(round((high - low) * arms_per_decade)) + 1)
    return 10.0 ** np.linspace(high, low, count)


def _design(frequency_hz: np.ndarray, taus: np.ndarray) -> np.ndarray:
    wt = 2.0 * np.pi * frequency_hz[:, None] * taus
    storage = np.column_stack([np.ones_like(frequency_hz), wt ** 2 / (1.0 + wt ** 2)])
    loss = np.column_stack([np.zeros_like(frequency_hz), wt / (1.0 + wt ** 2)])
    return np.vstack([storage, loss])


def _polish(frequency_hz: np.ndarray, taus: np.ndarray, storage: np.ndarray, loss: np.ndarray,
            coefficients: np.ndarray, storage_weight: float) -> tuple[np.ndarray, np.ndarray]:
    """Least squares on [w ln(M'_fit/M'), ln(tan_fit/tan)] over ln-moduli and the times, from the NNLS fit.

    Each time may move by up to half a grid step from its grid place (the arms stay ordered, about one
    per decade): a spectrum whose features fall between grid points is then followed too.
    """
    from scipy.optimize import least_squares

    n = storage.size
    count = taus.size
    positive = loss > 0.0
    scale = float(np.median(storage))
    low, high = math.log(1e-12), math.log(1e6)
    log_grid = np.log10(taus)
    half_step = 0.5 * float(np.min(np.abs(np.diff(log_grid)))) if count > 1 else 0.5

    def unpack(parameters):
        return scale * np.exp(parameters[: count + 1]), 10.0 ** (log_grid + parameters[count + 1:])

    def residual(parameters):
        moduli, times = unpack(parameters)
        model = _design(frequency_hz, times) @ moduli
        storage_log_error = np.log(model[:n] / storage)
        loss_log_error = np.log(np.maximum(model[n:][positive], 1e-300) / loss[positive])
        return np.concatenate([storage_weight * storage_log_error, loss_log_error - storage_log_error[positive]])

    omega = 2.0 * np.pi * frequency_hz

    def jacobian(parameters):
        # analytic: d ln S and d ln L by ln-moduli (p) and log10-times (q); x = w tau, dx/dq = x ln 10
        moduli, times = unpack(parameters)
        x = omega[:, None] * times
        denominator = 1.0 + x ** 2
        storage_columns = np.column_stack([np.full(n, moduli[0]), moduli[1:] * x ** 2 / denominator])
        loss_columns = np.column_stack([np.zeros(n), moduli[1:] * x / denominator])
        storage_time = moduli[1:] * 2.0 * x ** 2 / denominator ** 2 * math.log(10.0)
        loss_time = moduli[1:] * (1.0 - x ** 2) * x / denominator ** 2 * math.log(10.0)
        d_storage = np.hstack([storage_columns, storage_time])
        d_loss = np.hstack([loss_columns, loss_time])
        storage_model = d_storage[:, 0] + storage_columns[:, 1:].sum(1)
        loss_model = np.maximum(loss_columns.sum(1), 1e-300)
        d_log_storage = d_storage / storage_model[:, None]
        d_log_loss = d_loss / loss_model[:, None]
        return np.vstack([storage_weight * d_log_storage, (d_log_loss - d_log_storage)[positive]])

    start = np.concatenate([np.clip(np.log(np.maximum(coefficients, 1e-6 * scale) / scale), low, high),
                            np.zeros(count)])
    lower = np.concatenate([np.full(count + 1, low), np.full(count, -half_step)])
    upper = np.concatenate([np.full(count + 1, high), np.full(count, half_step)])
    # lsmr with Jacobian scaling: no dense SVD per step (slow on a busy multi-threaded BLAS), and it
    # reaches the same minimum as the exact solver on the round-trip test (0.1 %)
    solution = least_squares(residual, start, jac=jacobian, bounds=(lower, upper), max_nfev=MAX_POLISH_EVALUATIONS,
                             tr_solver="lsmr", x_scale="jac")
    moduli, times = unpack(solution.x)
    moduli[solution.x[: count + 1] <= low + 1e-6] = 0.0  # at the floor: an arm the data do not want
    return moduli, times


def fit_broadband(frequency_hz, storage_pa, loss_pa, *, arms_per_decade: float = 1.0, margin_decades: float = 1.0,
                  storage_weight: float = 1.0, polish: bool = True) -> BroadbandFit:
    """Fit a non-negative Prony series to M'(f), M''(f) over all decades (see the module docstring).

    The polish minimises sum (w ln(M'_fit/M'_data))^2 + (ln(tan_fit/tan_data))^2 with
    w = `storage_weight`: measured master curves are often not Kramers-Kronig consistent (shifted
    filled-rubber data), so no linear law matches M' and M'' both; w < 1 trades M' for tan delta.
    w = 0 fits tan delta alone (the best any non-negative Prony series on this grid can do for it);
    tan delta does not change when every modulus is multiplied by one factor, so that factor is
    then the one that fits ln M' best (the shape follows tan delta, the level follows M').
    Loss values of exactly zero are left out of the relative residuals (they carry no scale).
    """
    if not 0.0 <= storage_weight <= 10.0:
        raise InputError("out of range", key="storage_weight", value=storage_weight,
                         valid="0 <= w <= 10 (0: tan delta alone)")
    from scipy.optimize import nnls

    f = np.asarray(frequency_hz, dtype=float)
    storage = np.asarray(storage_pa, dtype=float)
    loss = np.asarray(loss_pa, dtype=float)
    taus = relaxation_time_grid(f.min(), f.max(), arms_per_decade=arms_per_decade, margin_decades=margin_decades)
    design = _design(f, taus)
    data = np.concatenate([storage, loss])
    used = data > 0.0
    weighted = design[used] / data[used, None]
    coefficients, _ = nnls(weighted, np.ones(int(used.sum())), maxiter=100 * design.shape[1])
    if polish:
        coefficients, taus = _polish(f, taus, storage, loss, coefficients, storage_weight)
    if storage_weight == 0.0:
        # the tan-delta-only polish leaves the common level free: the factor that fits ln M' best
        storage_model = (_design(f, taus) @ coefficients)[: f.size]
        coefficients = coefficients * math.exp(float(np.mean(np.log(storage / storage_model))))
    model = _design(f, taus) @ coefficients
    n = f.size
    storage_model, loss_model = model[:n], model[n:]
    per_decade = decade_errors(f, storage, loss, storage_model, loss_model)
    storage_error = storage_model / storage - 1.0
    positive = loss > 0.0
    loss_error = loss_model[positive] / loss[positive] - 1.0
    tangent_error = (loss_model[positive] / storage_model[positive]) / (loss[positive] / storage[positive]) - 1.0
    keep = coefficients[1:] > 0.0
    return BroadbandFit(float(coefficients[0]), coefficients[1:][keep], taus[keep],
                        float(np.sqrt(np.mean(storage_error ** 2))), float(np.sqrt(np.mean(loss_error ** 2))),
                        float(np.sqrt(np.mean(tangent_error ** 2))), per_decade)
