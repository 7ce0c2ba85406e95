"""The outputs of the micro-contact study kind (shoetrib.studies.micro_contact): per pressure the 3-D
frictionless contact's real area, pressure distribution and mean gap, and across pressures A/A0 = a p^b."""

from __future__ import annotations

from shoetrib.results.declared import fit_parameter, run_field, run_fit, run_scalar, summary_field, summary_fit
from shoetrib.results.kind_outputs import checks

MEAN_PRESSURE = run_scalar("mean_pressure", "Pa", "mean nominal pressure reached")
REAL_CONTACT_FRACTION = run_scalar("real_contact_fraction", "1", "real over nominal contact area A / A0")
MEAN_GAP = run_scalar("mean_gap", "m", "mean gap between the block's bottom and the floor")
KAPPA = run_scalar("kappa", "1", "Persson's small-load constant: (A / A0) / (p / (E* rms gradient))")
STEP_COUNT = run_scalar("step_count", "1", "dynamic-relaxation steps")
PRESSURE_MAP = run_field("pressure_map", "Pa", "contact pressure of every bottom face over one floor period "
                         "(x by y)")
PERIOD_X = fit_parameter("period_x", "m", "floor period along x")
PERIOD_Y = fit_parameter("period_y", "m", "floor period along y")
FLOOR_MAP = run_fit("floor_map", "@model: how the floor's height map was made", (PERIOD_X, PERIOD_Y))
NORMAL_FORCE = run_scalar("normal_force", "N", "normal force on the block")
CONTACT_AREA = run_scalar("contact_area", "m^2", "real contact area")

RUN = (
    *checks.surface_resolution(("floor_surface",), psd_units=("m^4",)),
    run_scalar("target_pressure", "Pa", "the nominal pressure asked for"),
    MEAN_PRESSURE,
    NORMAL_FORCE,
    run_scalar("nominal_area", "m^2", "the block's plan area (one floor period)"),
    CONTACT_AREA,
    REAL_CONTACT_FRACTION,
    run_scalar("contact_area_per_normal_force", "m^2/N", "real contact area over normal force"),
    MEAN_GAP,
    run_scalar("youngs_modulus", "Pa", "the elastic block's Young's modulus"),
    run_scalar("contact_modulus", "Pa", "E* = E / (1 - nu^2) of the block on the rigid floor"),
    run_scalar("floor_rms_gradient", "1", "rms |grad z| of the floor's bilinear map"),
    run_scalar("floor_rms_height", "m", "rms height of the floor map"),
    KAPPA,
    run_scalar("contact_penalty_scale", "1", "penalty scale the contact rule used"),
    run_scalar("contact_subdivisions", "1", "quadrature subdivisions of each contact facet"),
    run_scalar("element_count", "1", "elements of the block"),
    STEP_COUNT,
    run_scalar("force_balance_error", "1", "|contact force - target| / target at the end (convergence)"),
    run_scalar("relaxation_wall_time", "s", "wall-clock time of the relaxation"),
    run_field("face_pressure", "Pa", "contact pressure of every bottom face"),
    run_field("face_area", "m^2", "area of every bottom face"),
    run_field("face_centroid", "m", "centroid of every bottom face"),
    PRESSURE_MAP,
    run_field("floor_heights", "m", "the floor's height map as the mesh took it"),
    run_scalar("floor_spacing_x", "m", "sample spacing of the floor map along x"),
    run_scalar("floor_spacing_y", "m", "sample spacing of the floor map along y"),
    FLOOR_MAP,
    run_fit("contact_rule", "@model: the contact rule (facet or nodes)", (
        fit_parameter("penalty_scale", "1", "its penalty scale"),)),
)

SUMMARY_MEAN_PRESSURE = summary_field("mean_pressure", "Pa", "each run's mean pressure, ascending")
SUMMARY_REAL_CONTACT_FRACTION = summary_field("real_contact_fraction", "1", "A / A0 at each pressure")
SUMMARY_MEAN_GAP = summary_field("mean_gap", "m", "mean gap at each pressure")

SUMMARY = (
    SUMMARY_MEAN_PRESSURE,
    summary_field("normal_force", "N", "normal force at each pressure"),
    summary_field("contact_area", "m^2", "real contact area at each pressure"),
    SUMMARY_REAL_CONTACT_FRACTION, SUMMARY_MEAN_GAP,
    summary_field("kappa", "1", "Persson's kappa at each pressure"),
    summary_fit("contact_fraction_power_law", "A / A0 = a p^b, three pressures or more", (
        fit_parameter("a", "1/Pa^b", "prefactor"), fit_parameter("a_standard_error", "1/Pa^b", "its error"),
        fit_parameter("b", "1", "exponent"), fit_parameter("b_standard_error", "1", "its error"),
        fit_parameter("r_squared", "1", "coefficient of determination"))),
)

OUTPUTS = RUN + SUMMARY
