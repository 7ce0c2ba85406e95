"""A material for one run: shifted to the run's temperature and cut to the frequencies the run excites.

The kernels hold at most 8 Maxwell arms; a broadband series has about one per decade over 12+
decades. Over a run that excites frequencies f_low..f_high (Hz), an arm of time tau is
  - unrelaxed, i.e. elastic, when w_low tau >> 1: it joins the equilibrium modulus G_inf;
  - relaxed, i.e. absent, when w_high tau << 1: it is dropped, and its loss at f_high is stated.
Arms with 1/(2 pi tau) within `margin_decades` of the band are kept; if more than 8 remain, or
the cut misses G' or G'' by more than 1 % in the band (the dropped fast arms' loss, G w tau each,
can be a few per cent), the full series' G'(f), G''(f) over the band plus one decade are refitted
by NNLS with 8 arms log-evenly over it, and the better of the two is kept. The cut is then measured, not assumed: the cut law's G', G'' from its
closed form over the band, and from the harmonic material-point test (the Warp stress update the
kernels call) at a few band frequencies, against the full series' closed form. The record of
that check (`BandRecord`) travels with the material to the run's results.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from shoetrib.kernels.viscoelastic import MAX_MAXWELL_TERMS
from shoetrib.materials.prony import MaterialProny

DEFAULT_MARGIN_DECADES = 2.0
REFIT_ABOVE = 0.01  # refit with 8 arms when the plain cut misses G' or G'' by more than this
REFIT_MARGIN_DECADES = 1.0
HARMONIC_CHECK_POINTS = 3


@dataclass(frozen=True)
class BandRecord:
    """What the run's material is and how well its cut series follows the full one (relative errors, 1)."""

    temperature_c: float
    log10_shift_factor: float
    band_low_hz: float
    band_high_hz: float
    reduced_band_low_hz: float  # the band on the reference-temperature master curve: f a_T
    reduced_band_high_hz: float
    full_arms: int
    kept_arms: int
    elastic_arms: int  # joined G_inf
    dropped_arms: int  # relaxed over the band
    dropped_loss_fraction_at_high: float  # G'' of the dropped arms / full G'' at band_high_hz
    refitted: bool
    storage_max_error: float  # closed form of the cut series vs the full one, over the band
    loss_max_error: float
    harmonic_storage_max_error: float  # material-point harmonic test of the cut series vs the full closed form
    harmonic_loss_max_error: float
    storage_shear_modulus_centre_pa: float  # full series at the band's log centre
    loss_tangent_centre: float
    loss_tangent_low: float
    loss_tangent_high: float

    def scalars(self) -> dict[str, tuple[float, str]]:
        units = {"temperature_c": "C", "band_low_hz": "Hz", "band_high_hz": "Hz", "reduced_band_low_hz": "Hz",
                 "reduced_band_high_hz": "Hz", "storage_shear_modulus_centre_pa": "Pa"}
        out = {}
        for key, value in asdict(self).items():
            name = key.removesuffix("_pa").removesuffix("_hz").removesuffix("_c") if key in units else key
            out[f"material_{name}"] = (float(value), units.get(key, "1"))
        return out


class BandCutProny(MaterialProny):
    """A Prony series (at most 8 arms) cut from a broadband law for one run; `band` is its BandRecord."""

    name = "prony-band-cut"

    def __init__(self, *args, band: BandRecord, source: dict[str, Any], **kwargs):
        super().__init__(*args, **kwargs)
        self.band = band
        self.source = source

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "law": self.name, "cut_from": self.source, "band": asdict(self.band)}


def _refit(full, low_hz: float, high_hz: float) -> tuple[float, np.ndarray, np.ndarray]:
    from scipy.optimize import nnls

    f = np.geomspace(low_hz, high_hz, 12 * max(1, int(math.ceil(math.log10(high_hz / low_hz)))))
    taus = np.geomspace(1.0 / (2 * math.pi * low_hz), 1.0 / (2 * math.pi * high_hz), MAX_MAXWELL_TERMS)
    target = full.complex_modulus(2 * math.pi * f)
    wt = 2 * math.pi * f[:, None] * taus
    design = np.vstack([np.column_stack([np.ones_like(f), wt ** 2 / (1 + wt ** 2)]),
                        np.column_stack([np.zeros_like(f), wt / (1 + wt ** 2)])])
    data = np.concatenate([target.real, target.imag])
    used = data > 0
    coefficients, _ = nnls(design[used] / data[used, None], np.ones(int(used.sum())), maxiter=2000)
    return float(coefficients[0]), coefficients[1:], taus


def _max_errors(full, cut, frequencies_hz) -> tuple[float, float]:
    a = full.complex_modulus(2 * math.pi * frequencies_hz)
    b = cut.complex_modulus(2 * math.pi * frequencies_hz)
    return float(np.max(np.abs(b.real / a.real - 1))), float(np.max(np.abs(b.imag / a.imag - 1)))


def cut_to_band(full, band_low_hz: float, band_high_hz: float, *, margin_decades: float = DEFAULT_MARGIN_DECADES,
                harmonic_check: bool = True, device: str = "cpu") -> BandCutProny:
    """Cut `full` (any Prony-like law with shear_moduli_pa, relaxation_times_s) to the band; see the module doc."""
    moduli = np.asarray(full.shear_moduli_pa, dtype=float)
    times = np.asarray(full.relaxation_times_s, dtype=float)
    arm_frequency = 1.0 / (2 * math.pi * times)
    margin = 10.0 ** margin_decades
    slow = arm_frequency < band_low_hz / margin
    fast = arm_frequency > band_high_hz * margin
    kept = ~slow & ~fast & (moduli > 0)
    # Spare kernel slots take the nearest arms outside the margin, the one whose loss in the band
    # is larger first (a fast arm's G w_high tau at the band top, a slow arm's G / (w_low tau) at the bottom).
    omega_low = 2 * math.pi * band_low_hz
    omega_top = 2 * math.pi * band_high_hz
    while kept.sum() < MAX_MAXWELL_TERMS:
        outside = ~kept & (moduli > 0)
        if not outside.any():
            break
        loss_in_band = np.where(fast, moduli * omega_top * times, moduli / (omega_low * times))
        candidate = int(np.argmax(np.where(outside, loss_in_band, -1.0)))
        kept[candidate] = True
        slow[candidate] = fast[candidate] = False
    omega_high = 2 * math.pi * band_high_hz
    full_loss_high = float(full.complex_modulus(omega_high).imag)
    dropped_loss = float(np.sum(moduli[fast] * omega_high * times[fast] / (1 + (omega_high * times[fast]) ** 2)))
    long_term = full.long_term_shear_modulus + float(moduli[slow].sum())
    band_f = np.geomspace(band_low_hz, band_high_hz, 25)
    cut_moduli, cut_times = moduli[kept], times[kept]
    probe = MaterialProny(cut_moduli, cut_times, long_term_shear_modulus_pa=long_term,
                          poisson_ratio=full.poisson_ratio, density_kg_m3=full.density,
                          bulk_modulus_pa=full.bulk_modulus)
    storage_error, loss_error = _max_errors(full, probe, band_f) if kept.sum() <= MAX_MAXWELL_TERMS else (1.0, 1.0)
    refitted = max(storage_error, loss_error) > REFIT_ABOVE
    if refitted:
        # 8 arms spread over the band and a narrower margin: the fast arms' loss is then carried by
        # the fastest kept arm's tail instead of being lost
        refit_margin = 10.0 ** REFIT_MARGIN_DECADES
        refit_long_term, refit_moduli, refit_times = _refit(full, band_low_hz / refit_margin,
                                                            band_high_hz * refit_margin)
        refit_probe = MaterialProny(refit_moduli, refit_times, long_term_shear_modulus_pa=refit_long_term,
                                    poisson_ratio=full.poisson_ratio, density_kg_m3=full.density,
                          bulk_modulus_pa=full.bulk_modulus)
        refit_errors = _max_errors(full, refit_probe, band_f)
        if max(refit_errors) < max(storage_error, loss_error):
            long_term, cut_moduli, cut_times, probe = refit_long_term, refit_moduli, refit_times, refit_probe
            storage_error, loss_error = refit_errors
        else:
            refitted = False
    harmonic_storage = harmonic_loss = math.nan
    if harmonic_check:
        from shoetrib.contracts.material import harmonic_test

        checks = np.geomspace(band_low_hz, band_high_hz, HARMONIC_CHECK_POINTS)
        storage_errors, loss_errors = [], []
        for f in checks:
            test = harmonic_test(probe, 2 * math.pi * f, device=device)
            reference = full.complex_modulus(2 * math.pi * f)
            storage_errors.append(abs(test.storage_modulus_pa / reference.real - 1))
            loss_errors.append(abs(test.loss_modulus_pa / reference.imag - 1))
        harmonic_storage, harmonic_loss = float(max(storage_errors)), float(max(loss_errors))
    centre = math.sqrt(band_low_hz * band_high_hz)
    g_centre = full.complex_modulus(2 * math.pi * centre)
    g_low = full.complex_modulus(2 * math.pi * band_low_hz)
    g_high = full.complex_modulus(2 * math.pi * band_high_hz)
    shift = float(getattr(full, "log10_shift", 0.0))
    record = BandRecord(
        temperature_c=float(getattr(full, "temperature_c", math.nan)), log10_shift_factor=shift,
        band_low_hz=band_low_hz, band_high_hz=band_high_hz,
        reduced_band_low_hz=band_low_hz * 10.0 ** shift, reduced_band_high_hz=band_high_hz * 10.0 ** shift,
        full_arms=int((moduli > 0).sum()), kept_arms=int(np.count_nonzero(cut_moduli > 0)),
        elastic_arms=int((slow & (moduli > 0)).sum()), dropped_arms=int((fast & (moduli > 0)).sum()),
        dropped_loss_fraction_at_high=dropped_loss / full_loss_high if full_loss_high > 0 else 0.0,
        refitted=refitted, storage_max_error=storage_error, loss_max_error=loss_error,
        harmonic_storage_max_error=harmonic_storage, harmonic_loss_max_error=harmonic_loss,
        storage_shear_modulus_centre_pa=float(g_centre.real), loss_tangent_centre=float(g_centre.imag / g_centre.real),
        loss_tangent_low=float(g_low.imag / g_low.real), loss_tangent_high=float(g_high.imag / g_high.real))
    active = cut_moduli > 0
    return BandCutProny(cut_moduli[active], cut_times[active], long_term_shear_modulus_pa=long_term,
                        poisson_ratio=full.poisson_ratio, density_kg_m3=full.density,
                        bulk_modulus_pa=full.bulk_modulus, band=record,
                        source=full.describe())


def material_for_run(material, *, temperature_c: float, band_low_hz: float, band_high_hz: float,
                     device: str = "cpu"):
    """The material a run uses: a broadband law at `temperature_c` cut to the band; other laws unchanged.

    Laws without a shift law (the dissertation's relaxation-test Prony series, elastic laws) have no
    temperature dependence in shoetrib: they are returned as they are.
    """
    if not hasattr(material, "at_temperature"):
        return material
    shifted = material.at_temperature(temperature_c)
    return cut_to_band(shifted, band_low_hz, band_high_hz, device=device)


def macro_shear_modulus(material, *, temperature_c: float = 20.0, frequency_hz: float = 10.0) -> float:
    """Shear modulus (Pa) of the quasi-static macro models.

    For the seed laws it is the instantaneous modulus G(t = 0) (SCIENCE.md: the macro model uses
    the t = 0 value of a 240 s relaxation test, whose fastest arm is 0.2 s). A broadband law's
    G(t = 0) is its glassy modulus, which no heel strike reaches; it gives instead its storage
    modulus at `frequency_hz` (10 Hz: a heel strike loads over about 0.1 s) at `temperature_c`.
    """
    if not hasattr(material, "at_temperature"):
        return float(material.instantaneous_shear_modulus)
    return float(material.at_temperature(temperature_c).complex_modulus(2 * math.pi * frequency_hz).real)


def micro_band_hz(speed_m_s: float, sliding_distance_m: float, element_m: float) -> tuple[float, float]:
    """The frequencies a micro run excites: v / (distance slid) to v / (contact element size), Hz.

    The slowest is one pass over the whole run; the fastest is the shortest wavelength the mesh
    carries at the sliding surface (a floor or shoe feature finer than an element is not resolved).
    """
    return speed_m_s / sliding_distance_m, speed_m_s / element_m


def micro_run_sliding_distance(loading: dict, floor_period_m: float) -> float:
    """m: the sliding a micro run's band is sized on, its skipped and averaged floor periods (at least one)."""
    periods = loading.get("steady_skip_periods", 1.0) + loading.get("averaging_periods", 1)
    return max(periods, 1.0) * floor_period_m


def micro_run_material(material, run_config: dict, floor_period_m: float, element_m: float, *, device: str = "cpu"):
    """The micro sweep's material at loading.temperature_c, cut to the run's band (broadband laws only)."""
    loading = run_config["loading"]
    low, high = micro_band_hz(loading["speed_m_s"], micro_run_sliding_distance(loading, floor_period_m), element_m)
    return material_for_run(material, temperature_c=loading.get("temperature_c", 20.0), band_low_hz=low,
                            band_high_hz=high, device=device)


def run_duration_shear_modulus(run_config: dict, material, floor_period_m: float) -> float:
    """Pa: G(t) of the run's law at the run's duration, the time to slide the distance its band is sized
    on (the longest time the band cut keeps: micro_band_hz)."""
    loading = run_config["loading"]
    duration = micro_run_sliding_distance(loading, floor_period_m) / loading["speed_m_s"]
    return float(material.relaxation_modulus(duration))


def store_material_band(output, material) -> None:
    """Scalars `material_*` (temperature, band, shift, the cut's measured errors) of a band-cut material."""
    band = getattr(material, "band", None)
    if band is None:
        return
    for name, (value, unit) in band.scalars().items():
        output.scalar(name, value, unit)
