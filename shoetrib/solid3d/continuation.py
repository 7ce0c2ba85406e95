"""Coarse-to-fine continuation of the heel contact: a converged coarse heel, interpolated inside its hexahedra onto
a finer mesh of the same body, starts the finer relaxation (solid3d.heel's warm start).

Why inside the hexahedra. Each fine node takes the displacement of the coarse element that holds it,
u(X) = sum_I N_I(xi) u_I with N_I the trilinear shape functions and xi the node's parametric
coordinates in that element (a few Newton steps of X(xi) = sum_I N_I(xi) X_I). This is the coarse
solution itself, continuous across shared faces, and it never reads a node on the other side of a
groove or of the curved bevel: an interpolation over a triangulation of the node cloud did (its
convex hull spans the grooves), and the fine heel it started inverted an element within 100 steps.
A fine node that no coarse element holds (on a bevel the coarse chords cut inside the arc, by the
sag of the chord) takes the value at the nearest point of its nearest coarse element, the parametric
coordinates clamped to the element (a constant extrapolation along the outward normal over that
sag, never a linear one that could run away on a flat contact element).

The start keeps the coarse last's displacement; solid3d.heel._shifted_start then translates the whole
start along the floor normal so that the fine nodes in contact keep their penetrations on average,
whatever the small difference in the lowest point the two meshes put the floor at.

What it buys (macro-bench treaded heel, 250 N / 7 deg, steps of the fine mesh; "equivalent" adds the
coarse steps weighted by the element counts). The warm fine solve always took fewer steps than a cold
one, but a chain only pays where the coarse answer is close: the last's travel is 0.555 / 0.434 /
0.524 / 0.523 mm at 8 / 4 / 2.5 / 1.6 mm elements (the bevel's chords and the contact layer change
with the mesh), so
- damped, 8 -> 4 mm: 7 600 warm (9 820 equivalent) against 8 600 cold; 4 -> 2.5 mm: 6 400 (10 310)
  against 8 200; 2.5 -> 1.6 mm: 8 200 (10 670) against 13 400;
- FIRE, 4 -> 2.5 -> 1.6 mm: 4 000 + 5 000 + 3 400 steps (5 460 equivalent) against 13 400 damped
  cold; "fire-damped" (solid3d.relaxation): 5 200 + 3 200 + 3 600 (5 280 equivalent);
- at 50 N FIRE's 4 -> 2.5 mm took 83 600 warm steps (its slow bounce), "fire-damped" 4 800
  (8 080 equivalent, against 8 200 damped cold); at 1100 N the start struck the 2.5 mm heel and
  was redone cold.
The warm answers agreed with the cold damped ones within 0.03 % in contact area and 0.3 % in face
pressures (L2), except "fire-damped" on 1.6 mm: 1.05 % (the pressure of 8 of 222 contact faces off by
up to 4 % of the peak, the contact force 0.2 % high), a state the convergence checks pass. With the
travel check tightened to 3e-5 for both, that chain took 9 220 equivalent steps against 14 600 damped
cold and agreed within 0.09 %.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import InputError

from .heel import HeelContactResult, HeelStart, run_heel_contact
from .mesh import SolidMesh, solid_mesh_from_volume_mesh
from .relaxation import RelaxationOptions, RelaxedState

# Natural coordinates of the VTK hex8 nodes (bottom face 0-3, top face 4-7 above them).
HEX_NATURAL = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                        [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)
NEWTON_STEPS = 12
NEWTON_TOLERANCE_M = 1e-14  # about 100 float64 round-offs of a heel-sized coordinate
NATURAL_LIMIT = 4.0
CANDIDATES = 6  # coarse elements tried per fine node, nearest by bounding box first
SEARCH_MARGIN = 0.25  # of the largest element radius: how far outside its sphere a point still finds an element


def trilinear_weights(natural: np.ndarray) -> np.ndarray:
    """(..., 8) shape functions N_I at natural coordinates (..., 3) in [-1, 1]^3 (VTK hex8 order)."""
    factors = 0.5 * (1.0 + natural[..., None, :] * HEX_NATURAL)  # (..., 8, 3)
    return factors.prod(axis=-1)


def _weight_gradients(natural: np.ndarray) -> np.ndarray:
    """(..., 8, 3) dN_I / dxi_j."""
    factors = 0.5 * (1.0 + natural[..., None, :] * HEX_NATURAL)
    gradient = np.empty(factors.shape)
    for j in range(3):
        others = [k for k in range(3) if k != j]
        gradient[..., j] = 0.5 * HEX_NATURAL[:, j] * factors[..., others[0]] * factors[..., others[1]]
    return gradient


def natural_coordinates(point_m: np.ndarray, element_node_m: np.ndarray) -> np.ndarray:
    """(P, 3) natural coordinates of points (P, 3) in hexahedra (P, 8, 3) by Newton on X(xi) = point.

    Pairs stop iterating once their residual is below NEWTON_TOLERANCE_M. The coordinates are kept
    within [-NATURAL_LIMIT, NATURAL_LIMIT] (a point in a neighbouring element converges at up to 3; one
    farther out need not converge, only come out outside), and a step is skipped where the Jacobian
    is singular (a far extrapolation of a distorted element)."""
    natural = np.zeros_like(point_m)
    active = np.arange(len(point_m))
    for _ in range(NEWTON_STEPS):
        nodes = element_node_m[active]
        residual = np.einsum("pi,pij->pj", trilinear_weights(natural[active]), nodes) - point_m[active]
        moving = np.linalg.norm(residual, axis=1) > NEWTON_TOLERANCE_M
        active, nodes, residual = active[moving], nodes[moving], residual[moving]
        if active.size == 0:
            break
        jacobian = np.einsum("pij,pik->pjk", nodes, _weight_gradients(natural[active]))  # dX_j / dxi_k
        determinant = np.linalg.det(jacobian)
        regular = np.abs(determinant) > 1e-30
        step = np.zeros_like(residual)
        step[regular] = np.linalg.solve(jacobian[regular], residual[regular][..., None])[..., 0]
        natural[active] = np.clip(natural[active] - step, -NATURAL_LIMIT, NATURAL_LIMIT)
    return natural


def locate_in_hexahedra(point_m: np.ndarray, element_node_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each point (N, 3), m: the hexahedron of (E, 8, 3) that holds it, or else the nearest one.

    Returns (element (N,) int, natural coordinates (N, 3) clamped to [-1, 1], distance (N,) m from the
    point to the element's point at those coordinates: 0 to round-off inside). Candidates: the
    CANDIDATES elements whose bounding boxes lie nearest the point, among those whose circumscribed
    sphere (grown by SEARCH_MARGIN of the largest radius) holds it, or all elements for a point that
    no sphere holds."""
    from scipy.spatial import cKDTree

    point_m = np.asarray(point_m, dtype=np.float64)
    low = element_node_m.min(axis=1)
    high = element_node_m.max(axis=1)
    centre = element_node_m.mean(axis=1)
    radius = np.linalg.norm(element_node_m - centre[:, None], axis=2).max(axis=1)
    reach = radius + SEARCH_MARGIN * radius.max()
    found = cKDTree(point_m).query_ball_point(centre, reach)
    pair_element = np.repeat(np.arange(len(centre)), [len(f) for f in found])
    pair_point = np.concatenate([np.asarray(f, dtype=np.int64) for f in found]) if len(found) else np.zeros(0, int)
    lonely = np.setdiff1d(np.arange(len(point_m)), pair_point)
    if lonely.size:  # points outside every sphere: try every element
        pair_element = np.concatenate([pair_element, np.tile(np.arange(len(centre)), lonely.size)])
        pair_point = np.concatenate([pair_point, np.repeat(lonely, len(centre))])
    gap = np.maximum(np.maximum(low[pair_element] - point_m[pair_point], point_m[pair_point] - high[pair_element]), 0.0)
    box_distance = np.sqrt((gap * gap).sum(axis=1))
    order = np.lexsort((box_distance, pair_point))  # by point, nearest boxes first
    pair_point, pair_element = pair_point[order], pair_element[order]
    first_of_point = np.searchsorted(pair_point, pair_point, side="left")
    kept = np.arange(len(pair_point)) - first_of_point < CANDIDATES
    pair_point, pair_element = pair_point[kept], pair_element[kept]
    pair_nodes = element_node_m[pair_element]
    pair_natural = np.clip(natural_coordinates(point_m[pair_point], pair_nodes), -1.0, 1.0)
    image = np.einsum("pi,pij->pj", trilinear_weights(pair_natural), pair_nodes)
    pair_distance = np.linalg.norm(image - point_m[pair_point], axis=1)
    order = np.lexsort((pair_distance, pair_point))
    best = order[np.searchsorted(pair_point[order], np.arange(len(point_m)), side="left")]
    return pair_element[best], pair_natural[best], pair_distance[best]


def interpolated_displacement(coarse_mesh: SolidMesh, coarse_displacement_m: np.ndarray,
                              fine_node_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The coarse displacement field (nodes, 3), m, at the points `fine_node_m` (N, 3), m, by trilinear
    interpolation inside the coarse hexahedra (module docstring). Returns (displacement (N, 3) m, image
    (N, 3) m: the coarse reference point each value was taken at, the point itself inside the coarse body)."""
    element, natural, _ = locate_in_hexahedra(np.asarray(fine_node_m, dtype=np.float64),
                                              coarse_mesh.element_node_positions)
    weights = trilinear_weights(natural)
    nodes = coarse_mesh.element_nodes[element]
    displacement = np.einsum("ni,nij->nj", weights, np.asarray(coarse_displacement_m, dtype=np.float64)[nodes])
    image = np.einsum("ni,nij->nj", weights, coarse_mesh.element_node_positions[element])
    return displacement, image


def _solid(mesh) -> SolidMesh:
    return mesh if isinstance(mesh, SolidMesh) else solid_mesh_from_volume_mesh(mesh)


def interpolated_start(coarse_start: HeelStart, coarse_mesh, fine_mesh) -> HeelStart:
    """A start for `fine_mesh` (VolumeMesh or SolidMesh of the same body) from a converged contact on
    `coarse_mesh`: its `HeelContactResult.start`. Pass it as `run_heel_contact(fine_mesh, ..., start=...)`
    at the same angles; the heel then shifts it onto its own floor (solid3d.heel._shifted_start).

    The fine contact surface is not the coarse one: on the bevel the fine nodes stand out of the
    coarse chords by their sag (0.51 mm for the 8 mm heel's 30 degree chords, 0.13 mm for the 4 mm
    heel's 15 degree ones, against a travel of 0.43 mm at 250 N), so the interpolated displacement
    alone presses them that much deeper into the floor than the coarse surface was (measured: an
    element inverted within 100 steps, 8 -> 4 and 4 -> 2.5 mm). So the whole start moves off the
    floor along its normal until no fine contact node penetrates deeper than the coarse surface does
    at its image (nor at all where that surface is clear of the floor); the fine heel then presses on by that
    much itself (its elastic response, not a kinematic guess, shapes the bevel). Setting those nodes
    to the coarse gaps instead, the correction spread into the body by a graph-harmonic extension,
    compressed the first layer (J = 0.93 with K/G = 500) and blew up within 10 steps.
    Raises InputError when `coarse_start` does not belong to `coarse_mesh`.
    """
    coarse, fine = _solid(coarse_mesh), _solid(fine_mesh)
    if np.shape(coarse_start.relaxed.node_displacement_m) != (coarse.node_count, 3):
        raise InputError("the coarse start does not belong to the coarse mesh", key="coarse_start",
                         value=f"{len(coarse_start.relaxed.node_displacement_m)} nodes",
                         valid=f"{coarse.node_count} nodes, those of the coarse mesh")
    displacement, image = interpolated_displacement(coarse, coarse_start.relaxed.node_displacement_m,
                                                    fine.node_positions)
    normal = np.asarray(coarse_start.floor_normal, dtype=np.float64)
    floor_point = np.asarray(coarse_start.floor_point_m, dtype=np.float64)
    surface = fine.contact_nodes
    fine_gap = (fine.node_positions[surface] + displacement[surface] - floor_point) @ normal
    coarse_gap = (image[surface] + displacement[surface] - floor_point) @ normal
    # A fine node may go as deep as the coarse surface at its image, and no deeper than the floor where
    # that surface is clear of it.
    lift = max(float(np.max(np.minimum(coarse_gap, 0.0) - fine_gap)), 0.0) if surface.size else 0.0
    displacement = displacement + lift * normal
    last = np.array(coarse_start.relaxed.last_displacement_m, dtype=np.float64) + lift * normal
    relaxed = RelaxedState(node_displacement_m=displacement, last_displacement_m=last,
                           damping_rate=coarse_start.relaxed.damping_rate)
    return HeelStart(relaxed=relaxed, node_position_m=np.array(fine.node_positions, dtype=np.float64),
                     floor_point_m=floor_point.copy(), floor_normal=normal.copy())


@dataclass(frozen=True)
class ContinuationResult:
    """A coarse-to-fine chain of heel contacts. finest: the finest mesh's HeelContactResult (the answer).
    levels: every level's result, coarse to fine. equivalent_steps: the chain's element-steps over the
    finest mesh's element count, the figure to set against a cold run's step count on that mesh.
    interpolation_time_s: s, spent building the starts."""

    finest: HeelContactResult
    levels: tuple
    equivalent_steps: float
    interpolation_time_s: float


def run_heel_continuation(volume_meshes, material, *, normal_force_n: float, angle_rad: float,
                          lateral_angle_rad: float = 0.0, device: str = "cpu",
                          options: RelaxationOptions = RelaxationOptions()) -> ContinuationResult:
    """`run_heel_contact` on each of `volume_meshes` (the same heel, coarse to fine), each level started from the
    one before by `interpolated_start`. Arguments as `run_heel_contact`'s. Raises InputError for an empty
    mesh list, before any solve.

    Measured: see the module docstring (on the 45k-hex heel at 250 N, 4 -> 2.5 -> 1.6 mm took 5 460
    equivalent steps with FIRE, against 13 400 damped cold).
    """
    meshes = list(volume_meshes)
    if not meshes:
        raise InputError("the continuation needs at least one mesh", key="volume_meshes", value=0,
                         valid="one or more meshes, coarse to fine")
    levels, previous, element_steps, interpolation = [], None, 0.0, 0.0
    for mesh in meshes:
        started = time.perf_counter()
        start = interpolated_start(levels[-1].start, previous, mesh) if levels else None
        interpolation += time.perf_counter() - started
        result = run_heel_contact(mesh, material, normal_force_n=normal_force_n, angle_rad=angle_rad,
                                  lateral_angle_rad=lateral_angle_rad, device=device, options=options, start=start)
        element_steps += result.step_count * _solid(mesh).element_count
        levels.append(result)
        previous = mesh
    return ContinuationResult(finest=levels[-1], levels=tuple(levels),
                              equivalent_steps=element_steps / _solid(meshes[-1]).element_count,
                              interpolation_time_s=interpolation)
