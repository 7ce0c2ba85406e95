"""Heel contact: an outsole heel (scan, CAD or parametric) pressed on the rigid floor at a gait load and
shoe-floor angle; the pressure p_i and area A_i of every contact face, their totals, and the untreaded
contact patches that the hydrodynamic and wear models use.

The outsole is elastic with the instantaneous modulus of its material law (SCIENCE.md sec. 2: the
macro model's modulus is the t = 0 value of G(t)); the quasi-static answer comes from dynamic
relaxation with a visible convergence criterion (force balance and kinetic-energy ratio).
"""

from __future__ import annotations


import numpy as np

from shoetrib.inputs.config import NUMBER, Field, PluginTable, Table
from shoetrib.inputs.gait import ANGLE, HEEL_ANGLE_DEG, HEEL_FORCE_N, LATERAL_ANGLE, NORMAL_FORCE, TEMPERATURE
from shoetrib.foundation.records import PluginKind, PresetKind, StudyKindRecord
from shoetrib.report.figures import heel_contact_figures
from shoetrib.results.output import RunOutput
from shoetrib.results.kind_outputs import heel_contact as declared_outputs

GEOMETRY = PluginTable(PluginKind.GEOMETRY_SOURCE, selector="source",
                       description="[geometry] with source = parametric-heel or mesh-file and its parameters")
MATERIAL = PluginTable(PluginKind.MATERIAL_LAW, selector="law", preset_kind=PresetKind.MATERIAL,
                       description="[material] with preset = <name> or law = <material law>")

LOADING = Table((
    NORMAL_FORCE.field(250.0, description="normal force the floor carries", within=HEEL_FORCE_N),
    ANGLE.field(7.0, description="shoe-floor angle (heel strike: toe up)", within=HEEL_ANGLE_DEG),
    LATERAL_ANGLE.field(0.0),
    TEMPERATURE.field(20.0, description="outsole temperature (a broadband material's modulus at 10 Hz there)"),
), required=False, description="gait load and angle (shoetrib.inputs.gait; the shoe-cof gait's defaults, 250 N at 7 deg)")

MESH = Table((
    Field("element_size_mm", NUMBER, "in-plane element size", default=2.0, bounds=(0.05, 50.0), unit="mm"),
    Field("contact_refinement", NUMBER, "ratio of element size to the thickness of the contact layer",
          default=4.0, bounds=(1.0, 32.0)),
), required=False, description="volume mesh of the outsole")


def elastic_outsole(material, registry, *, temperature_c: float = 20.0):
    """The macro model's outsole: elastic, with the material law's instantaneous shear modulus (a broadband
    law, whose t = 0 modulus is glassy: its storage modulus at 10 Hz and `temperature_c`, see
    shoetrib.materials.material_band.macro_shear_modulus)."""
    from shoetrib.materials.material_band import macro_shear_modulus

    record = registry.get(PluginKind.MATERIAL_LAW, "elastic")
    shear = macro_shear_modulus(material, temperature_c=temperature_c)
    nu = material.poisson_ratio
    return record.factory(youngs_modulus=2.0 * shear * (1.0 + nu), poisson_ratio=nu, density=material.density)


def execute(run_config: dict, context) -> RunOutput:
    from shoetrib.meshing.patches import largest_patch, rectangular_untreaded_area_m2, untreaded_patches
    from shoetrib.solid3d.heel import run_heel_contact

    geometry = context.plugin("geometry", run_config)
    material = elastic_outsole(context.plugin("material", run_config), context.registry,
                               temperature_c=run_config["loading"]["temperature_c"])
    mesh_settings = run_config["mesh"]
    volume_mesh = geometry.volume_mesh(element_size_m=mesh_settings["element_size_mm"] * 1e-3,
                                       contact_refinement=mesh_settings["contact_refinement"])
    loading = run_config["loading"]
    result = run_heel_contact(volume_mesh, material, normal_force_n=loading["normal_force_n"],
                              angle_rad=np.radians(loading["angle_deg"]),
                              lateral_angle_rad=np.radians(loading["lateral_angle_deg"]), device=context.device)
    patches = untreaded_patches(volume_mesh.nodes, volume_mesh.contact_faces, result.face_pressure_pa > 0.0,
                                result.face_area_m2)
    biggest = largest_patch(patches)

    output = RunOutput()
    output.field("node_positions", volume_mesh.nodes, "m")
    output.field("elements", np.asarray(volume_mesh.elements, dtype=np.int64), "1")
    output.field("contact_faces", np.asarray(volume_mesh.contact_faces, dtype=np.int64), "1")
    output.field("face_pressure", result.face_pressure_pa, "Pa")
    output.field("face_area", result.face_area_m2, "m^2")
    output.field("face_centroid", result.face_centroid_m, "m")
    output.field("centre_of_pressure", result.centre_of_pressure_m, "m")
    output.field("floor_normal", result.floor_normal, "1")
    output.scalar("contact_area", result.contact_area_m2, "m^2")
    output.scalar("mean_pressure", result.mean_pressure_pa, "Pa")
    output.scalar("peak_pressure", result.peak_pressure_pa, "Pa")
    output.scalar("normal_force", result.normal_force_n, "N")
    output.scalar("contact_force", result.contact_force_n, "N")
    output.scalar("force_balance_error", result.force_balance_error, "1")
    output.scalar("kinetic_energy_ratio", result.kinetic_energy_ratio, "1")
    output.scalar("hourglass_energy_ratio", result.hourglass_energy_ratio, "1")
    output.scalar("last_push", result.last_push_m, "m")
    output.scalar("step_count", result.step_count, "1")
    output.scalar("relaxation_wall_time", result.wall_time_s, "s")
    output.scalar("element_steps_per_second", result.element_steps_per_second, "1/s")
    output.scalar("element_count", len(volume_mesh.elements), "1")
    output.scalar("youngs_modulus", material.youngs_modulus_instantaneous, "Pa")
    output.scalar("mesh_scaled_jacobian_min", volume_mesh.quality.scaled_jacobian_min, "1")
    output.scalar("untreaded_patch_count", len(patches), "1")
    output.scalar("largest_patch_area", biggest.area_m2 if biggest else 0.0, "m^2")
    output.scalar("largest_patch_ap_length", biggest.ap_length_m if biggest else 0.0, "m")
    output.scalar("largest_patch_ml_length", biggest.ml_length_m if biggest else 0.0, "m")
    output.scalar("rectangular_untreaded_area", rectangular_untreaded_area_m2(patches), "m^2")
    output.field("patch_area", np.array([p.area_m2 for p in patches]), "m^2")
    output.field("patch_ap_length", np.array([p.ap_length_m for p in patches]), "m")
    output.field("patch_ml_length", np.array([p.ml_length_m for p in patches]), "m")
    return output


def summarize(runs, study) -> RunOutput:
    """Across a sweep: contact area against load fitted with A = a F^b (Eq. 5-3), one fit per group of
    runs that differ only in their normal force (group k's other swept values are in fields)."""
    from shoetrib.foundation.fits import fit_power_law
    from shoetrib.studies.sweep_groups import groups_apart_from
    from shoetrib.results.output import Fit, Quantity

    force = np.array([run.scalar(declared_outputs.NORMAL_FORCE.name) for run in runs])
    area = np.array([run.scalar(declared_outputs.CONTACT_AREA.name) for run in runs])
    output = RunOutput()
    output.field("normal_force", force, "N")
    output.field("angle", np.array([run.config["loading"]["angle_deg"] for run in runs]), "deg")
    output.field("contact_area", area, "m^2")
    output.field("mean_pressure", np.array([run.scalar(declared_outputs.MEAN_PRESSURE.name) for run in runs]), "Pa")
    groups, group_of_run = groups_apart_from(runs, "loading.normal_force_n")
    for number, (label, members) in enumerate(groups.items()):
        if len(np.unique(force[members])) < 3:
            continue
        fit = fit_power_law(force[members], area[members], model=f"A = a F^b over the runs with {label}")
        output.fits[f"contact_area_power_law_{number}"] = Fit(model=fit.model, parameters={
            "a": Quantity(fit.value("a"), "m^2/N^b"), "a_standard_error": Quantity(fit.error("a"), "m^2/N^b"),
            "b": Quantity(fit.value("b"), "1"), "b_standard_error": Quantity(fit.error("b"), "1"),
            "r_squared": Quantity(fit.r_squared, "1")})
    output.field("group", group_of_run, "1")
    return output



def sub_study_config(*, geometry: dict, material: dict, normal_force_n: float, angle_deg: float,
                     lateral_angle_deg: float, mesh: dict, temperature_c: float | None = None) -> dict:
    """A heel contact as another kind's sub-study (the record's `sub_study`) at one load and angles. The
    table's default temperature is not written, so the config hash (the cache name) is that of a study
    file that leaves it out."""
    loading = {"normal_force_n": normal_force_n, "angle_deg": angle_deg, "lateral_angle_deg": lateral_angle_deg}
    if temperature_c is not None and temperature_c != LOADING.field("temperature_c").default:
        loading["temperature_c"] = temperature_c
    return {"study": {"kind": "heel-contact", "name": "heel-contact"}, "geometry": geometry, "material": material,
            "loading": loading, "mesh": mesh}

HEEL_CONTACT_STUDY = StudyKindRecord(
    name="heel-contact",
    description="outsole heel pressed on the rigid floor at a load and angle: per-face pressure and area, "
                "totals, centre of pressure and untreaded contact patches",
    schema={"geometry": GEOMETRY, "material": MATERIAL, "loading": LOADING, "mesh": MESH},
    expand=None,
    execute=execute,
    summarize=summarize,
    figures=heel_contact_figures,
    sub_study=sub_study_config,
    outputs=declared_outputs.OUTPUTS,
)
