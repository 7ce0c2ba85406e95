"""Time-temperature superposition of raw multi-temperature frequency sweeps: shift factors, WLF, master curve.

Each sweep (one temperature) is shifted horizontally in log frequency onto its neighbour, from the
reference temperature outwards (colder sweeps to higher reduced frequency). The shift between two
neighbours is their horizontal distance at equal storage modulus (M' rises monotonically with
frequency, so each new point's M' has one frequency on the placed sweep). Where M' is nearly flat
(the glassy end) the distance is ill-determined: a few per cent of M' scatter moves it by tenths
of a decade, and the error adds up sweep by sweep. So every shift carries its standard error:
each neighbour step's (see `_pair_shift`), the steps' variances added down the chain from the
reference sweep (taken as independent, though neighbouring steps share a sweep). WLF
constants are then fitted to the shifts, and the shifted points, sorted, are the master curve at
the reference temperature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.materials.master_curve import MasterCurve
from shoetrib.materials.shift_laws import WLFShift, fit_wlf
from shoetrib.materials.viscoelastic_csv import FREQUENCY_UNITS_HZ, MODULUS_UNITS_PA, read_headed_csv


@dataclass(frozen=True)
class RawSweeps:
    """Frequency sweeps at several temperatures: one row per point. Moduli in Pa, f in Hz, T in C."""

    frequency_hz: np.ndarray
    storage_pa: np.ndarray
    loss_pa: np.ndarray
    temperature_c: np.ndarray
    sweep: np.ndarray  # integer sweep id per point (the Set column, else one per rounded temperature)
    modulus: str = "E"
    source: str = ""

    def sweep_temperatures_c(self) -> dict[int, float]:
        return {int(k): float(np.mean(self.temperature_c[self.sweep == k])) for k in np.unique(self.sweep)}


def read_raw_sweeps(path: str | Path) -> RawSweeps:
    """A CSV with columns f, E_stor, E_loss (or G_...), T and optionally Set, units on line 2."""
    file = str(path)
    lines, columns = read_headed_csv(path)
    names = [name for name, _ in columns]
    modulus = "E" if "E_stor" in names else "G"
    wanted = ["f", f"{modulus}_stor", f"{modulus}_loss", "T"]
    missing = [w for w in wanted if w not in names]
    if missing:
        raise InputError(f"missing column(s) {', '.join(missing)}", file=file, line=1, value=",".join(names),
                         valid="f, E_stor, E_loss (or G_...), T [C], optional Set")
    index = [names.index(w) for w in wanted]
    set_index = names.index("Set") if "Set" in names else None
    f_unit, storage_unit, loss_unit = (columns[i][1] for i in index[:3])
    if f_unit not in FREQUENCY_UNITS_HZ or storage_unit not in MODULUS_UNITS_PA or loss_unit not in MODULUS_UNITS_PA:
        raise InputError("unknown unit", file=file, line=2, value=[f_unit, storage_unit, loss_unit],
                         valid=f"f in {', '.join(FREQUENCY_UNITS_HZ)}; moduli in {', '.join(MODULUS_UNITS_PA)}")
    rows = []
    for line_number, line in enumerate(lines[2:], start=3):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            row = [float(cells[i]) for i in index]
            row.append(float(cells[set_index]) if set_index is not None else math.nan)
        except (ValueError, IndexError):
            raise InputError("not a number", file=file, line=line_number, value=line,
                             valid="numbers in every used column") from None
        if not (row[0] > 0 and row[1] > 0 and row[2] >= 0 and all(math.isfinite(v) for v in row[:4])):
            raise InputError("f and storage must be > 0, loss >= 0", file=file, line=line_number, value=line)
        rows.append(row)
    data = np.array(rows)
    sweep = data[:, 4] if set_index is not None else np.round(data[:, 3])
    return RawSweeps(data[:, 0] * FREQUENCY_UNITS_HZ[f_unit], data[:, 1] * MODULUS_UNITS_PA[storage_unit],
                     data[:, 2] * MODULUS_UNITS_PA[loss_unit], data[:, 3], sweep.astype(int), modulus, file)


SWEEP_CURVE_DEGREE = 2  # a sweep spans about 3 decades: a line would count its curvature as scatter


def _sweep_scatter(log_f: np.ndarray, log_storage: np.ndarray) -> tuple[float, float]:
    """(slope d ln M'/d log10 f at the sweep's centre, residual sum of squares) of a least-squares
    quadratic in log f through one sweep."""
    curve, residual, *_ = np.polyfit(log_f, log_storage, SWEEP_CURVE_DEGREE, full=True)
    slope = float(np.polyval(np.polyder(curve), np.mean(log_f)))
    return slope, (float(residual[0]) if residual.size else 0.0)


def _pair_shift(placed_log_f: np.ndarray, placed_log_storage: np.ndarray, log_f: np.ndarray,
                log_storage: np.ndarray) -> tuple[float, float]:
    """(s, its standard error), decades: the shift that puts (log_f + s, log_storage) on the placed sweep.

    For each new point whose M' lies inside the placed sweep's M' range, the placed sweep's log f
    at that M' (interpolated, M' sorted) minus the point's log f; the mean of these is the shift.
    Without overlap in M', the placed sweep's end is extended by a line through its last 4 points.

    Standard error: from 3 overlapping points, the spread of the per-point distances over
    sqrt(count); with fewer, the noise floor of a horizontal distance between two noisy curves,
    sigma / |slope| sqrt(1/n1 + 1/n2), sigma the pooled scatter of ln M' about each sweep's own
    quadratic, slope their mean d ln M'/d log10 f. Where M' hardly changes with frequency (the
    glass) the slope is small and the step uncertain. On synthetic sweeps with 0.5 % noise the
    actual errors are 0.98 of these rms (tests/test_master_curve.py).
    """
    slopes, sums = zip(_sweep_scatter(placed_log_f, placed_log_storage), _sweep_scatter(log_f, log_storage))
    counts = (placed_log_f.size, log_f.size)
    sigma = math.sqrt(sum(sums) / max(sum(counts) - 2 * (SWEEP_CURVE_DEGREE + 1), 1))
    slope = max(abs(0.5 * (slopes[0] + slopes[1])), 1e-12)
    noise_error = sigma / slope * math.sqrt(1.0 / counts[0] + 1.0 / counts[1])
    order = np.argsort(placed_log_storage)
    inside = (log_storage >= placed_log_storage.min()) & (log_storage <= placed_log_storage.max())
    if inside.any():
        distances = np.interp(log_storage[inside], placed_log_storage[order], placed_log_f[order]) - log_f[inside]
        if distances.size >= 3:
            return float(np.mean(distances)), float(np.std(distances, ddof=1) / math.sqrt(distances.size))
        return float(np.mean(distances)), noise_error
    if log_storage.min() > placed_log_storage.max():  # stiffer: beyond the placed sweep's high end
        line = np.polyfit(placed_log_storage[order][-4:], placed_log_f[order][-4:], 1)
        return float(np.mean(np.polyval(line, log_storage[:4]) - log_f[:4])), noise_error
    line = np.polyfit(placed_log_storage[order][:4], placed_log_f[order][:4], 1)
    return float(np.mean(np.polyval(line, log_storage[-4:]) - log_f[-4:])), noise_error


@dataclass(frozen=True)
class ShiftResult:
    """log10 a_T per sweep temperature (C), the WLF fit to them, and the shifted master curve.

    log10_shift_errors: each shift's standard error (decades) relative to the reference sweep.
    """

    temperatures_c: np.ndarray
    log10_shifts: np.ndarray
    wlf: WLFShift
    master: MasterCurve
    log10_shift_errors: np.ndarray

    def wlf_shifts(self) -> np.ndarray:
        return np.array([self.wlf.log10_shift(t) for t in self.temperatures_c])


def shift_sweeps(sweeps: RawSweeps, reference_temperature_c: float) -> ShiftResult:
    """Shift every sweep onto the master curve at `reference_temperature_c` (the sweep nearest it is 0)."""
    temperatures = sweeps.sweep_temperatures_c()
    order = sorted(temperatures, key=lambda k: temperatures[k])
    if len(order) < 2:
        raise InputError("one temperature only: nothing to shift", file=sweeps.source, key="T",
                         valid="sweeps at two or more temperatures")
    start = min(order, key=lambda k: abs(temperatures[k] - reference_temperature_c))
    position = order.index(start)

    def sweep_logs(k):
        mask = sweeps.sweep == k
        sort = np.argsort(sweeps.frequency_hz[mask])
        return np.log10(sweeps.frequency_hz[mask][sort]), np.log(sweeps.storage_pa[mask][sort])

    shifts = {start: 0.0}
    variances = {start: 0.0}
    for direction in (+1, -1):  # warmer sweeps (lower reduced f), then colder ones
        previous = start
        index = position + direction
        while 0 <= index < len(order):
            k = order[index]
            placed_f, placed_s = sweep_logs(previous)
            shifts[k], error = _pair_shift(placed_f + shifts[previous], placed_s, *sweep_logs(k))
            variances[k] = variances[previous] + error ** 2
            previous = k
            index += direction
    temps = np.array([temperatures[k] for k in order])
    logs = np.array([shifts[k] for k in order])
    errors = np.sqrt([variances[k] for k in order])
    # a sweep within 1 K of the reference is the reference (nominal temperatures); else interpolate the zero
    nearest = float(temperatures[start])
    reference_shift = 0.0 if abs(nearest - reference_temperature_c) <= 1.0 else float(
        np.interp(reference_temperature_c, temps, logs))
    logs = logs - reference_shift
    wlf = fit_wlf(temps, logs, reference_temperature_c)
    by_sweep = dict(zip(order, logs))
    reduced = sweeps.frequency_hz * 10.0 ** np.array([by_sweep[k] for k in sweeps.sweep])
    sort = np.argsort(reduced)
    master = MasterCurve(reduced[sort], sweeps.storage_pa[sort], sweeps.loss_pa[sort], sweeps.modulus,
                         f"{sweeps.source} shifted to {reference_temperature_c:g} C")
    return ShiftResult(temps, logs, wlf, master, errors)
