"""One wear iteration: the schedule's heel contacts, nodal wear from the law, the surface moved, the mesh checked
and regenerated when its quality falls under the thresholds, and the worn outsole measured at a reference state.

Two modes (SCIENCE.md sec. 4). Location mode scales the schedule's slip so the largest nodal wear
of the iteration equals the cap (0.2 mm in the dissertation): where the outsole wears matters, k
drops out of the shape (the slip reported is what the given k would need). Physical mode wears
with the given k over the schedule's sliding distances, split into equal sub-steps so that no
iteration removes more than the cap anywhere; each iteration applies one such sub-step with the
contact recomputed before it. Every built-in wear law is linear in slip, which both modes use.

A loop that cannot go on stops: the state of the last good iteration is kept and the reason is one
of `StopReason`.
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import numpy as np

from shoetrib.foundation.errors import SimulationError
from shoetrib.meshing.elements import ElementType
from shoetrib.meshing.quality import element_aspect_ratios
from shoetrib.meshing.volume_mesh import VolumeMesh
from shoetrib.wear.column_outsole import (ColumnDesign, ColumnMesh, build_mesh, regraded, state_from_mesh)
from shoetrib.wear.surface import moved_nodes, smoothed_depth, surface_nodes


class WearMode(str, enum.Enum):
    LOCATION = "location"
    PHYSICAL = "physical"


class StopReason(enum.IntEnum):
    """Why a wear loop stopped early (stored as the integer code, scalar `stop_reason`)."""

    NONE = 0
    MESH_INVERTED = 1  # the moved surface turned elements inside out and remeshing is off
    WORN_TO_LAST = 2  # the wear reached the top layer: nothing left to regenerate a mesh in
    NO_WEAR = 3  # no node carries pressure with a positive wear rate
    CONTACT_FAILED = 4  # a heel contact of the schedule or the reference state did not converge

    @property
    def text(self) -> str:
        return STOP_TEXT[self]


STOP_TEXT = {
    StopReason.NONE: "not stopped",
    StopReason.MESH_INVERTED: "the worn surface turned elements inside out and remeshing is off",
    StopReason.WORN_TO_LAST: "the outsole wore through to the last (less than the minimum body thickness left)",
    StopReason.NO_WEAR: "no node carries contact pressure with a positive wear rate",
    StopReason.CONTACT_FAILED: "a heel contact did not converge",
}


@dataclass(frozen=True)
class ContactState:
    """One contact state of the schedule: force (N), angles (rad), sliding distance (m) per schedule pass."""

    normal_force_n: float
    angle_rad: float
    lateral_angle_rad: float
    slip_m: float


@dataclass(frozen=True)
class WearSettings:
    """How the loop wears. depth_cap_m: largest nodal wear per iteration. min_scaled_jacobian and
    aspect_ratio_growth: remesh when the moved mesh's smallest scaled Jacobian falls under the first,
    or its largest aspect ratio exceeds the second times the value after the last remesh.
    wear_through_m: a cell with less tread left (mean over its corners) has worn through.
    min_body_m: stop when less than this is left between the groove-floor level and the top.
    shear_cof: nodal shear = shear_cof p, for laws that need the frictional shear stress."""

    law: Any
    schedule: tuple[ContactState, ...]
    reference: ContactState
    mode: WearMode = WearMode.LOCATION
    depth_cap_m: float = 2e-4
    remesh: bool = True
    min_scaled_jacobian: float = 0.5
    aspect_ratio_growth: float = 2.0
    wear_through_m: float = 1e-4
    min_body_m: float = 1e-3
    smoothing_passes: int = 0
    shear_cof: float | None = None


@dataclass
class WearState:
    """Everything the next iteration needs (and what a checkpoint holds). Lengths m, areas m^2, volumes m^3.

    wear_depth_m (nx+1, ny+1): accumulated normal wear of each node column's lowest surface node.
    reference_aspect_ratio (elements,): each element's aspect ratio right after the last remesh (or
    of the design mesh); remeshing is judged on each element's growth against it.
    """

    iteration: int
    column_mesh: ColumnMesh
    tread_cell: np.ndarray
    wear_depth_m: np.ndarray
    slip_m: float = 0.0
    wear_volume_m3: float = 0.0
    sliver_volume_m3: float = 0.0
    remesh_count: int = 0
    reference_aspect_ratio: np.ndarray = None
    stop_reason: StopReason = StopReason.NONE
    stopped_at: int = -1  # the iteration that could not be completed


@dataclass
class IterationRecord:
    """What one iteration measured (SI)."""

    wear_increment_m: np.ndarray  # (nx+1, ny+1)
    wear_volume_m3: float  # sum dh_i A_i
    mesh_volume_change_m3: float  # volume before minus after the move
    slip_m: float
    remeshed: bool
    remesh_volume_change_m3: float = 0.0  # moved mesh volume minus remeshed volume
    sliver_volume_m3: float = 0.0
    quality_before: dict = field(default_factory=dict)
    quality_after: dict = field(default_factory=dict)
    peak_depth_m: float = 0.0
    contact_seconds: float = 0.0
    remesh_seconds: float = 0.0
    reference: Any = None  # HeelContactResult at the reference state
    moved_contact_area_m2: float = math.nan  # reference-state contact area on the moved mesh, when remeshed


def initial_state(design: ColumnDesign, column_mesh: ColumnMesh) -> WearState:
    return WearState(iteration=0, column_mesh=column_mesh, tread_cell=design.block_cell.copy(),
                     wear_depth_m=np.zeros(design.grid_shape),
                     reference_aspect_ratio=element_aspect(column_mesh.mesh))


def element_aspect(mesh: VolumeMesh) -> np.ndarray:
    """Longest over shortest edge of every element."""
    return element_aspect_ratios(mesh.nodes, mesh.elements, mesh.element_type)


def _quality(mesh: VolumeMesh) -> dict:
    q = mesh.quality
    return {"scaled_jacobian_min": q.scaled_jacobian_min, "aspect_ratio_max": q.aspect_ratio_max,
            "inverted_count": q.inverted_count, "volume_m3": q.volume_total_m3}


def _with_nodes(column_mesh: ColumnMesh, nodes: np.ndarray) -> ColumnMesh:
    mesh = column_mesh.mesh
    return replace(column_mesh, mesh=VolumeMesh.assemble(
        nodes, mesh.elements, ElementType.HEX8, contact_faces=mesh.contact_faces,
        contact_face_elements=mesh.contact_face_elements, top_nodes=mesh.top_nodes))


def _lowest_surface_node(column_mesh: ColumnMesh, surface_node: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(positions into surface_node, flat column index) of each column's lowest surface node."""
    column = column_mesh.column_index(surface_node)
    level = column_mesh.level[surface_node]
    order = np.lexsort((level, column))
    first = np.concatenate([[True], column[order][1:] != column[order][:-1]])
    return order[first], column[order][first]


def schedule_depth(law, surface, pressures: list[np.ndarray], schedule, shear_cof) -> np.ndarray:
    """Nodal wear depth (m) of one whole schedule pass: the sum over its contact states."""
    total = np.zeros(surface.node.size)
    for pressure, state in zip(pressures, schedule):
        shear = None if shear_cof is None else shear_cof * pressure
        total += np.asarray(law.wear_depth(pressure, state.slip_m, shear_stress_pa=shear), dtype=np.float64)
    return total


def step_fraction(peak_depth_m: float, settings: WearSettings) -> float:
    """Fraction of a schedule pass one iteration applies: the cap over the peak (location mode), or one
    of ceil(peak / cap) equal sub-steps (physical mode)."""
    if settings.mode is WearMode.LOCATION:
        return settings.depth_cap_m / peak_depth_m
    return 1.0 / max(1, math.ceil(peak_depth_m / settings.depth_cap_m * (1.0 - 1e-12)))


def iterate(state: WearState, design: ColumnDesign, settings: WearSettings, contact: Callable,
            *, reference: bool = True) -> tuple[WearState, IterationRecord | None]:
    """Wear one iteration. `contact(mesh, ContactState)` returns a HeelContactResult (it may raise
    SimulationError). Returns the new state and its record, or the old state marked stopped and None."""
    mesh = state.column_mesh.mesh
    surface = surface_nodes(mesh.nodes, mesh.contact_faces)
    started = time.perf_counter()
    try:
        results = [contact(mesh, contact_state) for contact_state in settings.schedule]
    except SimulationError:
        return _stopped(state, StopReason.CONTACT_FAILED), None
    pressures = [surface.nodal_pressure_pa(r.face_pressure_pa, r.face_area_m2) for r in results]
    full = schedule_depth(settings.law, surface, pressures, settings.schedule, settings.shear_cof)
    peak = float(full.max(initial=0.0))
    if not peak > 0.0:
        return _stopped(state, StopReason.NO_WEAR), None
    fraction = step_fraction(peak, settings)
    depth = smoothed_depth(surface, full * fraction, passes=settings.smoothing_passes)
    slip = fraction * sum(s.slip_m for s in settings.schedule)
    contact_seconds = time.perf_counter() - started

    moved = _with_nodes(state.column_mesh, moved_nodes(mesh.nodes, surface, depth))
    record = IterationRecord(wear_increment_m=np.zeros(design.grid_shape),
                             wear_volume_m3=float(np.sum(depth * surface.area_m2)),
                             mesh_volume_change_m3=mesh.volume_m3 - moved.mesh.volume_m3, slip_m=slip,
                             remeshed=False, quality_before=_quality(moved.mesh), peak_depth_m=float(depth.max()),
                             contact_seconds=contact_seconds)
    position, column = _lowest_surface_node(state.column_mesh, surface.node)
    increment = record.wear_increment_m.reshape(-1)
    increment[column] = depth[position]

    quality = moved.mesh.quality
    growth = float(np.max(element_aspect(moved.mesh) / state.reference_aspect_ratio))
    record.quality_before["aspect_ratio_growth_max"] = growth
    needs_remesh = quality.inverted_count > 0 or quality.scaled_jacobian_min < settings.min_scaled_jacobian \
        or growth > settings.aspect_ratio_growth
    new_mesh, tread_cell = moved, state.tread_cell
    reference_aspect = state.reference_aspect_ratio
    if needs_remesh and not settings.remesh:
        if quality.inverted_count > 0:
            return _stopped(state, StopReason.MESH_INVERTED), None
    elif needs_remesh:
        remesh_started = time.perf_counter()
        worn = state_from_mesh(design, moved, state.tread_cell)
        regrown, sliver = regraded(design, worn, wear_through_m=settings.wear_through_m)
        if float(np.min(design.top_m - regrown.floor_m)) < settings.min_body_m:
            return _stopped(state, StopReason.WORN_TO_LAST), None
        new_mesh, tread_cell = build_mesh(design, regrown), regrown.tread_cell
        reference_aspect = element_aspect(new_mesh.mesh)
        record.remeshed = True
        record.sliver_volume_m3 = sliver
        record.remesh_volume_change_m3 = moved.mesh.volume_m3 - new_mesh.mesh.volume_m3
        record.quality_after = _quality(new_mesh.mesh)
        record.remesh_seconds = time.perf_counter() - remesh_started
        if reference and quality.inverted_count == 0:  # an inverted moved mesh cannot be pressed at all
            try:
                record.moved_contact_area_m2 = contact(moved.mesh, settings.reference).contact_area_m2
            except SimulationError:
                pass  # the moved mesh was going to be replaced; its reference area is only a check
    if reference:
        try:
            record.reference = contact(new_mesh.mesh, settings.reference)
        except SimulationError:
            return _stopped(state, StopReason.CONTACT_FAILED), None
    new_state = WearState(
        iteration=state.iteration + 1, column_mesh=new_mesh, tread_cell=tread_cell,
        wear_depth_m=state.wear_depth_m + record.wear_increment_m, slip_m=state.slip_m + slip,
        wear_volume_m3=state.wear_volume_m3 + record.wear_volume_m3,
        sliver_volume_m3=state.sliver_volume_m3 + record.sliver_volume_m3,
        remesh_count=state.remesh_count + int(record.remeshed), reference_aspect_ratio=reference_aspect)
    return new_state, record


def _stopped(state: WearState, reason: StopReason) -> WearState:
    return replace(state, stop_reason=reason, stopped_at=state.iteration + 1)


# --- checkpoints -------------------------------------------------------------------------------

def save_state(state: WearState, path) -> None:
    """Write a state to an .npz file atomically (a temporary beside it, then renamed)."""
    import os
    from pathlib import Path

    path = Path(path)
    mesh = state.column_mesh.mesh
    temporary = path.with_name(path.name + ".tmp.npz")
    np.savez(temporary, iteration=state.iteration, nodes=mesh.nodes, elements=mesh.elements,
             contact_faces=mesh.contact_faces, contact_face_elements=mesh.contact_face_elements,
             top_nodes=mesh.top_nodes, grid_i=state.column_mesh.grid_i, grid_j=state.column_mesh.grid_j,
             level=state.column_mesh.level, tread_cell=state.tread_cell, wear_depth_m=state.wear_depth_m,
             reference_aspect_ratio=state.reference_aspect_ratio,
             scalars=np.array([state.slip_m, state.wear_volume_m3, state.sliver_volume_m3, state.remesh_count,
                               int(state.stop_reason), state.stopped_at]))
    os.replace(temporary, path)


def load_state(path) -> WearState:
    with np.load(path) as data:
        mesh = VolumeMesh.assemble(data["nodes"], data["elements"], ElementType.HEX8,
                                   contact_faces=data["contact_faces"],
                                   contact_face_elements=data["contact_face_elements"], top_nodes=data["top_nodes"])
        scalars = data["scalars"]
        return WearState(iteration=int(data["iteration"]),
                         column_mesh=ColumnMesh(mesh=mesh, grid_i=data["grid_i"], grid_j=data["grid_j"],
                                                level=data["level"]),
                         tread_cell=data["tread_cell"], wear_depth_m=data["wear_depth_m"], slip_m=float(scalars[0]),
                         wear_volume_m3=float(scalars[1]), sliver_volume_m3=float(scalars[2]),
                         remesh_count=int(scalars[3]), reference_aspect_ratio=data["reference_aspect_ratio"],
                         stop_reason=StopReason(int(scalars[4])), stopped_at=int(scalars[5]))
