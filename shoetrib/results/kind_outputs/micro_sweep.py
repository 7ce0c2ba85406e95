"""The outputs of the micro-sweep study kind (shoetrib.studies.micro_sweep): per pressure the micro run's
COF_hyst, A_c/F_N and sigma_f with its energy balance and checks, and across pressures the fields and fits
the whole-shoe composition reads (shoetrib.multiscale.response).

A 2-D block (plane strain) writes forces, areas and energies per depth (N/m, m^2/m, J/m); a 3-D block
([block].model = "3d", shoetrib.studies.micro_contact.execute_sliding_3d) writes them whole (N, m^2, J).
"""

from __future__ import annotations

from shoetrib.results.declared import (fit_parameter, run_fit, run_scalar, run_series, summary_field, summary_fit)
from shoetrib.results.kind_outputs import checks

ENERGY_TERMS = ("external_work", "viscous_dissipation", "bulk_viscous_dissipation", "hourglass_energy", "free_energy",
                "contact_energy", "contact_discretisation_loss", "kinetic_energy")
"""The energy ledger's terms, each stored as `energy_<term>` at the end of the run."""

COF_HYSTERESIS = run_scalar("cof_hysteresis", "1", "hysteresis COF of the averaging window: F_T / F_N")
CONTACT_AREA_PER_NORMAL_FORCE = run_scalar("contact_area_per_normal_force", "m^2/N", "A_c / F_N over the window")
SHEAR_STRESS = run_scalar("shear_stress", "Pa", "friction shear stress sigma_f = F_T / A_c over the window")
MEAN_PRESSURE = run_scalar("mean_pressure", "Pa", "mean nominal pressure held over the window")
STEP_COUNT = run_scalar("step_count", "1", "explicit time steps")
CONTACT_ELEMENTS_PER_HALF_WIDTH_MIN = run_scalar(
    "contact_elements_per_half_width_min", "1", "2-D only: the fewest elements per contact half-width over the "
    "window's snapshots (each: edge-fitted contact length / 2 / patches, over the element size at the contact)")
CONTACT_ELEMENTS_PER_HALF_WIDTH_MEAN = run_scalar(
    "contact_elements_per_half_width_mean", "1", "2-D only: the window's mean of the elements per contact half-width")
CONTACT_PATCHES_MEAN = run_scalar("contact_patches_mean", "1", "2-D only: contact patches per snapshot, window mean")
CONTACT_RESOLVED = run_scalar("contact_resolved", "1", "2-D only: 1 when the mean elements per contact half-width "
                              "reach 5 (below it A_c is not converged to 2 % per mesh halving) or every node "
                              "is in contact; 0: the contact was under-resolved")

_SERIES = (("normal_force", "N/m", "normal contact force"), ("contact_force_x", "N/m", "tangential contact force"),
           ("contact_length", "m/m", "contact length (per unit length: the 2-D contact area per depth and width)"),
           ("kinetic_energy", "J/m", "kinetic energy"), ("free_energy", "J/m", "stored free energy"),
           ("external_work", "J/m", "work of the plate"), ("viscous_dissipation", "J/m", "material dissipation"),
           ("bulk_viscous_dissipation", "J/m", "bulk-viscosity dissipation"),
           ("hourglass_energy", "J/m", "hourglass-control energy"),
           ("plate_displacement_x", "m", "the top plate's sliding displacement"),
           ("plate_displacement_z", "m", "the top plate's normal displacement"))

SURFACE_RESOLVED, SURFACE_RESOLUTION_FIT, DISSIPATION_AUDIT = (checks.SURFACE_RESOLVED, checks.SURFACE_RESOLUTION_FIT,
                                                                checks.DISSIPATION_AUDIT)
SURFACE_RESOLUTION = checks.surface_resolution(("shoe_surface", "floor_surface"), psd_units=("m^3", "m^4"))
FLOOR_CUTOFF_WAVENUMBER = next(output for output in SURFACE_RESOLUTION
                               if output.name == "floor_surface_cutoff_wavenumber")
"""q_c (rad/m) of a floor the run low-pass filtered for its mesh; the sub-mesh terms start above it."""

RUN = (
    *checks.MATERIAL_BAND,
    *SURFACE_RESOLUTION,
    *checks.run_checks(work_units=("J/m", "J"), facet_areas=True),
    run_scalar("target_pressure", "Pa", "the nominal pressure asked for ([loading].pressure_kpa)"),
    run_scalar("block_length", "m", "block length (whole shoe periods when periodic)"),
    run_scalar("block_width", "m", "3-D only: block width across the sliding (whole floor periods)"),
    run_scalar("floor_period_scale", "1", "horizontal stretch of the floor to whole periods over the block"),
    COF_HYSTERESIS, CONTACT_AREA_PER_NORMAL_FORCE, SHEAR_STRESS, MEAN_PRESSURE,
    run_scalar("normal_force_per_depth", "N/m", "2-D only: normal force over the window, per depth"),
    run_scalar("tangential_force_per_depth", "N/m", "2-D only: tangential force over the window, per depth"),
    run_scalar("contact_area_per_depth", "m^2/m", "2-D only: contact area over the window, per depth"),
    run_scalar("normal_force", "N", "3-D only: normal force over the window"),
    run_scalar("tangential_force", "N", "3-D only: tangential force over the window"),
    run_scalar("contact_area", "m^2", "3-D only: real contact area over the window"),
    run_scalar("real_contact_fraction", "1", "real over nominal contact area"),
    run_scalar("time_step", "s", "explicit time step"),
    STEP_COUNT,
    CONTACT_ELEMENTS_PER_HALF_WIDTH_MIN, CONTACT_ELEMENTS_PER_HALF_WIDTH_MEAN, CONTACT_PATCHES_MEAN, CONTACT_RESOLVED,
    run_scalar("element_count", "1", "3-D only: elements of the block"),
    run_scalar("added_mass_fraction", "1", "mass added by mass scaling over the physical mass"),
    run_scalar("mass_scaling_mach", "1", "[solver].mass_scaling_mach (0: off)"),
    run_scalar("hourglass_shear_modulus", "Pa", "the shear modulus the hourglass stiffness scales on"),
    run_scalar("averaging_window_start", "s", "start of the averaging window"),
    run_scalar("averaging_window_end", "s", "end of the averaging window"),
    *(run_scalar(f"energy_{term}", "J/m", f"energy ledger at the end: {term.replace('_', ' ')} (J/m: 2-D, per "
                 "depth; J: 3-D)", other_units=("J",)) for term in ENERGY_TERMS),
    run_scalar("energy_closure_error", "1", "energy ledger's closure error relative to the external work"),
    run_scalar("kinetic_to_internal_ratio", "1", "2-D only: kinetic over internal energy"),
    *(run_series(name, unit, f"2-D only: {meaning} against time (per depth)") for name, unit, meaning in _SERIES),
    run_fit("floor_map", "3-D only: @model: how the floor's height map was made", (
        fit_parameter("period_x", "m", "floor period along the sliding"),
        fit_parameter("period_y", "m", "floor period across the sliding"))),
)

SUMMARY_MEAN_PRESSURE = summary_field("mean_pressure", "Pa", "each run's mean pressure, ascending")
SUMMARY_SHEAR_STRESS = summary_field("shear_stress", "Pa", "sigma_f at each pressure: the knots of the PCHIP "
                                     "interpolant sigma_f(p)")
SUMMARY_CONTACT_AREA_PER_NORMAL_FORCE = summary_field("contact_area_per_normal_force", "m^2/N", "A_c / F_N at each "
                                                      "pressure: the knots of its PCHIP interpolant")
SUMMARY_COF_HYSTERESIS = summary_field("cof_hysteresis", "1", "COF_hyst at each pressure")
COF_INF = fit_parameter("cof_inf", "1", "COF at high pressure")
COF_0 = fit_parameter("cof_0", "1", "COF at zero pressure")
BETA = fit_parameter("beta", "1/Pa", "decay rate")
COF_MICRO_R_SQUARED = fit_parameter("r_squared", "1", "coefficient of determination")
COF_MICRO = summary_fit("cof_micro", "COF_micro(p) = COF_inf + (COF_0 - COF_inf) exp(-beta p) (Eq. 4-7), four "
                        "pressures or more", (
    COF_INF, fit_parameter("cof_inf_standard_error", "1", "its error"),
    COF_0, fit_parameter("cof_0_standard_error", "1", "its error"),
    BETA, fit_parameter("beta_standard_error", "1/Pa", "its error"),
    COF_MICRO_R_SQUARED,
    fit_parameter("rms_residual", "1", "rms residual of the fit")))

SUMMARY = (
    SUMMARY_MEAN_PRESSURE,
    summary_field("surface_resolved", "1", "1 where the mesh resolved both surfaces, 0 where allowed unresolved"),
    SUMMARY_COF_HYSTERESIS, SUMMARY_CONTACT_AREA_PER_NORMAL_FORCE, SUMMARY_SHEAR_STRESS,
    summary_fit("shear_stress_interpolant", "@model: PCHIP through (mean_pressure, shear_stress); no extrapolation", (
        fit_parameter("pressure_min", "Pa", "lowest pressure run"),
        fit_parameter("pressure_max", "Pa", "highest pressure run"))),
    COF_MICRO,
)

OUTPUTS = RUN + SUMMARY
