"""Rigid floors of the 3-D solver: a tilted plane under a heel, or a periodic height map under a micro block."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from shoetrib.foundation.errors import InputError


def tilted_floor_normal(angle_rad: float, lateral_angle_rad: float = 0.0) -> np.ndarray:
    """Unit normal (3,) of the floor, in the shoe frame (x anterior, y mediolateral, z up).

    At heel strike the toe is up by the shoe-floor angle, so in the shoe frame the floor falls away
    towards the toe: the plane z = -x tan(angle) through the posterior edge, normal
    (sin angle, 0, cos angle). A lateral angle rolls the floor about x on top of that: positive
    values raise the floor on the +y side, so the +y edge touches first. The normal is
    (sin a cos l, -sin l, cos a cos l) for shoe-floor angle a and lateral angle l.
    """
    a, lateral = float(angle_rad), float(lateral_angle_rad)
    return np.array([math.sin(a) * math.cos(lateral), -math.sin(lateral), math.cos(a) * math.cos(lateral)])


@dataclass(frozen=True)
class PlaneFloor:
    """A rigid plane through `point` (3,), m, with unit `normal` (3,) pointing out of the floor into the body."""

    point: np.ndarray
    normal: np.ndarray

    def __post_init__(self):
        normal = np.asarray(self.normal, dtype=float)
        length = float(np.linalg.norm(normal))
        if normal.shape != (3,) or not math.isfinite(length) or length == 0.0:
            raise InputError("the floor normal must be a finite non-zero 3-vector", key="floor.normal",
                             value=np.asarray(self.normal).tolist(), valid="(nx, ny, nz), |n| > 0")
        object.__setattr__(self, "normal", normal / length)
        object.__setattr__(self, "point", np.asarray(self.point, dtype=float).reshape(3))

    def gap(self, positions: np.ndarray) -> np.ndarray:
        """Signed distance (m) of points (..., 3) from the plane, positive on the body side."""
        return (np.asarray(positions) - self.point) @ self.normal

    @classmethod
    def touching(cls, positions: np.ndarray, normal) -> "PlaneFloor":
        """The plane of this normal that touches the points (n, 3) from below: zero gap at the lowest one."""
        normal = np.asarray(normal, dtype=float)
        normal = normal / np.linalg.norm(normal)
        positions = np.asarray(positions, dtype=float)
        lowest = int(np.argmin(positions @ normal))
        return cls(positions[lowest].copy(), normal)


@dataclass(frozen=True)
class HeightMapFloor:
    """z_f(x, y) (m) sampled on a uniform grid that repeats in x and y, bilinear in each cell.

    heights: (count_x, count_y) float64, m, at (origin_x + i spacing_x, origin_y + j spacing_y). The
    periods are count * spacing. The contact kernel sees exactly this function
    (shoetrib.kernels.contact3d.height_map_sample).
    """

    heights: np.ndarray
    spacing_x: float
    spacing_y: float
    origin_x: float = 0.0
    origin_y: float = 0.0

    def __post_init__(self):
        heights = np.asarray(self.heights, dtype=float)
        if heights.ndim != 2 or min(heights.shape) < 2 or not (self.spacing_x > 0.0 and self.spacing_y > 0.0):
            raise InputError("a height map needs at least 2 x 2 samples and positive spacings", key="floor",
                             value=(heights.shape, self.spacing_x, self.spacing_y),
                             valid="(count_x, count_y) >= 2, spacing > 0 m")
        if not np.all(np.isfinite(heights)):
            raise InputError("height map samples must be finite", key="floor.heights", valid="finite heights in m")
        object.__setattr__(self, "heights", heights)

    @property
    def period_x(self) -> float:
        return self.heights.shape[0] * self.spacing_x

    @property
    def period_y(self) -> float:
        return self.heights.shape[1] * self.spacing_y

    @property
    def peak(self) -> float:
        return float(self.heights.max())

    @property
    def max_slope_sq(self) -> float:
        """The largest |grad z_f|^2 of the bilinear map. In a cell each slope component is linear in the
        other coordinate, so |grad z_f|^2 peaks at a cell corner, where the slopes are those of the
        cell's edges."""
        h = self.heights
        slope_x = (np.roll(h, -1, axis=0) - h) / self.spacing_x  # along the edge from (i, j) to (i + 1, j)
        slope_y = (np.roll(h, -1, axis=1) - h) / self.spacing_y
        largest = 0.0
        for gx in (slope_x, np.roll(slope_x, -1, axis=1)):      # the cell's two x edges
            for gy in (slope_y, np.roll(slope_y, -1, axis=0)):  # and its two y edges
                largest = max(largest, float(np.max(gx * gx + gy * gy)))
        return largest

    def height(self, x, y) -> np.ndarray:
        """z_f(x, y), m, the same periodic bilinear interpolation the kernel uses."""
        count_x, count_y = self.heights.shape
        sx = (np.asarray(x, dtype=float) - self.origin_x) / self.spacing_x
        sy = (np.asarray(y, dtype=float) - self.origin_y) / self.spacing_y
        cx, cy = np.floor(sx), np.floor(sy)
        tx, ty = sx - cx, sy - cy
        i, j = cx.astype(np.int64) % count_x, cy.astype(np.int64) % count_y
        i1, j1 = (i + 1) % count_x, (j + 1) % count_y
        h = self.heights
        z0 = h[i, j] + tx * (h[i1, j] - h[i, j])
        z1 = h[i, j1] + tx * (h[i1, j1] - h[i, j1])
        return z0 + ty * (z1 - z0)


def height_map_from_function(profile: Callable[[np.ndarray, np.ndarray], np.ndarray], length_x: float,
                             length_y: float, count_x: int, count_y: int, *, origin_x: float = 0.0,
                             origin_y: float = 0.0) -> HeightMapFloor:
    """Sample profile(x, y) (m) on count_x x count_y points over one period length_x x length_y (m)."""
    spacing_x, spacing_y = length_x / count_x, length_y / count_y
    x = origin_x + spacing_x * np.arange(count_x)
    y = origin_y + spacing_y * np.arange(count_y)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    return HeightMapFloor(np.asarray(profile(gx, gy), dtype=float), spacing_x, spacing_y, origin_x, origin_y)


def extruded_height_map(floor_2d, length_y: float, *, count_y: int = 2) -> HeightMapFloor:
    """A floor constant in y from a 2-D micro floor (shoetrib.micro.SampledFloor: heights, spacing, origin)."""
    heights = np.repeat(np.asarray(floor_2d.heights, dtype=float)[:, None], count_y, axis=1)
    return HeightMapFloor(heights, float(floor_2d.spacing), length_y / count_y, float(floor_2d.origin), 0.0)


EDGE_RULES = ("periodic", "mirror", "window")
"""How a measured map's edges become a periodic floor (height_map_from_surface)."""


def _mirrored(heights: np.ndarray) -> np.ndarray:
    """The even extension of a (count_x, count_y) map about its last row and column: period 2 (n - 1)
    samples, continuous across the seam (the map and its mirror image meet at the edge samples)."""
    heights = np.concatenate([heights, heights[-2:0:-1]], axis=0)
    return np.concatenate([heights, heights[:, -2:0:-1]], axis=1)


def _windowed(heights: np.ndarray, taper_fraction: float = 0.1) -> np.ndarray:
    """The map faded to its mean plane over `taper_fraction` of each side (a Tukey window), so that
    opposite edges meet at the same height; the taper flattens that border strip."""
    mean = float(heights.mean())
    weights = []
    for count in heights.shape:
        s = (np.arange(count) + 0.5) / count
        ramp = np.clip(np.minimum(s, 1.0 - s) / taper_fraction, 0.0, 1.0)
        weights.append(0.5 - 0.5 * np.cos(np.pi * ramp))
    return mean + (heights - mean) * np.outer(weights[0], weights[1])


def height_map_from_surface(surface, *, edges: str = "mirror", spacing_m: float | None = None,
                            where: str = "floor_surface") -> tuple[HeightMapFloor, str]:
    """A periodic HeightMapFloor from a surface object (shoetrib.plugins.surfaces) and how it was made.

    - A measured map (a surface with a 2-D `heights_m` grid and its `topography`) is taken sample
      for sample as the instrument wrote it, (ny, nx) transposed to the floor's (x, y) order, with
      nothing trimmed. Its edges: "periodic" (the map is one period of a periodic surface: n
      samples repeat with period n d), "mirror" (the map and its mirror images tile the plane:
      period 2 (n - 1) d, continuous) or "window" (faded to its mean plane over 10 % of each side,
      then periodic with period n d).
    - A generated periodic surface is sampled over one period without the seam: from its exact
      `periodic_map_samples()` where it has them, else from `height_map` at `spacing_m` with the
      end row and column (the seam, which repeats the first) dropped.
    Returns (floor, a sentence naming the rule, for the results file).
    """
    if edges not in EDGE_RULES:
        raise InputError("unknown edge rule for the height map", key=f"{where}.edges", value=edges,
                         valid=", ".join(EDGE_RULES))
    samples = getattr(surface, "heights_m", None)
    topography = getattr(surface, "topography", None)
    if isinstance(samples, np.ndarray) and samples.ndim == 2 and topography is not None:
        spacing_x, spacing_y = (float(s) for s in topography.spacing_m[:2])
        heights = np.asarray(samples, dtype=float).T  # (nx, ny)
        count_x, count_y = heights.shape
        if edges == "mirror":
            heights = _mirrored(heights)
            rule = (f"measured map of {count_x} x {count_y} samples, mirrored at its edges: period "
                    f"{heights.shape[0] * spacing_x:.6g} x {heights.shape[1] * spacing_y:.6g} m")
        elif edges == "window":
            heights = _windowed(heights)
            rule = (f"measured map of {count_x} x {count_y} samples, faded to its mean plane over 10 % of each "
                    f"side (Tukey window), period {count_x * spacing_x:.6g} x {count_y * spacing_y:.6g} m")
        else:
            rule = (f"measured map of {count_x} x {count_y} samples taken as one period, "
                    f"{count_x * spacing_x:.6g} x {count_y * spacing_y:.6g} m")
        return HeightMapFloor(heights, spacing_x, spacing_y), rule
    if isinstance(samples, np.ndarray) and samples.ndim == 1:
        raise InputError("a line scan has no height map for a 3-D floor", key=where,
                         valid="a measured map (2-D) or a generated surface")
    if hasattr(surface, "periodic_map_samples"):
        period_x, period_y, heights = surface.periodic_map_samples()
        heights = np.asarray(heights, dtype=float).T
        rule = f"exact periodic samples, {heights.shape[0]} x {heights.shape[1]} over one period"
        return HeightMapFloor(heights, period_x / heights.shape[0], period_y / heights.shape[1]), rule
    period = getattr(surface, "period_m", None)
    if not period or not math.isfinite(period):
        raise InputError("the surface has no period; a periodic 3-D block needs one", key=where,
                         valid="a periodic surface (sawtooth, sinusoid, self-affine, measured)")
    if spacing_m is None:
        raise ValueError("spacing_m is needed to sample a generated surface")
    x_m, y_m, z_m = surface.height_map(period, period, spacing_m)
    heights = np.asarray(z_m, dtype=float)[:-1, :-1].T  # drop the seam: the end samples repeat the first
    rule = f"sampled over one period {period:.6g} m at {x_m[1] - x_m[0]:.4g} m, seam dropped"
    return HeightMapFloor(heights, float(x_m[1] - x_m[0]), float(y_m[1] - y_m[0])), rule
