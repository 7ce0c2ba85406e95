"""The `persson` friction mechanism: hysteresis from Persson's theory over the macro contact faces.

F = sum_i mu_P(p_i, v) p_i A_i, with mu_P Persson's hysteresis friction (`persson_theory`) of the floor's
power spectrum (`persson_surfaces`) on the outsole's E*(omega) at the study's temperature, p_i the
face pressures (times the solid load share under a fluid film, as for `hysteresis`). Without a contact
field the mean nominal pressure F_N / A_nominal stands for every face.

The spectrum and the modulus come from the study, not from the mechanism's own table: a study binds
them with `bind_study(material, floor_surface, temperature_c=...)`. The friction band (the
`long_wavelength_um` .. `short_wavelength_um` parameters, or `q_band_rad_m` when bound in Python) lets
a caller take only part of the spectrum, such as the wavelengths below a micro mesh's cutoff.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.api import FrictionMechanismRecord, InputError, OperatingCondition, OperatingPoint, Parameter

FORMS = ("auto", "areal", "line")
SOURCES = ("model", "samples")

GAMMA = Parameter("gamma", "1", "S(q) = gamma + (1 - gamma) P(q)^2, Persson's (2006) correction of the "
                  "friction integrand; 0.5 is his value, 1 gives the 2001 theory", default=0.5, bounds=(0.0, 1.0))
FORM = Parameter("form", "1", "areal: isotropic 2-D theory; line: 1-D plane-strain theory of the profile along "
                 "the sliding direction (ridges, or what a 2-D micro model sees); auto: the surface's own",
                 default="auto", choices=FORMS)
SOURCE = Parameter("spectrum_source", "1", "model: a generated surface's analytic spectrum (the ensemble); "
                   "samples: the spectrum of its own realisation", default="model", choices=SOURCES)
LONG_WAVELENGTH = Parameter("long_wavelength", "um", "longest wavelength of the friction integral "
                            "(0: the spectrum's longest)", default=0.0, bounds=(0.0, 1e6))
SHORT_WAVELENGTH = Parameter("short_wavelength", "um", "shortest wavelength of the friction integral "
                             "(0: the spectrum's shortest)", default=0.0, bounds=(0.0, 1e6))
POINTS_PER_DECADE = Parameter("points_per_decade", "1", "bins per decade of wavenumber of a continuous spectrum",
                              default=40.0, bounds=(5.0, 2000.0))
PARAMETERS = (GAMMA, FORM, SOURCE, LONG_WAVELENGTH, SHORT_WAVELENGTH, POINTS_PER_DECADE)
# Face pressures are many; mu(p) is smooth in ln p, and 32 points per decade interpolate it within 1e-5.
PRESSURES_PER_DECADE = 32


@dataclass(frozen=True, eq=False)
class MechanismPersson:
    """Persson hysteresis; `spectrum` and `modulus` stay None until a study binds its material and floor."""

    gamma: float = 0.5
    form: str = "auto"
    spectrum_source: str = "model"
    q_band_rad_m: tuple[float | None, float | None] = (None, None)  # rad/m, friction band; None: spectrum's
    points_per_decade: float = 40.0
    spectrum: Any = None  # persson_spectra.PowerSpectrum of the floor
    modulus: Any = None  # omega (rad/s) -> E*(omega) = E/(1 - nu^2), complex Pa
    temperature_c: float | None = None  # deg C, the temperature the modulus is taken at

    def bind_study(self, material, floor_surface, *, temperature_c: float | None = None,
                   q_band_rad_m: tuple[float | None, float | None] | None = None) -> "MechanismPersson":
        """This mechanism with the study's material law and floor surface (and band, if given)."""
        from .persson_surfaces import surface_spectrum
        from .persson_theory import contact_modulus

        spectrum = surface_spectrum(floor_surface, form=self.form, source=self.spectrum_source)
        modulus = contact_modulus(material, temperature_c=temperature_c)
        return dataclasses.replace(self, spectrum=spectrum, modulus=modulus, temperature_c=temperature_c,
                                   q_band_rad_m=self.q_band_rad_m if q_band_rad_m is None else q_band_rad_m)

    def friction(self, pressure_pa: Any, speed_m_s: Any):
        """`persson_theory.PerssonFriction` at the given pressures (Pa) and speeds (m/s)."""
        from .persson_theory import persson_hysteresis

        if self.spectrum is None or self.modulus is None:
            raise InputError("persson needs the study's material law and floor surface, and none were given",
                             key="mechanisms.persson",
                             valid="a study that binds them (MechanismPersson.bind_study(material, floor_surface))")
        return persson_hysteresis(self.spectrum, self.modulus, pressure_pa, speed_m_s, self.q_band_rad_m,
                                  gamma=self.gamma, points_per_decade=self.points_per_decade)

    def friction_force_n(self, point: OperatingPoint) -> float:
        field = point.contact
        if field is not None:
            share = point.normal_force / field.normal_force if field.normal_force > 0 else 0.0
            loaded = field.face_pressure > 0.0
            pressure = field.face_pressure[loaded] * share
            area = field.face_area[loaded]
        elif point.nominal_contact_area > 0.0:
            pressure, area = np.array([point.mean_pressure]), np.array([point.nominal_contact_area])
        else:
            raise InputError("persson needs the face pressures or a nominal contact area", key="mechanisms.persson",
                             valid="a study that computes the macro contact")
        if pressure.size == 0 or not np.any(pressure > 0.0):
            return 0.0
        return float(np.sum(self.friction_coefficient_at(pressure, point.sliding_speed) * pressure * area))

    def friction_coefficient_at(self, pressure_pa: np.ndarray, speed_m_s: float) -> np.ndarray:
        """mu at many pressures (Pa) and one speed (m/s), on the `pressure_grid` and interpolated (cubic spline
        in ln p) where there is one."""
        pressure = np.asarray(pressure_pa, dtype=float)
        grid = self.pressure_grid(pressure)
        if grid is None:
            return self.friction(pressure, speed_m_s).friction_coefficient
        from scipy.interpolate import CubicSpline

        return CubicSpline(np.log(grid), self.friction(grid, speed_m_s).friction_coefficient)(np.log(pressure))

    @staticmethod
    def pressure_grid(pressure_pa: np.ndarray) -> np.ndarray | None:
        """The log grid of PRESSURES_PER_DECADE over the pressures' range (Pa) that the theory is evaluated on
        and interpolated from, or None where the distinct pressures are no more than the grid would be."""
        pressure = np.asarray(pressure_pa, dtype=float)
        low, high = float(pressure.min()), float(pressure.max())
        count = max(2, math.ceil(PRESSURES_PER_DECADE * math.log10(high / low)) + 1) if high > low else 1
        return None if count >= np.unique(pressure).size else np.geomspace(low, high, count)


def _wavenumber(wavelength_m: float) -> float | None:
    return None if wavelength_m == 0.0 else 2.0 * math.pi / wavelength_m


def make_persson(*, gamma: float = 0.5, form: str = "auto", spectrum_source: str = "model",
                 long_wavelength: float = 0.0, short_wavelength: float = 0.0,
                 points_per_decade: float = 40.0) -> MechanismPersson:
    """The `persson` factory: SI values (wavelengths in m)."""
    if long_wavelength and short_wavelength and not short_wavelength < long_wavelength:
        raise InputError("the short wavelength must lie below the long one", key=SHORT_WAVELENGTH.key,
                         value=short_wavelength * 1e6, valid=f"< {LONG_WAVELENGTH.key} = {long_wavelength * 1e6:g}")
    return MechanismPersson(gamma=gamma, form=form, spectrum_source=spectrum_source,
                            q_band_rad_m=(_wavenumber(long_wavelength), _wavenumber(short_wavelength)),
                            points_per_decade=points_per_decade)


PERSSON = FrictionMechanismRecord(
    name="persson",
    description="hysteresis friction from Persson's theory (2001, 2006) of the floor's power spectrum and the "
                "outsole's E(omega), summed over the macro contact faces: sum mu_P(p_i, v) p_i A_i",
    parameters=PARAMETERS,
    factory=make_persson,
    depends_on=frozenset({OperatingCondition.CONTACT_PRESSURE, OperatingCondition.SLIDING_SPEED,
                          OperatingCondition.ROUGHNESS, OperatingCondition.MATERIAL}),
)
