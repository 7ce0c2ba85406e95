"""Micro sweep: the 2-D micro model at a list of nominal pressures for one material, shoe and floor
surface and speed; fits COF_micro(p) (Eq. 4-7) and interpolates sigma_f(p) and A_c/F_N(p) (Eq. 4-2/4-3).

Each pressure is one run (so a sweep resumes point by point and spreads over Dask workers); the
fits across pressures go to the results file's `/summary` once every point is stored.

The block is the dissertation's (0.415 x 0.275 mm) with the shoe surface as its bottom edge. With
periodic boundaries (the default) its length is rounded to a whole number of shoe-surface periods,
so the block repeats seamlessly; the floor is one period of the floor surface, repeated.
"""

from __future__ import annotations

import math

import numpy as np

from shoetrib.inputs.config import BOOLEAN, INTEGER, NUMBER, STRING, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError
from shoetrib.inputs.gait import SLIDING_SPEED_M_S, SPEED, TEMPERATURE
from shoetrib.inputs.option_table import option_fields, options_from_table
from shoetrib.micro.options import SolverOptions
from shoetrib.foundation.records import PluginKind, PresetKind, StudyKindRecord
from shoetrib.report.figures import micro_sweep_figures
from shoetrib.results.output import Fit, Quantity, RunOutput, Series
from shoetrib.results.kind_outputs import micro_sweep as declared_outputs

from .micro_block_surfaces import commensurate_length, profile_function, surface_period, surface_reports

# 16 levels from 20 to 1000 kPa, geometric: the dissertation used 15-21 levels per shoe-floor pair.
DEFAULT_PRESSURES_KPA = [round(float(p), 1) for p in np.geomspace(20.0, 1000.0, 16)]

MATERIAL = PluginTable(PluginKind.MATERIAL_LAW, selector="law", preset_kind=PresetKind.MATERIAL,
                       description="[material] with preset = <name> or law = <material law>")
SHOE_SURFACE = PluginTable(PluginKind.SURFACE, selector="surface", preset_kind=PresetKind.SURFACE,
                           description="[shoe_surface] with preset = <name> or surface = <generator>")
FLOOR_SURFACE = PluginTable(PluginKind.SURFACE, selector="surface", preset_kind=PresetKind.SURFACE,
                            description="[floor_surface] with preset = <name> or surface = <generator>")

LOADING = Table((
    Field("pressures_kpa", NUMBER, "mean nominal contact pressures, one run each", default=DEFAULT_PRESSURES_KPA,
          bounds=(0.1, 5000.0), is_list=True, unit="kPa"),
    SPEED.field(0.1, within=SLIDING_SPEED_M_S),
    Field("steady_skip_periods", NUMBER, "floor periods of sliding skipped as the transient", default=1.0,
          bounds=(0.0, 100.0)),
    Field("steady_skip_creep_times", NUMBER, "creep times of the material (mean relaxation time x G_0 / G_inf) of "
          "sliding skipped as the transient, when longer than the skipped periods", default=0.0, bounds=(0.0, 100.0)),
    Field("averaging_periods", INTEGER, "floor periods the steady averages span", default=1, bounds=(1, 100)),
    TEMPERATURE.field(20.0, description="rubber temperature: shifts a broadband material's relaxation times"),
), required=False, description="pressures and sliding (shoetrib.inputs.gait; the speed's default is the dissertation's "
   "micro runs' 0.1 m/s, not the shoe-cof gait's 0.3 m/s)")

BLOCK = Table((
    Field("length_um", NUMBER, "block length (rounded to whole shoe periods when periodic)", default=415.0,
          bounds=(1.0, 1e5), unit="um"),
    Field("height_um", NUMBER, "block height", default=275.0, bounds=(1.0, 1e5), unit="um"),
    Field("contact_element_um", NUMBER, "element size at the contact surface", default=10.0,
          bounds=(0.05, 1e4), unit="um"),
    Field("grading_ratio", NUMBER, "growth of element height away from the contact", default=1.25,
          bounds=(1.0, 2.0)),
    Field("periodic", BOOLEAN, "periodic boundaries in the sliding direction", default=True),
    Field("model", STRING, "2d (plane strain) or 3d (a block periodic in x and y sliding on the floor's height "
          "map; shoetrib.studies.micro_contact.execute_sliding_3d)", default="2d", choices=("2d", "3d")),
    Field("width_um", NUMBER, "3d: block width across the sliding, rounded to whole floor periods (0: one)",
          default=0.0, bounds=(0.0, 1e5), unit="um"),
    Field("floor_edges", STRING, "3d: how a measured floor map's edges become periodic", default="mirror",
          choices=("periodic", "mirror", "window")),
), required=False, description="the rubber block and its mesh")

# The SolverOptions fields the [solver] table offers (those with option metadata): their keys, defaults and
# bounds come from the fields; the table adds the settings a study derives options from.
_OPTION_FIELDS = {f.key: f for f in option_fields(SolverOptions)}

SOLVER = Table((
    _OPTION_FIELDS["time_step_safety"],
    _OPTION_FIELDS["mass_scaling_time_step_s"],
    Field("mass_scaling_mach", NUMBER, "mass scaling from the speed: raise the density of the smallest elements "
          "until the sliding speed is this fraction of their shear wave speed on the long-term modulus "
          "(shoetrib.micro.mass_scaling; inertia enters as its square; 0: off)", default=0.0, bounds=(0.0, 0.3)),
    _OPTION_FIELDS["bulk_viscosity"],
    _OPTION_FIELDS["bulk_viscosity_linear"],
    _OPTION_FIELDS["bulk_viscosity_quadratic"],
    _OPTION_FIELDS["hourglass_coefficient"],
    Field("hourglass_modulus", STRING, "the shear modulus the hourglass stiffness scales on: 'run-duration' (G(t) "
          "at the run's duration, what its slow motions see; 2-D) or 'instantaneous' (G0, a viscoelastic law's "
          "glassy one; the 3-D model's)", default="run-duration", choices=("instantaneous", "run-duration")),
    _OPTION_FIELDS["contact_penalty_scale"],
    _OPTION_FIELDS["contact_rule"],
    Field("floor_corner_contact", BOOLEAN, "replaced by contact_rule; refused when given", default=None),
), required=False, description="numerical settings of the explicit solver")


def expand(sections: dict, registry) -> list[dict]:
    loading = sections["loading"]
    block = sections["block"]
    if sections["solver"].get("floor_corner_contact") is not None:
        raise InputError("floor_corner_contact was replaced by contact_rule: 'facet' (the default) or 'nodes' "
                         "(nodes-only contact, the old floor_corner_contact = false)", key="solver.floor_corner_contact",
                         value=sections["solver"]["floor_corner_contact"],
                         valid="remove it; set contact_rule = 'facet' or 'nodes'")
    solver = sections["solver"]
    if solver.get("mass_scaling_mach") and solver.get("mass_scaling_time_step_s"):
        raise InputError("give one mass scaling: a target time step or a Mach number", key="solver.mass_scaling_mach",
                         value=solver["mass_scaling_mach"],
                         valid="mass_scaling_mach = 0 or mass_scaling_time_step_s = 0")
    if block["contact_element_um"] * 4 > block["height_um"]:
        raise InputError("the contact element is too large for the block height", key="block.contact_element_um",
                         value=block["contact_element_um"], valid=f"<= height_um / 4 = {block['height_um'] / 4:g}")
    runs = []
    for pressure in loading["pressures_kpa"]:
        run = {k: v for k, v in sections.items()}
        run["loading"] = {**{k: v for k, v in loading.items() if k != "pressures_kpa"}, "pressure_kpa": pressure}
        runs.append(run)
    check_surfaces_resolved(runs, registry)  # before any compute: refuse a mesh that does not resolve its surfaces
    return runs


def check_surfaces_resolved(runs: list[dict], registry, *, element_key: str = "block.contact_element_um") -> bool:
    """Refuse (exit 2) a sweep whose mesh does not resolve a surface not marked allow_unresolved;
    return whether every run resolves both surfaces (False: allowed unresolved, to be flagged).

    Each run needs the material, shoe_surface and floor_surface tables (all runs share them),
    block.contact_element_um and loading.pressure_kpa; `element_key` is the key a refusal names."""
    from shoetrib.inputs.config import build_plugin
    from shoetrib.micro.resolution import require_resolved

    tables = {"material": MATERIAL, "shoe_surface": SHOE_SURFACE, "floor_surface": FLOOR_SURFACE}
    built = {name: build_plugin(registry, spec.kind, spec.selector, runs[0][name], where=name)
             for name, spec in tables.items()}
    resolved = True
    for run in runs:
        reports = surface_reports(run, built["material"], built["shoe_surface"], built["floor_surface"])
        require_resolved(reports, element_key=element_key, element_value_um=run["block"]["contact_element_um"])
        resolved = resolved and all(report.resolved for report in reports)
    return resolved


def check_sub_sweeps_resolved(sections: dict, registry) -> bool:
    """The resolution check of the micro sweeps a whole-shoe or wear study will run, before any compute:
    its material, shoe_surface and floor_surface tables at [micro]'s element size and pressures.
    Returns whether they resolve (False: allowed unresolved, so the study flags its results)."""
    micro = sections["micro"]
    return check_surfaces_resolved([{"material": sections["material"], "shoe_surface": sections["shoe_surface"],
                              "floor_surface": sections["floor_surface"],
                              "block": {"contact_element_um": micro["contact_element_um"]},
                              "loading": {"pressure_kpa": pressure}} for pressure in micro["pressures_kpa"]],
                            registry, element_key="micro.contact_element_um")


def build_problem(run_config: dict, context):
    """The mesh, material and floor of one run (shared by the study and the benchmarks)."""
    from shoetrib.micro import floor_from_function, graded_lines, structured_block_mesh

    material = context.plugin("material", run_config)
    shoe = context.plugin("shoe_surface", run_config)
    floor_surface = context.plugin("floor_surface", run_config)
    shoe, floor_surface = (report.surface for report in surface_reports(run_config, material, shoe, floor_surface))
    block = run_config["block"]
    element = block["contact_element_um"] * 1e-6
    floor_period = surface_period(floor_surface, "floor_surface")
    # A flat shoe repeats with any period: it takes the floor's, so the floor is never stretched.
    shoe_period = floor_period if getattr(shoe, "any_period", False) else surface_period(shoe, "shoe_surface")
    length = block["length_um"] * 1e-6
    floor_scale = 1.0
    if block["periodic"]:
        length, floor_scale = commensurate_length(length, shoe_period, floor_period)
    columns = max(4, int(math.ceil(length / element)))
    samples = max(256, int(math.ceil(floor_period / (element / 8.0))))
    floor_height = profile_function(floor_surface, floor_period, floor_period / samples)
    floor = floor_from_function(lambda x: floor_height(x / floor_scale), floor_period * floor_scale, samples)
    x_lines = np.linspace(0.0, length, columns + 1)
    shoe_height = profile_function(shoe, shoe_period, element / 8.0)
    # The shoe's asperities point down at the floor: its profile is mirrored onto the block's bottom,
    # and the block starts a tenth of an element above the highest floor peak, out of contact.
    deepest = float(np.max(shoe_height(np.linspace(0.0, shoe_period, 2048))))
    bottom = floor.peak + deepest + 0.1 * element
    z_lines = graded_lines(block["height_um"] * 1e-6, element, block["grading_ratio"], start=bottom)
    mesh = structured_block_mesh(x_lines, z_lines, bottom_profile=lambda x: -shoe_height(x),
                                 periodic=block["periodic"])
    # A broadband law at the run's temperature, cut to the frequencies this run excites (<= 8 arms)
    from shoetrib.materials.material_band import micro_run_material

    material = micro_run_material(material, run_config, floor_period * floor_scale, element, device=context.device)
    return mesh, material, floor, floor_scale


def solver_options(run_config: dict, problem=None):
    """The run's SolverOptions. Two settings need `problem`, the run's (mesh, band-cut material, floor):
    the hourglass modulus at the run's duration and the mass-scaling step of [solver].mass_scaling_mach;
    without it (the table's own values only) they are left at the model's defaults."""
    from dataclasses import replace

    solver = run_config["solver"]
    options = SolverOptions(**options_from_table(SolverOptions, solver))
    if problem is None:
        return options
    mesh, material, floor = problem
    if solver["hourglass_modulus"] == "run-duration":
        from shoetrib.materials.material_band import run_duration_shear_modulus

        options = replace(options, hourglass_shear_modulus=run_duration_shear_modulus(run_config, material, floor.period))
    if solver.get("mass_scaling_mach"):
        from shoetrib.micro.mass_scaling import mach_limited_time_step

        options = replace(options, mass_scaling_time_step=mach_limited_time_step(
            mesh, material, floor, run_config["loading"]["speed_m_s"], solver["mass_scaling_mach"], options))
    return options


def execute(run_config: dict, context) -> RunOutput:
    from shoetrib.micro.driver import run_micro_2d

    if run_config["block"]["model"] == "3d":
        from shoetrib.studies.micro_contact import execute_sliding_3d

        return execute_sliding_3d(run_config, context)

    mesh, material, floor, floor_scale = build_problem(run_config, context)
    loading = run_config["loading"]
    options = solver_options(run_config, (mesh, material, floor))
    result = run_micro_2d(mesh, material, floor, pressure=loading["pressure_kpa"] * 1e3,
                          sliding_speed=loading["speed_m_s"], steady_skip_periods=loading["steady_skip_periods"],
                          steady_skip_creep_times=loading["steady_skip_creep_times"],
                          averaging_periods=loading["averaging_periods"], options=options,
                          device=context.device)
    output = RunOutput()
    from shoetrib.materials.material_band import store_material_band

    store_material_band(output, material)
    from shoetrib.micro.resolution import store_resolution

    store_resolution(output, surface_reports(run_config, material, context.plugin("shoe_surface", run_config),
                                             context.plugin("floor_surface", run_config)))
    from shoetrib.micro.audit import store_run_checks

    store_run_checks(output, result)
    output.scalar("target_pressure", loading["pressure_kpa"] * 1e3, "Pa")
    output.scalar("block_length", mesh.width, "m")
    output.scalar("floor_period_scale", floor_scale, "1")
    output.scalar("cof_hysteresis", result.coefficient_of_friction, "1")
    output.scalar("contact_area_per_normal_force", result.contact_area_per_normal_force, "m^2/N")
    output.scalar("shear_stress", result.shear_stress, "Pa")
    output.scalar("mean_pressure", result.mean_pressure, "Pa")
    output.scalar("normal_force_per_depth", result.normal_force, "N/m")
    output.scalar("tangential_force_per_depth", result.tangential_force, "N/m")
    output.scalar("contact_area_per_depth", result.contact_area, "m^2/m")
    output.scalar("real_contact_fraction", result.contact_area / result.nominal_area, "1")
    output.scalar("time_step", result.time_step, "s")
    output.scalar("step_count", result.step_count, "1")
    output.scalar("contact_elements_per_half_width_min", result.contact_elements_per_half_width_min, "1")
    output.scalar("contact_elements_per_half_width_mean", result.contact_elements_per_half_width_mean, "1")
    output.scalar("contact_patches_mean", result.contact_patches_mean, "1")
    output.scalar("contact_resolved", float(result.contact_resolved), "1")
    output.scalar("added_mass_fraction", result.added_mass_fraction, "1")
    output.scalar("mass_scaling_mach", run_config["solver"].get("mass_scaling_mach") or 0.0, "1")
    output.scalar("hourglass_shear_modulus", options.hourglass_shear_modulus or material.instantaneous_shear_modulus,
                  "Pa")
    output.scalar("averaging_window_start", result.window[0], "s")
    output.scalar("averaging_window_end", result.window[1], "s")
    energy = result.energy
    for name in ("external_work", "viscous_dissipation", "bulk_viscous_dissipation", "hourglass_energy",
                 "free_energy", "contact_energy", "contact_discretisation_loss", "kinetic_energy"):
        output.scalar(f"energy_{name}", getattr(energy, name), "J/m")
    output.scalar("energy_closure_error", energy.closure_error, "1")
    output.scalar("kinetic_to_internal_ratio", energy.kinetic_to_internal_ratio, "1")
    series = result.series
    time = series["time"]
    for name, unit in (("normal_force", "N/m"), ("contact_force_x", "N/m"), ("contact_length", "m/m"),
                       ("kinetic_energy", "J/m"), ("free_energy", "J/m"), ("external_work", "J/m"),
                       ("viscous_dissipation", "J/m"), ("bulk_viscous_dissipation", "J/m"),
                       ("hourglass_energy", "J/m"), ("plate_displacement_x", "m"), ("plate_displacement_z", "m")):
        output.series[name] = Series(time=time, value=series[name], unit=unit,
                                     step=series["step"].astype(np.int64))
    return output


def summarize(runs, study) -> RunOutput:
    from shoetrib.foundation.fits import fit_exponential_decay

    pressure = np.array([run.scalar(declared_outputs.MEAN_PRESSURE.name) for run in runs])
    order = np.argsort(pressure)
    pressure = pressure[order]
    cof = np.array([run.scalar(declared_outputs.COF_HYSTERESIS.name) for run in runs])[order]
    area_per_force_name = declared_outputs.CONTACT_AREA_PER_NORMAL_FORCE.name
    area_per_force = np.array([run.scalar(area_per_force_name) for run in runs])[order]
    shear = np.array([run.scalar(declared_outputs.SHEAR_STRESS.name) for run in runs])[order]
    # 1 where the mesh resolved both surfaces (shoetrib.micro.resolution), 0 where allowed unresolved.
    resolved_name = declared_outputs.SURFACE_RESOLVED.name
    resolved = np.array([run.scalars.get(resolved_name, (np.nan, "1"))[0] for run in runs])[order]
    output = RunOutput()
    output.field("mean_pressure", pressure, "Pa")
    output.field("surface_resolved", resolved, "1")
    output.field("cof_hysteresis", cof, "1")
    output.field("contact_area_per_normal_force", area_per_force, "m^2/N")
    output.field("shear_stress", shear, "Pa")
    # Shape-preserving (PCHIP) interpolants: their knots are these fields; rebuild them with
    # scipy.interpolate.PchipInterpolator(mean_pressure, shear_stress) and likewise for A_c/F_N.
    output.fits["shear_stress_interpolant"] = Fit(
        model="PCHIP through (mean_pressure, shear_stress); no extrapolation outside the pressures run",
        parameters={"pressure_min": Quantity(pressure[0], "Pa"), "pressure_max": Quantity(pressure[-1], "Pa")})
    if len(pressure) >= 4:
        fit = fit_exponential_decay(pressure, cof, model="COF_micro(p) = COF_inf + (COF_0 - COF_inf) exp(-beta p)")
        output.fits["cof_micro"] = Fit(model=fit.model, parameters={
            "cof_inf": Quantity(fit.value("value_inf"), "1"),
            "cof_inf_standard_error": Quantity(fit.error("value_inf"), "1"),
            "cof_0": Quantity(fit.value("value_0"), "1"),
            "cof_0_standard_error": Quantity(fit.error("value_0"), "1"),
            "beta": Quantity(fit.value("rate"), "1/Pa"),
            "beta_standard_error": Quantity(fit.error("rate"), "1/Pa"),
            "r_squared": Quantity(fit.r_squared, "1"),
            "rms_residual": Quantity(fit.rms_residual, "1"),
        })
    return output


def headline(run) -> str:
    """One printed line per pressure: COF_hyst, A_c/F_N, whether the mesh resolved the surfaces, whether it
    resolved the contact (2-D: said only when it did not), and the dissipation audit's verdict (physical,
    or why not)."""
    resolution = run.fits.get(declared_outputs.SURFACE_RESOLUTION_FIT, {}).get("model", "resolution not checked")
    audit = run.fits.get(declared_outputs.DISSIPATION_AUDIT.name, {}).get("model", "no dissipation audit")
    cof = run.scalar(declared_outputs.COF_HYSTERESIS.name)
    area_per_force = run.scalar(declared_outputs.CONTACT_AREA_PER_NORMAL_FORCE.name)
    return (f"{run.config['loading']['pressure_kpa']:g} kPa: COF_hyst {cof:.4f}, "
            f"A_c/F_N {area_per_force:.4g} m^2/N; surfaces {resolution}; {contact_resolution_note(run)}"
            f"{audit}")


def contact_resolution_note(run) -> str:
    """'contact N elements per half-width (< 5: A_c not converged); ' for a run whose contact the mesh
    under-resolved; '' for a resolved one, a 3-D run and a run stored before the check existed."""
    from shoetrib.micro.resolution import RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH

    if run.scalars.get(declared_outputs.CONTACT_RESOLVED.name, (1.0, "1"))[0] == 1.0:
        return ""
    elements = run.scalar(declared_outputs.CONTACT_ELEMENTS_PER_HALF_WIDTH_MEAN.name)
    return (f"contact {elements:.1f} elements per half-width (< {RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH:g}: "
            "A_c not converged); ")



def sub_study_config(*, material: dict, shoe_surface: dict, floor_surface: dict, pressures_kpa, speed_m_s: float,
                     contact_element_um: float, temperature_c: float | None = None, height_um: float | None = None,
                     length_um: float | None = None, steady_skip_creep_times: float | None = None,
                     solver: dict | None = None) -> dict:
    """A micro sweep as another kind's sub-study (the record's `sub_study`): the plugin tables as resolved,
    the loading and the block. A setting left at None, the table's default temperature and an empty solver
    table are not written, so the sub-study's config hash (its cache name) is that of a study file that
    leaves them out, and sweeps cached before a setting existed are still found."""
    loading = {"pressures_kpa": pressures_kpa, "speed_m_s": speed_m_s}
    if temperature_c is not None and temperature_c != LOADING.field("temperature_c").default:
        loading["temperature_c"] = temperature_c
    if steady_skip_creep_times is not None:
        loading["steady_skip_creep_times"] = steady_skip_creep_times
    block = {"contact_element_um": contact_element_um}
    block.update({key: value for key, value in (("height_um", height_um), ("length_um", length_um)) if value is not None})
    config = {"study": {"kind": "micro-sweep", "name": "micro-sweep"}, "material": material,
              "shoe_surface": shoe_surface, "floor_surface": floor_surface, "loading": loading, "block": block}
    if solver:
        config["solver"] = dict(solver)
    return config

MICRO_SWEEP_STUDY = StudyKindRecord(
    name="micro-sweep",
    description="2-D explicit micro model of a rubber block sliding on a rigid rough floor at a list of "
                "pressures: COF_hyst, A_c/F_N and sigma_f per pressure, with the COF_micro(p) fit",
    schema={"material": MATERIAL, "shoe_surface": SHOE_SURFACE, "floor_surface": FLOOR_SURFACE,
            "loading": LOADING, "block": BLOCK, "solver": SOLVER},
    expand=expand,
    execute=execute,
    summarize=summarize,
    headline=headline,
    figures=micro_sweep_figures,
    sub_study=sub_study_config,
    outputs=declared_outputs.OUTPUTS,
)
