"""The macro heel contact: a heel mesh held by a rigid last, pressed on a rigid floor tilted by the shoe-floor
angle, relaxed to a target normal force; per contact face pressure and area."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import InputError, SimulationError

from .floor import PlaneFloor, tilted_floor_normal
from .mesh import SolidMesh, solid_mesh_from_volume_mesh
from .relaxation import RelaxationOptions, RelaxedState, relax_to_normal_force, relaxed_state
from .solver import SolidSolver3D

MAX_SHOE_FLOOR_ANGLE_DEG = 45.0
MAX_LATERAL_ANGLE_DEG = 45.0


@dataclass(frozen=True)
class HeelStart:
    """A converged heel contact to warm-start the next contact of the same state from (SI, shoe frame).

    relaxed: the displacements, last position and damping it converged with. node_position_m:
    (nodes, 3) the reference node positions of the mesh it converged on. floor_point_m,
    floor_normal: (3,) the floor it was pressed on. Arrays are float64 and round-trip through a
    file exactly (the solver's float32 values widened), so a start read back repeats a run.
    """

    relaxed: RelaxedState
    node_position_m: np.ndarray
    floor_point_m: np.ndarray
    floor_normal: np.ndarray


@dataclass(frozen=True)
class HeelContactResult:
    """A converged heel contact (SI units; vectors in the shoe frame).

    face_pressure_pa: (faces,) p_i, Pa, per contact face of the mesh (0 out of contact).
    face_area_m2: (faces,) A_i, m^2, real contact area of each face (rule in kernels.contact3d).
    face_centroid_m: (faces, 3) m, current centroids of the contact faces.
    contact_area_m2: sum A_i. mean_pressure_pa: sum p_i A_i / sum A_i. peak_pressure_pa: max p_i.
    centre_of_pressure_m: (3,) m, sum p_i A_i c_i / sum p_i A_i.
    normal_force_n: the target F_N. contact_force_n: sum p_i A_i. last_force_n: force of the heel
    on the last along the floor normal. force_balance_error: |sum p_i A_i - F_N| / F_N.
    kinetic_energy_ratio: kinetic / internal energy at the end. hourglass_energy_ratio: hourglass /
    internal energy. last_push_m: the last's travel towards the floor, m.
    floor_point_m, floor_normal: (3,) the floor plane. step_count, wall_time_s (s, relaxation only),
    setup_time_s (s, model build), element_steps_per_second. time_step_s: s. added_mass_fraction.
    damping_rate: 1/s. converged: True (a non-converged run raises instead). start: this contact as a
    HeelStart for the next one. warm_started: whether this contact began from a given start.
    """

    face_pressure_pa: np.ndarray
    face_area_m2: np.ndarray
    face_centroid_m: np.ndarray
    contact_area_m2: float
    mean_pressure_pa: float
    peak_pressure_pa: float
    centre_of_pressure_m: np.ndarray
    normal_force_n: float
    contact_force_n: float
    last_force_n: float
    force_balance_error: float
    kinetic_energy_ratio: float
    hourglass_energy_ratio: float
    last_push_m: float
    floor_point_m: np.ndarray
    floor_normal: np.ndarray
    step_count: int
    wall_time_s: float
    setup_time_s: float
    element_steps_per_second: float
    time_step_s: float
    added_mass_fraction: float
    damping_rate: float
    converged: bool
    start: HeelStart | None = None
    warm_started: bool = False


def _checked_angle(value, key: str, low_deg: float, high_deg: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not low_deg <= math.degrees(value) <= high_deg:
        shown = math.degrees(value) if isinstance(value, (int, float)) and math.isfinite(value) else value
        raise InputError("angle out of range", key=key, value=shown, valid=f"{low_deg:g} to {high_deg:g} deg")
    return float(value)


def contact_summary(solver: SolidSolver3D) -> dict:
    """Per-face p_i, A_i, centroids and their totals at the solver's current state (host side)."""
    pressure, area = solver.evaluate_contact_faces()
    mesh = solver.model.mesh
    # Corners as each face sees them (a face across a periodic seam sees the merged nodes shifted by the
    # period), moved by the nodes' displacement: the positions the contact kernel uses.
    centroid = (mesh.contact_face_positions + solver.absolute_displacement()[mesh.contact_faces]).mean(axis=1)
    force = pressure * area
    total_force = float(force.sum())
    total_area = float(area.sum())
    centre = (force[:, None] * centroid).sum(axis=0) / total_force if total_force > 0.0 else np.full(3, np.nan)
    return {"face_pressure_pa": pressure, "face_area_m2": area, "face_centroid_m": centroid,
            "contact_area_m2": total_area, "contact_force_n": total_force,
            "mean_pressure_pa": total_force / total_area if total_area > 0.0 else 0.0,
            "peak_pressure_pa": float(pressure.max()) if pressure.size else 0.0, "centre_of_pressure_m": centre}


def _shifted_start(start: HeelStart | None, floor: PlaneFloor, mesh: SolidMesh) -> RelaxedState | None:
    """`start` for `mesh` pressed on `floor`, or None (cold start) when it does not fit.

    The floor is placed touching the heel's lowest point, and wear moves both that point and the
    contact surface, so the start's displacements are translated along the normal by s, chosen so
    that the nodes in contact at the start keep their penetrations on average (weighted by
    penetration, i.e. by penalty force): then the start carries about the load it carried.
    """
    if start is None or np.shape(start.relaxed.node_displacement_m) != (mesh.node_count, 3) \
            or np.shape(start.node_position_m) != (mesh.node_count, 3) \
            or not np.allclose(start.floor_normal, floor.normal, rtol=0.0, atol=1e-12):
        return None
    normal, relaxed = floor.normal, start.relaxed
    gap_before = (start.node_position_m + relaxed.node_displacement_m - start.floor_point_m) @ normal
    gap_now = (mesh.node_positions + relaxed.node_displacement_m - floor.point) @ normal
    weight = np.maximum(-gap_before, 0.0)
    shift = float(np.sum(weight * (gap_before - gap_now)) / np.sum(weight)) if np.sum(weight) > 0.0 \
        else float(np.dot(normal, floor.point - start.floor_point_m))
    return RelaxedState(node_displacement_m=relaxed.node_displacement_m + normal * shift,
                        last_displacement_m=relaxed.last_displacement_m + normal * shift,
                        damping_rate=relaxed.damping_rate)


def run_heel_contact(volume_mesh, material, *, normal_force_n: float, angle_rad: float,
                     lateral_angle_rad: float = 0.0, device: str = "cpu",
                     options: RelaxationOptions = RelaxationOptions(),
                     start: HeelStart | None = None) -> HeelContactResult:
    """Press a heel on the floor at the shoe-floor angle until the floor carries `normal_force_n` (N).

    volume_mesh: a hex8 `shoetrib.meshing.VolumeMesh` (or a SolidMesh) in the shoe frame, its top
    nodes held by the rigid last. material: a MaterialLaw. angle_rad: shoe-floor angle, 0 to 45 deg;
    lateral_angle_rad: -45 to 45 deg (see floor.tilted_floor_normal). The floor plane starts touching
    the heel's lowest point along its normal, and the last moves along -normal. Raises InputError
    for bad input, SimulationError when the heel cannot carry the load or does not converge.

    start: a previous contact's `HeelContactResult.start` at the same angles, on a mesh with the
    same node count (e.g. the last wear iteration's): the relaxation starts from it (warm start,
    see solid3d.relaxation) and converges to the same answer within its tolerances, in far fewer
    steps when the mesh is the same or nearly so. Any other start (another node count or floor
    normal) is ignored, and a warm start that goes unstable is redone cold: `warm_started` says
    which. A wear iteration's 0.2 mm is about the whole travel of a 40 N contact, and there the
    previous state saves little (measured 4200-4800 steps warm against 4400 cold on the 4 mm
    treaded heel), so the wear loop does not use it.
    """
    angle = _checked_angle(angle_rad, "angle_deg", 0.0, MAX_SHOE_FLOOR_ANGLE_DEG)
    lateral = _checked_angle(lateral_angle_rad, "lateral_angle_deg", -MAX_LATERAL_ANGLE_DEG, MAX_LATERAL_ANGLE_DEG)
    if isinstance(normal_force_n, bool) or not isinstance(normal_force_n, (int, float)) \
            or not math.isfinite(normal_force_n) or normal_force_n <= 0.0:
        raise InputError("the normal force must be a positive number", key="normal_force_n", value=normal_force_n,
                         valid="> 0 N")
    mesh = volume_mesh if isinstance(volume_mesh, SolidMesh) else solid_mesh_from_volume_mesh(volume_mesh)
    started = time.perf_counter()
    normal = tilted_floor_normal(angle, lateral)
    floor = PlaneFloor.touching(mesh.node_positions[mesh.contact_nodes], normal)
    solver = SolidSolver3D(mesh, material, floor, options=options.solver, device=device)
    setup = time.perf_counter() - started
    warm = _shifted_start(start, floor, mesh)
    try:
        report = relax_to_normal_force(solver, float(normal_force_n), options=options, start=warm)
    except SimulationError:
        if warm is None:
            raise
        # A start too far from this mesh's equilibrium can strike it hard enough to invert an element
        # (measured: a 250 N heel started from the previous wear iteration's state); start cold instead.
        warm = None
        solver = SolidSolver3D(mesh, material, floor, options=options.solver, device=device)
        report = relax_to_normal_force(solver, float(normal_force_n), options=options)
    summary = contact_summary(solver)
    series = solver.series()
    internal = series["free_energy"][-1] + series["hourglass_energy"][-1] + series["contact_energy"][-1]
    return HeelContactResult(
        **summary,
        normal_force_n=float(normal_force_n),
        last_force_n=report.last_force_n,
        force_balance_error=abs(summary["contact_force_n"] - normal_force_n) / normal_force_n,
        kinetic_energy_ratio=report.kinetic_energy_ratio,
        hourglass_energy_ratio=float(series["hourglass_energy"][-1] / internal) if internal > 0.0 else 0.0,
        last_push_m=report.last_push_m,
        floor_point_m=floor.point, floor_normal=floor.normal,
        step_count=report.step_count, wall_time_s=report.wall_time_s, setup_time_s=setup,
        element_steps_per_second=report.element_steps_per_second, time_step_s=solver.time_step,
        added_mass_fraction=solver.model.added_mass_fraction, damping_rate=report.damping_rate,
        converged=report.converged,
        start=HeelStart(relaxed=relaxed_state(solver, report.damping_rate),
                        node_position_m=np.array(mesh.node_positions, dtype=np.float64), floor_point_m=np.array(floor.point),
                        floor_normal=np.array(floor.normal)),
        warm_started=warm is not None)
