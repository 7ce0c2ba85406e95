"""The worn surface's nodal quantities: tributary areas, normals, pressures from face pressures, and the wear move.

Every contact face hands a quarter of its area and of its contact force to each of its corners,
so the nodal pressure p_i = f_i / A_i carries exactly the face forces: sum_i p_i A_i = sum_f p_f A_f,
and an Archard step removes sum_i dh_i A_i = k s F. A node receding by dh along its normal n moves
up its vertical column edge by dh / n_z: for a locally plane surface that is the same new surface
(it differs by a slide along the surface), and it keeps the column mesh's edges vertical.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix

from shoetrib.meshing.volume_mesh import face_areas_m2, face_normals


@dataclass(frozen=True)
class SurfaceNodes:
    """Contact-surface nodes of a mesh: node (s,) int64 mesh indices; area_m2 (s,) tributary area;
    normal (s, 3) outward unit normal (down); face_corner (faces, 4) int64, each face's corners as
    indices into `node`."""

    node: np.ndarray
    area_m2: np.ndarray
    normal: np.ndarray
    face_corner: np.ndarray

    def nodal_pressure_pa(self, face_pressure_pa: np.ndarray, face_contact_area_m2: np.ndarray) -> np.ndarray:
        """p_i (Pa): a quarter of each face's contact force over the node's tributary area."""
        force = np.asarray(face_pressure_pa, dtype=np.float64) * np.asarray(face_contact_area_m2, dtype=np.float64)
        nodal = np.bincount(self.face_corner.ravel(), weights=np.repeat(0.25 * force, 4), minlength=self.node.size)
        return np.divide(nodal, self.area_m2, out=np.zeros_like(nodal), where=self.area_m2 > 0.0)


def surface_nodes(nodes: np.ndarray, contact_faces: np.ndarray) -> SurfaceNodes:
    """Tributary areas and area-weighted normals of the nodes of `contact_faces` (quads)."""
    faces = np.asarray(contact_faces, dtype=np.int64)
    node, corner = np.unique(faces, return_inverse=True)
    corner = corner.reshape(faces.shape)
    face_area = face_areas_m2(nodes, faces)
    area = np.bincount(corner.ravel(), weights=np.repeat(0.25 * face_area, 4), minlength=node.size)
    vectors = face_normals(nodes, faces) * face_area[:, None]
    normal = np.stack([np.bincount(corner.ravel(), weights=np.repeat(vectors[:, axis], 4), minlength=node.size)
                       for axis in range(3)], axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return SurfaceNodes(node=node, area_m2=area, normal=normal, face_corner=corner)


def smoothed_depth(surface: SurfaceNodes, depth_m: np.ndarray, *, passes: int, weight: float = 0.5) -> np.ndarray:
    """Wear depth after `passes` of area-weighted Laplacian smoothing over face edges; sum(dh A) is kept.

    dh <- dh - w M^-1 L dh with L the graph Laplacian of the surface (L 1 = 0, symmetric) and M the
    nodal areas, so 1^T M dh does not change; w M^-1 L is scaled by its largest row sum so a pass
    never makes a depth negative.
    """
    depth = np.asarray(depth_m, dtype=np.float64).copy()
    if passes <= 0:
        return depth
    corner = surface.face_corner
    pairs = np.concatenate([corner[:, [0, 1]], corner[:, [1, 2]], corner[:, [2, 3]], corner[:, [3, 0]]])
    pairs = np.unique(np.sort(pairs, axis=1), axis=0)
    size = surface.node.size
    # Edge weight: the smaller of the two nodal areas, so the operator is symmetric.
    edge = np.minimum(surface.area_m2[pairs[:, 0]], surface.area_m2[pairs[:, 1]])
    adjacency = coo_matrix((np.concatenate([edge, edge]), (np.concatenate([pairs[:, 0], pairs[:, 1]]),
                                                           np.concatenate([pairs[:, 1], pairs[:, 0]]))),
                           shape=(size, size)).tocsr()
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    step = weight / max(float(np.max(degree / surface.area_m2)), 1e-300)
    for _ in range(passes):
        laplacian = degree * depth - adjacency @ depth
        depth = depth - step * laplacian / surface.area_m2
    return depth


def moved_nodes(nodes: np.ndarray, surface: SurfaceNodes, depth_m: np.ndarray) -> np.ndarray:
    """Node positions with every surface node receded by its wear depth along its normal, moved up its
    vertical column edge (dz = dh / |n_z|)."""
    moved = np.array(nodes, dtype=np.float64, copy=True)
    n_z = np.abs(surface.normal[:, 2])
    moved[surface.node, 2] += np.asarray(depth_m, dtype=np.float64) / np.maximum(n_z, 1e-6)
    return moved
