"""Persson's viscoelastic hysteresis friction and contact area of a rough rigid floor on a rubber half-space.

Persson, J. Chem. Phys. 115:3840 (2001); J. Phys. Condens. Matter 18:7789 (2006); VALIDATION.md sec. 3.
E*(omega) below is the plane-strain modulus E(omega) / (1 - nu^2) (Pa), sigma0 the nominal pressure (Pa),
v the sliding speed (m/s) along x, C(q) the floor's spectrum in the form of `persson_spectra`.

Areal (2-D isotropic) form:
    mu = 1/2 int q^3 C(q) S(q) P(q) dq int_0^2pi cos(phi) Im E*(q v cos(phi)) / sigma0 dphi
    G(q) = 1/8 int_q0^q q'^3 C(q') dq' int_0^2pi |E*(q' v cos(phi)) / sigma0|^2 dphi

Line (1-D, plane strain: heights vary along x only) form, derived the same way from C(q_x, q_y) =
C1(q_x) delta(q_y), with the friction integral over q_x > 0 (Im E* is odd in omega):
    mu = int q^2 C1(q) S(q) P(q) Im E*(q v) / sigma0 dq
    G(q) = 1/4 int_q0^q q'^2 C1(q') |E*(q' v) / sigma0|^2 dq'
In both, G = <(sigma - sigma0)^2> / (2 sigma0^2), the variance of the full-contact pressure from the
wavelengths up to q, which is what the diffusion equation of P(sigma, q) needs; so in the elastic limit
G = (E* g / sigma0)^2 / 8 with g the rms gradient (areal) or the rms slope (line), and
A / A0 = P(q1) = erf(1 / (2 sqrt G)) -> sqrt(8 / pi) sigma0 / (E* g) at small load, in both forms.

Contact factor P(q) = erf(1 / (2 sqrt G(q))), correction S(q) = gamma + (1 - gamma) P(q)^2
(Persson 2006; gamma = 0.5 is his value, gamma = 1 gives the 2001 theory). In full contact P = S = 1 and
one mode z = h cos(k x) gives mu = (k h)^2 Im E*(k v) / (4 sigma0) exactly (VALIDATION.md 1.1).

Numerics. The phi integrals use Im E*(-w) = -Im E*(w) and |E*(-w)| = |E*(w)|: 4 times the integral over
[0, pi/2] (Gauss-Legendre), so a modulus is only ever evaluated at w >= 0. The q integrals are sums
over bins (`persson_spectra`). G accumulates from the spectrum's lowest wavenumber even when the
friction band starts higher, so a band above a cutoff sees the contact area the longer waves leave.
Within one bin G rises by that bin's share g_i; the bin's friction takes the mean of S(P) P over
G in [G_i, G_i + g_i] (Gauss-Legendre), which is the exact limit for a line spectrum (a narrow band)
and the midpoint rule for a continuous one.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
from scipy.special import erf

from shoetrib.api import InputError

from .persson_spectra import PowerSpectrum, SpectrumForm

ContactModulus = Callable[[np.ndarray], np.ndarray]
"""omega (rad/s, >= 0, any shape) -> E*(omega) = E / (1 - nu^2), complex Pa, same shape."""

ANGLE_POINTS = 48  # Gauss-Legendre nodes on [0, pi/2]; 96 changes mu by < 1e-4 (tests/plugins/test_persson.py)
POINTS_PER_DECADE = 40.0  # bins per decade of q for a continuous spectrum
BIN_AVERAGE_POINTS = 4  # Gauss-Legendre nodes of the mean of S(P) P over one bin's rise in G


def plane_strain_modulus(shear_modulus_pa: Any, bulk_modulus_pa: float) -> np.ndarray:
    """E/(1 - nu^2) = 4 G (3K + G) / (3K + 4G) from a complex shear modulus and a real bulk modulus (Pa).

    Exact for frequency-independent K (correspondence principle); K = inf gives 4G (incompressible).
    """
    g = np.asarray(shear_modulus_pa)
    if math.isinf(bulk_modulus_pa):
        return 4.0 * g
    return 4.0 * g * (3.0 * bulk_modulus_pa + g) / (3.0 * bulk_modulus_pa + 4.0 * g)


def _prony_shear_modulus(law) -> Callable[[np.ndarray], np.ndarray]:
    """G*(w) = G_inf + sum G_m i w tau_m / (1 + i w tau_m) from a law's Prony parameters."""
    moduli = np.asarray(law.shear_moduli_pa, dtype=float)
    times = np.asarray(law.relaxation_times_s, dtype=float)
    long_term = float(law.long_term_shear_modulus)

    def shear(omega):
        iwt = 1j * np.asarray(omega, dtype=float)[..., np.newaxis] * times
        return long_term + (moduli * iwt / (1.0 + iwt)).sum(-1)

    return shear


def _shear_modulus_at(law, temperature_c: float | None) -> Callable[[np.ndarray], np.ndarray]:
    """The law's G*(w) (Pa), at `temperature_c` when the law shifts with temperature.

    A temperature-dependent law may offer any one of: `at_temperature(t_c)` returning the law at that
    temperature, `complex_modulus(omega, temperature_c=...)`, or `shift_factor(t_c)` (a_T, with
    G*(w, T) = G*(a_T w, T_ref)). A law with none of them has no temperature dependence.
    """
    if temperature_c is not None:
        if callable(getattr(law, "at_temperature", None)):
            law = law.at_temperature(temperature_c)
        elif callable(getattr(law, "complex_modulus", None)) and \
                "temperature_c" in inspect.signature(law.complex_modulus).parameters:
            return lambda omega: law.complex_modulus(omega, temperature_c=temperature_c)
        elif callable(getattr(law, "shift_factor", None)):
            shift = float(law.shift_factor(temperature_c))
            return lambda omega: law.complex_modulus(shift * np.asarray(omega, dtype=float))
    if callable(getattr(law, "complex_modulus", None)):
        return law.complex_modulus
    if all(hasattr(law, name) for name in ("shear_moduli_pa", "relaxation_times_s", "long_term_shear_modulus")):
        return _prony_shear_modulus(law)
    raise InputError("the material law gives no complex modulus and no Prony series", key="material",
                     value=getattr(law, "name", type(law).__name__),
                     valid="a law with complex_modulus(omega) or Prony parameters")


def contact_modulus(law, *, temperature_c: float | None = None) -> ContactModulus:
    """E*(w) = E(w)/(1 - nu^2) (complex Pa) of a material law, from its G*(w) and bulk modulus."""
    shear = _shear_modulus_at(law, temperature_c)
    bulk = float(law.bulk_modulus)
    return lambda omega: plane_strain_modulus(shear(np.asarray(omega, dtype=float)), bulk)


@dataclass(frozen=True)
class PerssonFriction:
    """Persson's hysteresis at every (pressure, speed): arrays of shape pressure.shape + speed.shape.

    friction_coefficient: mu from the wavenumber band q_band_rad_m (1). contact_area_ratio: A/A0 =
    P at the band's upper limit (1). q_band_rad_m: (low, high) of the friction integral, rad/m.
    """

    friction_coefficient: np.ndarray
    contact_area_ratio: np.ndarray
    q_band_rad_m: tuple[float, float]


def _angle_quadrature(angle_points: int) -> tuple[np.ndarray, np.ndarray]:
    nodes, weights = np.polynomial.legendre.leggauss(angle_points)
    return np.cos(0.25 * np.pi * (nodes + 1.0)), 0.25 * np.pi * weights


def _per_bin_terms(form: SpectrumForm, q: np.ndarray, weight: np.ndarray, speed: np.ndarray,
                   modulus: ContactModulus, angle_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Per bin and speed, (friction numerator m, G share g) for sigma0 = 1 Pa: mu = sum m ... / sigma0,
    G = sum g / sigma0^2. Shapes (speeds, bins)."""
    if form is SpectrumForm.LINE:
        e_star = modulus(speed[:, np.newaxis] * q[np.newaxis, :])
        return q ** 2 * weight * np.imag(e_star), 0.25 * q ** 2 * weight * np.abs(e_star) ** 2
    cosines, angle_weights = _angle_quadrature(angle_points)
    e_star = modulus(speed[:, np.newaxis, np.newaxis] * q[np.newaxis, :, np.newaxis] * cosines)
    loss = 4.0 * np.sum(angle_weights * cosines * np.imag(e_star), axis=-1)
    magnitude = 4.0 * np.sum(angle_weights * np.abs(e_star) ** 2, axis=-1)
    return 0.5 * q ** 3 * weight * loss, 0.125 * q ** 3 * weight * magnitude


def _contact_factor(g_total):
    """P = erf(1 / (2 sqrt G)), with P = 1 at G = 0."""
    with np.errstate(divide="ignore"):
        return erf(0.5 / np.sqrt(g_total))


def persson_hysteresis(spectrum: PowerSpectrum, modulus: ContactModulus, pressure_pa: Any, speed_m_s: Any,
                       q_band_rad_m: tuple[float | None, float | None] | None = None, *, gamma: float = 0.5,
                       full_contact: bool = False, points_per_decade: float = POINTS_PER_DECADE,
                       angle_points: int = ANGLE_POINTS) -> PerssonFriction:
    """Persson's hysteresis friction of `spectrum` on a rubber of modulus E*(w) (see the module docstring).

    pressure_pa: nominal pressure(s) sigma0 > 0 (Pa). speed_m_s: sliding speed(s) >= 0 (m/s).
    q_band_rad_m: (low, high) wavenumbers of the friction integral (rad/m); None or a None end takes the
    spectrum's own limit. The contact factor always accumulates from the spectrum's lowest wavenumber.
    gamma: S(q) = gamma + (1 - gamma) P^2. full_contact: P = S = 1 (the exact limit of high pressure).
    Returns arrays of shape pressure.shape + speed.shape.
    """
    pressure = np.asarray(pressure_pa, dtype=float)
    speed = np.asarray(speed_m_s, dtype=float)
    if not (np.all(np.isfinite(pressure)) and np.all(pressure > 0.0)):
        raise InputError("Persson's theory needs positive nominal pressures", key="pressure_pa",
                         value=pressure.tolist(), valid="> 0 Pa")
    if not (np.all(np.isfinite(speed)) and np.all(speed >= 0.0)):
        raise InputError("sliding speeds must be finite and not negative", key="speed_m_s",
                         value=speed.tolist(), valid=">= 0 m/s")
    if not 0.0 <= gamma <= 1.0:
        raise InputError("the correction S = gamma + (1 - gamma) P^2 needs 0 <= gamma <= 1", key="gamma",
                         value=gamma, valid="0 to 1")
    low, high = q_band_rad_m if q_band_rad_m is not None else (None, None)
    low = spectrum.q_min_rad_m if low is None else max(float(low), spectrum.q_min_rad_m)
    high = spectrum.q_max_rad_m if high is None else min(float(high), spectrum.q_max_rad_m)
    bins = spectrum.bins(spectrum.q_min_rad_m, high, points_per_decade=points_per_decade, edges_rad_m=(low,))
    in_band = bins.q_rad_m >= low * (1.0 - 1e-12)
    if high < low or not np.any(in_band):
        raise InputError("the friction band holds no wavenumber of the spectrum", key="q_band_rad_m", value=[low, high],
                         valid=f"within {spectrum.q_min_rad_m:.4g} to {spectrum.q_max_rad_m:.4g} rad/m")
    speeds = speed.reshape(-1)
    friction_numerator, g_share = _per_bin_terms(bins.form, bins.q_rad_m, bins.weight, speeds, modulus, angle_points)
    g_before = np.cumsum(g_share, axis=1) - g_share  # (speeds, bins), for sigma0 = 1 Pa

    band_numerator = np.where(in_band, friction_numerator, 0.0)
    pressures = pressure.reshape(-1)
    # Pressures in chunks, so that the (pressures, speeds, bins, nodes) array stays near 32 MB.
    chunk = max(1, int(4e6 // (speeds.size * bins.q_rad_m.size * BIN_AVERAGE_POINTS)))
    parts = [_contact_terms(g_before, g_share, band_numerator, pressures[start:start + chunk], gamma, full_contact)
             for start in range(0, pressures.size, chunk)]
    mu, area = np.concatenate([part[0] for part in parts]), np.concatenate([part[1] for part in parts])
    shape = pressure.shape + speed.shape
    return PerssonFriction(mu.reshape(shape), area.reshape(shape), (float(low), float(high)))


def _contact_terms(g_before, g_share, band_numerator, pressures, gamma, full_contact):
    """(mu, A/A0), each (pressures, speeds), from the per-bin terms for sigma0 = 1 Pa (shapes (speeds, bins))."""
    sigma2 = pressures.reshape(-1, 1, 1) ** 2
    if full_contact:
        return band_numerator.sum(axis=-1)[np.newaxis] / pressures.reshape(-1, 1), \
            np.ones((pressures.size, g_share.shape[0]))
    nodes, node_weights = np.polynomial.legendre.leggauss(BIN_AVERAGE_POINTS)
    fractions = 0.5 * (nodes + 1.0)
    # G at the averaging nodes within each bin: (pressures, speeds, bins, nodes).
    g_nodes = (g_before[..., np.newaxis] + fractions * g_share[..., np.newaxis])[np.newaxis] / sigma2[..., np.newaxis]
    factor = _contact_factor(g_nodes)
    weighted = np.sum(0.5 * node_weights * (gamma + (1.0 - gamma) * factor ** 2) * factor, axis=-1)
    mu = np.sum(band_numerator[np.newaxis] * weighted, axis=-1) / pressures.reshape(-1, 1)
    total_g = (g_before[:, -1] + g_share[:, -1])[np.newaxis, :] / sigma2[:, :, 0]
    return mu, _contact_factor(total_g)
