"""The outputs of the shoe-cof study kind (shoetrib.studies.shoe_cof): the whole-shoe COF and each
mechanism's share, the contact state it was composed at, the hysteresis checks, and across a sweep the
COF and contact-area fits against load."""

from __future__ import annotations

from shoetrib.results.declared import fit_parameter, run_field, run_scalar, summary_field, summary_fit
from shoetrib.results.kind_outputs import heel_contact

FRICTION_FORCE_OF = run_scalar("friction_force_<mechanism>", "N", "friction force of one mechanism term "
                               "(hysteresis_sub_mesh: Persson's hysteresis of the wavelengths the micro mesh filters)")
COF_OF = run_scalar("cof_<mechanism>", "1", "that term's force over the normal force")
COF = run_scalar("cof", "1", "whole-shoe COF: the terms' forces over the normal force")
NOMINAL_CONTACT_AREA = run_scalar("nominal_contact_area", "m^2", "the heel contact's area")
MEAN_PRESSURE = run_scalar("mean_pressure", "Pa", "the heel contact's mean pressure")
FILM_THICKNESS = run_scalar("film_thickness", "m", "fluid film thickness of the wedge (0: dry)")
HYSTERESIS_NUMERICAL_SHARE = run_scalar("hysteresis_numerical_share", "1", "load-weighted numerical share of the "
                                        "resolved (FE) hysteresis, from the micro runs' dissipation audits")
MICRO_RUNS_AUDITED = run_scalar("micro_runs_audited", "1", "micro runs whose audit feeds the share")
MICRO_RUNS_NOT_PHYSICAL = run_scalar("micro_runs_not_physical", "1", "of those, the runs not physical")
MICRO_CONTACT_UNDER_RESOLVED_SHARE = run_scalar(
    "micro_contact_under_resolved_share", "1", "load-weighted share of the heel's load whose micro response comes from "
    "runs whose mesh under-resolved their contact (micro sweep contact_resolved = 0; nan: no run stored the flag)")
VISCOSITY = run_scalar("viscosity", "Pa s", "contaminant viscosity")
SOLID_LOAD_FRACTION = run_scalar("solid_load_fraction", "1", "share of the load the solid contact carries (the rest: "
                                 "the film)")
MICRO_SURFACE_RESOLVED = run_scalar("micro_surface_resolved", "1", "1 where the micro mesh resolves both surfaces, "
                                    "0 where allowed unresolved")

RUN = (
    FRICTION_FORCE_OF, COF_OF,
    run_scalar("sub_mesh_cutoff_wavenumber", "rad/m", "wavenumber above which the sub-mesh hysteresis acts (0: none)"),
    HYSTERESIS_NUMERICAL_SHARE,
    run_scalar("hysteresis_total_numerical_share", "1", "the numerical share of resolved + sub-mesh hysteresis"),
    MICRO_RUNS_AUDITED, MICRO_RUNS_NOT_PHYSICAL,
    run_scalar("micro_physical", "1", "1 when every micro run feeding the hysteresis is physical"),
    MICRO_CONTACT_UNDER_RESOLVED_SHARE,
    COF,
    run_scalar("friction_force", "N", "sum of the terms' forces"),
    SOLID_LOAD_FRACTION, FILM_THICKNESS, VISCOSITY,
    NOMINAL_CONTACT_AREA,
    run_scalar("real_contact_area", "m^2", "real contact area the adhesion acts on"),
    run_scalar("real_contact_area_resolved", "m^2", "the micro runs' own real contact area (floor cut at the mesh's "
               "cutoff)"),
    MEAN_PRESSURE,
    run_scalar("untreaded_length", "m", "side of the largest untreaded patch"),
    run_scalar("composite_roughness", "m", "composite rms roughness of shoe and floor"),
    run_scalar("load_share_outside_micro_pressures", "1", "share of the load on faces whose pressure lies outside "
               "the micro sweeps' pressures"),
    run_scalar("micro_reused_from_cache", "1", "1 when every micro sweep came from the cache"),
    MICRO_SURFACE_RESOLVED,
    run_scalar("macro_reused_from_cache", "1", "1 when the heel contact came from the cache"),
    run_field("face_pressure", "Pa", "contact pressure of every heel contact face"),
    run_field("face_area", "m^2", "area of every heel contact face"),
    heel_contact.NODE_POSITIONS, heel_contact.CONTACT_FACES, heel_contact.CENTRE_OF_PRESSURE,
)

SUMMARY_NORMAL_FORCE = summary_field("normal_force", "N", "each run's normal force")
SUMMARY_ANGLE = summary_field("angle", "deg", "each run's shoe-floor angle")
SUMMARY_COF = summary_field("cof", "1", "each run's COF")
SUMMARY_COF_OF = summary_field("cof_<mechanism>", "1", "each run's COF term (0 where a run has no such term)")
SUMMARY_GROUP = summary_field("group", "1", "each run's group: the runs that differ only in their normal force")
SUMMARY_SPEED = summary_field("speed", "m/s", "each run's sliding speed")
SUMMARY_VISCOSITY = summary_field("viscosity", "Pa s", "each run's contaminant viscosity")
COF_H = fit_parameter("cof_h", "1", "COF at high load")
COF_L = fit_parameter("cof_l", "1", "COF at low load")
LAMBDA = fit_parameter("lambda", "1/N", "decay rate")
COF_LOAD = summary_fit("cof_load_<group>", "COF(F) = COF_H + (COF_L - COF_H) exp(-lambda F) (Eq. 5-2) over one "
                       "group's runs, four loads or more", (
    COF_H, COF_L, LAMBDA, fit_parameter("lambda_standard_error", "1/N", "its error"),
    fit_parameter("r_squared", "1", "coefficient of determination")))

SUMMARY = (
    SUMMARY_NORMAL_FORCE, SUMMARY_ANGLE,
    SUMMARY_SPEED, SUMMARY_VISCOSITY,
    SUMMARY_COF, SUMMARY_COF_OF,
    summary_field("nominal_contact_area", "m^2", "each run's nominal contact area"),
    summary_field("mean_pressure", "Pa", "each run's mean pressure"),
    summary_field("solid_load_fraction", "1", "each run's solid load fraction"),
    summary_field("film_thickness", "m", "each run's film thickness"),
    SUMMARY_GROUP, COF_LOAD,
    summary_fit(heel_contact.CONTACT_AREA_POWER_LAW.name, "A = a F^b (Eq. 5-3) of the nominal contact area over "
                "one group's runs, three loads or more", heel_contact.CONTACT_AREA_POWER_LAW.parameters),
)

OUTPUTS = RUN + SUMMARY
