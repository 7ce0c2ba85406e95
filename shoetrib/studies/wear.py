"""Wear progression: a parametric heel worn iteration by iteration over a schedule of contact states, one run per
iteration (run 0 is the unworn outsole), with the worn mesh, wear depth, volume lost, reference-state contact,
tread blocks worn through, untreaded area and, with a micro model given, the whole-shoe COF over its life.

Iterations depend on each other, so each run continues from the previous iteration's checkpoint in
the results folder's `cache/` (named by the hash of the study config without the iteration). A run
whose checkpoint is missing recomputes the iterations before it, so a killed study resumes with
`--resume` and gives the same numbers. A loop that cannot go on (see `shoetrib.wear.loop.StopReason`)
stores, in its run and every later one, `stopped` = 1, the reason code and the last good iteration.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from shoetrib.inputs.config import BOOLEAN, INTEGER, NUMBER, STRING, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError
from shoetrib.inputs.gait import (ANGLE, HEEL_ANGLE_DEG, HEEL_FORCE_N, LATERAL_ANGLE, NORMAL_FORCE, SLIDING_SPEED_M_S, SPEED,
                           TEMPERATURE)
from shoetrib.foundation.records import PluginKind, StudyKindRecord
from shoetrib.report.wear_figures import wear_report
from shoetrib.results.output import RunOutput
from shoetrib.results.kind_outputs import wear as declared_outputs
from shoetrib.studies import heel_contact, micro_sweep, shoe_cof

WEAR_LAW = PluginTable(PluginKind.WEAR_LAW, selector="law", default_plugin="archard", required=False,
                       description="[wear] with law = archard, power-law or frictional-energy and its parameters")
SCHEDULE = Table((
    NORMAL_FORCE.field(40.0, description="normal force of every contact state", within=HEEL_FORCE_N),
    Field("angles_deg", NUMBER, "shoe-floor angles of the contact states", default=[2.0, 7.0, 17.0],
          bounds=(HEEL_ANGLE_DEG.low, HEEL_ANGLE_DEG.high), is_list=True, unit=ANGLE.unit),
    LATERAL_ANGLE.field(0.0, description="lateral tilt of every contact state"),
    SPEED.field(2.4),
    Field("duration_s", NUMBER, "sliding time per contact state and schedule pass", default=20.0,
          bounds=(0.0, 1e6), unit="s"),
), required=False, description="the wear trial's contact states (shoetrib.inputs.gait; the defaults are the dissertation's "
   "wear trial, not the shoe-cof gait: 40 N at 2, 7, 17 deg, 2.4 m/s, 20 s)")
REFERENCE = Table((
    NORMAL_FORCE.field(250.0, description="normal force of the reference state", within=HEEL_FORCE_N),
    ANGLE.field(7.0, description="shoe-floor angle of the reference state", within=HEEL_ANGLE_DEG),
    SPEED.field(0.3, description="sliding speed of the COF at the reference state", within=SLIDING_SPEED_M_S),
    TEMPERATURE.field(20.0, description="outsole temperature (a broadband material's heel modulus and micro sweeps)"),
), required=False, description="the state the worn outsole's contact area, pressure and COF are measured at "
   "(shoetrib.inputs.gait; the shoe-cof gait's defaults, 250 N at 7 deg and 0.3 m/s)")
LOOP = Table((
    Field("mode", STRING, "location: k s scaled so the largest nodal wear per iteration is the cap; physical: the "
          "given k over the schedule, sub-stepped under the cap", default="location", choices=("location", "physical")),
    Field("iterations", INTEGER, "wear iterations after the unworn state", default=30, bounds=(1, 10000)),
    Field("depth_cap_mm", NUMBER, "largest nodal wear per iteration", default=0.2, bounds=(1e-4, 5.0), unit="mm"),
    Field("remesh", BOOLEAN, "regenerate the mesh when its quality falls under the thresholds", default=True),
    Field("min_scaled_jacobian", NUMBER, "remesh when an element's scaled Jacobian falls under this", default=0.5,
          bounds=(0.0, 1.0)),
    Field("aspect_ratio_growth", NUMBER, "remesh when an element's aspect ratio grows this many times over its "
          "value after the last remesh", default=2.0, bounds=(1.01, 100.0)),
    Field("wear_through_mm", NUMBER, "a cell with less tread left than this has worn through", default=0.1,
          bounds=(1e-4, 10.0), unit="mm"),
    Field("min_body_mm", NUMBER, "stop when less outsole than this is left under the last", default=1.0,
          bounds=(0.01, 100.0), unit="mm"),
    Field("smoothing_passes", INTEGER, "volume-preserving Laplacian passes over each iteration's wear depth",
          default=0, bounds=(0, 100)),
    Field("shear_cof", NUMBER, "nodal shear stress = shear_cof x pressure, for the frictional-energy law",
          bounds=(0.0, 5.0)),
    Field("slip_per_step_mm", NUMBER, "physical mode: heel slip per step of walking, for the distance walked",
          default=5.0, bounds=(1e-3, 1e3), unit="mm"),
    Field("step_length_m", NUMBER, "physical mode: step length, for the distance walked", default=0.7,
          bounds=(0.1, 3.0), unit="m"),
), required=False, description="how the outsole is worn and remeshed")
SHOE_SURFACE = PluginTable(micro_sweep.SHOE_SURFACE.kind, selector=micro_sweep.SHOE_SURFACE.selector,
                           preset_kind=micro_sweep.SHOE_SURFACE.preset_kind, required=False,
                           description="outsole roughness for the COF over life (no COF without it)")
FLOOR_SURFACE = PluginTable(micro_sweep.FLOOR_SURFACE.kind, selector=micro_sweep.FLOOR_SURFACE.selector,
                            preset_kind=micro_sweep.FLOOR_SURFACE.preset_kind, required=False,
                            description="floor roughness for the COF over life")
MESH = Table((
    Field("element_size_mm", NUMBER, "in-plane element size (coarse by default: 30 iterations run many contacts)",
          default=4.0, bounds=(0.05, 50.0), unit="mm"),
    Field("contact_refinement", NUMBER, "ratio of element size to the thickness of the contact layer",
          default=2.0, bounds=(1.0, 32.0)),
), required=False, description="volume mesh of the outsole")
COF_TABLES = ("shoe_surface", "floor_surface", "contaminant", "micro", "micro_solver", "mechanisms")


def expand(sections: dict, registry) -> list[dict]:
    schedule, loop = sections["schedule"], sections["loop"]
    if schedule["speed_m_s"] * schedule["duration_s"] <= 0.0:
        key = "schedule.speed_m_s" if schedule["speed_m_s"] <= 0.0 else "schedule.duration_s"
        raise InputError("the schedule slides no distance, so nothing wears", key=key,
                         value=schedule[key.split(".")[1]], valid="speed_m_s > 0 and duration_s > 0")
    geometry = sections["geometry"]
    if geometry["source"] != "parametric-heel":
        raise InputError("the wear loop remeshes the structured parametric heel only", key="geometry.source",
                         value=geometry["source"], valid="parametric-heel")
    if geometry.get("texture"):
        raise InputError("the wear model omits fine texture, as the dissertation's ch. 6 does", key="geometry.texture",
                         value=True, valid="false")
    if sections["wear"]["law"] == "frictional-energy" and loop["shear_cof"] is None:
        raise InputError("the frictional-energy law needs the nodal shear stress", key="loop.shear_cof",
                         valid="a friction coefficient, 0 to 5")
    if (sections["shoe_surface"] is None) != (sections["floor_surface"] is None):
        raise InputError("the COF over life needs both surfaces", key="floor_surface"
                         if sections["floor_surface"] is None else "shoe_surface", valid="both tables or neither")
    if sections["shoe_surface"] is not None and not sections["mechanisms"]:
        sections = {**sections, "mechanisms": [{"name": "hysteresis", "composition": "shear-stress"}]}
    if sections["shoe_surface"] is not None:
        micro_sweep.check_sub_sweeps_resolved(sections, registry)  # before any compute
    return [{**sections, "iteration": index} for index in range(loop["iterations"] + 1)]


def settings_of(run_config: dict, context):
    from shoetrib.wear.loop import ContactState, WearMode, WearSettings

    schedule, loop, reference = run_config["schedule"], run_config["loop"], run_config["reference"]
    slip = schedule["speed_m_s"] * schedule["duration_s"]
    states = tuple(ContactState(schedule["normal_force_n"], math.radians(angle),
                                math.radians(schedule["lateral_angle_deg"]), slip) for angle in schedule["angles_deg"])
    return WearSettings(
        law=context.plugin("wear", run_config), schedule=states,
        reference=ContactState(reference["normal_force_n"], math.radians(reference["angle_deg"]), 0.0, 0.0),
        mode=WearMode(loop["mode"]), depth_cap_m=loop["depth_cap_mm"] * 1e-3, remesh=loop["remesh"],
        min_scaled_jacobian=loop["min_scaled_jacobian"], aspect_ratio_growth=loop["aspect_ratio_growth"],
        wear_through_m=loop["wear_through_mm"] * 1e-3, min_body_m=loop["min_body_mm"] * 1e-3,
        smoothing_passes=loop["smoothing_passes"], shear_cof=loop["shear_cof"])


def execute(run_config: dict, context) -> RunOutput:
    from shoetrib.inputs.config import config_hash
    from shoetrib.solid3d.heel import run_heel_contact
    from shoetrib.wear.column_outsole import build_mesh, design_from_mesh, design_state
    from shoetrib.wear.loop import StopReason, initial_state, iterate, load_state, save_state

    target = run_config["iteration"]
    base = {k: v for k, v in run_config.items() if k != "iteration"}
    folder = context.cache_dir / f"wear-{config_hash(base)[:16]}"
    folder.mkdir(parents=True, exist_ok=True)
    geometry = context.plugin("geometry", run_config)
    material = heel_contact.elastic_outsole(context.plugin("material", run_config), context.registry,
                                            temperature_c=run_config["reference"]["temperature_c"])
    mesh_settings = run_config["mesh"]
    design = design_from_mesh(geometry.volume_mesh(element_size_m=mesh_settings["element_size_mm"] * 1e-3,
                                                   contact_refinement=mesh_settings["contact_refinement"]))
    settings = settings_of(run_config, context)

    def contact(mesh, state):
        return run_heel_contact(mesh, material, normal_force_n=state.normal_force_n, angle_rad=state.angle_rad,
                                lateral_angle_rad=state.lateral_angle_rad, device=context.device)

    def checkpoint(index):
        return folder / f"iteration-{index:05d}.npz"

    start = max((i for i in range(target + 1) if checkpoint(i).exists()), default=None)
    state = load_state(checkpoint(start)) if start is not None else \
        initial_state(design, build_mesh(design, design_state(design)))
    if start is None:
        save_state(state, checkpoint(0))
    record = None
    while state.iteration < target and state.stop_reason is StopReason.NONE:
        last = state.iteration + 1 == target
        state, record = iterate(state, design, settings, contact, reference=last)
        save_state(state, checkpoint(state.iteration if record is not None else state.stopped_at))
    if state.stop_reason is not StopReason.NONE:
        return stopped_output(state)
    if record is None:  # the unworn outsole, or a finished iteration being recomputed for its record
        if target > 0:
            previous = load_state(checkpoint(target - 1))
            state, record = iterate(previous, design, settings, contact, reference=True)
            if record is None:
                return stopped_output(state)
        reference = contact(state.column_mesh.mesh, settings.reference)
    else:
        reference = record.reference
    return iteration_output(run_config, context, design, state, record, reference, settings)


def stopped_output(state) -> RunOutput:
    output = RunOutput()
    output.scalar("stopped", 1.0, "1")
    output.scalar("stop_reason", int(state.stop_reason), "1")
    output.scalar("last_good_iteration", state.stopped_at - 1, "1")
    return output


def iteration_output(run_config, context, design, state, record, reference, settings) -> RunOutput:
    from shoetrib.meshing.patches import largest_patch, untreaded_patches
    from shoetrib.wear.tread import find_blocks, untreaded_area

    mesh = state.column_mesh.mesh
    output = RunOutput()
    output.scalar("iteration", state.iteration, "1")
    output.scalar("stopped", 0.0, "1")
    output.scalar("stop_reason", 0, "1")
    output.field("node_positions", mesh.nodes, "m")
    output.field("elements", mesh.elements, "1")
    output.field("contact_faces", mesh.contact_faces, "1")
    output.field("grid_x", design.x_lines, "m")
    output.field("grid_y", design.y_lines, "m")
    output.field("wear_depth", state.wear_depth_m, "m")
    output.field("face_pressure_reference", reference.face_pressure_pa, "Pa")
    output.field("face_area_reference", reference.face_area_m2, "m^2")
    output.scalar("plan_area", float(np.ptp(design.x_lines) * np.ptp(design.y_lines)), "m^2")
    output.scalar("volume", mesh.volume_m3, "m^3")
    output.scalar("wear_volume", state.wear_volume_m3, "m^3")
    output.scalar("wear_through_volume", state.sliver_volume_m3, "m^3")
    output.scalar("distance_slid", state.slip_m, "m")
    loop = run_config["loop"]
    if loop["mode"] == "physical":
        output.scalar("distance_walked", state.slip_m / (loop["slip_per_step_mm"] * 1e-3) * loop["step_length_m"], "m")
    output.scalar("remesh_count", state.remesh_count, "1")
    output.scalar("contact_area", reference.contact_area_m2, "m^2")
    output.scalar("mean_pressure", reference.mean_pressure_pa, "Pa")
    output.scalar("peak_pressure", reference.peak_pressure_pa, "Pa")
    output.scalar("element_count", mesh.element_count, "1")
    output.scalar("scaled_jacobian_min", mesh.quality.scaled_jacobian_min, "1")
    output.scalar("aspect_ratio_max", mesh.quality.aspect_ratio_max, "1")
    if record is not None:
        output.field("wear_depth_increment", record.wear_increment_m, "m")
        output.scalar("wear_volume_iteration", record.wear_volume_m3, "m^3")
        output.scalar("mesh_volume_change_iteration", record.mesh_volume_change_m3, "m^3")
        output.scalar("volume_balance_error", abs(record.mesh_volume_change_m3 - record.wear_volume_m3)
                      / record.wear_volume_m3, "1")
        output.scalar("distance_slid_iteration", record.slip_m, "m")
        output.scalar("peak_wear_depth_iteration", record.peak_depth_m, "m")
        output.scalar("remeshed", float(record.remeshed), "1")
        output.scalar("scaled_jacobian_min_before_remesh", record.quality_before["scaled_jacobian_min"], "1")
        output.scalar("aspect_ratio_growth_before_remesh", record.quality_before["aspect_ratio_growth_max"], "1")
        output.scalar("contact_seconds", record.contact_seconds, "s")
        if record.remeshed:
            output.scalar("remesh_volume_change", record.remesh_volume_change_m3, "m^3")
            output.scalar("wear_through_volume_iteration", record.sliver_volume_m3, "m^3")
            output.scalar("contact_area_before_remesh", record.moved_contact_area_m2, "m^2")
            output.scalar("remesh_seconds", record.remesh_seconds, "s")

    blocks = find_blocks(design.block_cell, design.x_lines, design.y_lines)
    if blocks.count:
        depth = blocks.max_depth_m(state.wear_depth_m)
        output.field("block_centroid", blocks.centroid_m, "m")
        output.field("block_max_wear_depth", depth, "m")
        output.field("block_worn_through", (depth >= design.tread_depth_m).astype(np.int64), "1")
        output.field("node_block", blocks.node_block, "1")
        output.scalar("tread_depth", design.tread_depth_m, "m")
    # A face is on the untreaded worn surface when every corner is its column's surface node (no tread
    # cell touches the column) and has worn; groove floors beside an intact block are not.
    from shoetrib.wear.column_outsole import touches

    corner_columns = state.column_mesh.column_index(mesh.contact_faces.ravel()).reshape(-1, 4)
    flat_surface = ~touches(state.tread_cell).reshape(-1) & (state.wear_depth_m.reshape(-1) > 0.0)
    worn = np.all(flat_surface[corner_columns], axis=1)
    untreaded = untreaded_area(mesh.nodes, mesh.contact_faces, worn)
    output.scalar("untreaded_area", untreaded.rectangle_m2, "m^2")
    output.scalar("untreaded_ap_length", untreaded.ap_length_m, "m")
    output.scalar("untreaded_ml_length", untreaded.ml_length_m, "m")
    output.scalar("untreaded_total_area", untreaded.total_m2, "m^2")
    patches = untreaded_patches(mesh.nodes, mesh.contact_faces, reference.face_pressure_pa > 0.0,
                                reference.face_area_m2)
    biggest = largest_patch(patches)
    output.scalar("largest_contact_patch_area", biggest.area_m2 if biggest else 0.0, "m^2")
    if run_config["shoe_surface"] is not None:
        for name, (value, unit) in whole_shoe_cof(run_config, context, reference, biggest).items():
            output.scalar(name, value, unit)
    return output


def cof_condition(run_config: dict) -> dict:
    """The shoe-cof run config of the wear study's reference state: its COF tables, material and gait."""
    ref = run_config["reference"]
    return {**{name: run_config.get(name) for name in COF_TABLES}, "material": run_config["material"],
            "gait": {"normal_force_n": ref["normal_force_n"], "angle_deg": ref["angle_deg"], "lateral_angle_deg": 0.0,
                     "speed_m_s": ref["speed_m_s"], "temperature_c": ref["temperature_c"]}}


def whole_shoe_cof(run_config, context, reference, biggest) -> dict[str, tuple[float, str]]:
    """COF (by mechanism and in all) and real contact area at the reference state over the worn contact,
    composed as the shoe-cof study does (micro sweeps from the cache), as name -> (value, unit)."""
    from shoetrib.multiscale.friction_composition import compose_friction
    from shoetrib.multiscale.orchestrator import (micro_sweeps, operating_point, shoe_mechanisms, speed_response,
                                                  sub_mesh_area_term, sub_mesh_term)
    from shoetrib.multiscale.sub_mesh import with_sub_mesh_term

    condition = cof_condition(run_config)
    sweeps, _ = micro_sweeps(condition, registry=context.registry, cache_dir=context.cache_dir, device=context.device)
    point, _ = operating_point(condition, registry=context.registry, face_pressure=reference.face_pressure_pa,
                               face_area=reference.face_area_m2, contact_area=reference.contact_area_m2,
                               largest_patch_area=biggest.area_m2 if biggest else 0.0, response=speed_response(sweeps))
    # The sub-mesh terms as the shoe-cof study adds them (shoetrib.multiscale.sub_mesh).
    area = sub_mesh_area_term(condition, context.registry, sweeps)
    if area is not None:
        point = dataclasses.replace(point, real_contact_area=point.contact.real_contact_area(area.factor))
    mechanisms = with_sub_mesh_term(shoe_mechanisms(condition, context.registry),
                                    sub_mesh_term(condition, context.registry, sweeps))
    composed = compose_friction(point, mechanisms)
    values = {f"cof_{name}": (force / point.normal_force, "1") for name, force in composed["forces_n"].items()}
    values["cof"] = (composed["cof"], "1")
    values["real_contact_area"] = (point.real_contact_area, "m^2")
    return values


def summarize(runs, study) -> RunOutput:
    """Over the iterations: volume lost, distance slid, contact area, untreaded area and COF against iteration,
    and the iteration at which each tread block wore through."""
    from shoetrib.results.output import Series

    good = [run for run in runs if run.scalar(declared_outputs.STOPPED.name) == 0.0]
    output = RunOutput()
    iteration = np.array([run.scalar(declared_outputs.ITERATION.name) for run in good])
    volume0 = good[0].scalar(declared_outputs.VOLUME.name)
    named = {"volume_lost": ("m^3", lambda r: volume0 - r.scalar(declared_outputs.VOLUME.name))}
    for stored in (declared_outputs.DISTANCE_SLID, declared_outputs.CONTACT_AREA, declared_outputs.MEAN_PRESSURE,
                   declared_outputs.UNTREADED_AREA, declared_outputs.REMESH_COUNT):
        named[stored.name] = (stored.unit, lambda r, name=stored.name: r.scalar(name))
    if declared_outputs.COF.name in good[0].scalars:
        named[declared_outputs.COF.name] = (declared_outputs.COF.unit, lambda r: r.scalar(declared_outputs.COF.name))
    for name, (unit, value) in named.items():
        output.series[name] = Series(time=iteration, value=np.array([value(r) for r in good]), unit=unit,
                                     time_unit="1", step=iteration.astype(np.int64))
    stopped = [run for run in runs if run.scalar(declared_outputs.STOPPED.name) == 1.0]
    output.scalar("stopped", float(bool(stopped)), "1")
    output.scalar("stop_reason", stopped[0].scalar(declared_outputs.STOP_REASON.name) if stopped else 0.0, "1")
    output.scalar("last_good_iteration", iteration[-1], "1")
    if declared_outputs.BLOCK_MAX_WEAR_DEPTH.name in good[0].fields:
        through = np.array([r.field(declared_outputs.BLOCK_WORN_THROUGH.name) for r in good], dtype=bool)
        # NaN for a block that never wore through (wear_comparison ranks those last, tied).
        first = [iteration[np.argmax(column)] if column.any() else np.nan for column in through.T]
        output.field("block_wear_through_iteration", np.array(first, dtype=float), "1")
        output.field("block_centroid", good[0].field(declared_outputs.BLOCK_CENTROID.name), "m")
    return output


WEAR_STUDY = StudyKindRecord(
    name="wear",
    description="wear progression of a parametric heel: schedule contacts, nodal wear, surface moved and remeshed, "
                "volume lost, tread wear-through order, untreaded area and COF over the outsole's life",
    schema={"geometry": heel_contact.GEOMETRY, "material": heel_contact.MATERIAL, "wear": WEAR_LAW,
            "schedule": SCHEDULE, "reference": REFERENCE, "loop": LOOP, "mesh": MESH,
            "shoe_surface": SHOE_SURFACE, "floor_surface": FLOOR_SURFACE,
            "contaminant": shoe_cof.CONTAMINANT, "micro": shoe_cof.MICRO, "micro_solver": shoe_cof.MICRO_SOLVER,
            "mechanisms": shoe_cof.MECHANISMS},
    expand=expand,
    execute=execute,
    summarize=summarize,
    figures=wear_report,
    outputs=declared_outputs.OUTPUTS,
)
