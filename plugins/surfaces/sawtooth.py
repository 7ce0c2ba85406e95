"""The dissertation's sawtooth surface: ridges across the sliding direction set by Rz and Delta_q.

Its peaks and valleys are rounded by default with arcs of radius 2.5 um (STYLUS_TIP_RADIUS_M), the tip
radius of the stylus that measures such surfaces. Why: the dissertation's Rz and Delta_q come from
stylus profiles at a 0.8 mm cut-off (ch. 3.2, 4.3.2). A stylus of tip radius r traces any sharper
peak as an arc of radius r, so a stylus profile cannot show a sharper peak than its tip. The
project's own stylus line scan (the Dektak profile among the external topography data) was taken
with a 2.5 um tip; ISO 3274 pairs the 0.8 mm cut-off with a 2 um nominal tip and a short-wavelength
filter lambda_s = 2.5 um, which removes every wavelength shorter than that. Either way nothing in
the data describes a tip sharper than about 2.5 um, while a sharp corner is ill-posed for the FE
contact (its hysteresis changes as the mesh resolves it, SCIENCE.md sec. 7). 2.5 um is the
measurement's resolution, not a measured tip radius: the real tips may be blunter. The sharp
sawtooth of the dissertation's own model stays available on request with tip_radius_um = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import Parameter, RidgeProfile, SurfaceRecord
from shoetrib.plugins.surfaces.base import (ALLOW_UNRESOLVED, describe_parameters, parameter_error, require_finite,
                                            require_positive)

RZ = Parameter("rz", "um", "peak-to-valley height Rz; peaks and valleys sit at +-Rz/2 from the mean line",
               bounds=(1e-3, 1e4))
DELTA_Q = Parameter("delta_q", "deg", "rms slope angle Delta_q; every flank has slope tan(Delta_q)",
                    bounds=(0.01, 89.0))
OFFSET = Parameter("offset", "um", "shift of the pattern along x; with 0 a valley sits at x = 0",
                   default=0.0, required=False)
# The measurement's resolution: a 2.5 um stylus tip, the 0.8 mm cut-off's lambda_s 2.5 um (module docstring).
STYLUS_TIP_RADIUS_M = 2.5e-6
TIP_RADIUS = Parameter("tip_radius", "um", "radius of the circular arcs that round every peak and valley, tangent to "
                       "both flanks; default 2.5 um, the resolution of the stylus profile the dissertation's Rz and "
                       "Delta_q come from (0: sharp tips, as in the dissertation's model, only on request)",
                       default=STYLUS_TIP_RADIUS_M * 1e6, required=False, bounds=(0.0, 1e4))
PARAMETERS = (RZ, DELTA_Q, OFFSET, TIP_RADIUS, ALLOW_UNRESOLVED)
RMS_SAMPLES = 20001  # samples of one period for the rms of a rounded profile


@dataclass(frozen=True)
class SurfaceSawtooth(RidgeProfile):
    """Symmetric triangle wave in x, constant in y (SCIENCE.md sec. 1, dissertation ch. 3).

    One flank spans Rz / tan(Delta_q) in x, so the period is 2 Rz / tan(Delta_q). The rms slope is
    tan(Delta_q) exactly and the rms height is Rz / (2 sqrt 3).

    With tip_radius r > 0 every peak and valley is an arc of radius r tangent to both flanks (real
    asperities are never sharp, and a sharp corner makes contact on it depend on the mesh). The arc
    spans r sin(Delta_q) either side of the apex and lowers it by r (1 / cos(Delta_q) - 1); the period
    and flanks stay, so Rz and the rms values fall slightly (computed from the profile then).
    """

    rz_m: float  # m, peak-to-valley height
    delta_q_rad: float  # rad, flank angle (the rms slope angle)
    offset_m: float = 0.0  # m, shift along x of the valley that sits at x = 0 when unshifted
    tip_radius_m: float = STYLUS_TIP_RADIUS_M  # m, radius of the arcs rounding the peaks and valleys (0: sharp)
    allow_unresolved: bool = False  # a micro mesh that does not resolve the tips runs, flagged

    def __post_init__(self) -> None:
        require_positive(RZ, self.rz_m)
        require_finite(OFFSET, self.offset_m)
        if not (isinstance(self.delta_q_rad, (int, float)) and 0.0 < self.delta_q_rad < math.pi / 2):
            raise parameter_error(DELTA_Q, self.delta_q_rad, "a flank angle must lie strictly between 0 and 90 deg",
                                  "0 < delta_q_deg < 90")
        require_finite(TIP_RADIUS, self.tip_radius_m)
        largest = 0.5 * self.flank_length_m / math.sin(self.delta_q_rad)
        if not 0.0 <= self.tip_radius_m <= largest:
            raise parameter_error(TIP_RADIUS, self.tip_radius_m, "the peak and valley arcs must fit on one flank",
                                  f"0 <= tip_radius_um <= Rz / (2 tan(Delta_q) sin(Delta_q)) = {largest * 1e6:.4g} um")

    @classmethod
    def from_parameters(cls, *, rz: float, delta_q: float, offset: float = 0.0,
                        tip_radius: float = STYLUS_TIP_RADIUS_M, allow_unresolved: bool = False) -> "SurfaceSawtooth":
        """The record factory: SI values keyed by parameter name."""
        return cls(rz_m=rz, delta_q_rad=delta_q, offset_m=offset, tip_radius_m=tip_radius,
                   allow_unresolved=allow_unresolved)

    @property
    def flank_length_m(self) -> float:
        """Horizontal span of one flank, Rz / tan(Delta_q), in m."""
        return self.rz_m / math.tan(self.delta_q_rad)

    @property
    def tip_arc_length_m(self) -> float:
        """Length (m) of each peak and valley arc: radius times the 2 Delta_q it turns through (0 if sharp)."""
        return 2.0 * self.tip_radius_m * self.delta_q_rad

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        """The lengths a mesh must resolve, as (what, length in m, kind) for shoetrib.micro.resolution."""
        return [("peak and valley arc", self.tip_arc_length_m, "tip"), ("period", self.period_m, "wavelength")]

    @property
    def period_m(self) -> float:
        """Ridge spacing 2 Rz / tan(Delta_q), in m."""
        return 2.0 * self.flank_length_m

    @property
    def rms_height_m(self) -> float:
        if self.tip_radius_m == 0.0:
            return self.rz_m / (2.0 * math.sqrt(3.0))
        z = self.heights_m(np.linspace(0.0, self.period_m, RMS_SAMPLES)[:-1])
        return float(np.sqrt(np.mean((z - z.mean()) ** 2)))

    @property
    def rms_slope(self) -> float:
        if self.tip_radius_m == 0.0:
            return math.tan(self.delta_q_rad)
        x = np.linspace(0.0, self.period_m, RMS_SAMPLES)
        return float(np.sqrt(np.mean((np.diff(self.heights_m(x)) / np.diff(x)) ** 2)))

    def heights_m(self, x_m: np.ndarray) -> np.ndarray:
        """Heights (m) at positions `x_m` (m) along the sliding direction."""
        phase = np.mod(np.asarray(x_m, dtype=np.float64) - self.offset_m, self.period_m) / self.period_m
        heights = 0.5 * self.rz_m * (1.0 - 4.0 * np.abs(phase - 0.5))
        r = self.tip_radius_m
        if r == 0.0:
            return heights
        # Distance in x from the nearest peak (phase 1/2) and valley (phase 0 or 1), and the arcs there.
        to_peak = np.abs(phase - 0.5) * self.period_m
        to_valley = (0.5 - np.abs(phase - 0.5)) * self.period_m
        half_width = r * math.sin(self.delta_q_rad)
        drop = r / math.cos(self.delta_q_rad)
        peak = 0.5 * self.rz_m - drop + np.sqrt(np.maximum(r * r - to_peak ** 2, 0.0))
        valley = -0.5 * self.rz_m + drop - np.sqrt(np.maximum(r * r - to_valley ** 2, 0.0))
        heights = np.where(to_peak < half_width, peak, heights)
        return np.where(to_valley < half_width, valley, heights)

    def describe(self) -> dict[str, Any]:
        values = {"rz": self.rz_m, "delta_q": self.delta_q_rad, "offset": self.offset_m, "tip_radius": self.tip_radius_m,
                  "allow_unresolved": self.allow_unresolved}
        return {"name": SAWTOOTH.name, "parameters": describe_parameters(PARAMETERS, values),
                "rms_height_m": self.rms_height_m, "rms_slope": self.rms_slope,
                "rz_m": self.rz_m, "period_m": self.period_m, "flank_length_m": self.flank_length_m,
                "tip_arc_length_m": self.tip_arc_length_m, "sharp_tips": self.tip_radius_m == 0.0}


SAWTOOTH = SurfaceRecord(
    name="sawtooth",
    description="sawtooth ridges across the sliding direction from Rz and Delta_q (dissertation ch. 3), peaks and "
                "valleys rounded with 2.5 um arcs unless tip_radius_um says otherwise (0: sharp)",
    parameters=PARAMETERS,
    factory=SurfaceSawtooth.from_parameters,
)
