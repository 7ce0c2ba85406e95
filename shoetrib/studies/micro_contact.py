"""Micro contact: a rubber block pressed frictionlessly onto a rigid rough floor (a 3-D height map) at a list
of mean nominal pressures; per pressure the real contact area, the contact pressure distribution and the
mean gap, and across pressures the area against load.

The floor comes from any surface plugin: a measured map is taken as the instrument wrote it (no
trimming; its edges made periodic as [floor].edges states), a generated surface is sampled over one
period (shoetrib.solid3d.floor.height_map_from_surface). The block is one period of the floor,
periodic in x and y, its top bonded to the rigid last, its bottom flat. The contact is the facet rule
of the 3-D solver (kernels.contact3d). The answer is quasi-static, so the block is elastic with the
material's relaxed (long-term) modulus by default, or its instantaneous one on request. Each
pressure is one run, relaxed from rest (so a study resumes point by point).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from shoetrib.inputs.config import NUMBER, STRING, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.records import PluginKind, PresetKind, StudyKindRecord
from shoetrib.inputs.option_table import option_fields, options_from_table
from shoetrib.micro.options import SolverOptions
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.results.output import Fit, Quantity, RunOutput
from shoetrib.results.kind_outputs import micro_contact as declared_outputs

MATERIAL = PluginTable(PluginKind.MATERIAL_LAW, selector="law", preset_kind=PresetKind.MATERIAL,
                       description="[material] with preset = <name> or law = <material law>")
FLOOR_SURFACE = PluginTable(PluginKind.SURFACE, selector="surface", preset_kind=PresetKind.SURFACE,
                            description="[floor_surface] with preset = <name> or surface = <generator> (e.g. "
                                        "measured with path = <topography file>)")

LOADING = Table((
    Field("pressures_kpa", NUMBER, "mean nominal contact pressures, one run each", default=[20.0, 50.0, 100.0],
          bounds=(0.01, 5000.0), is_list=True, unit="kPa"),
    Field("modulus", STRING, "the material's shear modulus the elastic block takes: relaxed (long-term), "
          "instantaneous, or at-contact-time (G(t) at contact_time_s, the load's dwell time)", default="relaxed",
          choices=("relaxed", "instantaneous", "at-contact-time")),
    Field("contact_time_s", NUMBER, "dwell time of the load, for modulus = at-contact-time", default=1.0,
          bounds=(1e-9, 1e9), unit="s"),
), required=False, description="the pressures")

FLOOR = Table((
    Field("edges", STRING, "how a measured map's edges become periodic: periodic (the map is one period), "
          "mirror (tiled with its mirror images) or window (faded to its mean plane over 10 % of each side)",
          default="mirror", choices=("periodic", "mirror", "window")),
    Field("map_spacing_um", NUMBER, "sample spacing of a generated surface without exact periodic samples "
          "(0: half the contact element)", default=0.0, bounds=(0.0, 1e4), unit="um"),
), required=False, description="how the floor's height map is made")

BLOCK = Table((
    Field("height_um", NUMBER, "block height (0: half the floor period)", default=0.0, bounds=(0.0, 1e5),
          unit="um"),
    Field("contact_element_um", NUMBER, "element size in plan at the contact (0: the floor map's spacing)",
          default=0.0, bounds=(0.0, 1e4), unit="um"),
    Field("grading_ratio", NUMBER, "growth of element height away from the contact", default=1.3,
          bounds=(1.0, 2.0)),
), required=False, description="the periodic rubber block and its mesh")

SOLVER = Table((
    # The Solid3DOptions fields with option metadata: their keys, defaults and bounds come from the fields.
    *option_fields(Solid3DOptions, ("contact_rule", "contact_penalty_scale", "hourglass_coefficient")),
    Field("max_steps", NUMBER, "dynamic-relaxation steps allowed per pressure", default=200_000.0,
          bounds=(1000.0, 1e7)),
), required=False, description="numerical settings of the 3-D explicit solver")

MAX_ELEMENTS = 2_000_000


def block_shear_modulus(material, loading: dict) -> float:
    """Pa: the shear modulus of the elastic block by [loading].modulus. A held load on a viscoelastic body
    sees about G(t) at its dwell time t (the correspondence principle with the creep compliance
    approximated by 1 / G(t)); relaxed is t -> infinity, instantaneous t = 0."""
    modulus = loading["modulus"]
    if modulus == "instantaneous":
        return float(material.instantaneous_shear_modulus)
    if modulus == "at-contact-time":
        return float(np.asarray(material.relaxation_modulus(np.array([loading["contact_time_s"]])))[0])
    return float(getattr(material, "long_term_shear_modulus", material.instantaneous_shear_modulus))


def elastic_block(material, loading: dict, registry):
    """The elastic block: the law's shear modulus by [loading].modulus, its Poisson ratio and density."""
    shear = block_shear_modulus(material, loading)
    nu = material.poisson_ratio
    record = registry.get(PluginKind.MATERIAL_LAW, "elastic")
    return record.factory(youngs_modulus=2.0 * shear * (1.0 + nu), poisson_ratio=nu, density=material.density)


def floor_resolution(run_config: dict, surface, floor, element: float, registry):
    """The resolution check of the sampled floor at the contact element (shoetrib.micro.resolution):
    (floor the mesh takes, report). A spectral floor finer than 10 elements per wavelength is low-pass
    filtered on its samples; a single asperity is checked at every pressure. Refused (exit 2) unless
    resolved or allow_unresolved."""
    from shoetrib.micro.resolution import check_height_map, require_resolved
    from shoetrib.contracts.surface import HertzLoad
    from shoetrib.solid3d.floor import HeightMapFloor

    loads = [None]
    if hasattr(surface, "posedness_issues"):
        from shoetrib.inputs.config import build_plugin

        material = build_plugin(registry, MATERIAL.kind, MATERIAL.selector, run_config["material"], where="material")
        loading = run_config["loading"]
        modulus = 2.0 * block_shear_modulus(material, loading) / (1.0 - material.poisson_ratio)  # E* of the block
        loads = [HertzLoad(p * 1e3, modulus, modulus, sliding=False)
                 for p in loading.get("pressures_kpa") or [loading["pressure_kpa"]]]
    for load in loads:
        heights, report = check_height_map(surface, floor.heights, floor.spacing_x, floor.spacing_y, element,
                                           where="floor_surface", load=load)
        require_resolved([report], element_key="block.contact_element_um",
                         element_value_um=float(f"{element * 1e6:.6g}"))
    if report.filtered:
        floor = HeightMapFloor(heights, floor.spacing_x, floor.spacing_y)
    return floor, report


def floor_and_mesh_sizes(run_config: dict, surface, registry):
    """(floor, the floor rule's sentence, element size m, block height m, the resolution report),
    checked before any compute."""
    from shoetrib.solid3d.floor import height_map_from_surface

    floor_table, block = run_config["floor"], run_config["block"]
    spacing = floor_table["map_spacing_um"] * 1e-6 or (0.5 * block["contact_element_um"] * 1e-6) or None
    period = getattr(surface, "period_m", None)
    if spacing is None and period and not hasattr(surface, "periodic_map_samples") \
            and getattr(surface, "topography", None) is None:
        spacing = period / 64.0
    floor, rule = height_map_from_surface(surface, edges=floor_table["edges"], spacing_m=spacing,
                                          where="floor_surface")
    element = block["contact_element_um"] * 1e-6 or min(floor.spacing_x, floor.spacing_y)
    floor, resolution = floor_resolution(run_config, surface, floor, element, registry)
    if resolution.filtered:
        removed = resolution.removed
        rule += (f"; low-pass filtered at {removed.cutoff_wavelength_m * 1e6:.4g} um for the mesh (removed rms "
                 f"height {removed.removed_rms_height_m * 1e6:.3g} um, rms gradient {removed.removed_rms_gradient:.3g})")
    height = block["height_um"] * 1e-6 or 0.5 * max(floor.period_x, floor.period_y)
    columns = (round(floor.period_x / element), round(floor.period_y / element))
    if min(columns) < 2:
        raise InputError("the contact element is larger than half the floor period", key="block.contact_element_um",
                         value=block["contact_element_um"],
                         valid=f"<= {0.5e6 * min(floor.period_x, floor.period_y):.4g} um")
    if element > 16.0 * min(floor.spacing_x, floor.spacing_y):
        raise InputError("the contact element spans more than 16 floor samples: the mesh cannot follow the map",
                         key="block.contact_element_um", value=block["contact_element_um"],
                         valid=f"<= {16e6 * min(floor.spacing_x, floor.spacing_y):.4g} um, or resample the map")
    if height < 4.0 * element:
        raise InputError("the block is too thin for its contact element", key="block.height_um",
                         value=block["height_um"], valid=f">= 4 contact elements = {4e6 * element:.4g} um")
    layers = max(1.0, math.log(height / element) / math.log(max(block["grading_ratio"], 1.0 + 1e-9)))
    if columns[0] * columns[1] * layers > MAX_ELEMENTS:
        raise InputError("the mesh would be too large", key="block.contact_element_um",
                         value=block["contact_element_um"],
                         valid=f"about {MAX_ELEMENTS} elements at most: a coarser element or a smaller map")
    return floor, rule, element, height, resolution


def expand(sections: dict, registry) -> list[dict]:
    from shoetrib.inputs.config import build_plugin

    # Build the floor once here: a map that cannot be meshed is refused before any run computes.
    surface = build_plugin(registry, FLOOR_SURFACE.kind, FLOOR_SURFACE.selector, sections["floor_surface"],
                           where="floor_surface")
    floor_and_mesh_sizes(sections, surface, registry)
    material = build_plugin(registry, MATERIAL.kind, MATERIAL.selector, sections["material"], where="material")
    if not block_shear_modulus(material, sections["loading"]) > 0.0:
        raise InputError("the material has no relaxed shear modulus (its long-term modulus is zero): it flows "
                         "under a held load", key="loading.modulus", value=sections["loading"]["modulus"],
                         valid="instantaneous, or at-contact-time with contact_time_s")
    runs = []
    for pressure in sections["loading"]["pressures_kpa"]:
        run = dict(sections)
        run["loading"] = {**{k: v for k, v in sections["loading"].items() if k != "pressures_kpa"},
                          "pressure_kpa": pressure}
        runs.append(run)
    return runs


def build_solver(run_config: dict, context):
    """The 3-D solver of one run: elastic block over one period of the floor."""
    from shoetrib.solid3d.micro import NORMAL_CONTACT, periodic_block_on_floor
    from shoetrib.solid3d.solver import SolidSolver3D

    material = elastic_block(context.plugin("material", run_config), run_config["loading"], context.registry)
    floor, rule, element, height, resolution = floor_and_mesh_sizes(
        run_config, context.plugin("floor_surface", run_config), context.registry)
    mesh = periodic_block_on_floor(floor, element_m=element, height_m=height,
                                   grading_ratio=run_config["block"]["grading_ratio"])
    solver_table = run_config["solver"]
    options = Solid3DOptions(mass_scaling_quantile=0.5, **options_from_table(Solid3DOptions, solver_table))
    relaxation = dataclasses.replace(NORMAL_CONTACT, solver=options, max_steps=int(solver_table["max_steps"]))
    solver = SolidSolver3D(mesh, material, floor, options=options, device=context.device)
    return solver, relaxation, material, floor, rule, resolution


def rms_gradient(floor) -> float:
    """rms |grad z_f| of the bilinear map (its cell-edge slopes), 1."""
    h = floor.heights
    slope_x = (np.roll(h, -1, axis=0) - h) / floor.spacing_x
    slope_y = (np.roll(h, -1, axis=1) - h) / floor.spacing_y
    return float(np.sqrt(np.mean(slope_x ** 2) + np.mean(slope_y ** 2)))


def execute(run_config: dict, context) -> RunOutput:
    from shoetrib.solid3d.micro import normal_contact_3d

    solver, relaxation, material, floor, rule, resolution = build_solver(run_config, context)
    pressure = run_config["loading"]["pressure_kpa"] * 1e3
    result = normal_contact_3d(solver, pressure, relaxation=relaxation)
    contact_modulus = material.youngs_modulus_instantaneous / (1.0 - material.poisson_ratio ** 2)
    gradient = rms_gradient(floor)
    model = solver.model
    output = RunOutput()
    from shoetrib.micro.resolution import store_resolution

    store_resolution(output, [resolution])
    output.scalar("target_pressure", pressure, "Pa")
    output.scalar("mean_pressure", result.mean_pressure_pa, "Pa")
    output.scalar("normal_force", result.normal_force_n, "N")
    output.scalar("nominal_area", result.nominal_area_m2, "m^2")
    output.scalar("contact_area", result.contact_area_m2, "m^2")
    output.scalar("real_contact_fraction", result.contact_fraction, "1")
    output.scalar("contact_area_per_normal_force", result.contact_area_m2 / result.normal_force_n, "m^2/N")
    output.scalar("mean_gap", result.mean_gap_m, "m")
    output.scalar("youngs_modulus", material.youngs_modulus_instantaneous, "Pa")
    output.scalar("contact_modulus", contact_modulus, "Pa")
    output.scalar("floor_rms_gradient", gradient, "1")
    output.scalar("floor_rms_height", float(np.std(floor.heights)), "m")
    # Persson's small-load constant: A / A0 = kappa p / (E* rms gradient), kappa near 2 for small loads.
    output.scalar("kappa", result.contact_fraction / (result.mean_pressure_pa / (contact_modulus * gradient)), "1")
    output.scalar("contact_penalty_scale", solver.options.penalty_scale(model.contact_rule == "facet"), "1")
    output.scalar("contact_subdivisions", model.contact_subdivisions, "1")
    output.scalar("element_count", model.element_count, "1")
    output.scalar("step_count", result.relaxation.step_count, "1")
    output.scalar("force_balance_error", result.relaxation.force_balance_error, "1")
    output.scalar("relaxation_wall_time", result.relaxation.wall_time_s, "s")
    output.field("face_pressure", result.face_pressure_pa, "Pa")
    output.field("face_area", result.face_area_m2, "m^2")
    output.field("face_centroid", result.face_centroid_m, "m")
    output.field("pressure_map", result.pressure_map_pa, "Pa")
    output.field("floor_heights", floor.heights, "m")
    output.scalar("floor_spacing_x", floor.spacing_x, "m")
    output.scalar("floor_spacing_y", floor.spacing_y, "m")
    output.fits["floor_map"] = Fit(model=rule, parameters={
        "period_x": Quantity(floor.period_x, "m"), "period_y": Quantity(floor.period_y, "m")})
    output.fits["contact_rule"] = Fit(model=model.contact_rule, parameters={
        "penalty_scale": Quantity(solver.options.penalty_scale(model.contact_rule == "facet"), "1")})
    return output


def summarize(runs, study) -> RunOutput:
    """Across the pressures: area, mean gap and load, and A/A0 = a p^b where three or more loads were run."""
    from shoetrib.foundation.fits import fit_power_law

    order = np.argsort([run.scalar(declared_outputs.MEAN_PRESSURE.name) for run in runs])
    runs = [runs[i] for i in order]
    pressure = np.array([run.scalar(declared_outputs.MEAN_PRESSURE.name) for run in runs])
    fraction = np.array([run.scalar(declared_outputs.REAL_CONTACT_FRACTION.name) for run in runs])
    output = RunOutput()
    output.field("mean_pressure", pressure, "Pa")
    output.field("normal_force", np.array([run.scalar(declared_outputs.NORMAL_FORCE.name) for run in runs]), "N")
    output.field("contact_area", np.array([run.scalar(declared_outputs.CONTACT_AREA.name) for run in runs]), "m^2")
    output.field("real_contact_fraction", fraction, "1")
    output.field("mean_gap", np.array([run.scalar(declared_outputs.MEAN_GAP.name) for run in runs]), "m")
    output.field("kappa", np.array([run.scalar(declared_outputs.KAPPA.name) for run in runs]), "1")
    if len(np.unique(pressure)) >= 3 and np.all(fraction > 0.0):
        fit = fit_power_law(pressure, fraction, model="A / A0 = a p^b")
        output.fits["contact_fraction_power_law"] = Fit(model=fit.model, parameters={
            "a": Quantity(fit.value("a"), "1/Pa^b"), "a_standard_error": Quantity(fit.error("a"), "1/Pa^b"),
            "b": Quantity(fit.value("b"), "1"), "b_standard_error": Quantity(fit.error("b"), "1"),
            "r_squared": Quantity(fit.r_squared, "1")})
    return output


def headline(run) -> str:
    """One printed line per pressure: real contact fraction, mean gap, Persson's kappa."""
    fraction, gap = run.scalar(declared_outputs.REAL_CONTACT_FRACTION.name), run.scalar(declared_outputs.MEAN_GAP.name)
    kappa, steps = run.scalar(declared_outputs.KAPPA.name), run.scalar(declared_outputs.STEP_COUNT.name)
    return (f"{run.config['loading']['pressure_kpa']:g} kPa: A/A0 {fraction:.4f}, "
            f"mean gap {gap * 1e6:.4g} um, kappa {kappa:.3f}, "
            f"{int(steps)} relaxation steps")


# -- report figures ------------------------------------------------------------------------------------

def area_against_load_figure(summary, path):
    """Real contact fraction and mean gap against the mean nominal pressure."""
    from shoetrib.report.figures import pyplot

    plt = pyplot()
    pressure = summary.field(declared_outputs.SUMMARY_MEAN_PRESSURE.name) / 1e3
    figure, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    left.plot(pressure, summary.field(declared_outputs.SUMMARY_REAL_CONTACT_FRACTION.name), "o-")
    left.set_xlabel("mean nominal pressure (kPa)")
    left.set_ylabel("real contact fraction A / A0")
    right.plot(pressure, summary.field(declared_outputs.SUMMARY_MEAN_GAP.name) * 1e6, "s-")
    right.set_xlabel("mean nominal pressure (kPa)")
    right.set_ylabel("mean gap (um)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def pressure_map_figure(run, path):
    """The contact pressure of every face of the block's bottom over one floor period (um, kPa)."""
    from shoetrib.report.figures import pyplot

    plt = pyplot()
    pressure = run.field(declared_outputs.PRESSURE_MAP.name) / 1e3
    floor_map = run.fits[declared_outputs.FLOOR_MAP.name]
    period_x = floor_map[declared_outputs.PERIOD_X.name][0] * 1e6
    period_y = floor_map[declared_outputs.PERIOD_Y.name][0] * 1e6
    extent = [0.0, period_x, 0.0, period_y]
    figure, axes = plt.subplots(figsize=(6.0, 5.0))
    image = axes.imshow(pressure.T, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
    axes.set_xlabel("x (um)")
    axes.set_ylabel("y (um)")
    fraction = run.scalar(declared_outputs.REAL_CONTACT_FRACTION.name)
    axes.set_title(f"{run.config['loading']['pressure_kpa']:g} kPa: A/A0 = {fraction:.3f}")
    figure.colorbar(image, ax=axes, label="contact pressure (kPa)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def report_figures(results, folder):
    """The record's figures hook: contact area against load (from the summary) and every run's pressure map."""
    from shoetrib.report.figure import file_safe

    written = [] if results.summary is None else [
        area_against_load_figure(results.summary, folder / "contact-area-against-load.png")]
    return written + [pressure_map_figure(run, folder / f"pressure-map-{file_safe(run.run_id)}.png")
                      for run in results.runs]


MICRO_CONTACT_STUDY = StudyKindRecord(
    name="micro-contact",
    description="3-D frictionless normal contact of a periodic rubber block on a rigid height map (generated or "
                "measured) at a list of pressures: real contact area, pressure distribution and mean gap",
    schema={"material": MATERIAL, "floor_surface": FLOOR_SURFACE, "loading": LOADING, "floor": FLOOR,
            "block": BLOCK, "solver": SOLVER},
    expand=expand,
    execute=execute,
    summarize=summarize,
    headline=headline,
    figures=report_figures,
    outputs=declared_outputs.OUTPUTS,
)


# -- the micro sweep's 3-D option: sliding on a height map ------------------------------------------------

def execute_sliding_3d(run_config: dict, context) -> RunOutput:
    """One pressure of a micro sweep with [block].model = "3d": a block periodic in x and y, its bottom the
    shoe surface's profile along x (extruded across), sliding along x on the floor's height map.

    The floor is made as in the micro-contact study (a measured map as it comes, edges by
    [block].floor_edges); along x the block is whole shoe periods and the floor is stretched to a
    whole number of its periods (the 2-D sweep's rule, shoetrib.studies.micro_sweep); across
    it is whole floor periods near [block].width_um (0: one). The solver settings are the sweep's
    [solver] table, the contact rule and penalty as given there; every run carries the dissipation
    audit of its window (shoetrib.explicit.audit, friction work in J).
    """
    from shoetrib.materials.material_band import micro_run_material, store_material_band
    from shoetrib.micro import graded_lines
    from shoetrib.micro.resolution import store_resolution
    from .micro_block_surfaces import commensurate_length, profile_function, surface_period, surface_reports
    from shoetrib.solid3d.floor import HeightMapFloor, height_map_from_surface
    from shoetrib.solid3d.mesh import structured_solid_mesh
    from shoetrib.solid3d.micro import run_micro_3d

    block, loading, solver = run_config["block"], run_config["loading"], run_config["solver"]
    if not block["periodic"]:
        raise InputError("the 3-D micro block is periodic in x and y", key="block.periodic", value=False,
                         valid="true with model = '3d'")
    material = context.plugin("material", run_config)
    raw_floor_surface = context.plugin("floor_surface", run_config)
    reports = surface_reports(run_config, material, context.plugin("shoe_surface", run_config), raw_floor_surface)
    shoe = reports[0].surface
    element = block["contact_element_um"] * 1e-6
    # The floor's map is made from the surface as given (edges by floor_edges), then checked and low-pass
    # filtered on its own samples (shoetrib.micro.resolution.check_height_map), as micro-contact does.
    floor, rule = height_map_from_surface(raw_floor_surface, edges=block["floor_edges"], spacing_m=element / 4.0)
    from shoetrib.micro.resolution import check_height_map, hertz_load

    heights, reports[1] = check_height_map(raw_floor_surface, floor.heights, floor.spacing_x, floor.spacing_y, element,
                                           where="floor_surface",
                                           load=hertz_load(material, loading["pressure_kpa"] * 1e3))
    if reports[1].filtered:
        floor = HeightMapFloor(heights, floor.spacing_x, floor.spacing_y)
        rule += f"; low-pass filtered at {reports[1].removed.cutoff_wavelength_m * 1e6:.4g} um for the mesh"
    shoe_period = floor.period_x if getattr(shoe, "any_period", False) else surface_period(shoe, "shoe_surface")
    length, scale = commensurate_length(block["length_um"] * 1e-6, shoe_period, floor.period_x)
    floor = HeightMapFloor(floor.heights, floor.spacing_x * scale, floor.spacing_y)
    width = max(1, round(block["width_um"] * 1e-6 / floor.period_y)) * floor.period_y
    columns, rows = max(4, int(math.ceil(length / element))), max(2, int(round(width / element)))
    shoe_height = profile_function(shoe, shoe_period, element / 8.0)
    deepest = float(np.max(shoe_height(np.linspace(0.0, shoe_period, 2048))))
    z_lines = graded_lines(block["height_um"] * 1e-6, element, block["grading_ratio"],
                           start=floor.peak + deepest + 0.1 * element)
    mesh = structured_solid_mesh(np.linspace(0.0, length, columns + 1), np.linspace(0.0, width, rows + 1), z_lines,
                                 bottom_profile=lambda x, y: -shoe_height(x), periodic_x=True, periodic_y=True)
    material = micro_run_material(material, run_config, floor.period_x, element, device=context.device)
    # The micro sweep's [solver] table is SolverOptions' (2-D); the 3-D model takes the same settings by name.
    options = Solid3DOptions(**options_from_table(SolverOptions, solver))
    # The hourglass stiffness stays on G0 here, whatever [solver].hourglass_modulus says: on the 3-D sweep
    # test's coarse block (tests/solid3d/test_micro_sweep_3d.py) G(run) let the hourglass modes ring
    # (kinetic share +8.5 % of the window's friction work, against -0.4 % on G0) and moved COF_hyst by
    # +10 %; no resolved 3-D case has decided it yet. Solid3DOptions.hourglass_shear_modulus takes it.
    if solver.get("mass_scaling_mach"):
        from shoetrib.solid3d.mass_scaling import mach_limited_time_step_3d

        options = dataclasses.replace(options, mass_scaling_time_step=mach_limited_time_step_3d(
            mesh, material, floor, loading["speed_m_s"], solver["mass_scaling_mach"], options))
    pressure = loading["pressure_kpa"] * 1e3
    result = run_micro_3d(mesh, material, floor, pressure=pressure, sliding_speed=loading["speed_m_s"],
                          steady_skip_periods=loading["steady_skip_periods"],
                          averaging_periods=loading["averaging_periods"], options=options, device=context.device)
    print(f"  3-D micro at {loading['pressure_kpa']:g} kPa: {result.audit_line()}")
    output = RunOutput()
    store_material_band(output, material)
    store_resolution(output, reports)
    store_audit_3d(output, result)
    output.scalar("target_pressure", pressure, "Pa")
    output.scalar("block_length", length, "m")
    output.scalar("block_width", width, "m")
    output.scalar("floor_period_scale", scale, "1")
    output.scalar("cof_hysteresis", result.coefficient_of_friction, "1")
    output.scalar("contact_area_per_normal_force", result.contact_area_per_normal_force, "m^2/N")
    output.scalar("shear_stress", result.shear_stress_pa, "Pa")
    output.scalar("mean_pressure", result.mean_pressure_pa, "Pa")
    output.scalar("normal_force", result.normal_force_n, "N")
    output.scalar("tangential_force", result.tangential_force_n, "N")
    output.scalar("contact_area", result.contact_area_m2, "m^2")
    output.scalar("real_contact_fraction", result.contact_area_m2 / result.nominal_area_m2, "1")
    output.scalar("time_step", result.time_step_s, "s")
    output.scalar("step_count", result.step_count, "1")
    output.scalar("element_count", mesh.element_count, "1")
    output.scalar("added_mass_fraction", result.added_mass_fraction, "1")
    output.scalar("mass_scaling_mach", solver.get("mass_scaling_mach") or 0.0, "1")
    output.scalar("hourglass_shear_modulus", options.hourglass_shear_modulus or material.instantaneous_shear_modulus,
                  "Pa")
    output.scalar("averaging_window_start", result.window_s[0], "s")
    output.scalar("averaging_window_end", result.window_s[1], "s")
    energy = result.energy
    for name in ("external_work", "viscous_dissipation", "bulk_viscous_dissipation", "hourglass_energy",
                 "free_energy", "contact_energy", "contact_discretisation_loss", "kinetic_energy"):
        output.scalar(f"energy_{name}", getattr(energy, name), "J")
    output.scalar("energy_closure_error", energy.closure_error, "1")
    output.fits["floor_map"] = Fit(model=rule, parameters={
        "period_x": Quantity(floor.period_x, "m"), "period_y": Quantity(floor.period_y, "m")})
    return output


def store_audit_3d(output: RunOutput, result) -> None:
    """A 3-D run's dissipation audit and window check into its output, under the 2-D sweep's names
    (shoetrib.micro.audit.store_run_checks): `physical` (1 or 0), `audit_<share>` (1), `audit_friction_work`
    (J), `window_stationarity` (1), `window_load_error` (1), `creep_time` (s), fits `dissipation_audit` and
    `averaging_window`."""
    from shoetrib.explicit.audit import DissipationAudit

    audit = result.audit
    output.scalar("physical", 1.0 if result.physical else 0.0, "1")
    output.scalar("audit_friction_work", audit.friction_work, "J")
    for name in DissipationAudit.SHARES + ("non_material",):
        output.scalar(f"audit_{name}", getattr(audit, name), "1")
    output.fits["dissipation_audit"] = Fit(
        model="physical" if result.physical else f"not physical: {result.flags}",
        parameters={name: Quantity(getattr(audit, name), "1") for name in DissipationAudit.SHARES})
    window = result.window_check
    output.scalar("window_stationarity", window.stationarity, "1")
    output.scalar("window_load_error", window.load_error, "1")
    output.scalar("creep_time", window.creep_time, "s")
    output.fits["averaging_window"] = Fit(model=window.rule, parameters={
        "skip_distance": Quantity(window.skip_distance, "m"), "stationarity": Quantity(window.stationarity, "1"),
        "load_error": Quantity(window.load_error, "1"), "creep_time": Quantity(window.creep_time, "s")})
