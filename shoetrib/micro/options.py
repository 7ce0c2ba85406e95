"""Numerical settings of the explicit micro model: time step, mass scaling, bulk viscosity, hourglass, penalty."""

from __future__ import annotations

from dataclasses import dataclass

from shoetrib.errors import require_fields
from shoetrib.explicit_checks import BulkViscositySwitch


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
    floor_corner_contact: also let the floor's convex vertices (the sawtooth's peaks) push on the block's
        bottom facets, not only the block's nodes on the floor. Without it a sharp floor peak passes
        through a facet between two nodes unopposed, until a node drops off the peak: a snap whose
        size is set by the node spacing, which makes the friction mesh-dependent. On by default.
    contact_penalty_scale: penalty stiffness per contact node k = s M l / L_e, with M = K + 4/3 G0
        the P-wave modulus, l the node's share of the bottom facets and L_e the characteristic length
        (area / longest edge) of the elements above it (s = 1: for a square element the penalty spring
        is as stiff as the element in compression). Its frequency enters the stable time step.
    energy_interval: steps between evaluations of the energies and dissipation rates (each as
        costly as the stress update); the ledger integrates the sampled rates, which is exact far
        below the closure tolerance when a loading period spans many samples.
    record_interval: steps between rows of the recorded series; an even multiple of energy_interval.
    blowup_factor: the run stops (SimulationError) when the mechanical energy exceeds this many
        times the energy put in.
    """

    time_step_safety: float = 0.9
    mass_scaling_time_step: float | None = None
    bulk_viscosity: bool = True
    bulk_viscosity_linear: float = 0.06
    bulk_viscosity_quadratic: float = 1.5
    hourglass_coefficient: float = 1.0
    contact_penalty_scale: float = 1.0
    floor_corner_contact: bool = True
    energy_interval: int = 10
    record_interval: int = 50
    blowup_factor: float = 10.0

    def __post_init__(self):
        checks = [
            ("time_step_safety", 0.0 < self.time_step_safety <= 1.0, "0 < value <= 1"),
            ("mass_scaling_time_step", self.mass_scaling_time_step is None or self.mass_scaling_time_step > 0.0,
             "None or > 0 s"),
            ("bulk_viscosity_linear", self.bulk_viscosity_linear >= 0.0, ">= 0"),
            ("bulk_viscosity_quadratic", self.bulk_viscosity_quadratic >= 0.0, ">= 0"),
            ("hourglass_coefficient", self.hourglass_coefficient >= 0.0, ">= 0"),
            ("contact_penalty_scale", self.contact_penalty_scale > 0.0, "> 0"),
            ("energy_interval", self.energy_interval >= 1, ">= 1"),
            ("record_interval", self.record_interval >= 2 and self.record_interval % 2 == 0
             and self.record_interval % self.energy_interval == 0, "an even multiple of energy_interval"),
            ("blowup_factor", self.blowup_factor > 1.0, "> 1"),
        ]
        require_fields(self, checks, what="solver option")
