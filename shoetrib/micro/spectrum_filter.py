"""Low-pass filtering of periodic surfaces at a cutoff wavelength, and the spectrum it removes.

A mesh of element size h resolves wavelengths down to about 10 h. A self-affine or measured surface
holds shorter ones; the micro model then runs on the surface filtered at lambda_c = 10 h (an ideal
filter: every Fourier mode with |q| > q_c = 2 pi / lambda_c is dropped), and what was dropped is
returned so that a sub-mesh theory (Persson's) can account for it.

The filtered surface is a finite Fourier series over the period of the samples, so it is smooth
and periodic and any grid samples the same function (as the self-affine generator's surfaces are).

Spectra (one-sided, so that the variance is the integral over q from 0 to infinity):
- a profile: C1(q) per discrete wavenumber q_k = 2 pi k / L, with h_rms^2 = sum C1(q_k) dq,
  dq = 2 pi / L;
- a height map: the isotropic C(q) of Persson's convention, h_rms^2 = integral of C(q) d^2q =
  2 pi integral of q C(q) dq, binned in rings of width dq = 2 pi / max(Lx, Ly).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shoetrib.contracts.surface import sample_axis_m

_CUTOFF_RTOL = 1e-12  # a mode exactly at the cutoff is kept
# Periodic samples of a filtered surface: at least this many per cutoff wavelength, so that a floor
# interpolated linearly between them follows the shortest kept mode within (pi / 20)^2 / 2 = 1.2 %
# of its amplitude (two samples per wavelength, the exact minimum, would turn it into a triangle wave).
SAMPLES_PER_CUTOFF_WAVELENGTH = 20


@dataclass(frozen=True)
class RemovedSpectrum:
    """What a low-pass filter took out of a surface, in SI units.

    `wavenumber_rad_m` and `psd` are the removed part's spectrum: for a profile the one-sided
    C1(q) (m^3), for a map the isotropic C(q) (m^4), see the module docstring; `psd_convention`
    says which. The rms values are exact sums over the removed modes (slope along x for a map,
    plus the full gradient).
    """

    cutoff_wavelength_m: float
    cutoff_wavenumber_rad_m: float
    removed_rms_height_m: float
    removed_rms_slope: float
    kept_rms_height_m: float
    kept_rms_slope: float
    removed_rms_gradient: float | None = None
    wavenumber_rad_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    psd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    psd_unit: str = "m^3"
    psd_convention: str = "one-sided profile C1(q): h_rms^2 = integral_0^inf C1 dq"

    def describe(self) -> dict[str, Any]:
        return {"cutoff_wavelength_m": self.cutoff_wavelength_m,
                "cutoff_wavenumber_rad_m": self.cutoff_wavenumber_rad_m,
                "removed_rms_height_m": self.removed_rms_height_m, "removed_rms_slope": self.removed_rms_slope,
                "removed_rms_gradient": self.removed_rms_gradient,
                "kept_rms_height_m": self.kept_rms_height_m, "kept_rms_slope": self.kept_rms_slope,
                "psd_convention": self.psd_convention, "psd_unit": self.psd_unit}


def _rfft_weights(count: int) -> np.ndarray:
    """How many times each rfft mode counts in the variance: 2, except the mean and the Nyquist mode."""
    weights = np.full(count // 2 + 1, 2.0)
    weights[0] = 1.0
    if count % 2 == 0:
        weights[-1] = 1.0
    return weights


class FilteredProfile:
    """A band-limited periodic profile z(x) = sum_k w_k Re(c_k exp(i q_k x)), ridges across sliding.

    Follows the surface contract (shoetrib.plugins.surfaces.base); its shortest wavelength is the
    cutoff it was filtered at, which is what the resolution check asks of it.
    """

    def __init__(self, coefficients: np.ndarray, weights: np.ndarray, period_m: float, cutoff_wavelength_m: float,
                 source: dict[str, Any], allow_unresolved: bool = False):
        self._coefficients = coefficients  # c_k for k = 0 .. K (kept modes only)
        self._weights = weights
        self.period_m = float(period_m)
        self.cutoff_wavelength_m = float(cutoff_wavelength_m)
        self.source = source
        self.allow_unresolved = allow_unresolved
        q = 2.0 * np.pi * np.arange(coefficients.size) / self.period_m
        power = weights * np.abs(coefficients) ** 2
        power[0] = 0.0
        self.rms_height_m = float(math.sqrt(np.sum(power)))
        self.rms_slope = float(math.sqrt(np.sum(q ** 2 * power)))

    def heights_m(self, x_m: np.ndarray) -> np.ndarray:
        x_m = np.asarray(x_m, dtype=np.float64)
        turns = np.mod(np.outer(np.arange(self._coefficients.size), x_m / self.period_m), 1.0)
        scaled = self._weights * self._coefficients
        return np.real(scaled @ np.exp(2j * np.pi * turns))

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        x_m = sample_axis_m(length_m, spacing_m)
        return x_m, self.heights_m(x_m)

    @property
    def shortest_wavelength_m(self) -> float:
        """The cutoff: no kept mode is shorter (m)."""
        return self.cutoff_wavelength_m

    def periodic_profile_samples(self) -> tuple[float, np.ndarray]:
        """(period in m, heights over one period without its end point), exact for the kept modes, at
        SAMPLES_PER_CUTOFF_WAVELENGTH per cutoff wavelength or more."""
        count = max(2 * self._coefficients.size + 2,
                    math.ceil(SAMPLES_PER_CUTOFF_WAVELENGTH * self.period_m / self.cutoff_wavelength_m))
        return self.period_m, self.heights_m(np.arange(count) * (self.period_m / count))

    def height_map(self, size_x_m: float, size_y_m: float, spacing_m: float):
        from shoetrib.contracts.surface import extrude_along_y

        x_m, z_m = self.profile(size_x_m, spacing_m)
        return extrude_along_y(x_m, z_m, size_y_m, spacing_m)

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        return [("shortest wavelength kept by the low-pass filter", self.cutoff_wavelength_m, "wavelength")]

    def describe(self) -> dict[str, Any]:
        return {"name": f"{self.source.get('name', 'surface')} (low-pass filtered)", "filtered_from": self.source,
                "cutoff_wavelength_m": self.cutoff_wavelength_m, "rms_height_m": self.rms_height_m,
                "rms_slope": self.rms_slope, "period_m": self.period_m}


def low_pass_profile(heights_m: np.ndarray, period_m: float, cutoff_wavelength_m: float, *,
                     source: dict[str, Any] | None = None,
                     allow_unresolved: bool = False) -> tuple[FilteredProfile, RemovedSpectrum]:
    """Filter a periodic profile sampled uniformly over one period (no end point repeated).

    Returns the filtered surface and the removed spectrum; the two rms heights add in quadrature
    to the profile's (Parseval), which the tests check.
    """
    heights = np.asarray(heights_m, dtype=np.float64)
    count = heights.size
    coefficients = np.fft.rfft(heights) / count
    weights = _rfft_weights(count)
    q = 2.0 * np.pi * np.arange(coefficients.size) / period_m
    q_cut = 2.0 * np.pi / cutoff_wavelength_m
    kept = q <= q_cut * (1.0 + _CUTOFF_RTOL)
    power = weights * np.abs(coefficients) ** 2
    power[0] = 0.0  # the mean is not roughness
    surface = FilteredProfile(coefficients[kept], weights[kept], period_m, cutoff_wavelength_m,
                              source or {}, allow_unresolved)
    removed = ~kept
    dq = 2.0 * np.pi / period_m
    spectrum = RemovedSpectrum(
        cutoff_wavelength_m=float(cutoff_wavelength_m), cutoff_wavenumber_rad_m=float(q_cut),
        removed_rms_height_m=float(math.sqrt(np.sum(power[removed]))),
        removed_rms_slope=float(math.sqrt(np.sum(q[removed] ** 2 * power[removed]))),
        kept_rms_height_m=surface.rms_height_m, kept_rms_slope=surface.rms_slope,
        wavenumber_rad_m=q[removed], psd=power[removed] / dq)
    return surface, spectrum


class FilteredMap:
    """A band-limited periodic height map z(x, y) = Re sum c_n exp(i q_n . r) over kept modes (|q| <= q_c).

    Follows the surface contract; `profile` samples the line y = 0, `height_map` any grid.
    """

    def __init__(self, coefficients: np.ndarray, index_x: np.ndarray, index_y: np.ndarray, period_x_m: float,
                 period_y_m: float, cutoff_wavelength_m: float, source: dict[str, Any],
                 allow_unresolved: bool = False):
        self._coefficients = coefficients  # (ny modes, nx modes) over index_y x index_x
        self._index_x, self._index_y = index_x, index_y
        self.period_m = float(period_x_m)
        self.period_y_m = float(period_y_m)
        self.cutoff_wavelength_m = float(cutoff_wavelength_m)
        self.source = source
        self.allow_unresolved = allow_unresolved
        qx = 2.0 * np.pi * index_x / self.period_m
        qy = 2.0 * np.pi * index_y / self.period_y_m
        power = np.abs(coefficients) ** 2
        self.rms_height_m = float(math.sqrt(np.sum(power)))
        self.rms_slope = float(math.sqrt(np.sum(qx[np.newaxis, :] ** 2 * power)))
        self.rms_gradient = float(math.sqrt(np.sum((qx[np.newaxis, :] ** 2 + qy[:, np.newaxis] ** 2) * power)))

    def _sample_count(self, index: np.ndarray, period_m: float) -> int:
        """Samples per period: above twice the highest index, and SAMPLES_PER_CUTOFF_WAVELENGTH per cutoff."""
        return max(2 * int(np.max(np.abs(index), initial=0)) + 2,
                   math.ceil(SAMPLES_PER_CUTOFF_WAVELENGTH * period_m / self.cutoff_wavelength_m))

    @staticmethod
    def _phases(index: np.ndarray, positions_m: np.ndarray, period_m: float) -> np.ndarray:
        turns = np.mod(np.outer(index, np.asarray(positions_m, dtype=np.float64) / period_m), 1.0)
        return np.exp(2j * np.pi * turns)

    def heights_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Heights (m) of shape (ny, nx) on the tensor grid `x_m`, `y_m` (m)."""
        phase_x = self._phases(self._index_x, x_m, self.period_m)
        phase_y = self._phases(self._index_y, y_m, self.period_y_m)
        return np.real(phase_y.T @ self._coefficients @ phase_x)

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        x_m = sample_axis_m(length_m, spacing_m)
        return x_m, self.heights_m(x_m, np.zeros(1))[0]

    @property
    def shortest_wavelength_m(self) -> float:
        """The cutoff: no kept mode is shorter (m)."""
        return self.cutoff_wavelength_m

    def periodic_profile_samples(self) -> tuple[float, np.ndarray]:
        """(period x in m, the line y = 0 over one period without its end point), exact for the kept modes."""
        count = self._sample_count(self._index_x, self.period_m)
        return self.period_m, self.heights_m(np.arange(count) * (self.period_m / count), np.zeros(1))[0]

    def periodic_map_samples(self) -> tuple[float, float, np.ndarray]:
        """(period x, period y in m, heights (ny, nx) over one period without the seam), exact as above."""
        count_x = self._sample_count(self._index_x, self.period_m)
        count_y = self._sample_count(self._index_y, self.period_y_m)
        return (self.period_m, self.period_y_m,
                self.heights_m(np.arange(count_x) * (self.period_m / count_x),
                               np.arange(count_y) * (self.period_y_m / count_y)))

    def height_map(self, size_x_m: float, size_y_m: float, spacing_m: float):
        x_m, y_m = sample_axis_m(size_x_m, spacing_m), sample_axis_m(size_y_m, spacing_m)
        return x_m, y_m, self.heights_m(x_m, y_m)

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        return [("shortest wavelength kept by the low-pass filter", self.cutoff_wavelength_m, "wavelength")]

    def describe(self) -> dict[str, Any]:
        return {"name": f"{self.source.get('name', 'surface')} (low-pass filtered)", "filtered_from": self.source,
                "cutoff_wavelength_m": self.cutoff_wavelength_m, "rms_height_m": self.rms_height_m,
                "rms_slope": self.rms_slope, "rms_gradient": self.rms_gradient, "period_m": self.period_m,
                "period_y_m": self.period_y_m}


def low_pass_map(heights_m: np.ndarray, period_x_m: float, period_y_m: float, cutoff_wavelength_m: float, *,
                 source: dict[str, Any] | None = None,
                 allow_unresolved: bool = False) -> tuple[FilteredMap, RemovedSpectrum]:
    """Filter a periodic height map (ny, nx) sampled over one period in x and y (no seam row or column).

    Returns the filtered surface and the removed part's isotropic spectrum (Persson's C(q), binned
    in rings). Nyquist modes of an even grid are always removed (their sign is ambiguous).
    """
    heights = np.asarray(heights_m, dtype=np.float64)
    ny, nx = heights.shape
    coefficients = np.fft.fft2(heights) / heights.size
    index_x = np.rint(np.fft.fftfreq(nx) * nx).astype(np.int64)
    index_y = np.rint(np.fft.fftfreq(ny) * ny).astype(np.int64)
    qx = 2.0 * np.pi * index_x / period_x_m
    qy = 2.0 * np.pi * index_y / period_y_m
    qx_grid, qy_grid = np.meshgrid(qx, qy)
    magnitude = np.hypot(qx_grid, qy_grid)
    q_cut = 2.0 * np.pi / cutoff_wavelength_m
    below_nyquist = (2 * np.abs(index_x)[np.newaxis, :] < nx) & (2 * np.abs(index_y)[:, np.newaxis] < ny)
    kept = (magnitude <= q_cut * (1.0 + _CUTOFF_RTOL)) & below_nyquist
    power = np.abs(coefficients) ** 2
    power[0, 0] = 0.0  # the mean is not roughness
    removed = ~kept
    removed[0, 0] = False
    keep_x = int(np.max(np.abs(np.broadcast_to(index_x[np.newaxis, :], kept.shape)[kept]), initial=0))
    keep_y = int(np.max(np.abs(np.broadcast_to(index_y[:, np.newaxis], kept.shape)[kept]), initial=0))
    modes_x, modes_y = np.arange(-keep_x, keep_x + 1), np.arange(-keep_y, keep_y + 1)
    grid = np.where(kept, coefficients, 0.0)
    grid[0, 0] = 0.0
    kept_coefficients = grid[np.ix_(modes_y % ny, modes_x % nx)]
    surface = FilteredMap(kept_coefficients, modes_x, modes_y, period_x_m, period_y_m, cutoff_wavelength_m,
                          source or {}, allow_unresolved)
    ring = 2.0 * np.pi / max(period_x_m, period_y_m)
    bins = np.floor(magnitude[removed] / ring).astype(np.int64)
    ring_power = np.bincount(bins, weights=power[removed]) if bins.size else np.zeros(0)
    ring_index = np.flatnonzero(ring_power > 0.0)
    ring_q = (ring_index + 0.5) * ring
    # the power in a ring is C(q) times the ring's area in q-space, 2 pi q dq
    psd = ring_power[ring_index] / (2.0 * np.pi * ring_q * ring)
    spectrum = RemovedSpectrum(
        cutoff_wavelength_m=float(cutoff_wavelength_m), cutoff_wavenumber_rad_m=float(q_cut),
        removed_rms_height_m=float(math.sqrt(np.sum(power[removed]))),
        removed_rms_slope=float(math.sqrt(np.sum(qx_grid[removed] ** 2 * power[removed]))),
        removed_rms_gradient=float(math.sqrt(np.sum(magnitude[removed] ** 2 * power[removed]))),
        kept_rms_height_m=surface.rms_height_m, kept_rms_slope=surface.rms_slope,
        wavenumber_rad_m=ring_q, psd=psd, psd_unit="m^4",
        psd_convention="isotropic C(q): h_rms^2 = 2 pi integral_0^inf q C(q) dq (rings of width 2 pi / L)")
    return surface, spectrum
