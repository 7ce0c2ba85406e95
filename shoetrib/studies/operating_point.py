"""Operating-point study: evaluate friction mechanisms at a prescribed contact state and sum their COF."""

from __future__ import annotations

import math

from shoetrib.inputs.config import NUMBER, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError
from shoetrib.inputs.gait import ANGLE, NORMAL_FORCE, SPEED
from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.foundation.records import PluginKind, StudyKindRecord
from shoetrib.results.output import RunOutput
from shoetrib.results.kind_outputs import operating_point as declared_outputs
from shoetrib.foundation.units import unit

CONDITIONS = Table((
    NORMAL_FORCE.field(required=True, description="normal force on the shoe"),
    SPEED.field(0.0),
    Field("viscosity_pa_s", NUMBER, "contaminant viscosity (0: dry)", default=0.0, bounds=(0.0, 100.0), unit="Pa s"),
    ANGLE.field(0.0),
    Field("nominal_contact_area_cm2", NUMBER, "macroscopic contact area", required=True, bounds=(1e-6, 1e3), unit="cm^2"),
    Field("real_contact_area_cm2", NUMBER, "real (asperity) contact area", default=0.0, bounds=(0.0, 1e3), unit="cm^2"),
    Field("untreaded_length_mm", NUMBER, "side of the largest untreaded patch", default=0.0, bounds=(0.0, 500.0), unit="mm"),
    Field("composite_roughness_um", NUMBER, "composite rms roughness", default=0.0, bounds=(0.0, 1e4), unit="um"),
), description="operating conditions and contact state (shoetrib.inputs.gait; by default a flat shoe at rest: 0 m/s, "
   "0 deg)")

MECHANISMS = PluginTable(PluginKind.FRICTION_MECHANISM, selector="name", many=True,
                         description="[[mechanisms]] tables, each with name = <mechanism> and its parameters")


def expand(sections: dict, registry) -> list[dict]:
    conditions = sections["conditions"]
    if not sections["mechanisms"]:
        raise InputError("at least one [[mechanisms]] table is needed", key="mechanisms",
                         valid="names from `shoetrib plugins`")
    if conditions["real_contact_area_cm2"] > conditions["nominal_contact_area_cm2"]:
        raise InputError("real contact area exceeds the nominal contact area",
                         key="conditions.real_contact_area_cm2", value=conditions["real_contact_area_cm2"],
                         valid=f"<= nominal_contact_area_cm2 = {conditions['nominal_contact_area_cm2']}")
    return [sections]


def operating_point(conditions: dict) -> OperatingPoint:
    si = {key: value * unit(field.unit).si_factor
          for field in CONDITIONS.fields for key, value in [(field.key, conditions[field.key])]}
    return OperatingPoint(
        normal_force=si["normal_force_n"], sliding_speed=si["speed_m_s"], viscosity=si["viscosity_pa_s"],
        angle=si["angle_deg"], nominal_contact_area=si["nominal_contact_area_cm2"],
        real_contact_area=si["real_contact_area_cm2"], untreaded_length=si["untreaded_length_mm"],
        composite_roughness=si["composite_roughness_um"])


def execute(run_config: dict, context) -> RunOutput:
    point = operating_point(run_config["conditions"])
    output = RunOutput()
    total = 0.0
    for index, entry in enumerate(run_config["mechanisms"]):
        mechanism = context.plugin("mechanisms", run_config, entry=index)
        force = float(mechanism.friction_force_n(point))
        if not math.isfinite(force):
            raise InputError("mechanism returned a non-finite force", key=f"mechanisms[{index}]",
                             value=entry["name"])
        output.scalar(f"friction_force_{entry['name']}", force, "N")
        output.scalar(f"cof_{entry['name']}", force / point.normal_force, "1")
        total += force
    output.scalar("friction_force", total, "N")
    output.scalar("cof", total / point.normal_force, "1")
    output.scalar("mean_pressure", point.mean_pressure, "Pa")
    return output


OPERATING_POINT_STUDY = StudyKindRecord(
    name="operating-point",
    description="friction mechanisms evaluated at a prescribed contact state; COF and its breakdown",
    schema={"conditions": CONDITIONS, "mechanisms": MECHANISMS},
    expand=expand,
    execute=execute,
    outputs=declared_outputs.OUTPUTS,
)
