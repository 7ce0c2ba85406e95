"""Reading a closed triangle surface (STL, OBJ, PLY, OFF) through trimesh, repaired where that is safe.

This is the one module that imports trimesh. trimesh merges duplicate vertices and drops
degenerate triangles, and fixes winding and outward orientation. Its hole filling needs
networkx, an optional extra shoetrib does not depend on, so holes are filled here: each hole
whose boundary is a simple loop gets a fan of triangles from the loop's centroid, oriented to
match. Defects that cannot be repaired safely are rejected, naming the file, the defect and its
count: non-manifold edges, hole boundaries that touch, holes covering more than
MAX_HOLE_AREA_FRACTION of the surface, a surface enclosing no volume. Self-intersections are
found later, where the slab is meshed (`surface_raster`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError

SURFACE_SUFFIXES = (".stl", ".obj", ".ply", ".off")
# Filling more than this share of the surface area would invent a large part of the shape.
MAX_HOLE_AREA_FRACTION = 0.1


@dataclass(frozen=True)
class SurfaceRead:
    """A closed, outward-oriented triangle surface in file units, and what repair did to it."""

    vertices: np.ndarray  # (n, 3) float64, file units
    faces: np.ndarray  # (t, 3) int64
    holes_filled: int
    triangles_added: int
    winding_fixed: bool
    inverted: bool


def _edge_use(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Directed edges (3t, 2) in face order, and for each how many faces use its undirected edge."""
    directed = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    undirected = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(undirected, axis=0, return_inverse=True, return_counts=True)
    return directed, counts[inverse.ravel()], counts


def _hole_loops(boundary_edges: np.ndarray, file: str) -> list[list[int]]:
    """Boundary loops in fill order: a fill triangle must hold edge (b, a) for boundary edge (a, b)."""
    successor: dict[int, int] = {}
    touching = 0
    for a, b in boundary_edges:
        if int(b) in successor:
            touching += 1
        successor[int(b)] = int(a)
    if touching:
        raise InputError(f"cannot repair: hole boundaries touch at {touching} vertices "
                         f"({len(boundary_edges)} open edges)", file=file,
                         valid="a closed surface, or holes bounded by simple loops")
    loops, seen = [], set()
    for start in successor:
        if start in seen:
            continue
        loop, vertex = [], start
        while vertex not in seen:
            seen.add(vertex)
            loop.append(vertex)
            vertex = successor.get(vertex, start)
        loops.append(loop)
    return loops


def _fill_holes(vertices: np.ndarray, faces: np.ndarray, boundary_edges: np.ndarray,
                file: str) -> tuple[np.ndarray, np.ndarray, int, int]:
    loops = _hole_loops(boundary_edges, file)
    new_vertices, new_faces = [vertices], [faces]
    next_index = vertices.shape[0]
    fill_area = 0.0
    for loop in loops:
        ring = np.asarray(loop)
        centre = vertices[ring].mean(axis=0)
        following = np.roll(ring, -1)
        fan = np.stack([ring, following, np.full(ring.size, next_index)], axis=1)
        fill_area += 0.5 * np.linalg.norm(np.cross(vertices[following] - vertices[ring],
                                                   centre - vertices[ring]), axis=1).sum()
        new_vertices.append(centre[None, :])
        new_faces.append(fan)
        next_index += 1
    triangles = vertices[faces]
    surface_area = 0.5 * np.linalg.norm(np.cross(triangles[:, 1] - triangles[:, 0],
                                                 triangles[:, 2] - triangles[:, 0]), axis=1).sum()
    if fill_area > MAX_HOLE_AREA_FRACTION * surface_area:
        raise InputError(f"cannot repair: {len(loops)} hole(s) bounded by {len(boundary_edges)} open edges "
                         f"would need {100 * fill_area / surface_area:.0f} % of the surface area filled",
                         file=file, valid=f"holes covering at most {100 * MAX_HOLE_AREA_FRACTION:g} % of the area")
    added = sum(len(loop) for loop in loops)
    return np.concatenate(new_vertices), np.concatenate(new_faces), len(loops), added


def read_surface(path: str | Path) -> SurfaceRead:
    """Read, check and repair a surface file; InputError names the file and the defect."""
    import trimesh  # the heavy import stays here, so `import shoetrib` stays fast

    file = str(path)
    if not Path(path).is_file():
        raise InputError("file not found", file=file, key="path")
    try:
        mesh = trimesh.load(file, force="mesh", process=True)
    except Exception as error:  # trimesh raises many types for unreadable files
        raise InputError(f"cannot read as a surface mesh: {error}", file=file) from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputError("the file holds no triangles", file=file)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)

    directed, use, _ = _edge_use(faces)
    non_manifold = int(np.unique(np.sort(directed[use > 2], axis=1), axis=0).shape[0])
    if non_manifold:
        raise InputError(f"cannot repair: {non_manifold} non-manifold edges (shared by more than two "
                         "triangles)", file=file, valid="a closed manifold surface")
    holes = triangles_added = 0
    if np.any(use == 1):
        vertices, faces, holes, triangles_added = _fill_holes(vertices, faces, directed[use == 1], file)

    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    winding_fixed = not mesh.is_winding_consistent
    trimesh.repair.fix_normals(mesh)  # consistent winding, then outward orientation
    if not (mesh.is_watertight and mesh.is_winding_consistent):
        raise InputError("cannot repair: the surface is still open or inconsistently wound after repair",
                         file=file, valid="a closed manifold surface")
    inverted = False
    if mesh.volume < 0.0:
        mesh.invert()
        inverted = True
    extent = float(np.ptp(mesh.vertices, axis=0).max())
    if not mesh.volume > 1e-9 * extent ** 3:
        raise InputError(f"the closed surface encloses no volume ({mesh.volume:.3g} cubic file units)",
                         file=file, valid="a solid outsole")
    return SurfaceRead(vertices=np.asarray(mesh.vertices, dtype=np.float64),
                       faces=np.asarray(mesh.faces, dtype=np.int64), holes_filled=holes,
                       triangles_added=triangles_added, winding_fixed=winding_fixed, inverted=inverted)
