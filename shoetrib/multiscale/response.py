"""The micro model's response to nominal pressure (from a micro-sweep summary), evaluated on a heel's faces.

sigma_f(p) and A_c/F_N(p) are the PCHIP interpolants through the swept pressures (Eq. 4-2/4-3) and
COF_micro(p) the exponential fit (Eq. 4-7). Between two simulated speeds the responses are
interpolated linearly in log(speed). Outside the simulated pressures each response is held at its
value at the nearest simulated pressure in the form that stays bounded: the friction per unit load
sigma_f/p (so a face below the lowest pressure does not get the lowest pressure's shear stress, which
would read as a COF rising without bound as p -> 0, and a face above the highest does not get a COF
falling as 1/p), A_c/F_N, and the fit's pressure. The share of the normal load that fell outside is
reported, never hidden.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shoetrib.results.kind_outputs import micro_sweep as micro_outputs


def response_interpolant(pressure: np.ndarray, values: np.ndarray):
    """The PCHIP interpolant through (pressure, values); with one simulated pressure, that value everywhere
    (the held forms below then hold sigma_f/p and A_c/F_N at the one point)."""
    if np.size(pressure) == 1:
        value = float(np.ravel(values)[0])
        return lambda p: np.full(np.shape(p), value)
    from shoetrib.foundation.fits import shape_preserving_interpolant

    return shape_preserving_interpolant(pressure, values)


def held_ratio(interpolant, inside: np.ndarray, pressure: np.ndarray) -> np.ndarray:
    """sigma_f at `pressure` from its interpolant at the clamped pressures `inside`: sigma_f/p is held at the
    edge of the simulated range (the identity inside it)."""
    return interpolant(inside) * (np.asarray(pressure, dtype=float) / inside)


@dataclass(frozen=True)
class MicroResponse:
    """One speed's response. pressure: (n,) Pa, increasing; shear_stress: Pa; contact_area_per_normal_force:
    m^2/N; cof_fit: (cof_inf, cof_0, beta in 1/Pa) or None."""

    speed: float
    pressure: np.ndarray
    shear_stress: np.ndarray
    contact_area_per_normal_force: np.ndarray
    cof_fit: tuple[float, float, float] | None

    @classmethod
    def from_summary(cls, summary, speed: float) -> "MicroResponse":
        fit = summary.fits.get(micro_outputs.COF_MICRO.name)
        cof_fit = tuple(fit[p.name][0] for p in (micro_outputs.COF_INF, micro_outputs.COF_0, micro_outputs.BETA)) \
            if fit else None
        area_per_force = summary.field(micro_outputs.SUMMARY_CONTACT_AREA_PER_NORMAL_FORCE.name)
        return cls(speed=speed, pressure=summary.field(micro_outputs.SUMMARY_MEAN_PRESSURE.name),
                   shear_stress=summary.field(micro_outputs.SUMMARY_SHEAR_STRESS.name),
                   contact_area_per_normal_force=area_per_force, cof_fit=cof_fit)

    def clamp(self, pressure: np.ndarray) -> np.ndarray:
        return np.clip(pressure, self.pressure[0], self.pressure[-1])

    def shear_stress_at(self, pressure: np.ndarray) -> np.ndarray:
        return held_ratio(response_interpolant(self.pressure, self.shear_stress), self.clamp(pressure), pressure)

    def contact_area_per_normal_force_at(self, pressure: np.ndarray) -> np.ndarray:
        return response_interpolant(self.pressure, self.contact_area_per_normal_force)(self.clamp(pressure))

    def cof_at(self, pressure: np.ndarray) -> np.ndarray:
        if self.cof_fit is None:
            raise ValueError("the micro sweep has too few pressures for the COF_micro(p) fit")
        cof_inf, cof_0, beta = self.cof_fit
        return cof_inf + (cof_0 - cof_inf) * np.exp(-beta * self.clamp(pressure))


@dataclass(frozen=True)
class SpeedResponse:
    """Responses at several speeds; evaluation at a speed between them interpolates in log(speed)."""

    responses: tuple[MicroResponse, ...]

    def _bracket(self, speed: float) -> tuple[MicroResponse, MicroResponse, float]:
        ordered = sorted(self.responses, key=lambda r: r.speed)
        speeds = [r.speed for r in ordered]
        if not speeds[0] * (1 - 1e-9) <= speed <= speeds[-1] * (1 + 1e-9):
            raise ValueError(f"sliding speed {speed} m/s outside the simulated micro speeds {speeds}")
        upper = min(max(int(np.searchsorted(speeds, speed)), 1), len(speeds) - 1) if len(speeds) > 1 else 0
        if len(speeds) == 1:
            return ordered[0], ordered[0], 0.0
        low, high = ordered[upper - 1], ordered[upper]
        weight = (math.log(speed) - math.log(low.speed)) / (math.log(high.speed) - math.log(low.speed))
        return low, high, float(np.clip(weight, 0.0, 1.0))

    def evaluate(self, quantity: str, pressure: np.ndarray, speed: float) -> np.ndarray:
        low, high, weight = self._bracket(speed)
        values = [getattr(response, f"{quantity}_at")(pressure) for response in (low, high)]
        return (1.0 - weight) * values[0] + weight * values[1]

    def pressure_range(self, speed: float) -> tuple[float, float]:
        low, high, _ = self._bracket(speed)
        return max(low.pressure[0], high.pressure[0]), min(low.pressure[-1], high.pressure[-1])


@dataclass(frozen=True)
class ContactField:
    """The macro contact the solid mechanisms act over: per-face pressure (Pa) and area (m^2), the micro
    response, and the sliding speed (m/s)."""

    face_pressure: np.ndarray
    face_area: np.ndarray
    response: SpeedResponse
    speed: float

    @property
    def normal_force(self) -> float:
        return float(np.sum(self.face_pressure * self.face_area))

    def share_outside_micro_range(self) -> float:
        """Share of the normal load on faces whose pressure lies outside the simulated micro pressures."""
        low, high = self.response.pressure_range(self.speed)
        loaded = self.face_pressure > 0.0
        outside = loaded & ((self.face_pressure < low) | (self.face_pressure > high))
        return float(np.sum((self.face_pressure * self.face_area)[outside]) / max(self.normal_force, 1e-300))

    def real_contact_area(self, area_factor=None) -> float:
        """A_c = sum_i (A_c/F_N)(p_i) p_i A_i f(p_i), m^2; f = area_factor(p, speed) (1 without it: the
        sub-mesh area factor of shoetrib.multiscale.sub_mesh is one)."""
        loaded = self.face_pressure > 0.0
        p = self.face_pressure[loaded]
        ratio = self.response.evaluate("contact_area_per_normal_force", p, self.speed)
        if area_factor is not None:
            ratio = ratio * area_factor(p, self.speed)
        return float(np.sum(ratio * p * self.face_area[loaded]))
