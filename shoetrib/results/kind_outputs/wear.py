"""The outputs of the wear study kind (shoetrib.studies.wear): one run per iteration (the worn mesh, wear
depth, volume lost, the reference-state contact, tread blocks, untreaded area and, with a micro model, the
COF), or the stop record of a loop that could not go on; over the iterations, the series of each."""

from __future__ import annotations

from shoetrib.results.declared import run_field, run_scalar, summary_field, summary_scalar, summary_series

STOPPED = run_scalar("stopped", "1", "1 when the loop stopped before this iteration (then only stop_reason and "
                     "last_good_iteration are stored)")
STOP_REASON = run_scalar("stop_reason", "1", "shoetrib.wear.loop.StopReason code (0: none)")
ITERATION = run_scalar("iteration", "1", "wear iteration (0: the unworn outsole)")
NODE_POSITIONS = run_field("node_positions", "m", "worn mesh node coordinates")
ELEMENTS = run_field("elements", "1", "hexahedra as node indices")
CONTACT_FACES = run_field("contact_faces", "1", "floor-facing quads as node indices")
GRID_X = run_field("grid_x", "m", "column grid lines along x")
GRID_Y = run_field("grid_y", "m", "column grid lines along y")
WEAR_DEPTH = run_field("wear_depth", "m", "accumulated wear depth of every column (x by y)")
VOLUME = run_scalar("volume", "m^3", "outsole volume")
WEAR_VOLUME = run_scalar("wear_volume", "m^3", "accumulated wear volume")
DISTANCE_SLID = run_scalar("distance_slid", "m", "accumulated sliding distance")
REMESH_COUNT = run_scalar("remesh_count", "1", "remeshes so far")
CONTACT_AREA = run_scalar("contact_area", "m^2", "contact area at the reference state")
MEAN_PRESSURE = run_scalar("mean_pressure", "Pa", "mean pressure at the reference state")
UNTREADED_AREA = run_scalar("untreaded_area", "m^2", "bounding rectangle of the untreaded worn surface")
ELEMENT_COUNT = run_scalar("element_count", "1", "hexahedra in the worn mesh")
COF = run_scalar("cof", "1", "micro model given: whole-shoe COF at the reference state over the worn contact")
BLOCK_MAX_WEAR_DEPTH = run_field("block_max_wear_depth", "m", "largest wear depth of every tread block")
BLOCK_WORN_THROUGH = run_field("block_worn_through", "1", "1 for a tread block worn to its tread depth")
BLOCK_CENTROID = run_field("block_centroid", "m", "centroid of every tread block")

RUN = (
    STOPPED, STOP_REASON,
    run_scalar("last_good_iteration", "1", "stopped: the last iteration completed"),
    ITERATION, NODE_POSITIONS, ELEMENTS, CONTACT_FACES, GRID_X, GRID_Y, WEAR_DEPTH,
    run_field("face_pressure_reference", "Pa", "contact pressure of every face at the reference state"),
    run_field("face_area_reference", "m^2", "area of every face at the reference state"),
    run_scalar("plan_area", "m^2", "plan area of the column grid"),
    VOLUME, WEAR_VOLUME,
    run_scalar("wear_through_volume", "m^3", "accumulated volume of cells worn through (slivers removed)"),
    DISTANCE_SLID,
    run_scalar("distance_walked", "m", "physical mode: walking distance the sliding corresponds to"),
    REMESH_COUNT, CONTACT_AREA, MEAN_PRESSURE,
    run_scalar("peak_pressure", "Pa", "peak face pressure at the reference state"),
    ELEMENT_COUNT,
    run_scalar("scaled_jacobian_min", "1", "smallest scaled Jacobian of the worn mesh"),
    run_scalar("aspect_ratio_max", "1", "largest element aspect ratio of the worn mesh"),
    run_field("wear_depth_increment", "m", "wear depth added in this iteration"),
    run_scalar("wear_volume_iteration", "m^3", "wear volume of this iteration"),
    run_scalar("mesh_volume_change_iteration", "m^3", "mesh volume change of this iteration"),
    run_scalar("volume_balance_error", "1", "|mesh volume change - wear volume| / wear volume of this iteration"),
    run_scalar("distance_slid_iteration", "m", "sliding distance of this iteration"),
    run_scalar("peak_wear_depth_iteration", "m", "largest nodal wear of this iteration"),
    run_scalar("remeshed", "1", "1 when this iteration remeshed"),
    run_scalar("scaled_jacobian_min_before_remesh", "1", "smallest scaled Jacobian before the remesh check"),
    run_scalar("aspect_ratio_growth_before_remesh", "1", "largest aspect-ratio growth before the remesh check"),
    run_scalar("contact_seconds", "s", "wall time of this iteration's contact solves"),
    run_scalar("remesh_volume_change", "m^3", "remeshed: volume change of the remesh"),
    run_scalar("wear_through_volume_iteration", "m^3", "remeshed: volume of cells worn through in this iteration"),
    run_scalar("contact_area_before_remesh", "m^2", "remeshed: contact area of the moved mesh before the remesh"),
    run_scalar("remesh_seconds", "s", "remeshed: wall time of the remesh"),
    BLOCK_CENTROID, BLOCK_MAX_WEAR_DEPTH, BLOCK_WORN_THROUGH,
    run_field("node_block", "1", "tread block of every node (-1: none)"),
    run_scalar("tread_depth", "m", "tread depth of the blocks"),
    UNTREADED_AREA,
    run_scalar("untreaded_ap_length", "m", "anterior-posterior length of the untreaded worn surface"),
    run_scalar("untreaded_ml_length", "m", "medial-lateral length of the untreaded worn surface"),
    run_scalar("untreaded_total_area", "m^2", "total area of the untreaded worn surface"),
    run_scalar("largest_contact_patch_area", "m^2", "largest untreaded contact patch at the reference state"),
    run_scalar("cof_<mechanism>", "1", "micro model given: one mechanism term's COF at the reference state"),
    COF,
    run_scalar("real_contact_area", "m^2", "micro model given: real contact area at the reference state"),
)

SUMMARY_SERIES = tuple(summary_series(name, unit, f"{meaning} against iteration", time_unit="1")
                       for name, unit, meaning in (
    ("volume_lost", "m^3", "outsole volume lost"), ("distance_slid", "m", "distance slid"),
    ("contact_area", "m^2", "reference-state contact area"), ("mean_pressure", "Pa", "reference-state mean pressure"),
    ("untreaded_area", "m^2", "untreaded worn area"), ("remesh_count", "1", "remeshes"),
    ("cof", "1", "micro model given: whole-shoe COF")))

SUMMARY = (
    *SUMMARY_SERIES,
    summary_scalar("stopped", "1", "1 when the loop stopped early"),
    summary_scalar("stop_reason", "1", "the stop's StopReason code (0: none)"),
    summary_scalar("last_good_iteration", "1", "the last iteration completed"),
    summary_field("block_wear_through_iteration", "1", "iteration at which each tread block wore through (NaN: never)"),
    summary_field("block_centroid", "m", "centroid of every tread block"),
)

OUTPUTS = RUN + SUMMARY
