"""Numerical settings of the 3-D explicit solid model, and how the rigid last holds the top nodes."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from shoetrib.foundation.errors import require_fields
from shoetrib.explicit.checks import BulkViscositySwitch
from shoetrib.inputs.option_table import option


# The facet rule's default penalty scale s, k = s E* / L_e, chosen by measurement: frictionless contact
# of a layer on a self-affine map (64 x 64 over 0.5 mm, rms slope 0.15, 64 element columns) against
# ContactMechanics on a grid 8x finer (tests/solid3d/test_solid3d_vs_contact_mechanics.py), at five
# loads p/E* 0.002-0.04. Contact fraction against the reference:
#   nu 0.3:  s = 4: +3.8 to -0.1 %; s = 5: -1.6 to -2.6 %;
#   nu 0.49: s = 4: +9.9 to +5.6 %; s = 5: +4.8 to +2.5 %.
# The penalty's penetration spreads the contact at small s, while at large s the mesh (one element per
# map cell) is too coarse for the small spots, which then come out too small (on the 32 x 32 case at
# nu 0.3: +14 / +2 / -5 / -21 % at s = 2.5 / 4 / 5 / 10). s = 5 keeps both materials within 5 %; a
# calibrated default, not a converged one. It was 4 on M = K + 4/3 G0 (the same penalty at nu 0.3,
# where M = 1.22 E*), but M = 13 E* at nu 0.49, and there the fraction came out -37 / -25 % small at
# p/E* 0.005 / 0.02 (32 x 32 case): the penalty's ratio to the material's contact stiffness followed
# the bulk modulus.
FACET_PENALTY_SCALE = 5.0


class TopConstraint(str, enum.Enum):
    """How the rigid last holds the top nodes: FULL (bonded to the last) or NORMAL (a lubricated platen:
    held along the floor normal, free in the tangent plane)."""

    FULL = "full"
    NORMAL = "normal"


@dataclass(frozen=True)
class Solid3DOptions(BulkViscositySwitch):
    """Numerical settings, each with the default an LS-DYNA user would expect (as the 2-D micro solver's).

    time_step_safety: fraction of the stable step used (LS-DYNA TSSFAC 0.9).
    mass_scaling_time_step: s; elements whose stable step is below it get their density raised
        until it is reached (LS-DYNA DT2MS < 0); None runs at the physical masses. The added mass
        fraction is reported on the model.
    mass_scaling_quantile: instead of a time step, scale the elements whose stable step is below
        this quantile of all element steps up to it (e.g. 0.5: the median; for dynamic relaxation,
        where the mass is fictitious and a uniform step speeds convergence). None: off.
    bulk_viscosity: on by default; linear and quadratic coefficients Q2 = 0.06 and Q1 = 1.5.
    hourglass_coefficient: scales the hourglass stiffness k = c (8/3) G0 V0 (b . b) (b the mean
        gradient vectors, G0 the instantaneous shear modulus); c = 1 gives a cube of incompressible
        material its exact pure-bending energy in each bending hourglass pattern. 0 disables it.
    hourglass_shear_modulus: Pa, the G of that stiffness; None takes G0 (why a broadband law wants the
        modulus at the run's duration instead, with the 2-D measurements: shoetrib.micro.options).
    contact_penalty_scale: s in the penalty k per unit contact area (Pa/m), L_e the height of the
        element above the face: the facet rule's k = s E* / L_e, E* = E / (1 - nu^2) the contact
        modulus of the instantaneous response; the node rules' k = s M / L_e, M = K + 4/3 G0 the
        P-wave modulus (s = 1: the penalty layer is as stiff as that element in compression), per node
        k t with t the node's tributary contact area (`penalty_modulus`). None: the rule's default, 1
        for the node rules (plane floors, contact_rule "nodes") and FACET_PENALTY_SCALE for the facet rule.
    contact_rule: on a height map, "facet" (default) integrates the penalty energy over each bottom
        face against the bilinear floor (kernels.contact3d, rule (c): conservative, and a floor
        peak cannot pass between the nodes); "nodes" is the node-to-floor rule (b), kept for
        comparison. The names are the 2-D micro solver's. A plane floor always takes the node rule
        (a flat floor cannot pass between nodes), so the heel contact is unchanged.
    record_interval: steps between rows of the recorded series.
    time_step_check_interval: steps between re-estimates of the stable step from the current element
        shapes (rounded to whole record intervals).
    blowup_factor: the run stops (SimulationError) when the mechanical energy exceeds this many
        times the energy put in (checked on record steps, where the element energies are summed).
    track_contact_area: evaluate per-face contact area and pressure every step (the contact-area
        series and its time integral); otherwise only on request.
    use_graphs: replay the step's launches as a captured Warp graph (CUDA graph, or Warp's CPU
        capture), two steps per graph; False replays recorded launches one by one.
    """

    time_step_safety: float = 0.9
    mass_scaling_time_step: float | None = None
    mass_scaling_quantile: float | None = None
    bulk_viscosity: bool = True
    bulk_viscosity_linear: float = 0.06
    bulk_viscosity_quadratic: float = 1.5
    # The metadata is what the micro-contact [solver] table says of a setting (shoetrib.inputs.option_table).
    hourglass_coefficient: float = field(default=1.0, metadata=option("hourglass stiffness scale", bounds=(0.0, 10.0)))
    hourglass_shear_modulus: float | None = None
    contact_penalty_scale: float | None = field(default=None, metadata=option(
        "penalty scale s of k = s E* / L_e for the facet rule, s M / L_e for the node rules (0: the rule's default)",
        bounds=(0.0, 1e3), off=0.0))
    contact_rule: str = field(default="facet", metadata=option(
        "facet (penalty integrated over each bottom face) or nodes (comparison)", choices=("facet", "nodes")))
    record_interval: int = 50
    time_step_check_interval: int = 100
    blowup_factor: float = 10.0
    track_contact_area: bool = False
    use_graphs: bool = True

    def penalty_scale(self, facet_rule: bool) -> float:
        """s of the rule in use: the given contact_penalty_scale, else the rule's default."""
        if self.contact_penalty_scale is not None:
            return float(self.contact_penalty_scale)
        return FACET_PENALTY_SCALE if facet_rule else 1.0

    def penalty_modulus(self, facet_rule: bool, bulk_modulus: float, shear_modulus: float) -> float:
        """Pa: s times the modulus the rule's penalty scales on (k = this / L_e). The facet rule scales on
        the contact modulus E* = E / (1 - nu^2) of the instantaneous response (E and nu from the bulk
        modulus K and the instantaneous shear modulus G0), so that its ratio to the material's own
        contact stiffness does not depend on nu (on M = K + 4/3 G0 it was 13 times larger at nu 0.49
        than at 0.3, and the contact area came out 25-37 % small); the node rules on M."""
        scale = self.penalty_scale(facet_rule)
        if not facet_rule:
            return scale * (bulk_modulus + 4.0 / 3.0 * shear_modulus)
        youngs = 9.0 * bulk_modulus * shear_modulus / (3.0 * bulk_modulus + shear_modulus)
        poisson = (3.0 * bulk_modulus - 2.0 * shear_modulus) / (2.0 * (3.0 * bulk_modulus + shear_modulus))
        return scale * youngs / (1.0 - poisson ** 2)

    def __post_init__(self):
        checks = [
            ("time_step_safety", 0.0 < self.time_step_safety <= 1.0, "0 < value <= 1"),
            ("mass_scaling_time_step", self.mass_scaling_time_step is None or self.mass_scaling_time_step > 0.0,
             "None or > 0 s"),
            ("mass_scaling_quantile", self.mass_scaling_quantile is None or 0.0 < self.mass_scaling_quantile <= 1.0,
             "None or 0 < value <= 1"),
            ("bulk_viscosity_linear", self.bulk_viscosity_linear >= 0.0, ">= 0"),
            ("bulk_viscosity_quadratic", self.bulk_viscosity_quadratic >= 0.0, ">= 0"),
            ("hourglass_coefficient", self.hourglass_coefficient >= 0.0, ">= 0"),
            ("hourglass_shear_modulus", self.hourglass_shear_modulus is None or self.hourglass_shear_modulus > 0.0,
             "None or > 0 Pa"),
            ("contact_penalty_scale", self.contact_penalty_scale is None or self.contact_penalty_scale > 0.0,
             "None or > 0"),
            ("contact_rule", self.contact_rule in ("facet", "nodes"), '"facet" or "nodes"'),
            ("record_interval", self.record_interval >= 1, ">= 1"),
            ("time_step_check_interval", self.time_step_check_interval >= 1, ">= 1"),
            ("blowup_factor", self.blowup_factor > 1.0, "> 1"),
        ]
        require_fields(self, checks, what="solver option")
