"""Single-asperity floors: one rigid cylinder (ridge across sliding) or sphere per long flat period, and a flat.

Hunter's and Persson's references for viscoelastic sliding (SCIENCE.md sec. 7) are one rigid
cylinder on a half-plane. The micro model's floor is periodic, so here the asperity repeats every
`period_um` with a flat between: the wake behind one asperity must recover before the next one
arrives, which needs a period of at least 100 contact widths (shoetrib.micro.resolution checks it
against a sliding run's load; a block only pressed on the floor needs just the cap-edge clearance).
For a sphere under a nominal pressure p the contact radius grows as (p period^2)^(1/3), so 100
widths need p below about period E* / (6e6 R): a periodic sphere lattice is mainly a floor for
normal contact; a sliding one is flagged unless the pressure is tiny. The asperity is a circular cap of radius R standing `cap_height_um` above
the flat; its apex sits at x = offset + period / 2 (and y = period / 2 for the sphere), so the flat
lies around x = 0 like a sawtooth's valley. Heights are measured from the mean line, as every
surface's are: the flat sits slightly below zero.

The cap's edge, where it meets the flat, is a corner; the default cap height R (1 - cos 30 deg)
makes it a 30 deg one at half-width R / 2, far outside any Hertz contact (a << R), and keeps the
floor's steepest facet (which sets the explicit contact's stable step) gentle. The check refuses a
load whose contact reaches half the cap's half-width.

`flat` is a plane (z = 0): the bottom of a smooth block pressed on such a floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import HertzLoad, Parameter, RidgeProfile, SurfaceRecord, sample_axis_m
from shoetrib.plugins.surfaces.base import (ALLOW_UNRESOLVED, describe_parameters, parameter_error, require_finite,
                                            require_positive)

RADIUS = Parameter("radius", "um", "radius R of the rigid cylinder or sphere", bounds=(1e-3, 1e7))
PERIOD = Parameter("period", "um", "spacing of the asperities along x (and y for the sphere): the flat between them "
                   "lets the wake recover; at least 100 contact widths", bounds=(1e-3, 1e7))
CAP_HEIGHT = Parameter("cap_height", "um", "height of the cap above the flat (default R (1 - cos 30 deg): a 30 deg "
                       "edge at half-width R / 2)", default=None, required=False, bounds=(0.0, 1e7))
OFFSET = Parameter("offset", "um", "shift along x; with 0 the apex sits at x = period / 2", default=0.0,
                   required=False)
PARAMETERS = (RADIUS, PERIOD, CAP_HEIGHT, OFFSET, ALLOW_UNRESOLVED)

DEFAULT_EDGE_ANGLE_RAD = math.radians(30.0)
WAKE_RECOVERY_CONTACT_WIDTHS = 100.0  # period / (2 a) at least: the wake behind one asperity has recovered
CAP_EDGE_CLEARANCE = 0.5  # the relaxed contact half-width stays below this fraction of the cap's half-width


class _Cap:
    """Shared geometry of a circular cap of radius R and height h on a flat of period P."""

    radius_m: float
    period_m: float
    cap_height_m: float | None
    offset_m: float

    def __post_init__(self) -> None:
        self._check()

    @classmethod
    def from_parameters(cls, *, radius: float, period: float, cap_height: float | None = None,
                        offset: float = 0.0, allow_unresolved: bool = False):
        """The record factory (cylinder or sphere): SI values keyed by parameter name."""
        return cls(radius_m=radius, period_m=period, cap_height_m=cap_height, offset_m=offset,
                   allow_unresolved=allow_unresolved)

    def _check(self) -> None:
        require_positive(RADIUS, self.radius_m)
        require_positive(PERIOD, self.period_m)
        require_finite(OFFSET, self.offset_m)
        height = self.cap_height
        if not 0.0 < height <= self.radius_m:
            raise parameter_error(CAP_HEIGHT, height, "the cap must stand above the flat and be at most a "
                                  "half cylinder or hemisphere", f"0 < cap_height_um <= radius_um = "
                                  f"{self.radius_m * 1e6:g}")
        if 2.0 * self.cap_half_width_m >= self.period_m:
            raise parameter_error(PERIOD, self.period_m, "the cap must fit in one period with flat around it",
                                  f"period_um > 2 sqrt(2 R h - h^2) = {2e6 * self.cap_half_width_m:.6g}")

    @property
    def cap_height(self) -> float:
        """Cap height h (m): the given one, else R (1 - cos 30 deg)."""
        if self.cap_height_m is None:
            return self.radius_m * (1.0 - math.cos(DEFAULT_EDGE_ANGLE_RAD))
        return float(self.cap_height_m)

    @property
    def cap_half_width_m(self) -> float:
        """Half-width w = sqrt(2 R h - h^2) of the cap where it meets the flat (m)."""
        h = self.cap_height
        return math.sqrt(max(2.0 * self.radius_m * h - h * h, 0.0))

    @property
    def cap_half_angle_rad(self) -> float:
        """Angle of the cap's edge from the apex, seen from the centre: asin(w / R)."""
        return math.asin(min(1.0, self.cap_half_width_m / self.radius_m))

    def _raw_heights(self, distance_m: np.ndarray) -> np.ndarray:
        """Heights above the flat (m) at distances from the apex, before the mean is taken off."""
        r, h = self.radius_m, self.cap_height
        inside = np.abs(distance_m) < self.cap_half_width_m
        return np.where(inside, np.sqrt(np.maximum(r * r - distance_m ** 2, 0.0)) - (r - h), 0.0)

    def _apex_distance_x(self, x_m: np.ndarray) -> np.ndarray:
        """Signed distance (m) along x from the nearest apex."""
        centred = np.asarray(x_m, dtype=np.float64) - self.offset_m - 0.5 * self.period_m
        return centred - self.period_m * np.round(centred / self.period_m)

    def _posedness(self, half_width_relaxed_m: float, sliding: bool) -> list[str]:
        issues = []
        if sliding and self.period_m < WAKE_RECOVERY_CONTACT_WIDTHS * 2.0 * half_width_relaxed_m:
            issues.append(f"the period {self.period_m * 1e6:.4g} um is shorter than {WAKE_RECOVERY_CONTACT_WIDTHS:g} "
                          f"relaxed contact widths 2 a = {2e6 * half_width_relaxed_m:.4g} um: the wake has not "
                          f"recovered when the next asperity arrives (period_um >= "
                          f"{WAKE_RECOVERY_CONTACT_WIDTHS * 2e6 * half_width_relaxed_m:.4g})")
        if half_width_relaxed_m > CAP_EDGE_CLEARANCE * self.cap_half_width_m:
            issues.append(f"the relaxed contact half-width {half_width_relaxed_m * 1e6:.4g} um reaches past "
                          f"{CAP_EDGE_CLEARANCE:g} of the cap's half-width {self.cap_half_width_m * 1e6:.4g} um: "
                          "raise cap_height_um or lower the load")
        return issues

    def _values(self) -> dict[str, Any]:
        return {"radius": self.radius_m, "period": self.period_m, "cap_height": self.cap_height,
                "offset": self.offset_m, "allow_unresolved": self.allow_unresolved}


@dataclass(frozen=True)
class SurfaceCylinder(_Cap, RidgeProfile):
    """Rigid cylinders (ridges across the sliding direction), one per period, on a flat."""

    radius_m: float
    period_m: float
    cap_height_m: float | None = None
    offset_m: float = 0.0
    allow_unresolved: bool = False  # a mesh that does not resolve the contact runs, flagged

    @property
    def mean_raw_height_m(self) -> float:
        """Mean height of the cap over one period above the flat: the segment's area / P (m)."""
        theta = self.cap_half_angle_rad
        return self.radius_m ** 2 * (theta - math.sin(theta) * math.cos(theta)) / self.period_m

    def heights_m(self, x_m: np.ndarray) -> np.ndarray:
        """Heights (m) at positions `x_m` (m), from the mean line."""
        return self._raw_heights(self._apex_distance_x(x_m)) - self.mean_raw_height_m

    def contact_half_width_m(self, load_per_length_n_m: float, plane_strain_modulus_pa: float) -> float:
        """Hertz's half-width a = sqrt(4 P R / (pi E*)) of a cylinder pressed with P (N/m) on E* (Pa)."""
        if plane_strain_modulus_pa <= 0.0:
            return math.inf  # no equilibrium modulus: the contact creeps without bound
        return math.sqrt(4.0 * load_per_length_n_m * self.radius_m / (math.pi * plane_strain_modulus_pa))

    def resolution_scales(self, load: HertzLoad | None = None) -> list[tuple[str, float, str]]:
        """(what, length in m, kind) a mesh must resolve; the contact half-width only with a load."""
        scales = [("cap arc", 2.0 * self.radius_m * self.cap_half_angle_rad, "tip"),
                  ("period", self.period_m, "wavelength")]
        if load is not None:
            per_length = load.mean_pressure_pa * self.period_m
            scales.append(("contact half-width at the instantaneous modulus",
                           self.contact_half_width_m(per_length, load.plane_strain_modulus_instantaneous_pa),
                           "contact"))
        return scales

    def posedness_issues(self, load: HertzLoad) -> list[str]:
        """Why this floor is not a single-asperity problem at this load (empty when it is)."""
        per_length = load.mean_pressure_pa * self.period_m
        return self._posedness(self.contact_half_width_m(per_length, load.plane_strain_modulus_relaxed_pa),
                               load.sliding)

    @property
    def rms_height_m(self) -> float:
        x = np.linspace(0.0, self.period_m, 200001)[:-1]
        return float(np.sqrt(np.mean(self.heights_m(x) ** 2)))

    @property
    def rms_slope(self) -> float:
        x = np.linspace(0.0, self.period_m, 200001)
        return float(np.sqrt(np.mean((np.diff(self.heights_m(x)) / np.diff(x)) ** 2)))

    def describe(self) -> dict[str, Any]:
        return {"name": CYLINDER.name, "parameters": describe_parameters(PARAMETERS, self._values()),
                "rms_height_m": self.rms_height_m, "rms_slope": self.rms_slope, "period_m": self.period_m,
                "cap_half_width_m": self.cap_half_width_m, "apex_x_m": self.offset_m + 0.5 * self.period_m}


@dataclass(frozen=True)
class SurfaceSphere(_Cap):
    """Rigid spheres on a square lattice of side `period`, one per cell, on a flat (a 3-D floor)."""

    areal_only = True  # its profile is no 2-D problem: a plane-strain model would make it a cylinder

    radius_m: float
    period_m: float
    cap_height_m: float | None = None
    offset_m: float = 0.0
    allow_unresolved: bool = False  # a mesh that does not resolve the contact runs, flagged

    @property
    def mean_raw_height_m(self) -> float:
        """Mean height of the cap over one cell above the flat: pi h^2 (3 R - h) / 3 / P^2 (m)."""
        h = self.cap_height
        return math.pi * h * h * (3.0 * self.radius_m - h) / 3.0 / self.period_m ** 2

    def heights_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Heights (m) of shape (ny, nx) on the grid `x_m`, `y_m` (m), from the mean line."""
        dx = self._apex_distance_x(x_m)
        centred_y = np.asarray(y_m, dtype=np.float64) - 0.5 * self.period_m
        dy = centred_y - self.period_m * np.round(centred_y / self.period_m)
        distance = np.hypot(dx[np.newaxis, :], dy[:, np.newaxis])
        return self._raw_heights(distance) - self.mean_raw_height_m

    def profile(self, length_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
        """Heights along x on the line y = period / 2 through the apexes."""
        x_m = sample_axis_m(length_m, spacing_m)
        return x_m, self.heights_m(x_m, np.array([0.5 * self.period_m]))[0]

    def height_map(self, size_x_m: float, size_y_m: float,
                   spacing_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x_m, y_m = sample_axis_m(size_x_m, spacing_m), sample_axis_m(size_y_m, spacing_m)
        return x_m, y_m, self.heights_m(x_m, y_m)

    def contact_radius_m(self, force_n: float, plane_strain_modulus_pa: float) -> float:
        """Hertz's contact radius a = (3 F R / (4 E*))^(1/3) of a sphere pressed with F (N) on E* (Pa)."""
        if plane_strain_modulus_pa <= 0.0:
            return math.inf  # no equilibrium modulus: the contact creeps without bound
        return (3.0 * force_n * self.radius_m / (4.0 * plane_strain_modulus_pa)) ** (1.0 / 3.0)

    def resolution_scales(self, load: HertzLoad | None = None) -> list[tuple[str, float, str]]:
        """(what, length in m, kind) a mesh must resolve; the contact radius only with a load."""
        scales = [("cap arc", 2.0 * self.radius_m * self.cap_half_angle_rad, "tip"),
                  ("period", self.period_m, "wavelength")]
        if load is not None:
            force = load.mean_pressure_pa * self.period_m ** 2
            scales.append(("contact radius at the instantaneous modulus",
                           self.contact_radius_m(force, load.plane_strain_modulus_instantaneous_pa), "contact"))
        return scales

    def posedness_issues(self, load: HertzLoad) -> list[str]:
        """Why this floor is not a single-asperity problem at this load (empty when it is)."""
        force = load.mean_pressure_pa * self.period_m ** 2
        return self._posedness(self.contact_radius_m(force, load.plane_strain_modulus_relaxed_pa), load.sliding)

    @property
    def rms_height_m(self) -> float:
        axis = np.linspace(0.0, self.period_m, 1025)[:-1]
        return float(np.sqrt(np.mean(self.heights_m(axis, axis) ** 2)))

    @property
    def rms_slope(self) -> float:
        axis = np.linspace(0.0, self.period_m, 1025)
        z = self.heights_m(axis, axis[:-1])
        return float(np.sqrt(np.mean((np.diff(z, axis=1) / np.diff(axis)) ** 2)))

    def describe(self) -> dict[str, Any]:
        return {"name": SPHERE.name, "parameters": describe_parameters(PARAMETERS, self._values()),
                "rms_height_m": self.rms_height_m, "rms_slope": self.rms_slope, "period_m": self.period_m,
                "cap_half_width_m": self.cap_half_width_m,
                "apex_m": [self.offset_m + 0.5 * self.period_m, 0.5 * self.period_m]}


FLAT_PERIOD = Parameter("period", "um", "length the flat reports as its period where one is asked for (the micro "
                        "sweep gives a flat shoe the floor's period instead)", default=1.0, required=False,
                        bounds=(1e-3, 1e7))


@dataclass(frozen=True)
class SurfaceFlat(RidgeProfile):
    """A plane, z = 0: nothing to resolve. It repeats with any period (`any_period`): the micro sweep
    gives it the floor's, so a periodic block is whole floor periods and the floor is not stretched."""

    any_period = True

    period_m: float = 1e-6
    allow_unresolved: bool = False  # nothing to resolve; taken for symmetry with the other surfaces

    def __post_init__(self) -> None:
        require_positive(FLAT_PERIOD, self.period_m)

    @classmethod
    def from_parameters(cls, *, period: float = 1e-6, allow_unresolved: bool = False) -> "SurfaceFlat":
        return cls(period_m=period, allow_unresolved=allow_unresolved)

    def heights_m(self, x_m: np.ndarray) -> np.ndarray:
        return np.zeros_like(np.asarray(x_m, dtype=np.float64))

    def resolution_scales(self, load: HertzLoad | None = None) -> list[tuple[str, float, str]]:
        return []

    def describe(self) -> dict[str, Any]:
        return {"name": FLAT.name, "parameters": describe_parameters((FLAT_PERIOD,), {"period": self.period_m}),
                "rms_height_m": 0.0, "rms_slope": 0.0, "period_m": self.period_m}


CYLINDER = SurfaceRecord(
    name="cylinder",
    description="one rigid cylinder (a ridge across sliding) per long flat period: the single-asperity floor of "
                "Hunter's viscoelastic sliding problem",
    parameters=PARAMETERS,
    factory=SurfaceCylinder.from_parameters,
)

SPHERE = SurfaceRecord(
    name="sphere",
    description="one rigid sphere per square cell of a long flat period: the 3-D single-asperity floor",
    parameters=PARAMETERS,
    factory=SurfaceSphere.from_parameters,
)

FLAT = SurfaceRecord(
    name="flat",
    description="a plane: the smooth bottom of a block on a single-asperity floor",
    parameters=(FLAT_PERIOD, ALLOW_UNRESOLVED),
    factory=SurfaceFlat.from_parameters,
)
