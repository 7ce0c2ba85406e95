"""Hydrodynamic-wedge friction: a Proctor & Coleman fluid film under an untreaded patch, and its load share.

Film thickness (Proctor & Coleman 1988, for a square untreaded patch of side l):

    h = sqrt(C mu l^3 v / F_N),  C = 0.066 * film_coefficient_scale

This is the load law of a plane slider bearing, F_N = C mu v l^3 / h^2, solved for h; for a square
pad the load-optimal inclination gives C of about 0.070, so P&C's 0.066 is of that order. The film
is evaluated with the whole normal force (the explicit P&C form, not iterated on the film's own
share of the load), which keeps the mechanism a closed-form function of the operating point.

Fluid force: Couette shear over the untreaded area A_u = l^2,

    F_fluid = mu v A_u / h = sqrt(mu v l F_N / C).

The pressure-driven (Poiseuille) part of the wall shear is left out: for a plane slider at its
load-optimal inclination it changes the friction force by a factor of order one (about 0.75 of the
Couette value at the outlet film), small beside the uncertainty of C, and it would need an
inclination the operating point does not carry.

Load sharing (dissertation Eq. 7-2 coupling): the film carries part of the load, so the solid
mechanisms (hysteresis, adhesion) see only the share phi_s of the normal force and real contact
area. With the film parameter Lambda = h / sigma (sigma the composite rms roughness),

    phi_s(Lambda) = 1 / (1 + (Lambda / lambda_0)^n).

Why this form: it is smooth and strictly decreasing, phi_s = 1 at Lambda = 0 and tends to 0 for
h >> sigma, and its two parameters read directly: lambda_0 is the film parameter at which film and
asperities carry equal shares, n how sharp the mixed regime is. The defaults lambda_0 = sqrt(3)
(1.73) and n = 4 give phi_s(1) = 0.9 and phi_s(3) = 0.1, i.e. the usual boundary / mixed / full-film
limits Lambda ~ 1 and Lambda ~ 3. A Greenwood-Tripp asperity-load integral would need the asperity
density, radius and a composite modulus that the operating point does not carry.

Fitting the film to measurements (the diagnosis) takes three more parameters, each at its default
giving the law above exactly:

- the film constant C (`film_coefficient_scale` times 0.066): it sets the fluid force (F ~ C^-1/2)
  and the film (h ~ C^1/2) apart from lambda_0, which acts on the load share alone;
- the roughness scale the film must exceed, lambda_0 sigma_eff with
  sigma_eff = sigma_ref (sigma / sigma_ref)^q, sigma_ref = 5 um (`roughness_exponent` q = 1: the
  composite rms itself). q < 1 says the film sees less of the roughness difference between floors
  than their rms does (a long-wavelength part drained, the peaks alone matter, ...);
- the share f of the untreaded patch where the film builds (`film_area_fraction`): the fluid force
  is f mu v l^2 / h and the solid share 1 - f (1 - phi_s(Lambda)). f = 1 is the whole patch; f = 0
  is no film at all, the model without the wedge, so on data with no film effect a fit can go there.

A dry floor (viscosity 0), zero speed or no untreaded patch (l = 0) gives h = 0, no fluid force
and phi_s = 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shoetrib.api import (FrictionMechanismRecord, InputError, OperatingCondition, OperatingPoint, Parameter,
                          ParameterError)

PROCTOR_COLEMAN_COEFFICIENT = 0.066  # dimensionless load coefficient C of h = sqrt(C mu l^3 v / F_N)
REFERENCE_ROUGHNESS_M = 5e-6  # sigma_ref of sigma_eff = sigma_ref (sigma / sigma_ref)^q: a mid-range composite rms


@dataclass(frozen=True)
class MechanismHydrodynamicWedge:
    lambda_0: float  # film parameter h/sigma at which the solid load share is one half
    load_sharing_exponent: float  # n of phi_s = 1 / (1 + (Lambda/lambda_0)^n), dimensionless
    film_coefficient_scale: float = 1.0  # multiplier on the 0.066 coefficient, dimensionless
    roughness_exponent: float = 1.0  # q of sigma_eff = sigma_ref (sigma / sigma_ref)^q, dimensionless
    film_area_fraction: float = 1.0  # f: share of the untreaded patch under the film, dimensionless

    def __post_init__(self) -> None:
        for key, value in (("lambda_0", self.lambda_0), ("load_sharing_exponent", self.load_sharing_exponent),
                           ("film_coefficient_scale", self.film_coefficient_scale)):
            if not (math.isfinite(value) and value > 0.0):
                raise ParameterError("must be a positive number", key=key, value=value, valid="> 0")
        if not (math.isfinite(self.roughness_exponent) and self.roughness_exponent >= 0.0):
            raise ParameterError("must be a non-negative number", key="roughness_exponent",
                                 value=self.roughness_exponent, valid=">= 0")
        if not (math.isfinite(self.film_area_fraction) and 0.0 <= self.film_area_fraction <= 1.0):
            raise ParameterError("must lie in [0, 1]", key="film_area_fraction", value=self.film_area_fraction,
                                 valid="0 to 1")

    @property
    def film_coefficient(self) -> float:
        """The load coefficient C of the film law (dimensionless)."""
        return PROCTOR_COLEMAN_COEFFICIENT * self.film_coefficient_scale

    def film_thickness_m(self, point: OperatingPoint) -> float:
        """Proctor & Coleman film thickness h (m) under the untreaded patch; 0 when no film forms."""
        viscosity, speed, length = _film_inputs(point)
        if viscosity == 0.0 or speed == 0.0 or length == 0.0:
            return 0.0
        return math.sqrt(self.film_coefficient * viscosity * length**3 * speed / point.normal_force)

    def film_parameter(self, point: OperatingPoint) -> float:
        """Lambda = h / sigma (dimensionless); 0 without a film."""
        thickness = self.film_thickness_m(point)
        if thickness == 0.0:
            return 0.0
        if not point.composite_roughness > 0.0:
            # A film between perfectly smooth surfaces would separate them completely; a zero here
            # is far more likely a roughness left unset, so say so instead of returning phi_s = 0.
            raise InputError("the hydrodynamic wedge needs the composite roughness once a film forms",
                             key="composite_roughness", value=point.composite_roughness,
                             valid="> 0 m (rms of shoe and floor together)")
        return thickness / point.composite_roughness

    def effective_film_parameter(self, point: OperatingPoint) -> float:
        """h / sigma_eff (dimensionless), the film against the roughness scale it must exceed; 0 without a film."""
        film_parameter = self.film_parameter(point)
        if film_parameter == 0.0 or self.roughness_exponent == 1.0:
            return film_parameter  # sigma_eff = sigma: the plain film parameter, bit for bit
        relative = point.composite_roughness / REFERENCE_ROUGHNESS_M
        return film_parameter * relative ** (1.0 - self.roughness_exponent)

    def solid_load_fraction(self, point: OperatingPoint) -> float:
        """phi_s in [0, 1]: the share of normal force and real contact area left to the asperities."""
        if self.film_area_fraction == 0.0:
            return 1.0
        film_parameter = self.effective_film_parameter(point)
        if film_parameter == 0.0:
            return 1.0
        under_film = 1.0 / (1.0 + (film_parameter / self.lambda_0) ** self.load_sharing_exponent)
        if self.film_area_fraction == 1.0:
            return under_film
        return 1.0 - self.film_area_fraction * (1.0 - under_film)

    def friction_force_n(self, point: OperatingPoint) -> float:
        """Couette shear force (N) of the film over the share f of the untreaded area l^2."""
        if self.film_area_fraction == 0.0:
            return 0.0
        thickness = self.film_thickness_m(point)
        if thickness == 0.0:
            return 0.0
        viscosity, speed, length = _film_inputs(point)
        force = viscosity * speed * length**2 / thickness
        return force if self.film_area_fraction == 1.0 else self.film_area_fraction * force


def _film_inputs(point: OperatingPoint) -> tuple[float, float, float]:
    """Viscosity (Pa s), speed magnitude (m/s) and patch side (m), checked."""
    if not (math.isfinite(point.normal_force) and point.normal_force > 0.0):
        raise InputError("the normal force must be positive", key="normal_force", value=point.normal_force,
                         valid="> 0 N")
    for key, value in (("viscosity", point.viscosity), ("untreaded_length", point.untreaded_length)):
        if not (math.isfinite(value) and value >= 0.0):
            raise InputError("must be a non-negative number", key=key, value=value, valid=">= 0")
    if not math.isfinite(point.sliding_speed):
        raise InputError("must be a finite number", key="sliding_speed", value=point.sliding_speed)
    # The film law is symmetric in sliding direction.
    return point.viscosity, abs(point.sliding_speed), point.untreaded_length


HYDRODYNAMIC_WEDGE = FrictionMechanismRecord(
    name="hydrodynamic-wedge",
    description="Proctor & Coleman fluid film under an untreaded patch: Couette shear force, and the share "
                "of the load it takes from the solid mechanisms (dissertation ch. 7, Eq. 7-2 coupling)",
    parameters=(
        Parameter("lambda_0", "1", "film parameter h/sigma at which film and asperities carry equal load",
                  default=1.73, bounds=(0.1, 10.0), free=True),
        Parameter("load_sharing_exponent", "1", "exponent n of phi_s = 1/(1 + (h/(sigma lambda_0))^n); "
                  "larger n gives a sharper mixed regime", default=4.0, bounds=(0.5, 20.0), free=True),
        Parameter("film_coefficient_scale", "1", "multiplier on the Proctor & Coleman coefficient 0.066 "
                  "(a square slider pad at its optimal inclination gives about 1.07); with the fluid force in the "
                  "data it is told apart from lambda_0", default=1.0, bounds=(0.05, 20.0), free=True),
        Parameter("roughness_exponent", "1", "q of the roughness scale sigma_eff = 5 um (sigma / 5 um)^q the film "
                  "is compared with; 1 (the default) is the composite rms itself", default=1.0, bounds=(0.0, 2.0),
                  free=True),
        Parameter("film_area_fraction", "1", "share f of the untreaded patch under the film; 1 (the default) is "
                  "the whole patch, 0 no film", default=1.0, bounds=(0.0, 1.0), free=True),
    ),
    factory=lambda lambda_0, load_sharing_exponent, film_coefficient_scale=1.0, roughness_exponent=1.0,
    film_area_fraction=1.0: MechanismHydrodynamicWedge(
        lambda_0=lambda_0, load_sharing_exponent=load_sharing_exponent,
        film_coefficient_scale=film_coefficient_scale, roughness_exponent=roughness_exponent,
        film_area_fraction=film_area_fraction),
    depends_on=frozenset({OperatingCondition.SLIDING_SPEED, OperatingCondition.CONTAMINANT_VISCOSITY,
                          OperatingCondition.NORMAL_FORCE, OperatingCondition.UNTREADED_LENGTH,
                          OperatingCondition.ROUGHNESS}),
)
