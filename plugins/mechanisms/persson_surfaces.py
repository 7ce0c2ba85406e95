"""The power spectrum of any surface plugin, in the form Persson's theory integrates (`persson_spectra`).

- sinusoid: one line, weight A^2 / 4 at k = 2 pi / lambda (line form);
- sawtooth: the triangle wave's odd harmonics, a_n = 4 Rz / (pi^2 n^2) (sharp), or the FFT of one
  sampled period when the tips are rounded (line form);
- self-affine: the analytic isotropic C(q) of its parameters (H, roll-off, box, short cutoff, rms),
  the ensemble, not the one random realisation (areal form), or its profile cut (line form); or,
  with source "samples", the exact spectrum of the realisation itself, from one sampled period
  (its height map, or its profile at y = 0: what a plane-strain micro model slides on);
- measured: the Hann-windowed periodogram of the height map (areal, ring-averaged) or of the
  profile rows (line form);
- any other surface: its own `power_spectrum(form)` if it has one, else the line spectrum of one
  sampled period of its profile.
The line form describes heights varying along the sliding direction only: ridge surfaces, or the
profile a plane-strain micro model slides on.
"""

from __future__ import annotations

import enum
import math

import numpy as np

from shoetrib.api import InputError
from shoetrib.plugins.surfaces import statistics
from shoetrib.plugins.surfaces.measured import SurfaceMeasured
from shoetrib.plugins.surfaces.sawtooth import SurfaceSawtooth
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine
from shoetrib.plugins.surfaces.sinusoid import SurfaceSinusoid

from .persson_spectra import (
    PowerSpectrum,
    SpectrumForm,
    SpectrumLines,
    cosine_series,
    periodic_profile,
    periodogram_line,
    profile_cut,
    self_affine_areal,
)

# A sharp sawtooth's harmonics fall as n^-2; its rms slope^2 misses about 1e-4 of tan^2 beyond this many.
SAWTOOTH_HARMONICS = 4095
PERIOD_SAMPLES = 2 ** 15  # samples of one period for the FFT of a rounded or unknown periodic profile


def _ridges_only(surface, form: SpectrumForm | None) -> SpectrumForm:
    if form is SpectrumForm.AREAL:
        raise InputError("a ridge surface is not isotropic: its spectrum has the line form only", key="form",
                         value=form.value, valid="line (or auto)")
    return SpectrumForm.LINE


def _sawtooth(surface: SurfaceSawtooth) -> SpectrumLines:
    if surface.tip_radius_m == 0.0:
        harmonics = np.arange(1, SAWTOOTH_HARMONICS + 1, 2)
        amplitudes = 4.0 * surface.rz_m / (np.pi ** 2 * harmonics ** 2)  # (8 / pi^2) (Rz / 2) / n^2
        return cosine_series(2.0 * np.pi * harmonics / surface.period_m, amplitudes)
    x = np.arange(PERIOD_SAMPLES) * (surface.period_m / PERIOD_SAMPLES)
    return periodic_profile(surface.heights_m(x), surface.period_m, harmonic_count=SAWTOOTH_HARMONICS)


def _self_affine(surface: SurfaceSelfAffine, form: SpectrumForm) -> PowerSpectrum:
    areal = self_affine_areal(surface.rms_height_m, surface.hurst, q_min_rad_m=2.0 * math.pi / surface.box_size_m,
                              q_roll_off_rad_m=2.0 * math.pi / surface.long_cutoff_m,
                              q_max_rad_m=2.0 * math.pi / surface.short_cutoff_m)
    return areal if form is SpectrumForm.AREAL else profile_cut(areal)


def _measured(surface: SurfaceMeasured, form: SpectrumForm, window: statistics.PsdWindow) -> SpectrumLines:
    heights = surface.heights_m
    if heights.ndim == 1 or form is SpectrumForm.LINE:
        if surface.topography.x_m is not None:  # a non-uniform scan: resample at its mean spacing
            _, heights = surface.profile((heights.size - 1) * surface.spacing_x_m, surface.spacing_x_m)
        q, psd = statistics.psd_profile(heights, surface.spacing_x_m, window=window)
        return periodogram_line(q, psd)
    return _areal_periodogram(heights, surface.spacing_x_m, surface.topography.spacing_m[1], window)


def _areal_periodogram(heights: np.ndarray, spacing_x_m: float, spacing_y_m: float,
                       window: statistics.PsdWindow) -> SpectrumLines:
    """Ring-averaged areal periodogram as bins; each ring's weight counts the modes it really holds."""
    q, psd = statistics.psd_area_radial(heights, spacing_x_m, spacing_y_m, window=window)
    row_count, column_count = heights.shape
    # The rings of psd_area_radial: width 2 pi / L (L the longer side), up to the Nyquist q.
    qx = 2.0 * np.pi * np.fft.fftfreq(column_count, d=spacing_x_m)
    qy = 2.0 * np.pi * np.fft.fftfreq(row_count, d=spacing_y_m)
    radius = np.hypot(qx[np.newaxis, :], qy[:, np.newaxis])
    ring_width = 2.0 * np.pi / max(column_count * spacing_x_m, row_count * spacing_y_m)
    ring = np.rint(radius / ring_width).astype(np.int64)
    inside = (ring >= 1) & (radius <= min(np.pi / spacing_x_m, np.pi / spacing_y_m))
    counts = np.bincount(ring[inside])
    counts = counts[counts > 0]
    cell = (2.0 * np.pi) ** 2 / (column_count * spacing_x_m * row_count * spacing_y_m)  # dqx dqy
    # Mode power in the ring, sum C2 dqx dqy / (2 pi)^2, spread as 2 pi q w (the areal convention).
    power = counts * psd * cell / (2.0 * np.pi) ** 2
    return SpectrumLines(SpectrumForm.AREAL, q, power / (2.0 * np.pi * q))


def _sampled_period(surface, form: SpectrumForm, *, sample_count: int) -> SpectrumLines:
    """The exact spectrum of a periodic band-limited surface from one period in `sample_count` samples per side
    (or the surface's own exact samples, `periodic_profile_samples()` / `periodic_map_samples()`)."""
    period = surface.period_m
    own = getattr(surface, "periodic_profile_samples" if form is SpectrumForm.LINE else "periodic_map_samples", None)
    if callable(own):
        samples = own()
        if form is SpectrumForm.LINE:
            period, z = samples
            return periodic_profile(z, period, harmonic_count=z.size // 2 - 1)
        period_x, period_y, z = samples
        return _areal_periodogram(z, period_x / z.shape[1], period_y / z.shape[0], statistics.PsdWindow.NONE)
    if form is SpectrumForm.LINE:
        _, z = surface.profile(period, period / sample_count)
        return periodic_profile(z[:-1], period, harmonic_count=sample_count // 2 - 1)
    _, _, z = surface.height_map(period, period, period / sample_count)
    spacing = period / sample_count
    return _areal_periodogram(z[:-1, :-1], spacing, spacing, statistics.PsdWindow.NONE)


class SpectrumSource(str, enum.Enum):
    """Where a generated surface's spectrum comes from: its model's parameters, or its own samples."""

    MODEL = "model"
    SAMPLES = "samples"


def surface_spectrum(surface, *, form: SpectrumForm | str | None = None,
                     source: SpectrumSource | str = SpectrumSource.MODEL,
                     window: statistics.PsdWindow | str = statistics.PsdWindow.HANN) -> PowerSpectrum:
    """The floor's spectrum for Persson's theory; `form` None takes the surface's own (see the module docstring).

    source: "model" (a self-affine surface's analytic spectrum) or "samples" (its realisation's).
    window: the periodogram window of measured data (Hann: the data are not periodic).
    """
    form = None if form in (None, "auto") else SpectrumForm(form)
    source = SpectrumSource(source)
    window = statistics.PsdWindow(window)
    if isinstance(surface, SurfaceSinusoid):
        _ridges_only(surface, form)
        return cosine_series(np.array([2.0 * np.pi / surface.wavelength_m]), np.array([surface.amplitude_m]))
    if isinstance(surface, SurfaceSawtooth):
        _ridges_only(surface, form)
        return _sawtooth(surface)
    if isinstance(surface, SurfaceSelfAffine):
        if source is SpectrumSource.SAMPLES:
            # Every mode has |n| <= box / short cutoff; 2 n_max + 2 samples per side alias none of them.
            highest = math.floor(surface.box_size_m / surface.short_cutoff_m * (1.0 + 1e-9))
            return _sampled_period(surface, form or SpectrumForm.AREAL, sample_count=2 * highest + 2)
        return _self_affine(surface, form or SpectrumForm.AREAL)
    if isinstance(surface, SurfaceMeasured):
        natural = SpectrumForm.LINE if surface.heights_m.ndim == 1 else SpectrumForm.AREAL
        if surface.heights_m.ndim == 1 and form is SpectrumForm.AREAL:
            _ridges_only(surface, form)  # a line scan's height map is its profile extruded: ridges
        return _measured(surface, form or natural, window)
    own = getattr(surface, "power_spectrum", None)
    if callable(own):
        return own(form)
    period = getattr(surface, "period_m", None)
    if period is None or form is SpectrumForm.AREAL:
        raise InputError("no spectrum for this surface: it has no power_spectrum() and no period to sample",
                         key="floor_surface", value=type(surface).__name__,
                         valid="a built-in surface, or one with power_spectrum(form) or a period_m (line form)")
    x, z = surface.profile(period, period / PERIOD_SAMPLES)
    return periodic_profile(z[:-1], period, harmonic_count=PERIOD_SAMPLES // 8)


def removed_spectrum(removed, *, wavenumber_step_rad_m: float | None = None) -> SpectrumLines:
    """Bins of the part of a spectrum a low-pass filter removed (`surfaces.spectrum.RemovedSpectrum`).

    Its profile psd is one-sided (h_rms^2 = sum C1 dq over q > 0), its map psd Persson's isotropic C(q)
    in rings; dq (rad/m) is the mode or ring spacing, taken from the wavenumbers when not given.
    Alone, these bins give a contact factor that starts at the cutoff: to keep the contact area the
    longer waves leave, integrate the whole surface's spectrum over the band (cutoff, q1) instead.
    """
    q = np.asarray(removed.wavenumber_rad_m, dtype=float)
    psd = np.asarray(removed.psd, dtype=float)
    if wavenumber_step_rad_m is None:
        if q.size < 2:
            raise ValueError("give wavenumber_step_rad_m: one removed mode does not tell its spacing")
        wavenumber_step_rad_m = float(np.min(np.diff(q)))
    if removed.psd_unit == "m^4":
        return SpectrumLines(SpectrumForm.AREAL, q, psd * wavenumber_step_rad_m)
    return SpectrumLines(SpectrumForm.LINE, q, 0.5 * psd * wavenumber_step_rad_m)  # weights count q > 0 once
