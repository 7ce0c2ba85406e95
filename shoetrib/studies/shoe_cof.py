"""Whole-shoe COF: the micro sweeps and the heel contact a shoe-floor-contaminant-gait condition needs,
composed over the contact faces with the friction mechanisms (Eq. 4-4..4-9, 7-2).

The micro sweeps (one per simulated speed) and the heel contact are sub-studies stored in the
results folder's `cache/`, named by the hash of their config, so a second study that needs them
does no micro or macro compute. Each mechanism's force is stored on its own, so a user sees what
carries the friction. The FE hysteresis (`hysteresis`, printed "hysteresis (resolved)") is joined by
Persson's hysteresis of the floor wavelengths the micro mesh filters out (`hysteresis_sub_mesh`,
"hysteresis (sub-mesh)"; added in mu, shoetrib.multiscale.sub_mesh), and the load-weighted numerical
share of the resolved term from the micro runs' dissipation audits is stored and printed
(shoetrib.multiscale.numerical_share). `shoetrib run --verify` reruns a study one refinement finer
(shoetrib.studies.verify).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from shoetrib.inputs.config import BOOLEAN, NUMBER, STRING, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError
from shoetrib.inputs.gait import (ANGLE, HEEL_ANGLE_DEG, HEEL_FORCE_N, LATERAL_ANGLE, NORMAL_FORCE, SLIDING_SPEED_M_S, SPEED,
                           TEMPERATURE)
from shoetrib.foundation.records import PluginKind, PresetKind, StudyKindRecord
from shoetrib.report.figures import shoe_cof_figures
from shoetrib.results.output import Fit, Quantity, RunOutput
from shoetrib.results.kind_outputs import heel_contact as heel_outputs
from shoetrib.results.kind_outputs import shoe_cof as declared_outputs
from shoetrib.studies import heel_contact, micro_sweep

MECHANISMS = PluginTable(PluginKind.FRICTION_MECHANISM, selector="name", many=True, required=False,
                         description="[[mechanisms]] tables (default: hysteresis alone)")

GAIT = Table((
    NORMAL_FORCE.field(250.0, within=HEEL_FORCE_N),
    ANGLE.field(7.0, within=HEEL_ANGLE_DEG),
    LATERAL_ANGLE.field(0.0, description="lateral tilt"),
    SPEED.field(0.3, within=SLIDING_SPEED_M_S),
    TEMPERATURE.field(20.0, description="rubber temperature, passed to the micro sweeps and the heel contact"),
), required=False, description="gait conditions (shoetrib.inputs.gait; defaults: a heel strike at 250 N, 7 deg and 0.3 m/s; "
   "load and angle within the heel contact model's ranges, a speed above 0 for the micro sweeps)")

CONTAMINANT = Table((
    Field("preset", STRING, "contaminant preset (see `shoetrib presets --kind contaminant`)", default="dry"),
    Field("viscosity_pa_s", NUMBER, "dynamic viscosity, replacing the preset's", bounds=(0.0, 100.0), unit="Pa s"),
), required=False, description="the fluid on the floor")

MICRO = Table((
    Field("pressures_kpa", NUMBER, "nominal pressures of the micro sweeps", default=micro_sweep.DEFAULT_PRESSURES_KPA,
          bounds=(0.1, 5000.0), is_list=True, unit="kPa"),
    Field("speeds_m_s", NUMBER, "speeds of the micro sweeps (default: the gait speed)", bounds=(0.001, 10.0),
          is_list=True, unit="m/s"),
    Field("contact_element_um", NUMBER, "micro element size at the contact", default=20.0, bounds=(0.05, 1e4),
          unit="um"),
    Field("block_height_um", NUMBER, "micro block height (default: the micro sweep's)", bounds=(1.0, 1e5), unit="um"),
    Field("block_length_um", NUMBER, "micro block length (default: the micro sweep's; a periodic block is rounded to "
          "whole floor periods, so one floor period is the shortest)", bounds=(1.0, 1e5), unit="um"),
    Field("steady_skip_creep_times", NUMBER, "creep times of the material skipped before each micro run's averaging "
          "window (default: the micro sweep's); a broadband compound's creep time can outlast the skipped periods",
          bounds=(0.0, 100.0)),
    Field("sub_mesh_hysteresis", BOOLEAN, "add Persson's hysteresis of the floor wavelengths the micro mesh filters "
          "out (below 10 elements) as the term hysteresis_sub_mesh (shoetrib.multiscale.sub_mesh)", default=True),
    Field("sub_mesh_area", BOOLEAN, "take the real contact area to the floor's whole spectrum: the micro runs' area "
          "times Persson's P(q_max) / P(q_c) across the wavelengths their mesh filters out (shoetrib.multiscale."
          "sub_mesh); the adhesion acts on it", default=True),
), required=False, description="the micro model the hysteresis and real contact area come from")

# The micro sweep's solver settings, each unset by default so that the micro sweep's own default applies.
MICRO_SOLVER = Table(tuple(dataclasses.replace(field, default=None) for field in micro_sweep.SOLVER.fields),
                     required=False, description="numerical settings of the micro model's explicit solver "
                                                 "(default: the micro sweep's)")


def expand(sections: dict, registry) -> list[dict]:
    try:  # contaminants are presets, not plugins: check the name against the installed ones
        registry.get(PluginKind.PRESET, sections["contaminant"]["preset"], preset_kind=PresetKind.CONTAMINANT)
    except InputError as error:
        raise error.located(prefix="contaminant.preset") from None
    speeds = sections["micro"]["speeds_m_s"] or [sections["gait"]["speed_m_s"]]
    speed = sections["gait"]["speed_m_s"]
    if not min(speeds) * (1 - 1e-9) <= speed <= max(speeds) * (1 + 1e-9):
        raise InputError("the gait speed lies outside the micro speeds; the micro response is not extrapolated",
                         key="gait.speed_m_s", value=speed, valid=f"{min(speeds):g} to {max(speeds):g} m/s")
    if not sections["mechanisms"]:
        sections = {**sections, "mechanisms": [{"name": "hysteresis", "composition": "shear-stress"}]}
    micro_sweep.check_sub_sweeps_resolved(sections, registry)  # before any compute
    return [sections]


def compose(run_config: dict, *, registry, cache_dir, device: str = "cpu", file=None):
    """(ShoeContact, composed friction dict, sub-mesh term or None) of one shoe-cof run config: the micro
    sweeps and heel contact run or read from `cache_dir`, the mechanisms and the sub-mesh term composed."""
    from shoetrib.multiscale.friction_composition import compose_friction
    from shoetrib.multiscale.orchestrator import shoe_contact, shoe_mechanisms, sub_mesh_term
    from shoetrib.multiscale.sub_mesh import with_sub_mesh_term

    mechanisms = shoe_mechanisms(run_config, registry, file=file)  # bad input before compute
    contact = shoe_contact(run_config, registry=registry, cache_dir=cache_dir, device=device, file=file)
    sub_mesh = sub_mesh_term(run_config, registry, contact.micro_sweeps, file=file)
    return contact, compose_friction(contact.point, with_sub_mesh_term(mechanisms, sub_mesh)), sub_mesh


def execute(run_config: dict, context) -> RunOutput:
    contact, composed, sub_mesh = compose(run_config, registry=context.registry, cache_dir=context.cache_dir,
                                          device=context.device, file=context.study.path)
    point, field, heel, roughness = contact.point, contact.field, contact.heel, contact.composite_roughness
    micro_reused, macro_reused = contact.micro_reused, contact.macro_reused
    output = RunOutput()
    for name, force in composed["forces_n"].items():
        output.scalar(f"friction_force_{name}", force, "N")
        output.scalar(f"cof_{name}", force / point.normal_force, "1")
    store_hysteresis_checks(output, contact, composed, sub_mesh)
    output.scalar("cof", composed["cof"], "1")
    output.scalar("friction_force", composed["friction_force_n"], "N")
    output.scalar("solid_load_fraction", composed["solid_load_fraction"], "1")
    output.scalar("film_thickness", composed["film_thickness_m"], "m")
    output.scalar("viscosity", point.viscosity, "Pa s")
    output.scalar("nominal_contact_area", point.nominal_contact_area, "m^2")
    output.scalar("real_contact_area", point.real_contact_area, "m^2")
    # The micro runs' own area (the floor cut at the mesh's cutoff), beside the one the adhesion acts on.
    resolved_area = contact.resolved_real_contact_area
    output.scalar("real_contact_area_resolved", point.real_contact_area if resolved_area is None else resolved_area,
                  "m^2")
    output.scalar("mean_pressure", heel.scalar(heel_outputs.MEAN_PRESSURE.name), "Pa")
    output.scalar("untreaded_length", point.untreaded_length, "m")
    output.scalar("composite_roughness", roughness, "m")
    output.scalar("load_share_outside_micro_pressures", field.share_outside_micro_range(), "1")
    output.scalar("micro_reused_from_cache", float(micro_reused), "1")
    # 1 where the micro mesh resolves both surfaces (shoetrib.micro.resolution), 0 where allowed unresolved.
    output.scalar("micro_surface_resolved", float(micro_sweep.check_sub_sweeps_resolved(run_config, context.registry)), "1")
    output.scalar("macro_reused_from_cache", float(macro_reused), "1")
    output.field("face_pressure", field.face_pressure, "Pa")
    output.field("face_area", field.face_area, "m^2")
    for name in ("node_positions", "contact_faces", "centre_of_pressure"):  # for the pressure map
        value, unit = heel.fields[name]
        output.field(name, value, unit)
    return output


def store_hysteresis_checks(output: RunOutput, contact, composed: dict, sub_mesh) -> None:
    """The sub-mesh cutoff, the load-weighted numerical share of the hysteresis from the micro audits
    (shoetrib.multiscale.numerical_share), and whether every micro run feeding it is physical."""
    from shoetrib.multiscale.numerical_share import AuditedSweep, numerical_share

    field = contact.field
    output.scalar("sub_mesh_cutoff_wavenumber", sub_mesh.cutoff_wavenumber_rad_m if sub_mesh else 0.0, "rad/m")
    sweeps = [AuditedSweep.from_results(results, speed) for speed, results in contact.micro_sweeps]
    share = numerical_share(sweeps, field.face_pressure * composed["solid_load_fraction"], field.face_area,
                            field.speed)
    forces = composed["forces_n"]
    resolved, sub = forces.get("hysteresis", 0.0), forces.get("hysteresis_sub_mesh", 0.0)
    output.scalar("hysteresis_numerical_share", share.share, "1")  # of the resolved (FE) term
    total_share = share.share * resolved / (resolved + sub) if resolved + sub > 0 else share.share
    output.scalar("hysteresis_total_numerical_share", total_share, "1")  # of resolved + sub-mesh
    output.scalar("micro_runs_audited", float(share.runs), "1")
    output.scalar("micro_runs_not_physical", float(share.not_physical), "1")
    output.scalar("micro_physical", 1.0 if share.all_physical else 0.0, "1")
    output.scalar("micro_contact_under_resolved_share",
                  under_resolved_contact_share(contact, field.face_pressure * composed["solid_load_fraction"]), "1")


def under_resolved_contact_share(contact, face_pressure) -> float:
    """The load-weighted share of the heel's load (faces at the pressures the response is read at) whose
    micro response comes from runs whose mesh under-resolved their contact (micro sweep
    `contact_resolved` = 0; nan where no run stored the flag: 3-D runs, or sweeps cached before it
    existed). Each face reads its response between the two swept pressures (and speeds) around it, so
    it takes the flags of those runs with the same weights, as the numerical share takes their audits (shoetrib.multiscale.numerical_share, whose load-weighted mean it reuses)."""
    from shoetrib.multiscale.numerical_share import AuditedSweep, numerical_share
    from shoetrib.results.kind_outputs import micro_sweep as micro_outputs

    sweeps = []
    for speed, results in contact.micro_sweeps:
        runs = [run for run in results.runs if micro_outputs.CONTACT_RESOLVED.name in run.scalars]
        pressure = np.array([run.scalar(micro_outputs.MEAN_PRESSURE.name) for run in runs])
        order = np.argsort(pressure)
        under = np.array([1.0 - run.scalar(micro_outputs.CONTACT_RESOLVED.name) for run in runs])[order]
        # The under-resolved indicator in the audit's place: the share is then the load-weighted mean of it.
        sweeps.append(AuditedSweep(speed=speed, pressure=pressure[order], non_material=under,
                                   physical=np.ones(len(runs), dtype=bool)))
    return numerical_share(sweeps, face_pressure, contact.field.face_area, contact.field.speed).share


TERM_LABELS = {"hysteresis": "hysteresis (resolved)", "hysteresis_sub_mesh": "hysteresis (sub-mesh)"}


def term_names(run) -> list[str]:
    names = [entry["name"] for entry in run.config["mechanisms"]]
    if declared_outputs.COF_OF.filled(mechanism="hysteresis_sub_mesh") in run.scalars and "hysteresis" in names:
        names.insert(names.index("hysteresis") + 1, "hysteresis_sub_mesh")
    return names


def headline(run) -> str:
    """One printed line per run: the COF and what carries it, the numerical share of the hysteresis, and
    the discretisation uncertainty where a --verify run measured it."""
    scalar = lambda key: run.scalars.get(key, (math.nan, "1"))[0]  # noqa: E731
    def term(name: str) -> float:
        return run.scalar(declared_outputs.COF_OF.filled(mechanism=name))

    terms = " + ".join(f"{TERM_LABELS.get(name, name)} {term(name):.3f}" for name in term_names(run))
    cof, area = run.scalar(declared_outputs.COF.name), run.scalar(declared_outputs.NOMINAL_CONTACT_AREA.name)
    pressure, film = run.scalar(declared_outputs.MEAN_PRESSURE.name), run.scalar(declared_outputs.FILM_THICKNESS.name)
    gait = run.config["gait"]
    line = (f"{gait['normal_force_n']:g} N, {gait['angle_deg']:g} deg, {gait['speed_m_s']:g} m/s: "
            f"COF {cof:.3f} = {terms}; contact {area * 1e4:.2f} cm^2 "
            f"at {pressure / 1e3:.0f} kPa mean, film {film * 1e6:.2g} um")
    if declared_outputs.HYSTERESIS_NUMERICAL_SHARE.name in run.scalars:
        share = scalar(declared_outputs.HYSTERESIS_NUMERICAL_SHARE.name)
        line += (f"; numerical share of hysteresis (resolved) {100 * share:.1f} %" if math.isfinite(share)
                 else "; no micro dissipation audit")
        not_physical, audited = (scalar(declared_outputs.MICRO_RUNS_NOT_PHYSICAL.name),
                                 scalar(declared_outputs.MICRO_RUNS_AUDITED.name))
        if not_physical > 0:
            line += (f" ({not_physical:.0f} of {audited:.0f} "
                     f"micro runs NOT physical)")
    if run.scalars.get(declared_outputs.MICRO_SURFACE_RESOLVED.name, (1.0, "1"))[0] != 1.0:
        line += "; micro mesh does not resolve the surfaces (resolved = false)"
    under_resolved = scalar(declared_outputs.MICRO_CONTACT_UNDER_RESOLVED_SHARE.name)
    if math.isfinite(under_resolved) and under_resolved > 0.0:
        line += (f"; {100 * under_resolved:.0f} % of the load read from micro runs with under-resolved contact "
                 "(A_c not converged)")
    return line


def summarize(runs, study) -> RunOutput:
    """Across a sweep: every run's COF, its mechanism terms and contact state in fields (a load x angle
    or speed x viscosity map is read from them), and per group of runs that differ only in their
    normal force, COF(F) = COF_H + (COF_L - COF_H) exp(-lambda F) (Eq. 5-2, four loads or more) and
    the nominal contact area A = a F^b (Eq. 5-3, three loads or more)."""
    from shoetrib.foundation.fits import fit_exponential_decay, fit_power_law
    from shoetrib.studies.sweep_groups import groups_apart_from

    def column(key: str) -> np.ndarray:
        return np.array([run.scalar(key) for run in runs])

    force = np.array([run.config["gait"]["normal_force_n"] for run in runs])
    cof, area = column(declared_outputs.COF.name), column(declared_outputs.NOMINAL_CONTACT_AREA.name)
    output = RunOutput()
    output.field("normal_force", force, "N")
    output.field("angle", np.array([run.config["gait"]["angle_deg"] for run in runs]), "deg")
    output.field("speed", np.array([run.config["gait"]["speed_m_s"] for run in runs]), "m/s")
    output.field("viscosity", column(declared_outputs.VISCOSITY.name), "Pa s")
    output.field("cof", cof, "1")
    for name in dict.fromkeys(name for run in runs for name in term_names(run)):
        term = declared_outputs.COF_OF.filled(mechanism=name)
        output.field(f"cof_{name}", np.array([run.scalars.get(term, (0.0, "1"))[0] for run in runs]), "1")
    output.field("nominal_contact_area", area, "m^2")
    output.field("mean_pressure", column(declared_outputs.MEAN_PRESSURE.name), "Pa")
    output.field("solid_load_fraction", column(declared_outputs.SOLID_LOAD_FRACTION.name), "1")
    output.field("film_thickness", column(declared_outputs.FILM_THICKNESS.name), "m")
    groups, group_of_run = groups_apart_from(runs, "gait.normal_force_n")
    output.field("group", group_of_run, "1")
    for number, (label, members) in enumerate(groups.items()):
        loads = np.unique(force[members])
        if len(loads) != len(members):
            continue  # repeated loads within a group: no single curve to fit
        if len(loads) >= 4:
            try:
                fit = fit_exponential_decay(
                    force[members], cof[members],
                    model=f"COF(F) = COF_H + (COF_L - COF_H) exp(-lambda F) over the runs with {label}")
            except RuntimeError:  # no decay to fit (COF flat or rising with load): the fields still show it
                fit = None
        if len(loads) >= 4 and fit is not None:
            output.fits[f"cof_load_{number}"] = Fit(model=fit.model, parameters={
                "cof_h": Quantity(fit.value("value_inf"), "1"), "cof_l": Quantity(fit.value("value_0"), "1"),
                "lambda": Quantity(fit.value("rate"), "1/N"),
                "lambda_standard_error": Quantity(fit.error("rate"), "1/N"),
                "r_squared": Quantity(fit.r_squared, "1")})
        if len(loads) >= 3:
            fit = fit_power_law(force[members], area[members], model=f"A = a F^b over the runs with {label}")
            output.fits[f"contact_area_power_law_{number}"] = Fit(model=fit.model, parameters={
                "a": Quantity(fit.value("a"), "m^2/N^b"), "a_standard_error": Quantity(fit.error("a"), "m^2/N^b"),
                "b": Quantity(fit.value("b"), "1"), "b_standard_error": Quantity(fit.error("b"), "1"),
                "r_squared": Quantity(fit.r_squared, "1")})
    return output


SHOE_COF_STUDY = StudyKindRecord(
    name="shoe-cof",
    description="whole-shoe COF: micro sweeps and heel contact (cached by config hash) composed over the "
                "contact faces with hysteresis, adhesion and fluid-film mechanisms",
    schema={"geometry": heel_contact.GEOMETRY, "material": heel_contact.MATERIAL,
            "shoe_surface": micro_sweep.SHOE_SURFACE, "floor_surface": micro_sweep.FLOOR_SURFACE,
            "gait": GAIT, "contaminant": CONTAMINANT, "micro": MICRO, "micro_solver": MICRO_SOLVER,
            "mesh": heel_contact.MESH, "mechanisms": MECHANISMS},
    expand=expand,
    execute=execute,
    summarize=summarize,
    headline=headline,
    figures=shoe_cof_figures,
    outputs=declared_outputs.OUTPUTS,
)
