"""A given solid mesh made ready as a heel mesh: oriented, cropped to the heel slab, contact and top found.

Used for geometry that arrives already meshed (tetrahedra or hexahedra): the elements are kept as
they are, so the element size asked for does not apply. Cropping keeps whole elements, those
whose centroid lies in the posterior window and within the slab height of the lowest point.
Contact faces are the boundary faces whose outward normal is within 60 deg of straight down; top
nodes are those of boundary faces whose outward normal is within 60 deg of straight up and whose
centroid lies in the upper half of the mesh's height.
"""

from __future__ import annotations

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.elements import ElementType
from shoetrib.meshing.quality import element_volumes_m3
from shoetrib.meshing.volume_mesh import VolumeMesh, boundary_faces, face_centroids, face_normals

_FACING_COSINE = 0.5  # cos 60 deg
_MIRRORED_ORDER = {ElementType.TET4: [0, 2, 1, 3], ElementType.HEX8: [0, 3, 2, 1, 4, 7, 6, 5]}


def oriented_elements(nodes_m: np.ndarray, elements: np.ndarray, element_type: ElementType,
                      source: str) -> np.ndarray:
    """Elements in positive orientation: all-negative meshes (mirrored node order) are reordered,
    meshes with both signs or degenerate elements are rejected."""
    volumes = element_volumes_m3(nodes_m, elements, element_type)
    if np.all(volumes < 0.0):
        return elements[:, _MIRRORED_ORDER[element_type]]
    bad = int(np.count_nonzero(volumes <= 0.0))
    if bad:
        raise InputError(f"{bad} of {volumes.size} elements are inverted or degenerate", file=source,
                         valid="elements with positive volume in VTK node order")
    return elements


def cropped_volume_mesh(nodes_m: np.ndarray, elements: np.ndarray, element_type: ElementType, *,
                        posterior_length_m: float | None, slab_height_m: float,
                        source: str = "<volume mesh>") -> VolumeMesh:
    """The heel part of a solid mesh in the shoe frame (m, x = 0 at the posterior end)."""
    nodes = np.asarray(nodes_m, dtype=np.float64)
    elements = oriented_elements(nodes, np.asarray(elements, dtype=np.int64), element_type, source)
    centroids = nodes[elements].mean(axis=1)
    keep = np.ones(elements.shape[0], dtype=bool)
    if posterior_length_m is not None:
        keep &= centroids[:, 0] <= posterior_length_m
    if not keep.any():
        raise InputError("no element lies in the posterior window", file=source,
                         key="posterior_length_mm", value=posterior_length_m * 1e3)
    lowest = nodes[np.unique(elements[keep])][:, 2].min()
    keep &= centroids[:, 2] <= lowest + slab_height_m
    if not keep.any():
        raise InputError("no element lies within the slab height of the lowest point", file=source,
                         key="slab_height_mm", value=slab_height_m * 1e3)
    used, kept = np.unique(elements[keep], return_inverse=True)
    kept = kept.reshape(-1, element_type.node_count)
    nodes = nodes[used].copy()
    nodes[:, 2] -= nodes[:, 2].min()
    nodes[:, 1] -= 0.5 * (nodes[:, 1].min() + nodes[:, 1].max())

    faces, owners = boundary_faces(kept, element_type)
    normals = face_normals(nodes, faces)
    down = normals[:, 2] <= -_FACING_COSINE
    up = (normals[:, 2] >= _FACING_COSINE) & (face_centroids(nodes, faces)[:, 2] >= 0.5 * nodes[:, 2].max())
    return VolumeMesh.assemble(nodes, kept, element_type, contact_faces=faces[down],
                               contact_face_elements=owners[down], top_nodes=np.unique(faces[up]))
