"""Numerical settings of the explicit micro model: time step, mass scaling, bulk viscosity, hourglass, penalty."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from shoetrib.foundation.errors import InputError, require_fields
from shoetrib.explicit.checks import BulkViscositySwitch
from shoetrib.inputs.option_table import option


class ContactRule(str, Enum):
    """How the rigid floor pushes on the block's bottom (kernels.contact2d).

    FACET: the penalty energy is integrated over every bottom facet against the piecewise-linear
    floor, and the forces are its exact gradient: conservative, and no floor peak passes between two
    nodes. NODES: each bottom node alone is pushed out of the floor; a sharp peak passes through a
    facet between two nodes unopposed (kept as a documented comparison)."""

    FACET = "facet"
    NODES = "nodes"


@dataclass(frozen=True)
class SolverOptions(BulkViscositySwitch):
    """Numerical settings, each with the default an LS-DYNA user would expect.

    time_step_safety: fraction of the stable step used (LS-DYNA TSSFAC 0.9).
    mass_scaling_time_step: s; elements whose stable step is below it get their density raised
        until it is reached (LS-DYNA DT2MS < 0); None runs at the physical masses. The added mass
        fraction and the kinetic/internal energy ratio are reported so the user can judge it.
    bulk_viscosity: on by default; linear and quadratic coefficients Q2 = 0.06 and Q1 = 1.5.
    hourglass_coefficient: scales the hourglass stiffness k = c (8/3) G0 A0 (b0 . b0); c = 1 gives a
        square element of incompressible material its exact pure-bending energy (G0: instantaneous
        shear modulus). 0 disables hourglass control.
    hourglass_shear_modulus: Pa, the G of that stiffness; None takes G0. A viscoelastic law's G0 is its
        stiffest (glassy) response, which the run's slow motions never see: on a broadband compound
        (G0 / G(run) about 70) the hourglass stiffness on G0 stiffened the surface elements, and COF_hyst
        moved +13 / -16 % with the coefficient x0.5 / x2 (on the modulus at the run's duration: +0.4 /
        -0.7 %). The micro sweep passes G(t) at the run's duration (its `hourglass_modulus`, "run-duration" by default).
    contact_rule: ContactRule (or its value "facet" / "nodes"); "facet" by default. Replaces the
        former `floor_corner_contact` switch, which is refused with a message naming this one.
    contact_penalty_scale: penalty per unit facet length k = s M / L_e (Pa/m), with M = K + 4/3 G0
        the P-wave modulus and L_e the characteristic length (area / longest edge) of the element
        above the facet; the node rule uses k l per node, l the node's share of the facets, so a
        uniformly pressed facet loads its nodes alike under both rules (s = 1: for a square element
        the penalty is as stiff as the element in compression). Its frequency enters the stable step.
        Kept on M, not on the contact modulus E* = 2 G0 / (1 - nu) (as the 3-D facet rule is), by
        measurement: the full-contact SLS sinusoid's COF (16 elements per wavelength, the issue's case)
        is -6.2 / -3.2 / -1.7 % off the closed form at s = 4 / 8 / 16 on E* against -2.0 % at 1 M (= 13 E*)
        at nu 0.49, and -3.9 / -2.4 % at 8 / 16 E* against -1.2 % at 1 M (= 125 E*) at nu 0.499;
        the contact area, which the stiff penalty on M shrank (facet overlap), is now the edge-fitted
        length, which the penalty does not move (shoetrib.micro.contact_edges).
    energy_interval: steps between evaluations of the energies and dissipation rates (each as
        costly as the stress update); the ledger integrates the sampled rates, which is exact far
        below the closure tolerance when a loading period spans many samples.
    record_interval: steps between rows of the recorded series; an even multiple of energy_interval.
    blowup_factor: the run stops (SimulationError) when the mechanical energy exceeds this many
        times the energy put in.
    """

    # The metadata is what a study's [solver] table says of a setting (shoetrib.inputs.option_table): the
    # table is generated from these fields, so each default is written here only.
    time_step_safety: float = field(default=0.9, metadata=option("fraction of the stable time step used",
                                                                 bounds=(0.01, 1.0)))
    mass_scaling_time_step: float | None = field(default=None, metadata=option(
        "mass scaling target step (0: physical masses)", unit="s", bounds=(0.0, 1.0), off=0.0))
    bulk_viscosity: bool = field(default=True, metadata=option("linear and quadratic bulk viscosity"))
    bulk_viscosity_linear: float = field(default=0.06, metadata=option("linear bulk-viscosity coefficient",
                                                                       bounds=(0.0, 10.0)))
    bulk_viscosity_quadratic: float = field(default=1.5, metadata=option("quadratic bulk-viscosity coefficient",
                                                                         bounds=(0.0, 10.0)))
    hourglass_coefficient: float = field(default=1.0, metadata=option("hourglass stiffness scale", bounds=(0.0, 10.0)))
    hourglass_shear_modulus: float | None = None
    contact_penalty_scale: float = field(default=1.0, metadata=option(
        "contact penalty stiffness scale (default: the model's, 1 in 2-D and the contact rule's in 3-D: 5 on the "
        "contact modulus E* for 'facet', 1 on K + 4/3 G0 for 'nodes')", bounds=(1e-3, 1e3), table_default=None))
    contact_rule: ContactRule = field(default=ContactRule.FACET, metadata=option(
        "how the floor pushes: 'facet' (penalty energy integrated over each bottom facet, conservative) or 'nodes' "
        "(bottom nodes only, a comparison: a sharp peak passes between two nodes)"))
    floor_corner_contact: bool | None = None
    energy_interval: int = 10
    record_interval: int = 50
    blowup_factor: float = 10.0

    def __post_init__(self):
        if self.floor_corner_contact is not None:
            raise InputError("floor_corner_contact was replaced by contact_rule: 'facet' (the default; the floor "
                             "pushes on whole facets, conservatively) or 'nodes' (nodes only, a comparison)",
                             key="floor_corner_contact", value=self.floor_corner_contact,
                             valid="remove it; set contact_rule = 'facet' or 'nodes'")
        try:
            object.__setattr__(self, "contact_rule", ContactRule(self.contact_rule))
        except ValueError:
            raise InputError("unknown contact rule", key="contact_rule", value=self.contact_rule,
                             valid=", ".join(repr(rule.value) for rule in ContactRule)) from None
        checks = [
            ("time_step_safety", 0.0 < self.time_step_safety <= 1.0, "0 < value <= 1"),
            ("mass_scaling_time_step", self.mass_scaling_time_step is None or self.mass_scaling_time_step > 0.0,
             "None or > 0 s"),
            ("bulk_viscosity_linear", self.bulk_viscosity_linear >= 0.0, ">= 0"),
            ("bulk_viscosity_quadratic", self.bulk_viscosity_quadratic >= 0.0, ">= 0"),
            ("hourglass_coefficient", self.hourglass_coefficient >= 0.0, ">= 0"),
            ("hourglass_shear_modulus", self.hourglass_shear_modulus is None or self.hourglass_shear_modulus > 0.0,
             "None or > 0 Pa"),
            ("contact_penalty_scale", self.contact_penalty_scale > 0.0, "> 0"),
            ("energy_interval", self.energy_interval >= 1, ">= 1"),
            ("record_interval", self.record_interval >= 2 and self.record_interval % 2 == 0
             and self.record_interval % self.energy_interval == 0, "an even multiple of energy_interval"),
            ("blowup_factor", self.blowup_factor > 1.0, "> 1"),
        ]
        require_fields(self, checks, what="solver option")
