"""Identify a Prony series from measured relaxation or dynamic-modulus data, and write a material file.

The fit starts as a non-negative least-squares (NNLS) problem: relaxation times are placed
log-evenly across the data range and the moduli follow from NNLS on relative residuals (so every
decade of the data counts alike). Optionally (the default) moduli and times are then refined
together by least squares on ln(model/data). With no term count given, 1..8 terms are tried and the
smallest count whose error is within 5 % of the best is kept.

The fit error reported everywhere is the rms of ln(model / data) over all fitted values
(storage and loss together for dynamic data): about the rms relative error when it is small.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.materials.viscoelastic_csv import DataKind, ViscoelasticData, read_viscoelastic_csv

MAX_TERMS = 8  # what the Warp law (kernels.viscoelastic.MAX_MAXWELL_TERMS) can hold


@dataclass(frozen=True)
class PronyFit:
    """M(t) = long_term_modulus_pa + sum moduli_pa exp(-t / relaxation_times_s), Pa and s.

    rms_log_error: rms of ln(model/data) over all fitted values; max_log_error: largest
    |ln(model/data)|; component_rms_log_errors: the rms per data column (relaxation: one value;
    dynamic: storage, loss). Terms whose modulus came out zero are dropped.
    """

    long_term_modulus_pa: float
    moduli_pa: np.ndarray
    relaxation_times_s: np.ndarray
    rms_log_error: float
    max_log_error: float
    component_rms_log_errors: tuple[float, ...] = ()

    @property
    def term_count(self) -> int:
        return int(self.moduli_pa.size)

    def relaxation_modulus(self, t_s) -> np.ndarray:
        t = np.asarray(t_s, dtype=float)[..., None]
        return self.long_term_modulus_pa + (self.moduli_pa * np.exp(-t / self.relaxation_times_s)).sum(-1)

    def complex_modulus(self, omega_rad_s) -> np.ndarray:
        iwt = 1j * np.asarray(omega_rad_s, dtype=float)[..., None] * self.relaxation_times_s
        return self.long_term_modulus_pa + (self.moduli_pa * iwt / (1.0 + iwt)).sum(-1)

    def scaled(self, factor: float) -> "PronyFit":
        """The same fit with every modulus times `factor` (E -> G is 1 / (2 (1 + nu)))."""
        return PronyFit(self.long_term_modulus_pa * factor, self.moduli_pa * factor, self.relaxation_times_s,
                        self.rms_log_error, self.max_log_error, self.component_rms_log_errors)


# A basis maps (abscissa, taus) to the design matrix whose columns are [long-term, term 1, ...].
Basis = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _relaxation_basis(time_s: np.ndarray, taus: np.ndarray) -> np.ndarray:
    return np.column_stack([np.ones_like(time_s), np.exp(-time_s[:, None] / taus)])


def _frequency_basis(frequency_hz: np.ndarray, taus: np.ndarray) -> np.ndarray:
    wt = 2.0 * np.pi * frequency_hz[:, None] * taus
    storage = np.column_stack([np.ones_like(frequency_hz), wt**2 / (1.0 + wt**2)])
    loss = np.column_stack([np.zeros_like(frequency_hz), wt / (1.0 + wt**2)])
    return np.vstack([storage, loss])


def _solve_moduli(basis: np.ndarray, data: np.ndarray) -> np.ndarray:
    """NNLS on relative residuals (basis @ c / data - 1), so every decade of the data counts alike."""
    from scipy.optimize import nnls

    weighted = basis / data[:, None]
    coefficients, _ = nnls(weighted, np.ones_like(data), maxiter=50 * basis.shape[1])
    return coefficients


def _refine_in_log_space(basis_of: Basis, abscissa: np.ndarray, data: np.ndarray, coefficients: np.ndarray,
                         log_taus: np.ndarray, log_tau_bounds: tuple[float, float]):
    """Least squares on ln(model/data) over all ln-moduli and log10-times, started from the NNLS fit.

    Working in logarithms keeps the moduli positive and weights a factor-of-two miss alike at every
    decade; the NNLS start avoids the local minima a cold start falls into.
    """
    from scipy.optimize import least_squares

    scale = float(np.mean(data))
    count = log_taus.size
    floor = 1e-12  # moduli below floor * scale are zero for every practical purpose
    start = np.concatenate([np.log(np.maximum(coefficients / scale, 1e-4)), log_taus])
    lower = np.concatenate([np.full(count + 1, math.log(floor)), np.full(count, log_tau_bounds[0])])
    upper = np.concatenate([np.full(count + 1, math.log(1e3)), np.full(count, log_tau_bounds[1])])

    def residual(parameters: np.ndarray) -> np.ndarray:
        moduli = scale * np.exp(parameters[: count + 1])
        return np.log(basis_of(abscissa, 10.0 ** parameters[count + 1:]) @ moduli / data)

    solution = least_squares(residual, np.clip(start, lower, upper), bounds=(lower, upper))
    moduli = scale * np.exp(solution.x[: count + 1])
    moduli[solution.x[: count + 1] <= math.log(floor) + 1e-6] = 0.0
    return moduli, solution.x[count + 1:]


def _fit_terms(basis_of: Basis, abscissa: np.ndarray, data: np.ndarray, tau_range: tuple[float, float],
               term_count: int, refine: bool) -> PronyFit:
    lo, hi = np.log10(tau_range[0]), np.log10(tau_range[1])
    # Centres of equal log-intervals: a fair start that leaves room at both ends of the data.
    log_taus = lo + (np.arange(term_count) + 0.5) * (hi - lo) / term_count
    coefficients = _solve_moduli(basis_of(abscissa, 10.0**log_taus), data)
    if refine:
        coefficients, log_taus = _refine_in_log_space(basis_of, abscissa, data, coefficients, log_taus,
                                                      (lo - 1.0, hi + 1.0))
    taus = 10.0**log_taus
    model = basis_of(abscissa, taus) @ coefficients
    log_error = np.log(np.maximum(model, 1e-300) / data)
    components = np.split(log_error, len(data) // len(abscissa))
    keep = coefficients[1:] > 0.0
    order = np.argsort(taus[keep])[::-1]  # longest time first, as in the dissertation's tables
    return PronyFit(float(coefficients[0]), coefficients[1:][keep][order], taus[keep][order],
                    float(np.sqrt(np.mean(log_error**2))), float(np.abs(log_error).max()),
                    tuple(float(np.sqrt(np.mean(c**2))) for c in components))


def _fit_best(basis_of: Basis, abscissa: np.ndarray, data: np.ndarray, tau_range: tuple[float, float],
              term_count: int | None, refine: bool) -> PronyFit:
    if term_count is not None:
        if not 1 <= term_count <= MAX_TERMS:
            raise InputError("unsupported term count", key="term_count", value=term_count, valid=f"1 to {MAX_TERMS}")
        return _fit_terms(basis_of, abscissa, data, tau_range, term_count, refine)
    fits = [_fit_terms(basis_of, abscissa, data, tau_range, n, refine) for n in range(1, MAX_TERMS + 1)]
    best = min(fit.rms_log_error for fit in fits)
    return next(fit for fit in fits if fit.rms_log_error <= 1.05 * best)


def fit_relaxation(time_s, modulus_pa, *, term_count: int | None = None, refine: bool = True) -> PronyFit:
    """Fit M(t) = M_inf + sum M_m exp(-t/tau_m) to relaxation data (t in s > 0, modulus in Pa > 0)."""
    t = np.asarray(time_s, dtype=float)
    return _fit_best(_relaxation_basis, t, np.asarray(modulus_pa, dtype=float), (t.min(), t.max()),
                     term_count, refine)


def fit_frequency(frequency_hz, storage_pa, loss_pa, *, term_count: int | None = None,
                  refine: bool = True) -> PronyFit:
    """Fit M' and M'' of a Prony series to dynamic data (f in Hz, moduli in Pa, all > 0)."""
    f = np.asarray(frequency_hz, dtype=float)
    data = np.concatenate([np.asarray(storage_pa, dtype=float), np.asarray(loss_pa, dtype=float)])
    tau_range = (1.0 / (2.0 * np.pi * f.max()), 1.0 / (2.0 * np.pi * f.min()))
    return _fit_best(_frequency_basis, f, data, tau_range, term_count, refine)


def fit_data(data: ViscoelasticData, *, term_count: int | None = None, refine: bool = True) -> PronyFit:
    """Fit the data's own modulus (E or G, as in the file)."""
    if data.kind is DataKind.RELAXATION:
        return fit_relaxation(data.abscissa, data.values[0], term_count=term_count, refine=refine)
    return fit_frequency(data.abscissa, *data.values, term_count=term_count, refine=refine)


@dataclass(frozen=True)
class FitReport:
    """The outcome of `fit_material_file`: the shear Prony series written, and how well it fits.

    `fit` is in the data's modulus (E or G); `shear_fit` is the shear series in the file.
    """

    source: str
    output_path: str
    kind: DataKind
    modulus: str
    point_count: int
    poisson_ratio: float
    fit: PronyFit
    shear_fit: PronyFit


def _toml_float(value: float) -> str:
    return repr(float(f"{value:.9g}"))  # repr keeps a decimal point or exponent, so TOML reads a float


def write_prony_toml(path: str | Path, shear_fit: PronyFit, *, poisson_ratio: float, comments: list[str]) -> None:
    """Write a `[material]` table for law "prony" (moduli in MPa, times in s) with leading comments."""
    moduli = ", ".join(_toml_float(g / 1e6) for g in shear_fit.moduli_pa)
    times = ", ".join(_toml_float(t) for t in shear_fit.relaxation_times_s)
    lines = [f"# {comment}" for comment in comments] + [
        "[material]",
        'law = "prony"',
        f"shear_moduli_mpa = [{moduli}]",
        f"relaxation_times_s = [{times}]",
        f"long_term_shear_modulus_mpa = {_toml_float(shear_fit.long_term_modulus_pa / 1e6)}",
        f"poisson_ratio = {_toml_float(poisson_ratio)}",
    ]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def fit_material_file(data_path: str | Path, output_path: str | Path, *, term_count: int | None = None,
                      poisson_ratio: float = 0.499, refine: bool = True) -> FitReport:
    """Fit a Prony series to a CSV master curve and write it as a TOML material file.

    Young's moduli become shear moduli by G = E / (2 (1 + nu)) with a constant Poisson ratio
    (Eq. 3-6), which is exact for the elastic limit and the usual assumption for rubber near nu = 0.5.
    """
    if not 0.0 <= poisson_ratio <= 0.4999:
        raise InputError("out of range", key="poisson_ratio", value=poisson_ratio, valid="0 to 0.4999")
    data = read_viscoelastic_csv(data_path)
    fit = fit_data(data, term_count=term_count, refine=refine)
    shear_fit = fit.scaled(1.0 / (2.0 * (1.0 + poisson_ratio))) if data.modulus == "E" else fit
    columns = "E_relax" if data.kind is DataKind.RELAXATION else "E_stor, E_loss"
    columns = columns.replace("E", data.modulus)
    comments = [
        "Prony series fitted by shoetrib fit-material",
        f"source: {Path(data_path).name} ({data.kind.value} data, {columns}, {data.abscissa.size} points)",
        f"fit error: rms of ln(model/data) = {100 * fit.rms_log_error:.2f} %, "
        f"max {100 * fit.max_log_error:.2f} %, {fit.term_count} terms",
    ]
    if data.modulus == "E":
        comments.append(f"shear moduli from Young's moduli by G = E / (2 (1 + nu)), nu = {poisson_ratio}")
    write_prony_toml(output_path, shear_fit, poisson_ratio=poisson_ratio, comments=comments)
    return FitReport(str(data_path), str(output_path), data.kind, data.modulus, int(data.abscissa.size),
                     poisson_ratio, fit, shear_fit)


# -- broadband master curves (all decades) and raw multi-temperature sweeps ---------------------------------


@dataclass(frozen=True)
class BroadbandReport:
    """`fit_broadband_file`'s outcome: the fit (data's modulus), the shift law, and the per-decade errors."""

    source: str
    output_path: str
    modulus: str
    point_count: int
    fit: object  # shoetrib.materials.master_curve.BroadbandFit
    shift: object  # the shift law written: WLFShift, or TabulatedShift (raw sweeps' default)
    log10_shifts: dict[float, float]  # measured shift per sweep temperature (raw sweeps only)
    figure_path: str | None
    log10_shift_errors: dict[float, float] = dataclasses.field(default_factory=dict)  # standard errors, decades
    wlf: object = None  # the WLF fit through the measured shifts (raw sweeps), written or not

    def wlf_misfits(self) -> dict[float, float]:
        """WLF fit minus measured log10 a_T per sweep temperature (decades); empty without raw sweeps."""
        if self.wlf is None:
            return {}
        return {t: self.wlf.log10_shift(t) - s for t, s in self.log10_shifts.items()}

    def lines(self) -> list[str]:
        rows = [f"broadband fit of {self.source}: {self.fit.term_count} arms, {self.point_count} points; "
                f"rms {self.modulus}' {100 * self.fit.storage_rms:.1f} %, tan delta {100 * self.fit.loss_tangent_rms:.1f} %"]
        rows += [f"  {r['decade_hz']:>14} Hz  {r['points']:3d} points  {self.modulus}' {100 * r['storage_rms']:6.1f} %"
                 f"  tan delta {100 * r['loss_tangent_rms']:6.1f} %" for r in self.fit.per_decade.rows()]
        if self.log10_shifts:
            misfits = self.wlf_misfits()
            worst = max(misfits, key=lambda t: abs(misfits[t]))
            written = "the measured table" if self.shift.name == "table" else "WLF"
            rows.append(f"  shift law written: {written}, reference {self.shift.reference_temperature_c:g} C")
            rows.append(f"  WLF at {self.wlf.reference_temperature_c:g} C: C1 = {self.wlf.c1:.4g}, "
                        f"C2 = {self.wlf.c2_k:.4g} K; misses the measured shifts by up to "
                        f"{abs(misfits[worst]):.2f} decades ({worst:.1f} C)")
            rows += [f"  {t:7.2f} C  log10 a_T {s:+.3f} +- {self.log10_shift_errors.get(t, math.nan):.3f} "
                     f"(WLF {self.wlf.log10_shift(t):+.3f})" for t, s in self.log10_shifts.items()]
        return rows


def draw_fit_figure(path, frequency_hz, storage_pa, loss_pa, fit, *, modulus: str = "E", title: str = "") -> None:
    """Data against fit: M'(f) and tan delta(f), log axes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = np.asarray(frequency_hz)
    dense = np.geomspace(f.min(), f.max(), 400)
    model = fit.complex_modulus(2 * np.pi * dense)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    top.loglog(f, storage_pa / 1e6, "o", ms=3, label="data")
    top.loglog(dense, model.real / 1e6, "-", label=f"fit ({fit.term_count} arms)")
    top.set_ylabel(f"{modulus}' (MPa)")
    top.legend()
    bottom.loglog(f, loss_pa / storage_pa, "o", ms=3)
    bottom.loglog(dense, model.imag / model.real, "-")
    bottom.set_ylabel("tan delta")
    bottom.set_xlabel("frequency (Hz), reference temperature")
    if title:
        top.set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


SHIFT_LAW_CHOICES = ("table", "wlf")


def _measured_table(result, data_path, reference_temperature_c: float):
    """The raw sweeps' own shifts as a TabulatedShift, zeroed where the measured shifts are zero.

    `shift_sweeps` places every sweep on the one within 1 K of the asked reference unshifted (nominal
    temperatures), so the master curve is that sweep's, at its measured temperature: that is the table's
    reference, which makes the law reproduce every measured shift exactly. Without such a sweep the shifts
    are zeroed at the asked reference by interpolation, and it is the reference.
    """
    from shoetrib.materials.shift_laws import TabulatedShift, check_shift_table

    temperatures = [float(t) for t in result.temperatures_c]
    factors = [float(s) for s in result.log10_shifts]
    zero = [t for t, s in zip(temperatures, factors) if s == 0.0]
    reference = zero[0] if zero else float(reference_temperature_c)
    try:
        check_shift_table(temperatures, factors, reference)
    except InputError as error:
        raise InputError(f"the measured shifts make no shift table: {error.message}", file=str(data_path),
                         key=error.key, value=error.value,
                         valid=f"{error.valid}; or --shift-law wlf for a smooth law through them") from None
    return TabulatedShift(tuple(temperatures), tuple(factors), reference)


def _shift_law_lines(shift, wlf, misfits: dict[float, float], asked_reference_c: float) -> list[str]:
    """The material file's shift-law keys, with the WLF fit recorded beside a table in comments."""
    if shift.name == "wlf":
        return ['shift_law = "wlf"', f"reference_temperature_c = {_toml_float(shift.reference_temperature_c)}",
                f"wlf_c1 = {_toml_float(shift.c1)}", f"wlf_c2_k = {_toml_float(shift.c2_k)}"]
    worst = max(misfits, key=lambda t: abs(misfits[t]))
    exact = ", ".join(repr(float(v)) for v in shift.log10_factors)  # full precision: the measured shifts exactly
    reference = [] if shift.reference_temperature_c == asked_reference_c else [
        f"# reference {_toml_float(shift.reference_temperature_c)} C, not the asked {asked_reference_c:g} C: the "
        "measured temperature of the sweep placed unshifted (nominally the reference), where log10 a_T = 0"]
    return [f"# shift law: the measured log10 a_T, linear between the sweep temperatures, refused outside "
            f"{shift.temperatures_c[0]:g} to {shift.temperatures_c[-1]:g} C", *reference,
            f"# WLF fit to the same shifts (--shift-law wlf writes it): wlf_c1 = {_toml_float(wlf.c1)}, "
            f"wlf_c2_k = {_toml_float(wlf.c2_k)} at {wlf.reference_temperature_c:g} C; it misses them by up to "
            f"{abs(misfits[worst]):.2f} decades ({worst:.1f} C)",
            'shift_law = "table"', f"reference_temperature_c = {_toml_float(shift.reference_temperature_c)}",
            f"shift_temperatures_c = [{', '.join(_toml_float(t) for t in shift.temperatures_c)}]",
            f"shift_log10_factors = [{exact}]"]


def fit_broadband_file(data_path, output_path, *, raw_sweeps: bool = False, reference_temperature_c: float = 20.0,
                       wlf: tuple[float, float] | None = None, storage_weight: float = 1.0,
                       poisson_ratio: float = 0.499, figure_path=None, shift_law: str | None = None) -> BroadbandReport:
    """Fit a broadband Prony series to a master curve (or to raw sweeps, shifted first) and write a
    `master-curve` material file. A master curve needs `wlf` = (C1, C2 in K) at the reference temperature
    (the file does not say how it shifts). Raw sweeps write their own measured shifts as a table law by
    default (`shift_law` "table"), or the WLF fit through them ("wlf"); the WLF fit is reported either way."""
    from shoetrib.materials.master_curve import check_master_curve, fit_broadband, read_master_curve
    from shoetrib.materials.shift_laws import WLFShift
    from shoetrib.materials.temperature_shift_fit import read_raw_sweeps, shift_sweeps

    if shift_law is None:
        shift_law = "table" if raw_sweeps else "wlf"
    if shift_law not in SHIFT_LAW_CHOICES:
        raise InputError("unknown shift law", key="--shift-law", value=shift_law, valid=" or ".join(SHIFT_LAW_CHOICES))
    if shift_law == "table" and not raw_sweeps:
        raise InputError("a master curve carries no measured shifts to tabulate", key="--shift-law", value=shift_law,
                         valid="wlf (with --wlf C1 C2_K), or --raw-sweeps for a table")
    shifts: dict[float, float] = {}
    shift_errors: dict[float, float] = {}
    fitted_wlf = None
    if raw_sweeps:
        result = shift_sweeps(read_raw_sweeps(data_path), reference_temperature_c)
        curve, fitted_wlf = result.master, result.wlf
        shifts = {float(t): float(s) for t, s in zip(result.temperatures_c, result.log10_shifts)}
        shift_errors = {float(t): float(e) for t, e in zip(result.temperatures_c, result.log10_shift_errors)}
        shift = _measured_table(result, data_path, reference_temperature_c) if shift_law == "table" else fitted_wlf
    else:
        if wlf is None:
            raise InputError("a master curve needs its shift law", key="--wlf", valid="--wlf C1 C2_K")
        curve = read_master_curve(data_path)
        shift = WLFShift(float(wlf[0]), float(wlf[1]), reference_temperature_c)
    misfits = {t: fitted_wlf.log10_shift(t) - s for t, s in shifts.items()} if fitted_wlf is not None else {}
    curve = check_master_curve(curve, file=str(data_path))
    fit = fit_broadband(curve.frequency_hz, curve.storage_pa, curve.loss_pa, storage_weight=storage_weight)
    to_shear = 1.0 / (2.0 * (1.0 + poisson_ratio)) if curve.modulus == "E" else 1.0
    moduli = ", ".join(_toml_float(g * to_shear / 1e6) for g in fit.moduli_pa)
    times = ", ".join(_toml_float(t) for t in fit.relaxation_times_s)
    lines = [
        "# broadband Prony series fitted by shoetrib fit-material --broadband",
        f"# source: {Path(data_path).name} ({curve.frequency_hz.size} points, "
        f"{'raw sweeps shifted' if raw_sweeps else 'master curve'})",
        f"# rms {curve.modulus}' {100 * fit.storage_rms:.2f} %, tan delta {100 * fit.loss_tangent_rms:.2f} %",
        "[material]", 'law = "master-curve"', f"shear_moduli_mpa = [{moduli}]", f"relaxation_times_s = [{times}]",
        f"long_term_shear_modulus_mpa = {_toml_float(fit.long_term_modulus_pa * to_shear / 1e6)}",
        *_shift_law_lines(shift, fitted_wlf, misfits, reference_temperature_c),
        f"poisson_ratio = {_toml_float(poisson_ratio)}",
    ]
    Path(output_path).write_text("\n".join(lines) + "\n", encoding="utf-8")
    if figure_path:
        draw_fit_figure(figure_path, curve.frequency_hz, curve.storage_pa, curve.loss_pa, fit, modulus=curve.modulus,
                        title=Path(data_path).name)
    return BroadbandReport(str(data_path), str(output_path), curve.modulus, int(curve.frequency_hz.size), fit, shift,
                           shifts, str(figure_path) if figure_path else None, shift_errors, fitted_wlf)


def broadband_command(args, staging: Path, output: Path) -> int:
    """`fit-material --broadband` / `--raw-sweeps`: fit into `staging` (the caller checks it and moves it to
    `output`), then print the per-decade errors naming `output`."""
    import json

    if args.storage_weight is not None and not 0.0 <= args.storage_weight <= 10.0:
        raise InputError("out of range", key="--storage-weight", value=args.storage_weight,
                         valid="0 <= w <= 10 (0: tan delta alone)")
    report = fit_broadband_file(args.data, staging, raw_sweeps=args.raw_sweeps,
                                reference_temperature_c=args.reference_temperature_c, wlf=args.wlf,
                                storage_weight=1.0 if args.storage_weight is None else args.storage_weight, poisson_ratio=args.poisson_ratio,
                                figure_path=args.figure, shift_law=getattr(args, "shift_law", None))
    report = dataclasses.replace(report, output_path=str(output))
    if args.json:
        print(json.dumps({"source": report.source, "output": report.output_path, "arms": report.fit.term_count,
                          "storage_rms": report.fit.storage_rms, "loss_tangent_rms": report.fit.loss_tangent_rms,
                          "per_decade": report.fit.per_decade.rows(),
                          "wlf": (report.wlf or report.shift).describe(), "shift_law": report.shift.describe(),
                          "log10_shifts": report.log10_shifts, "wlf_misfits": report.wlf_misfits(),
                          "log10_shift_standard_errors": report.log10_shift_errors, "figure": report.figure_path}, indent=2))
        return 0
    print("\n".join(report.lines()))
    print(f"wrote {report.output_path}" + (f" and {report.figure_path}" if report.figure_path else ""))
    return 0
