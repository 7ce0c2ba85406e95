"""A third-party friction mechanism: Coulomb boundary friction of a lubricant film, F = mu_b F_N.

Copy this folder, rename the package and the entry point, and replace the mechanism. shoetrib finds
the plugin through the `shoetrib` entry-point group in pyproject.toml; nothing in shoetrib changes.
"""

from __future__ import annotations

from dataclasses import dataclass

from shoetrib.api import FrictionMechanismRecord, OperatingCondition, OperatingPoint, Parameter, hookimpl

__version__ = "0.1.0"


@dataclass(frozen=True)
class MechanismBoundaryFriction:
    coefficient: float  # boundary-lubrication friction coefficient, dimensionless

    def friction_force_n(self, point: OperatingPoint) -> float:
        return self.coefficient * point.normal_force


@hookimpl
def shoetrib_friction_mechanisms():
    return [FrictionMechanismRecord(
        name="boundary-friction",
        description="Coulomb friction of a boundary lubricant film, F = mu_b * F_N (template plugin)",
        parameters=(Parameter("mu_b", "1", "boundary friction coefficient", default=0.05,
                              bounds=(0.0, 2.0), free=True),),
        factory=lambda mu_b: MechanismBoundaryFriction(coefficient=mu_b),
        depends_on=frozenset({OperatingCondition.NORMAL_FORCE}),
    )]
