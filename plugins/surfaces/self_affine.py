"""Random isotropic self-affine surfaces built from a power-law spectrum on a periodic square box.

The surface is a finite Fourier series on a box of side L,
z(x, y) = sum_k c_k exp(i k . r) with k = 2 pi (nx, ny) / L and Gaussian random c_k of variance
proportional to C(|k|): C is flat below the long-cutoff wavenumber q_L (the roll-off), follows
q^(-2(1 + H)) up to the short-cutoff wavenumber q_s and is zero beyond. Because the heights come
from the series itself, any grid samples the same continuous surface, the surface repeats with
period L in x and y, and its statistics over the box are exact sums over the coefficients: the rms
height is scaled to its target exactly, and so is the rms slope along x when that is the target.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shoetrib.api import Parameter, SurfaceRecord, sample_axis_m
from shoetrib.plugins.surfaces.base import ALLOW_UNRESOLVED, describe_parameters, parameter_error, require_positive

RMS_HEIGHT = Parameter("rms_height", "um", "rms height Sq over the periodic box", bounds=(0.0, 1e4))
HURST = Parameter("hurst", "1", "Hurst exponent H, 0 < H < 1: the spectrum falls as q^-2(1+H)",
                  bounds=(0.0, 1.0))
LONG_CUTOFF = Parameter("long_cutoff", "um", "roll-off wavelength: the spectrum is flat for longer ones",
                        bounds=(0.0, 1e6))
SHORT_CUTOFF = Parameter("short_cutoff", "um", "shortest wavelength in the spectrum; give this or rms_slope",
                         default=None, required=False, bounds=(0.0, 1e6))
RMS_SLOPE = Parameter("rms_slope", "1", "rms slope along x to reach by choosing the short cutoff; "
                      "give this or short_cutoff_um", default=None, required=False, bounds=(0.0, 100.0))
BOX_SIZE = Parameter("box_size", "um", "side of the generated periodic square (default: the long cutoff)",
                     default=None, required=False, bounds=(0.0, 1e6))
SEED = Parameter("seed", "1", "seed of the random generator; one seed gives one surface", default=0,
                 bounds=(0, 2 ** 32 - 1))
PARAMETERS = (RMS_HEIGHT, HURST, LONG_CUTOFF, SHORT_CUTOFF, RMS_SLOPE, BOX_SIZE, SEED, ALLOW_UNRESOLVED)

# Modes up to |n| = 512 per axis keep the coefficient array near 16 MB.
MAX_WAVELENGTHS_PER_BOX = 512


def _continuous_slope_ratio(q_short: float, q_long: float, hurst: float) -> float:
    """(rms slope along x / rms height)^2 of the continuous isotropic spectrum cut at q_short."""
    plateau = q_long ** (-2.0 * (1.0 + hurst))
    height2 = plateau * q_long ** 2 / 2.0 + (q_long ** (-2.0 * hurst) - q_short ** (-2.0 * hurst)) / (2.0 * hurst)
    gradient2 = plateau * q_long ** 4 / 4.0 + (q_short ** (2.0 - 2.0 * hurst) - q_long ** (2.0 - 2.0 * hurst)) \
        / (2.0 - 2.0 * hurst)
    return 0.5 * gradient2 / height2  # an isotropic surface has half its squared gradient along x


class SurfaceSelfAffine:
    """A seeded random self-affine surface, periodic on a square box of side `box_size_m`."""

    def __init__(self, rms_height_m: float, hurst: float, long_cutoff_m: float, *,
                 short_cutoff_m: float | None = None, rms_slope: float | None = None,
                 box_size_m: float | None = None, seed: int = 0, allow_unresolved: bool = False):
        self.allow_unresolved = bool(allow_unresolved)
        self.rms_height_m = require_positive(RMS_HEIGHT, rms_height_m)
        if not (isinstance(hurst, (int, float)) and 0.0 < hurst < 1.0):
            raise parameter_error(HURST, hurst, "the Hurst exponent must lie strictly between 0 and 1",
                                  "0 < hurst < 1")
        self.hurst = float(hurst)
        self.long_cutoff_m = require_positive(LONG_CUTOFF, long_cutoff_m)
        self.box_size_m = self.long_cutoff_m if box_size_m is None else require_positive(BOX_SIZE, box_size_m)
        if self.long_cutoff_m > self.box_size_m * (1.0 + 1e-12):
            raise parameter_error(LONG_CUTOFF, long_cutoff_m, "the long cutoff must fit in the box",
                                  f"long_cutoff_um <= box_size_um = {self.box_size_m * 1e6:g}")
        if (short_cutoff_m is None) == (rms_slope is None):
            raise parameter_error(SHORT_CUTOFF, short_cutoff_m, "give exactly one of the short cutoff and the "
                                  "rms slope", "short_cutoff_um or rms_slope, not both and not neither")
        if not (isinstance(seed, (int, float)) and float(seed).is_integer() and seed >= 0):
            raise parameter_error(SEED, seed, "the seed must be a whole number", "an integer >= 0")
        self.seed = int(seed)
        self._given = {"short_cutoff": short_cutoff_m, "rms_slope": rms_slope}
        if short_cutoff_m is not None:
            self._build_with_short_cutoff(require_positive(SHORT_CUTOFF, short_cutoff_m))
        else:
            self._build_with_slope(require_positive(RMS_SLOPE, rms_slope))

    @classmethod
    def from_parameters(cls, *, rms_height: float, hurst: float, long_cutoff: float,
                        short_cutoff: float | None = None, rms_slope: float | None = None,
                        box_size: float | None = None, seed: int = 0,
                        allow_unresolved: bool = False) -> "SurfaceSelfAffine":
        """The record factory: SI values keyed by parameter name."""
        return cls(rms_height, hurst, long_cutoff, short_cutoff_m=short_cutoff, rms_slope=rms_slope,
                   box_size_m=box_size, seed=seed, allow_unresolved=allow_unresolved)

    # -- generation --------------------------------------------------------------------------------

    def _random_coefficients(self, max_index: int) -> tuple[np.ndarray, np.ndarray]:
        """Hermitian random coefficients c[ny, nx] for |n| <= max_index, and |k| (rad/m) per mode."""
        index = np.arange(-max_index, max_index + 1)
        wavenumber = 2.0 * np.pi / self.box_size_m * np.hypot(index[np.newaxis, :], index[:, np.newaxis])
        q_long = 2.0 * np.pi / self.long_cutoff_m
        spectrum = np.maximum(wavenumber, q_long) ** (-2.0 * (1.0 + self.hurst))
        spectrum[max_index, max_index] = 0.0  # zero mean height
        rng = np.random.default_rng(self.seed)
        noise = rng.standard_normal(spectrum.shape) + 1j * rng.standard_normal(spectrum.shape)
        amplitude = noise * np.sqrt(spectrum / 2.0)
        # c_{-k} = conj(c_k) makes the series real; the index grid is symmetric, so -k is a flip.
        return 0.5 * (amplitude + np.conj(amplitude[::-1, ::-1])), wavenumber

    def _build_with_short_cutoff(self, short_cutoff_m: float) -> None:
        if short_cutoff_m >= self.long_cutoff_m:
            raise parameter_error(SHORT_CUTOFF, short_cutoff_m, "the short cutoff must lie below the long cutoff",
                                  f"short_cutoff_um < long_cutoff_um = {self.long_cutoff_m * 1e6:g}")
        max_index = math.floor(self.box_size_m / short_cutoff_m * (1.0 + 1e-12))
        if max_index > MAX_WAVELENGTHS_PER_BOX:
            raise parameter_error(SHORT_CUTOFF, short_cutoff_m, "too many modes for one box",
                                  f"box_size_um / short_cutoff_um <= {MAX_WAVELENGTHS_PER_BOX}")
        coefficients, wavenumber = self._random_coefficients(max_index)
        coefficients[wavenumber > 2.0 * np.pi / short_cutoff_m * (1.0 + 1e-12)] = 0.0
        self.short_cutoff_m = short_cutoff_m
        self._finish(coefficients, max_index)

    def _build_with_slope(self, rms_slope: float) -> None:
        target = (rms_slope / self.rms_height_m) ** 2
        q_long = 2.0 * np.pi / self.long_cutoff_m
        q_most = 2.0 * np.pi * MAX_WAVELENGTHS_PER_BOX / self.box_size_m
        reachable = (_continuous_slope_ratio(q_long * (1.0 + 1e-9), q_long, self.hurst),
                     _continuous_slope_ratio(q_most, q_long, self.hurst))
        if not reachable[0] < target < reachable[1]:
            slopes = [math.sqrt(ratio) * self.rms_height_m for ratio in reachable]
            raise parameter_error(RMS_SLOPE, rms_slope, "no short cutoff gives this rms slope with this rms "
                                  "height, Hurst exponent, long cutoff and box",
                                  f"{slopes[0]:.3g} < rms_slope < {slopes[1]:.3g}")
        from scipy.optimize import brentq  # slow to import, and only a slope target needs it

        q_short = brentq(lambda q: _continuous_slope_ratio(q, q_long, self.hurst) - target, q_long * (1.0 + 1e-9),
                         q_most)
        # A margin above the continuous estimate, since one realisation's ratio scatters about it.
        max_index = min(MAX_WAVELENGTHS_PER_BOX, math.ceil(1.5 * q_short * self.box_size_m / (2.0 * np.pi)) + 2)
        coefficients, wavenumber = self._random_coefficients(max_index)
        index = np.arange(-max_index, max_index + 1)
        nx, ny = np.meshgrid(index, index)
        half = np.flatnonzero(((nx > 0) | ((nx == 0) & (ny > 0))).ravel())  # one of each +-k pair
        order = half[np.argsort(wavenumber.ravel()[half], kind="stable")]
        power = np.abs(coefficients.ravel()[order]) ** 2
        slope_power = (2.0 * np.pi / self.box_size_m * nx.ravel()[order]) ** 2 * power
        height_sum, slope_sum = np.cumsum(power), np.cumsum(slope_power)
        crossing = np.flatnonzero(slope_sum >= target * height_sum)
        if crossing.size == 0 or crossing[0] == 0:
            raise parameter_error(RMS_SLOPE, rms_slope, "this realisation cannot reach the rms slope; "
                                  "try another seed or a larger box", "a slope inside the reachable range")
        last = crossing[0]
        # Mode `last` enters with the power fraction that puts the slope-to-height ratio on target.
        fraction = (target * height_sum[last - 1] - slope_sum[last - 1]) / (slope_power[last] - target * power[last])
        weight = np.zeros(coefficients.size)
        weight[order[:last]] = 1.0
        weight[order[last]] = math.sqrt(fraction)
        weight = weight.reshape(coefficients.shape)
        coefficients *= weight + weight[::-1, ::-1]
        self.short_cutoff_m = float(2.0 * np.pi / wavenumber.ravel()[order[last]])
        self._finish(coefficients, max_index)

    def _finish(self, coefficients: np.ndarray, max_index: int) -> None:
        """Scale to the rms height target, crop unused modes and record the exact statistics."""
        coefficients *= self.rms_height_m / math.sqrt(np.sum(np.abs(coefficients) ** 2))
        used = np.flatnonzero(np.any(coefficients != 0.0, axis=0) | np.any(coefficients != 0.0, axis=1))
        keep = int(np.max(np.abs(used - max_index)))
        self._index = np.arange(-keep, keep + 1)
        self._coefficients = coefficients[max_index - keep:max_index + keep + 1,
                                          max_index - keep:max_index + keep + 1]
        k = 2.0 * np.pi / self.box_size_m * self._index
        power = np.abs(self._coefficients) ** 2
        self.rms_slope = float(math.sqrt(np.sum(k[np.newaxis, :] ** 2 * power)))
        self.rms_gradient = float(math.sqrt(np.sum((k[np.newaxis, :] ** 2 + k[:, np.newaxis] ** 2) * power)))

    # -- the surface contract ----------------------------------------------------------------------

    @property
    def period_m(self) -> float:
        return self.box_size_m

    def _phases(self, positions_m: np.ndarray) -> np.ndarray:
        """exp(i 2 pi n s / L) for every mode n (rows) and position s (columns)."""
        turns = np.mod(np.outer(self._index, np.asarray(positions_m, dtype=np.float64) / self.box_size_m), 1.0)
        return np.exp(2j * np.pi * turns)

    def heights_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Heights (m) of shape (ny, nx) on the tensor grid of positions `x_m`, `y_m` (m)."""
        return np.real(self._phases(y_m).T @ self._coefficients @ self._phases(x_m))

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        x_m = sample_axis_m(length_m, spacing_m)
        return x_m, np.real(self._coefficients.sum(axis=0) @ self._phases(x_m))

    def height_map(self, size_x_m: float, size_y_m: float,
                   spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x_m, y_m = sample_axis_m(size_x_m, spacing_m), sample_axis_m(size_y_m, spacing_m)
        return x_m, y_m, self.heights_m(x_m, y_m)

    # -- for the resolution check's low-pass filter (shoetrib.micro.spectrum_filter) ----------

    @property
    def shortest_wavelength_m(self) -> float:
        """The shortest wavelength of any mode, along x or across: box / largest |index| (m)."""
        return self.box_size_m / max(1, int(np.max(np.abs(self._index))))

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        """The lengths a mesh must resolve, as (what, length in m, kind) for shoetrib.micro.resolution
        (which low-pass filters the surface first where the mesh is coarser)."""
        return [("shortest wavelength", self.shortest_wavelength_m, "wavelength")]

    def _exact_sample_count(self) -> int:
        return 2 * int(np.max(np.abs(self._index))) + 2  # above twice the highest index: no aliasing

    def periodic_profile_samples(self) -> tuple[float, np.ndarray]:
        """(period in m, the profile at y = 0 on a uniform grid over one period without its end point),
        fine enough that its discrete Fourier transform is the series' own coefficients."""
        count = self._exact_sample_count()
        x_m = np.arange(count) * (self.box_size_m / count)
        return self.box_size_m, np.real(self._coefficients.sum(axis=0) @ self._phases(x_m))

    def periodic_map_samples(self) -> tuple[float, float, np.ndarray]:
        """(period x, period y in m, heights (ny, nx) over one period without the seam), exact as above."""
        count = self._exact_sample_count()
        axis = np.arange(count) * (self.box_size_m / count)
        return self.box_size_m, self.box_size_m, self.heights_m(axis, axis)

    def describe(self) -> dict[str, Any]:
        values = {"rms_height": self.rms_height_m, "hurst": self.hurst, "long_cutoff": self.long_cutoff_m,
                  "box_size": self.box_size_m, "seed": self.seed, "allow_unresolved": self.allow_unresolved,
                  **self._given}
        return {"name": SELF_AFFINE.name, "parameters": describe_parameters(PARAMETERS, values),
                "rms_height_m": self.rms_height_m, "rms_slope": self.rms_slope, "rms_gradient": self.rms_gradient,
                "short_cutoff_m": self.short_cutoff_m, "period_m": self.period_m,
                "mode_count": int(np.count_nonzero(self._coefficients))}


SELF_AFFINE = SurfaceRecord(
    name="self-affine",
    description="seeded random isotropic self-affine surface from a power-law spectrum, periodic on its box",
    parameters=PARAMETERS,
    factory=SurfaceSelfAffine.from_parameters,
)
