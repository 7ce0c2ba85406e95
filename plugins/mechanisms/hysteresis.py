"""Hysteresis friction from the micro response surface, summed over the macro contact faces (Eq. 4-4..4-9).

Two compositions, as in the dissertation: `shear-stress`, F = sum_i sigma_f(p_i) A_i, and `cof-fit`,
F = sum_i COF_micro(p_i) p_i A_i. Under a fluid film the solid mechanisms carry the share phi_s of the
load: every face pressure is scaled by phi_s = F_N,solid / F_N before the response is evaluated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shoetrib.api import FrictionMechanismRecord, InputError, OperatingCondition, OperatingPoint, Parameter

COMPOSITIONS = ("shear-stress", "cof-fit")


@dataclass(frozen=True)
class MechanismHysteresis:
    composition: str

    def friction_force_n(self, point: OperatingPoint) -> float:
        field = point.contact
        if field is None:
            raise InputError("hysteresis needs the macro contact field and the micro response",
                             key="mechanisms", valid="a study that computes them (shoe-cof)")
        share = point.normal_force / field.normal_force if field.normal_force > 0 else 0.0
        loaded = field.face_pressure > 0.0
        pressure = field.face_pressure[loaded] * share
        area = field.face_area[loaded]
        if self.composition == "shear-stress":
            return float(np.sum(field.response.evaluate("shear_stress", pressure, field.speed) * area))
        return float(np.sum(field.response.evaluate("cof", pressure, field.speed) * pressure * area))


HYSTERESIS = FrictionMechanismRecord(
    name="hysteresis",
    description="hysteresis friction from the micro model over the macro contact faces: sum sigma_f(p_i) A_i "
                "or sum COF_micro(p_i) p_i A_i (dissertation Eq. 4-4..4-9)",
    parameters=(Parameter("composition", "1", "shear-stress: sum sigma_f(p_i) A_i; cof-fit: sum COF_micro(p_i) p_i A_i",
                          default="shear-stress", choices=COMPOSITIONS),),
    factory=lambda composition: MechanismHysteresis(composition=composition),
    depends_on=frozenset({OperatingCondition.CONTACT_PRESSURE, OperatingCondition.SLIDING_SPEED,
                          OperatingCondition.ROUGHNESS, OperatingCondition.MATERIAL}),
)
