"""In-test friction-mechanism plugins, registered the way a third-party package registers its own.

`PluginBoundaryFriction` (Coulomb friction mu_b F_N, the shape of the plugin template) is in every
diagnosis test's registry as a confounder that can soak up an offset. `PluginAngleFriction` models
a friction term proportional to the shoe-floor angle, for the test that a third-party candidate is
fitted and named through its declared dependencies and free parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import shoetrib.plugins.mechanisms as builtin_mechanisms
from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.foundation.records import FrictionMechanismRecord, OperatingCondition, Parameter


@dataclass(frozen=True)
class MechanismCoulomb:
    coefficient: float  # dimensionless

    def friction_force_n(self, point: OperatingPoint) -> float:
        return self.coefficient * point.normal_force


@dataclass(frozen=True)
class MechanismAngle:
    slope: float  # 1/rad, COF gained per radian of shoe-floor angle above the reference
    reference_angle: float  # rad

    def friction_force_n(self, point: OperatingPoint) -> float:
        return self.slope * (point.angle - self.reference_angle) * point.normal_force


class PluginBoundaryFriction:
    @hookimpl
    def shoetrib_friction_mechanisms(self):
        return [FrictionMechanismRecord(
            name="boundary-friction",
            description="Coulomb friction of a boundary film, F = mu_b F_N (in-test third-party plugin)",
            parameters=(Parameter("mu_b", "1", "boundary friction coefficient", default=0.05, bounds=(0.0, 2.0),
                                  free=True),),
            factory=lambda mu_b: MechanismCoulomb(mu_b),
            depends_on=frozenset({OperatingCondition.NORMAL_FORCE}))]


class PluginAngleFriction:
    @hookimpl
    def shoetrib_friction_mechanisms(self):
        return [FrictionMechanismRecord(
            name="angle-friction",
            description="friction proportional to the shoe-floor angle above a reference, F = k (a - a_0) F_N",
            parameters=(
                Parameter("slope", "1", "COF per radian above the reference angle", default=0.1,
                          bounds=(0.0, 5.0), free=True),
                Parameter("reference_angle", "deg", "angle with no extra friction", default=4.0,
                          bounds=(0.0, 45.0)),
            ),
            factory=lambda slope, reference_angle: MechanismAngle(slope, reference_angle),
            depends_on=frozenset({OperatingCondition.SHOE_FLOOR_ANGLE}))]


def registry(*extra) -> PluginRegistry:
    """Built-in mechanisms and the boundary-friction plugin, entry points off, plus `extra` plugins."""
    return PluginRegistry(make_plugin_manager(load_entry_points=False,
                                              plugins=[builtin_mechanisms, PluginBoundaryFriction(), *extra]))
