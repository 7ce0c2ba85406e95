"""A measured surface: a topography file, detrended, resampled by linear interpolation, tiled if needed.

The measurement is made periodic by tiling: a grid of n samples at spacing d repeats with period
n d, and positions between the last sample and the period interpolate across the seam to the first
sample (a non-uniform scan uses n times its mean spacing). A request longer than the measured
extent therefore tiles the data; it warns with TilingWarning and describe() reports it, because
the seam is not smooth. A line scan's height_map extrudes it along y (ridges across sliding).
"""

from __future__ import annotations

import enum
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.api import InputError, Parameter, SurfaceRecord, extrude_along_y, sample_axis_m
from shoetrib.plugins.surfaces import statistics
from shoetrib.plugins.surfaces.base import ALLOW_UNRESOLVED, describe_parameters, parameter_error, require_finite
from shoetrib.plugins.surfaces.topography_readers import FORMATS, LENGTH_UNITS_M, Topography, read_topography

PATH = Parameter("path", "1", f"topography file ({FORMATS}), relative to the study file", default="",
                 is_path=True)
DETREND = Parameter("detrend", "1", "what to subtract from the heights: the 'mean', or the least-squares "
                    "'plane' (a line for a profile)", default="mean")
LATERAL_UNIT = Parameter("lateral_unit", "1", "unit of the file's lateral numbers, replacing the unit the file "
                         "states (m, mm, um, nm); empty keeps the file's", default="")
HEIGHT_UNIT = Parameter("height_unit", "1", "unit of the file's height numbers, replacing the unit or factor "
                        "the file states (m, mm, um, nm); empty keeps the file's", default="")
PROFILE_Y = Parameter("profile_y", "um", "y of the line along which profile() samples a height map",
                      default=0.0)
PARAMETERS = (PATH, DETREND, LATERAL_UNIT, HEIGHT_UNIT, PROFILE_Y, ALLOW_UNRESOLVED)

# A request reaching this far past the last sample (relative) counts as tiling.
_TILING_RTOL = 1e-9


class Detrend(str, enum.Enum):
    MEAN = "mean"
    PLANE = "plane"


class TilingWarning(UserWarning):
    """A measured surface was asked for more than its extent and repeats itself (with a seam)."""


def _detrended(topography: Topography, detrend: Detrend) -> np.ndarray:
    heights = topography.heights_m
    if detrend is Detrend.MEAN:
        return heights - heights.mean()
    if heights.ndim == 1:
        x = topography.x_m if topography.x_m is not None else np.arange(heights.size) * topography.spacing_m[0]
        columns = [np.ones_like(x), x - x.mean()]
    else:
        row_count, column_count = heights.shape
        y, x = np.mgrid[0:row_count, 0:column_count]
        columns = [np.ones(heights.size), (x - x.mean()).ravel(), (y - y.mean()).ravel()]
    design = np.column_stack(columns)
    coefficients, *_ = np.linalg.lstsq(design, heights.ravel(), rcond=None)
    return heights - (design @ coefficients).reshape(heights.shape)


def _periodic_linear(values: np.ndarray, spacing_m: float, positions_m: np.ndarray, axis: int) -> np.ndarray:
    """Linear interpolation along `axis` of samples at i * spacing, repeating with period n * spacing."""
    count = values.shape[axis]
    fractional = np.asarray(positions_m) / spacing_m
    lower = np.floor(fractional)
    weight = fractional - lower
    lower = lower.astype(np.int64) % count
    shape = [1] * values.ndim
    shape[axis] = weight.size
    weight = weight.reshape(shape)
    return np.take(values, lower, axis=axis) * (1.0 - weight) + np.take(values, (lower + 1) % count, axis=axis) * weight


class SurfaceMeasured:
    """Heights from a topography file, with the mean line (or plane) at z = 0."""

    def __init__(self, path: str | Path, *, detrend: Detrend | str = Detrend.MEAN, lateral_unit: str = "",
                 height_unit: str = "", profile_y_m: float = 0.0, allow_unresolved: bool = False):
        self.allow_unresolved = bool(allow_unresolved)
        if not path or not Path(path).is_file():
            raise parameter_error(PATH, str(path), "topography file not found" if path else "no file given",
                                  f"an existing file: {FORMATS}")
        try:
            self.detrend = Detrend(detrend)
        except ValueError:
            raise parameter_error(DETREND, detrend, "unknown detrending", ", ".join(d.value for d in Detrend)) from None
        for parameter, unit in ((LATERAL_UNIT, lateral_unit), (HEIGHT_UNIT, height_unit)):
            if unit and unit.strip().lower() not in LENGTH_UNITS_M:
                raise parameter_error(parameter, unit, "not a length unit", "m, mm, um, nm, pm or empty")
        self.profile_y_m = require_finite(PROFILE_Y, profile_y_m)
        self.path = Path(path)
        self._units = {"lateral_unit": lateral_unit, "height_unit": height_unit}
        self.topography = read_topography(self.path, lateral_unit=lateral_unit or None,
                                          height_unit=height_unit or None)
        invalid = int(np.count_nonzero(~np.isfinite(self.topography.heights_m)))
        if invalid:
            raise InputError(f"{invalid} missing or invalid height points; fill them before use",
                             file=str(self.path), key=PATH.key)
        self.heights_m = _detrended(self.topography, self.detrend)
        self.tiled = False

    @classmethod
    def from_parameters(cls, *, path: str = "", detrend: str = "mean", lateral_unit: str = "",
                        height_unit: str = "", profile_y: float = 0.0,
                        allow_unresolved: bool = False) -> "SurfaceMeasured":
        """The record factory: SI values keyed by parameter name."""
        return cls(path, detrend=detrend, lateral_unit=lateral_unit, height_unit=height_unit,
                   profile_y_m=profile_y, allow_unresolved=allow_unresolved)

    @property
    def spacing_x_m(self) -> float:
        """Sample spacing along x in m (the mean spacing of a non-uniform scan)."""
        if self.topography.x_m is not None:
            x = self.topography.x_m
            return float((x[-1] - x[0]) / (x.size - 1))
        return self.topography.spacing_m[0]

    @property
    def period_m(self) -> float:
        """The tile length along x: sample count times spacing (the measured size)."""
        return self.heights_m.shape[-1] * self.spacing_x_m

    def _check_extent(self, requested_m: float, sample_count: int, spacing_m: float, axis_name: str) -> None:
        last_sample_m = (sample_count - 1) * spacing_m
        if requested_m > last_sample_m * (1.0 + _TILING_RTOL):
            self.tiled = True
            warnings.warn(f"{self.path.name}: {axis_name} = {requested_m:.6g} m exceeds the measured extent "
                          f"{last_sample_m:.6g} m; the surface is tiled with period {sample_count * spacing_m:.6g} m "
                          "and the seam is not smooth", TilingWarning, stacklevel=3)

    def _along_x(self, rows: np.ndarray, x_m: np.ndarray) -> np.ndarray:
        self._check_extent(float(x_m[-1]), rows.shape[-1], self.spacing_x_m, "x")
        if self.topography.x_m is not None:
            positions = self.topography.x_m - self.topography.x_m[0]
            return np.interp(x_m, positions, rows, period=self.period_m)
        return _periodic_linear(rows, self.spacing_x_m, x_m, axis=-1)

    def _along_y(self, y_m: np.ndarray) -> np.ndarray:
        spacing_y = self.topography.spacing_m[1]
        self._check_extent(float(np.max(y_m)), self.heights_m.shape[0], spacing_y, "y")
        return _periodic_linear(self.heights_m, spacing_y, y_m, axis=0)

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        x_m = sample_axis_m(length_m, spacing_m)
        rows = self.heights_m if self.heights_m.ndim == 1 else self._along_y(np.array([self.profile_y_m]))[0]
        return x_m, self._along_x(rows, x_m)

    def height_map(self, size_x_m: float, size_y_m: float,
                   spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self.heights_m.ndim == 1:
            x_m, z_m = self.profile(size_x_m, spacing_m)
            return extrude_along_y(x_m, z_m, size_y_m, spacing_m)
        x_m, y_m = sample_axis_m(size_x_m, spacing_m), sample_axis_m(size_y_m, spacing_m)
        return x_m, y_m, self._along_x(self._along_y(y_m), x_m)

    # -- for the resolution check's low-pass filter (shoetrib.micro.spectrum_filter) ----------

    @property
    def shortest_wavelength_m(self) -> float:
        """Twice the finest sample spacing (the Nyquist wavelength), m."""
        if self.heights_m.ndim == 1:
            return 2.0 * self.spacing_x_m
        return 2.0 * min(self.spacing_x_m, self.topography.spacing_m[1])

    def periodic_map_samples(self) -> tuple[float, float, np.ndarray]:
        """(period x, period y in m, the detrended heights (ny, nx)) taken as one periodic tile. A
        non-periodic map's seam leaks into its spectrum: window or mirror it before (the 3-D path)."""
        if self.heights_m.ndim == 1:
            period, heights = self.periodic_profile_samples()
            return period, period, np.broadcast_to(heights, (heights.size, heights.size)).copy()
        row_count, column_count = self.heights_m.shape
        return (column_count * self.spacing_x_m, row_count * self.topography.spacing_m[1],
                np.array(self.heights_m, dtype=np.float64))

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        """The lengths a mesh must resolve, as (what, length in m, kind) for shoetrib.micro.resolution
        (which low-pass filters the surface first where the mesh is coarser)."""
        return [("shortest wavelength", self.shortest_wavelength_m, "wavelength")]

    def periodic_profile_samples(self) -> tuple[float, np.ndarray]:
        """(period in m, the profile on a uniform grid of the scan's sample count over one period, no end
        point): a non-uniform scan is interpolated onto it, a map gives its row at profile_y."""
        count = self.heights_m.shape[-1]
        rows = self.heights_m if self.heights_m.ndim == 1 else self._along_y(np.array([self.profile_y_m]))[0]
        if self.topography.x_m is None:
            return self.period_m, np.array(rows, dtype=np.float64)
        positions = self.topography.x_m - self.topography.x_m[0]
        return self.period_m, np.interp(np.arange(count) * self.spacing_x_m, positions, rows, period=self.period_m)

    def describe(self) -> dict[str, Any]:
        values = {"path": str(self.path), "detrend": self.detrend.value, "profile_y": self.profile_y_m,
                  "allow_unresolved": self.allow_unresolved, **self._units}
        heights, x_m = self.heights_m, self.topography.x_m
        summary: dict[str, Any] = {
            "name": MEASURED.name, "parameters": describe_parameters(PARAMETERS, values),
            "format": self.topography.metadata.get("format"), "shape": list(heights.shape),
            "size_m": list(self.topography.size_m), "spacing_x_m": self.spacing_x_m,
            "rms_slope": statistics.rms_slope_profile(heights, None if x_m is not None else self.spacing_x_m,
                                                      x_m=x_m),
            "period_m": self.period_m, "tiled": self.tiled,
            "tiling": f"periodic with period {self.period_m:.6g} m along x; the seam is not smooth",
        }
        if heights.ndim == 1:
            summary["rms_height_m"] = statistics.rms_height_profile(heights, x_m=x_m)
            summary["height_map"] = "the line scan extruded along y"
        else:
            spacing_y = self.topography.spacing_m[1]
            summary["rms_height_m"] = statistics.rms_height_area(heights)
            summary["rms_gradient"] = statistics.rms_gradient(heights, self.spacing_x_m, spacing_y)
            summary["spacing_y_m"] = spacing_y
        return summary


MEASURED = SurfaceRecord(
    name="measured",
    description="a measured profile or height map read from a file (Dektak CSV, matrix text, Gwyddion text, X3P)",
    parameters=PARAMETERS,
    factory=SurfaceMeasured.from_parameters,
)
