"""Hexahedral meshes the 3-D solver takes: from a geometry source's VolumeMesh, or structured (and periodic) blocks."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from shoetrib.foundation.errors import InputError

# VTK hex8: bottom face 0-3 counter-clockwise seen from above, 4-7 above them.
BOTTOM_FACE = np.array([0, 3, 2, 1])  # outward normal pointing down (-z)


@dataclass(frozen=True)
class SolidMesh:
    """A body of 8-node hexahedra (VTK order), z up, the contact surface at the bottom.

    node_positions: (nodes, 3) float64, m, reference coordinates. element_nodes: (elements, 8) int64.
    element_node_positions: (elements, 8, 3) float64, m, the reference coordinates each element sees;
    in a periodic mesh an element that wraps round sees the merged nodes shifted by the period.
    contact_faces: (faces, 4) int64 node indices of the faces that may touch the floor, right-hand
    normal pointing out of the body. contact_face_positions: (faces, 4, 3) float64, m, their corner
    coordinates as the face sees them. contact_face_elements: (faces,) int64, the element of each.
    top_nodes: (top,) int64, sorted, the nodes the rigid last holds. periodic_lengths: (2,) m, the
    periods in x and y, 0 where the body has free sides.
    """

    node_positions: np.ndarray
    element_nodes: np.ndarray
    element_node_positions: np.ndarray
    contact_faces: np.ndarray
    contact_face_positions: np.ndarray
    contact_face_elements: np.ndarray
    top_nodes: np.ndarray
    periodic_lengths: tuple[float, float] = (0.0, 0.0)

    @property
    def node_count(self) -> int:
        return len(self.node_positions)

    @property
    def element_count(self) -> int:
        return len(self.element_nodes)

    @property
    def contact_nodes(self) -> np.ndarray:
        """Sorted node indices on contact faces."""
        return np.unique(self.contact_faces)

    @property
    def nominal_area(self) -> float:
        """Plan area of the body, m^2: the periods where periodic, else the bounding box in x and y."""
        extent = np.ptp(self.node_positions[:, :2], axis=0)
        lengths = [p if p > 0.0 else e for p, e in zip(self.periodic_lengths, extent)]
        return float(lengths[0] * lengths[1])


def solid_mesh_from_volume_mesh(volume_mesh) -> SolidMesh:
    """The solver's view of a geometry source's `shoetrib.meshing.VolumeMesh` (hex8 only)."""
    element_type = getattr(volume_mesh.element_type, "value", volume_mesh.element_type)
    if element_type != "hex8":
        raise InputError("the 3-D explicit solver takes 8-node hexahedra", key="mesh.element_type",
                         value=element_type, valid="hex8")
    nodes = np.asarray(volume_mesh.nodes, dtype=np.float64)
    elements = np.asarray(volume_mesh.elements, dtype=np.int64)
    faces = np.asarray(volume_mesh.contact_faces, dtype=np.int64).reshape(-1, 4)
    if len(faces) == 0 or len(volume_mesh.top_nodes) == 0:
        raise InputError("the mesh needs contact faces and top nodes", key="mesh",
                         value=f"{len(faces)} contact faces, {len(volume_mesh.top_nodes)} top nodes",
                         valid="at least one of each")
    return SolidMesh(nodes, elements, nodes[elements], faces, nodes[faces],
                     np.asarray(volume_mesh.contact_face_elements, dtype=np.int64),
                     np.unique(np.asarray(volume_mesh.top_nodes, dtype=np.int64)))


def _checked_lines(name: str, lines) -> np.ndarray:
    lines = np.asarray(lines, dtype=float)
    if lines.ndim != 1 or len(lines) < 2 or np.any(np.diff(lines) <= 0.0):
        raise InputError("mesh lines must be a strictly increasing list of at least two values", key=name,
                         value=lines.tolist() if lines.size < 8 else f"{lines.size} values",
                         valid="increasing coordinates in m")
    return lines


def _check_periodic_profile(profile, x_lines, y_lines, periodic_x, periodic_y, height):
    """InputError unless the profile repeats over each periodic direction."""
    for name, periodic, start, stop in (("x", periodic_x, (x_lines[0], y_lines), (x_lines[-1], y_lines)),
                                        ("y", periodic_y, (x_lines, y_lines[0]), (x_lines, y_lines[-1]))):
        if not periodic:
            continue
        a = np.asarray(profile(*np.broadcast_arrays(*start)), dtype=float)
        b = np.asarray(profile(*np.broadcast_arrays(*stop)), dtype=float)
        mismatch = float(np.max(np.abs(b - a)))
        if mismatch > 1e-6 * height:
            raise InputError(f"the bottom profile of a block periodic in {name} must repeat over the block",
                             key="bottom_profile", value=mismatch, valid="profile(start) == profile(start + period)")


def structured_solid_mesh(x_lines, y_lines, z_lines, *,
                          bottom_profile: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
                          periodic_x: bool = False, periodic_y: bool = False) -> SolidMesh:
    """A block on the grid x_lines x y_lines x z_lines (m, increasing; z_lines[0] is the bottom).

    bottom_profile(x, y) -> dz (m) shapes the bottom: node heights move by dz(x, y) times a weight
    falling linearly from 1 at the bottom to 0 at the top, so the top stays flat (as the 2-D micro
    mesh does). periodic_x / periodic_y join the last line of nodes to the first (the block repeats
    with period x_lines[-1] - x_lines[0], resp. y); the profile must then be periodic too. Every
    bottom face is a contact face and every top node is held by the last.
    """
    x_lines = _checked_lines("x_lines", x_lines)
    y_lines = _checked_lines("y_lines", y_lines)
    z_lines = _checked_lines("z_lines", z_lines)
    period_x = float(x_lines[-1] - x_lines[0]) if periodic_x else 0.0
    period_y = float(y_lines[-1] - y_lines[0]) if periodic_y else 0.0
    nx = len(x_lines) - 1 if periodic_x else len(x_lines)
    ny = len(y_lines) - 1 if periodic_y else len(y_lines)
    nz = len(z_lines)
    gx, gy, gz = np.meshgrid(x_lines[:nx], y_lines[:ny], z_lines, indexing="ij")  # (nx, ny, nz)
    if bottom_profile is not None:
        offset = np.asarray(bottom_profile(gx[:, :, 0], gy[:, :, 0]), dtype=float)
        weight = (z_lines[-1] - z_lines) / (z_lines[-1] - z_lines[0])
        gz = gz + offset[:, :, None] * weight[None, None, :]
    positions = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)

    ci, cj, ck = np.meshgrid(np.arange(len(x_lines) - 1), np.arange(len(y_lines) - 1), np.arange(nz - 1),
                             indexing="ij")
    ci, cj, ck = ci.ravel(), cj.ravel(), ck.ravel()
    corner_i = np.array([0, 1, 1, 0, 0, 1, 1, 0])
    corner_j = np.array([0, 0, 1, 1, 0, 0, 1, 1])
    corner_k = np.array([0, 0, 0, 0, 1, 1, 1, 1])
    ii = ci[:, None] + corner_i[None, :]
    jj = cj[:, None] + corner_j[None, :]
    kk = ck[:, None] + corner_k[None, :]
    element_nodes = ((ii % nx) * ny + (jj % ny)) * nz + kk
    element_positions = positions[element_nodes].copy()
    if periodic_x:
        element_positions[..., 0] += np.where(ii == nx, period_x, 0.0)
    if periodic_y:
        element_positions[..., 1] += np.where(jj == ny, period_y, 0.0)
    if bottom_profile is not None:
        _check_periodic_profile(bottom_profile, x_lines, y_lines, periodic_x, periodic_y, float(np.ptp(z_lines)))

    first_layer = np.nonzero(ck == 0)[0]
    faces = element_nodes[first_layer][:, BOTTOM_FACE]
    face_positions = element_positions[first_layer][:, BOTTOM_FACE]
    top = np.unique(element_nodes[ck == nz - 2][:, 4:])
    return SolidMesh(positions, element_nodes.astype(np.int64), element_positions, faces.astype(np.int64),
                     face_positions, first_layer.astype(np.int64), top.astype(np.int64), (period_x, period_y))
