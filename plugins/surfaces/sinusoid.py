"""A single-wavelength surface, z = A cos(2 pi (x - offset) / lambda): the simplest waviness model."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import Parameter, RidgeProfile, SurfaceRecord
from shoetrib.plugins.surfaces.base import ALLOW_UNRESOLVED, describe_parameters, require_finite, require_positive

AMPLITUDE = Parameter("amplitude", "um", "amplitude A: crests at +A and troughs at -A from the mean line",
                      bounds=(1e-4, 1e4))
WAVELENGTH = Parameter("wavelength", "um", "wavelength lambda along the sliding direction", bounds=(1e-3, 1e6))
OFFSET = Parameter("offset", "um", "shift of the pattern along x; with 0 a crest sits at x = 0",
                   default=0.0, required=False)
PARAMETERS = (AMPLITUDE, WAVELENGTH, OFFSET, ALLOW_UNRESOLVED)


@dataclass(frozen=True)
class SurfaceSinusoid(RidgeProfile):
    """Cosine ridges across the sliding direction: rms height A / sqrt 2, rms slope 2 pi A / (lambda sqrt 2)."""

    amplitude_m: float  # m, A
    wavelength_m: float  # m, lambda
    offset_m: float = 0.0  # m, shift along x of the crest that sits at x = 0 when unshifted
    allow_unresolved: bool = False  # a micro mesh coarser than a tenth of the wavelength runs, flagged

    def __post_init__(self) -> None:
        require_positive(AMPLITUDE, self.amplitude_m)
        require_positive(WAVELENGTH, self.wavelength_m)
        require_finite(OFFSET, self.offset_m)

    @classmethod
    def from_parameters(cls, *, amplitude: float, wavelength: float, offset: float = 0.0,
                        allow_unresolved: bool = False) -> "SurfaceSinusoid":
        """The record factory: SI values keyed by parameter name."""
        return cls(amplitude_m=amplitude, wavelength_m=wavelength, offset_m=offset, allow_unresolved=allow_unresolved)

    @property
    def period_m(self) -> float:
        return self.wavelength_m

    @property
    def rms_height_m(self) -> float:
        return self.amplitude_m / math.sqrt(2.0)

    @property
    def rms_slope(self) -> float:
        return 2.0 * math.pi * self.amplitude_m / (self.wavelength_m * math.sqrt(2.0))

    def resolution_scales(self, load=None) -> list[tuple[str, float, str]]:
        """The lengths a mesh must resolve, as (what, length in m, kind) for shoetrib.micro.resolution."""
        return [("wavelength", self.wavelength_m, "wavelength")]

    def heights_m(self, x_m: np.ndarray) -> np.ndarray:
        """Heights (m) at positions `x_m` (m) along the sliding direction."""
        x_m = np.asarray(x_m, dtype=np.float64)
        return self.amplitude_m * np.cos(2.0 * np.pi * (x_m - self.offset_m) / self.wavelength_m)

    def describe(self) -> dict[str, Any]:
        values = {"amplitude": self.amplitude_m, "wavelength": self.wavelength_m, "offset": self.offset_m,
                  "allow_unresolved": self.allow_unresolved}
        return {"name": SINUSOID.name, "parameters": describe_parameters(PARAMETERS, values),
                "rms_height_m": self.rms_height_m, "rms_slope": self.rms_slope, "period_m": self.period_m}


SINUSOID = SurfaceRecord(
    name="sinusoid",
    description="cosine ridges z = A cos(2 pi x / lambda) across the sliding direction",
    parameters=PARAMETERS,
    factory=SurfaceSinusoid.from_parameters,
)
