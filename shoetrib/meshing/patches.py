"""Untreaded contact patches: connected regions of contact faces that no groove crosses, and their extents.

Two faces belong to one patch when they share an edge (two nodes) and both are in contact; a
groove is any strip of faces not in contact, so the patches are the regions a groove separates.
The wear chapter's rectangular untreaded area (dissertation ch. 6) multiplies the largest
untreaded length anteroposterior (x) by the largest mediolateral one (y); here both lengths are
the extents of one patch, and the area is that of the patch where their product is largest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from shoetrib.meshing.volume_mesh import face_areas_m2, face_centroids


@dataclass(frozen=True)
class ContactPatch:
    """One untreaded region; lengths in m, area in m^2."""

    face_indices: np.ndarray  # (f,) int64 indices into the face array given
    area_m2: float
    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float

    @property
    def ap_length_m(self) -> float:
        """Anteroposterior (x) extent of the patch."""
        return self.x_max_m - self.x_min_m

    @property
    def ml_length_m(self) -> float:
        """Mediolateral (y) extent of the patch."""
        return self.y_max_m - self.y_min_m

    @property
    def rectangle_area_m2(self) -> float:
        return self.ap_length_m * self.ml_length_m


def face_adjacency(faces: np.ndarray) -> np.ndarray:
    """Pairs (p, 2) of face indices that share an edge."""
    faces = np.asarray(faces, dtype=np.int64)
    corner_count = faces.shape[1]
    edges = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    edges = np.sort(edges, axis=1)
    owner = np.repeat(np.arange(faces.shape[0]), corner_count)
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    edges, owner = edges[order], owner[order]
    same = np.all(edges[1:] == edges[:-1], axis=1)
    # An edge shared by more than two faces (non-manifold) links consecutive owners, which
    # still joins all of them into one component.
    return np.stack([owner[:-1][same], owner[1:][same]], axis=1)


def untreaded_patches(nodes: np.ndarray, faces: np.ndarray, in_contact: np.ndarray,
                      face_contact_area_m2: np.ndarray | None = None) -> list[ContactPatch]:
    """The connected regions of faces in contact (boolean per face, or pressure > 0), largest first.

    A patch's area is the sum of `face_contact_area_m2` (m^2 per face) over its faces, or of the
    faces' whole areas without it. A heel contact passes its faces' real contact areas (the contact
    rule's tributary quarters of the nodes in contact): a face that touches the floor at one corner
    then counts a quarter of its area, not all of it. The whole-face measure over-counts a patch by
    about half an element along its edge, so it shrinks as the mesh is refined (the quickstart's
    largest patch: 98.8 mm^2 at 3 mm elements, 85.6 mm^2 at 1.5 mm).
    """
    nodes = np.asarray(nodes, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    in_contact = np.asarray(in_contact)
    if in_contact.dtype != bool:
        in_contact = in_contact > 0
    if in_contact.shape != (faces.shape[0],):
        raise ValueError(f"in_contact has shape {in_contact.shape}, expected ({faces.shape[0]},)")
    selected = np.nonzero(in_contact)[0]
    if selected.size == 0:
        return []
    local = np.full(faces.shape[0], -1)
    local[selected] = np.arange(selected.size)
    pairs = face_adjacency(faces[selected])
    graph = coo_matrix((np.ones(pairs.shape[0]), (pairs[:, 0], pairs[:, 1])), shape=(selected.size,) * 2)
    _, labels = connected_components(graph, directed=False)
    areas = (face_areas_m2(nodes, faces[selected]) if face_contact_area_m2 is None
             else np.asarray(face_contact_area_m2, dtype=np.float64)[selected])
    patches = []
    for label in np.unique(labels):
        members = np.nonzero(labels == label)[0]
        points = nodes[np.unique(faces[selected[members]])]
        patches.append(ContactPatch(face_indices=selected[members], area_m2=float(areas[members].sum()),
                                    x_min_m=float(points[:, 0].min()), x_max_m=float(points[:, 0].max()),
                                    y_min_m=float(points[:, 1].min()), y_max_m=float(points[:, 1].max())))
    return sorted(patches, key=lambda patch: patch.area_m2, reverse=True)


def largest_patch(patches: list[ContactPatch]) -> ContactPatch | None:
    """The patch of largest area, or None when there is none."""
    return max(patches, key=lambda patch: patch.area_m2, default=None)


def rectangular_untreaded_area_m2(patches: list[ContactPatch]) -> float:
    """Largest AP length x ML length (m^2) of one untreaded patch; 0 when there is none."""
    return max((patch.rectangle_area_m2 for patch in patches), default=0.0)


def tread_surface_faces(nodes: np.ndarray, faces: np.ndarray, *, opening_width_m: float,
                        depth_tolerance_m: float) -> np.ndarray:
    """Which bottom faces lie on a lug face rather than in a groove (boolean per face).

    A grey-scale opening of the underside height (the lowest height within half the opening
    width, then the highest of those within the same distance) bridges every groove narrower
    than the opening while it follows the lug faces and any overall slope such as a bevel. A face
    whose height is within `depth_tolerance_m` of the opened surface is on a lug; the rest are in
    grooves. Heights are face-centroid z (m); the opening width should exceed the widest groove
    and stay below the smallest lug.
    """
    centroids = face_centroids(nodes, faces)
    tree = cKDTree(centroids[:, :2])
    neighbours = tree.query_ball_point(centroids[:, :2], r=0.5 * opening_width_m)
    height = centroids[:, 2]
    eroded = np.array([height[group].min() for group in neighbours])
    opened = np.array([eroded[group].max() for group in neighbours])
    return height - opened <= depth_tolerance_m
