"""The contract every rough-surface object follows, and the sampling rules it shares.

A surface object, as a surface record's factory returns it, offers:

- ``profile(length_m, spacing_m) -> (x_m, z_m)``: heights along the sliding direction x at
  y = 0 (or at the line a measured surface was asked for), float64 arrays of one length.
- ``height_map(size_x_m, size_y_m, spacing_m) -> (x_m, y_m, z_m)``: x of shape (nx,), y of
  shape (ny,), heights z of shape (ny, nx), so ``z[j, i]`` is the height at ``(x[i], y[j])``.
- ``period_m``: the natural period along x in m (the sawtooth or sinusoid period, the box of a
  generated random surface, the tile length of a measured one) or None. A periodic FE block
  whose length is a multiple of it has matching heights on both ends.
- ``describe() -> dict``: a JSON-ready summary with the record name, the parameters in their
  config units, ``rms_height_m``, ``rms_slope`` (along x) and ``period_m``.

Optional, for the micro model's resolution check (shoetrib.micro.resolution):

- ``resolution_scales(load=None) -> [(what, length_m, kind)]``: the lengths a mesh must resolve,
  kind "tip" (an arc: 5 elements across), "wavelength" (10 elements per wavelength) or "contact"
  (a contact half-width, needs a HertzLoad: 5 elements across).
- ``posedness_issues(load) -> [str]``: why a single-asperity floor is not one at this load.
- ``allow_unresolved``: True where the user accepts a mesh that does not resolve the surface (the
  ``allow_unresolved`` key every built-in surface takes); such runs are flagged, not refused.
- Spectral surfaces (self-affine, measured) are low-pass filtered by the check instead, from their
  periodic samples (``periodic_samples``).

All heights are in m and measured from the mean line (mean height zero). Grids always span the
requested length exactly, from 0 to ``length_m`` with both ends included, so a mesh can put nodes
on them; ``spacing_m`` is the largest spacing allowed, and the grid uses
``length_m / ceil(length_m / spacing_m)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class HertzLoad:
    """What a single-asperity floor needs to size its contact: the mean nominal pressure (Pa) over
    the floor, the block's plane-strain moduli E* = E / (1 - nu^2) (Pa) at t = 0 (instantaneous)
    and t -> infinity (relaxed), and whether the block slides (then the wake must recover within a
    period) or is only pressed."""

    mean_pressure_pa: float
    plane_strain_modulus_instantaneous_pa: float
    plane_strain_modulus_relaxed_pa: float
    sliding: bool = True


# Lengths within this relative tolerance of a whole number of spacings are not rounded up.
_WHOLE_SPACINGS_RTOL = 1e-9


@runtime_checkable
class Surface(Protocol):
    """What the FE kernels and studies may rely on from any surface plugin."""

    period_m: float | None

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]: ...

    def height_map(self, size_x_m: float, size_y_m: float,
                   spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...

    def describe(self) -> dict[str, Any]: ...


def sample_axis_m(length_m: float, spacing_m: float) -> np.ndarray:
    """Uniform positions from 0 to `length_m` (both included), spacing at most `spacing_m` (m)."""
    if not (math.isfinite(length_m) and length_m > 0.0):
        raise ValueError(f"length must be positive and finite, got {length_m!r} m")
    if not (math.isfinite(spacing_m) and spacing_m > 0.0):
        raise ValueError(f"spacing must be positive and finite, got {spacing_m!r} m")
    ratio = length_m / spacing_m
    interval_count = max(1, round(ratio)) if abs(ratio - round(ratio)) <= _WHOLE_SPACINGS_RTOL * ratio \
        else math.ceil(ratio)
    return np.linspace(0.0, length_m, interval_count + 1, dtype=np.float64)


def extrude_along_y(x_m: np.ndarray, z_m: np.ndarray, size_y_m: float,
                    spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A height map of ridges perpendicular to x: the profile `z_m(x_m)` repeated for every y."""
    y_m = sample_axis_m(size_y_m, spacing_m)
    return x_m, y_m, np.broadcast_to(z_m, (y_m.size, x_m.size)).copy()


class RidgeProfile:
    """Sampling for surfaces whose heights vary only along x (ridges across the sliding direction):
    a class that defines `heights_m(x_m)` gets `profile` and `height_map` from it."""

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        x_m = sample_axis_m(length_m, spacing_m)
        return x_m, self.heights_m(x_m)

    def height_map(self, size_x_m: float, size_y_m: float,
                   spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x_m, z_m = self.profile(size_x_m, spacing_m)
        return extrude_along_y(x_m, z_m, size_y_m, spacing_m)
