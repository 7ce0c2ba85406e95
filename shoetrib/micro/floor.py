"""Rigid floors as periodic height samples z_f(x): sinusoid, sawtooth, cylinder, or any function."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from shoetrib.foundation.errors import InputError


@dataclass(frozen=True)
class SampledFloor:
    """heights: (count,) float64, m, z_f at x = origin + i * spacing (m); linear in between.

    The floor repeats with `period` = count * spacing. The contact kernel sees exactly this
    piecewise-linear function (shoetrib.kernels.contact2d).
    """

    heights: np.ndarray
    spacing: float
    origin: float = 0.0

    def __post_init__(self):
        if len(self.heights) < 2 or not self.spacing > 0.0:
            raise InputError("a floor needs at least two samples and a positive spacing", key="floor",
                             value=(len(self.heights), self.spacing), valid="count >= 2, spacing > 0 m")

    @property
    def period(self) -> float:
        return len(self.heights) * self.spacing

    @property
    def facet_slopes(self) -> np.ndarray:
        """dz_f/dx of each facet, sample i to sample i + 1 (the last one closing the period), 1."""
        return (np.roll(self.heights, -1) - self.heights) / self.spacing

    @property
    def peak(self) -> float:
        return float(np.max(self.heights))

    def height(self, x) -> np.ndarray:
        """z_f(x), m, the same interpolation the kernel uses."""
        s = (np.asarray(x, dtype=float) - self.origin) / self.spacing
        cell = np.floor(s)
        t = s - cell
        i = cell.astype(np.int64) % len(self.heights)
        j = (i + 1) % len(self.heights)
        return self.heights[i] + t * (self.heights[j] - self.heights[i])


def floor_from_function(profile: Callable[[np.ndarray], np.ndarray], length: float, count: int, *,
                        origin: float = 0.0) -> SampledFloor:
    """Sample profile(x) (m) at `count` points over one period `length` (m) starting at `origin`."""
    spacing = length / count
    x = origin + spacing * np.arange(count)
    return SampledFloor(np.asarray(profile(x), dtype=float), spacing, origin)


def sinusoid_floor(wavelength: float, amplitude: float, *, samples_per_wavelength: int = 256,
                   mean_height: float = 0.0) -> SampledFloor:
    """z_f = mean_height + amplitude cos(2 pi x / wavelength) (m), one wavelength of samples."""
    k = 2.0 * math.pi / wavelength
    return floor_from_function(lambda x: mean_height + amplitude * np.cos(k * x), wavelength, samples_per_wavelength)


def sawtooth_floor(rz: float, rms_slope_deg: float, *, samples_per_period: int = 256,
                   mean_height: float = 0.0) -> SampledFloor:
    """Symmetric sawtooth of the dissertation: peaks and valleys at +-rz/2, flank slope tan(rms_slope).

    One flank spans rz / tan(slope) in x, so the period is 2 rz / tan(slope) (SCIENCE.md 1). The
    samples include the peak and valley points when samples_per_period is even.
    """
    period = 2.0 * rz / math.tan(math.radians(rms_slope_deg))

    def profile(x):
        phase = np.mod(x / period, 1.0)
        return mean_height + rz * (np.abs(2.0 * phase - 1.0) - 0.5)

    return floor_from_function(profile, period, samples_per_period)


def cylinder_floor(radius: float, half_length: float, spacing: float, *, top_height: float = 0.0) -> SampledFloor:
    """A rigid cylinder under the block: z_f = top_height - x^2 / (2 radius) on [-half_length, half_length).

    The parabola is Hertz's profile; outside the sampled length the floor repeats, so the
    half-length should exceed the block's half-width.
    """
    count = int(round(2.0 * half_length / spacing))
    return floor_from_function(lambda x: top_height - x * x / (2.0 * radius), 2.0 * half_length, count,
                               origin=-half_length)
