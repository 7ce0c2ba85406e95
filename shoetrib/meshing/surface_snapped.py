"""Hexahedral mesh of a heel slab cut from a closed outsole surface, its bottom snapped to the scan.

Why this approach: tetrahedral meshers that take a surface and fill it (TetGen, gmsh's 3-D
algorithms, CGAL) are GPL/AGPL or heavy native dependencies; the outsole slab, though, is a
height field from below: every vertical line through the heel meets its underside once before
the material above it. So the slab is meshed as columns (`hex_structured`): a plan grid at the
element size, each column's bottom nodes placed at the underside height found by casting a
vertical line through the surface (`surface_raster`), its top at the cut height, and graded
layers between them, thinnest at the contact surface. Lugs and grooves are resolved to the
element size (a groove wall becomes a slope across one element); the outline is staircased at
the element size. Every element has a positive Jacobian by construction.

Column rules, with b the underside height and T the cut (lowest point + slab height):
- a plan cell is meshed where the line through its centre meets the surface consistently, has
  b <= T - minimum thickness, and is inside the solid over at least half of [b, T] (hollows
  above the underside, such as a shank cavity, are filled);
- a node takes the underside height of the line through it when that line is usable, else the
  mean of its meshed cells' heights; on the outline it is held within its meshed cells' range
  (there its line may meet the sidewall above a rounded sole edge); no node sits higher than
  T - minimum thickness.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.hex_structured import extrude_columns, graded_levels
from shoetrib.meshing.surface_raster import vertical_crossings
from shoetrib.meshing.volume_mesh import VolumeMesh

# The thinnest column kept, as a fraction of the slab height: thinner ones are the rounded rim.
MINIMUM_THICKNESS_FRACTION = 0.1
# Share of the lines through the slab allowed to meet the surface inconsistently before the
# surface is rejected as self-intersecting (a few lines can graze edges of a clean surface).
INCONSISTENT_LINE_FRACTION = 0.005


@dataclass(frozen=True)
class SlabSummary:
    """What the slab mesher found; lengths in m, areas in m^2."""

    window_length_m: float
    width_m: float
    lowest_point_m: float  # height of the cut region's lowest point before shifting it to z = 0
    column_count: int
    plan_area_m2: float
    inconsistent_line_count: int


def _uniform_lines(lo: float, hi: float, largest_m: float) -> np.ndarray:
    return np.linspace(lo, hi, max(1, math.ceil((hi - lo) / largest_m - 1e-9)) + 1)


def _node_bottoms(node_bottom: np.ndarray, node_consistent: np.ndarray, cell_bottom: np.ndarray,
                  columns: np.ndarray, highest_m: float) -> np.ndarray:
    """Bottom height (m) of every grid node.

    Inside the footprint a node keeps the height its own line found, which puts lug edges where
    the scan has them. On the outline (a node with unmeshed cells around it) its line may pass
    the sole's rounded edge and find the sidewall far above, so there the height is held within
    the range of the meshed cells around the node; a node whose line is unusable takes their mean.
    """
    shape = node_bottom.shape
    around_sum, around_count = np.zeros(shape), np.zeros(shape)
    around_min, around_max = np.full(shape, np.inf), np.full(shape, -np.inf)
    nx, ny = columns.shape
    for di in (0, 1):
        for dj in (0, 1):
            window = (slice(di, di + nx), slice(dj, dj + ny))
            around_sum[window] += np.where(columns, cell_bottom, 0.0)
            around_count[window] += columns
            around_min[window] = np.minimum(around_min[window], np.where(columns, cell_bottom, np.inf))
            around_max[window] = np.maximum(around_max[window], np.where(columns, cell_bottom, -np.inf))
    meshed_around = around_count > 0
    mean = np.where(meshed_around, around_sum / np.maximum(around_count, 1), highest_m)
    usable = node_consistent & np.isfinite(node_bottom) & (node_bottom <= highest_m)
    own = np.where(usable, node_bottom, mean)
    on_outline = meshed_around & (around_count < 4)
    own = np.where(on_outline, np.clip(own, around_min, around_max), own)
    return np.minimum(own, highest_m)


def _column_heights(bottom_m: np.ndarray, top_m: float, slab_height_m: float, element_size_m: float,
                    contact_refinement: float) -> np.ndarray:
    """Node heights (nx+1, ny+1, nk+1): graded layers from each node's bottom to the flat top.

    The graded band (the layers thinner than the element size) keeps its absolute thicknesses
    under the whole sole, so the contact layer is equally fine on lugs and in grooves; only the
    uniform layers above it stretch with the column. In a column shorter than twice the band the
    band shrinks to half the column.
    """
    levels = graded_levels(np.array([0.0, slab_height_m]), first_m=element_size_m / contact_refinement,
                           largest_m=element_size_m)
    thickness = np.diff(levels)
    graded = np.nonzero(thickness < 0.999 * thickness.max())[0]
    band = levels[graded[-1] + 1] if graded.size and graded[-1] + 2 < levels.size else slab_height_m
    height = (top_m - bottom_m)[:, :, None]
    band_used = np.minimum(band, 0.5 * height) if band < slab_height_m else height
    level = levels[None, None, :]
    in_band = bottom_m[:, :, None] + level * band_used / band
    above = bottom_m[:, :, None] + band_used + (level - band) / max(slab_height_m - band, 1e-300) \
        * (height - band_used)
    return np.where(level <= band, in_band, above)


def snapped_slab_mesh(vertices_m: np.ndarray, faces: np.ndarray, *, posterior_length_m: float | None,
                      slab_height_m: float, element_size_m: float, contact_refinement: float,
                      source: str = "<surface>") -> tuple[VolumeMesh, SlabSummary]:
    """Mesh the slab x in [0, posterior_length] (the whole length if None), within `slab_height_m`
    of the lowest point there, of a closed outward-oriented surface in the shoe frame (m)."""
    vertices = np.asarray(vertices_m, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    length = float(vertices[:, 0].max()) if posterior_length_m is None else float(posterior_length_m)
    triangles = vertices[faces]
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    in_window = (triangles[:, :, 0].min(axis=1) <= length) & (triangles[:, :, 0].max(axis=1) >= 0.0)
    triangles, normals = triangles[in_window], normals[in_window]
    window_vertices = vertices[(vertices[:, 0] >= 0.0) & (vertices[:, 0] <= length)]
    if window_vertices.shape[0] == 0:
        raise InputError("no part of the surface lies in the posterior window", file=source,
                         key="posterior_length_mm", value=length * 1e3)

    x_lines = _uniform_lines(0.0, length, element_size_m)
    y_lines = _uniform_lines(window_vertices[:, 1].min(), window_vertices[:, 1].max(), element_size_m)
    x_mid = 0.5 * (x_lines[:-1] + x_lines[1:])
    y_mid = 0.5 * (y_lines[:-1] + y_lines[1:])
    at_nodes = vertical_crossings(triangles, normals, x_lines, y_lines)
    at_cells = vertical_crossings(triangles, normals, x_mid, y_mid)
    node_bottom = at_nodes.lowest_entry_m()
    cell_bottom = at_cells.lowest_entry_m()

    lowest = float(np.nanmin(cell_bottom)) if np.isfinite(cell_bottom).any() else math.nan
    if not math.isfinite(lowest):
        raise InputError("no vertical line through the posterior window meets the surface", file=source)
    lowest = min(lowest, float(np.nanmin(np.where(at_nodes.consistent, node_bottom, np.nan))))
    top = lowest + slab_height_m
    highest_bottom = top - MINIMUM_THICKNESS_FRACTION * slab_height_m

    through_slab = np.isfinite(cell_bottom) & (cell_bottom < top)
    inconsistent = int(np.count_nonzero(through_slab & ~at_cells.consistent))
    if inconsistent > max(2, INCONSISTENT_LINE_FRACTION * np.count_nonzero(through_slab)):
        raise InputError(f"the surface crosses itself or has flipped triangles: {inconsistent} of "
                         f"{np.count_nonzero(through_slab)} vertical lines through the heel slab meet it "
                         "with entries and exits out of order", file=source,
                         valid="a closed surface without self-intersections")
    usable = through_slab & at_cells.consistent & (cell_bottom <= highest_bottom)
    fill = np.zeros_like(cell_bottom)
    fill[usable] = at_cells.solid_length_m(np.where(usable, cell_bottom, np.nan), top)[usable] \
        / (top - cell_bottom[usable])
    columns = usable & (fill >= 0.5)
    if not columns.any():
        raise InputError("no material within the slab height of the lowest point in the posterior window",
                         file=source, key="slab_height_mm", value=slab_height_m * 1e3)

    bottom = _node_bottoms(node_bottom, at_nodes.consistent, cell_bottom, columns, highest_bottom)

    z_nodes = _column_heights(bottom, top, slab_height_m, element_size_m, contact_refinement)
    active = np.broadcast_to(columns[:, :, None], columns.shape + (z_nodes.shape[2] - 1,))
    mesh = extrude_columns(x_lines, y_lines - 0.5 * (y_lines[0] + y_lines[-1]), z_nodes, active)
    lowest_node = float(mesh.nodes[:, 2].min())
    mesh = dataclasses.replace(mesh, nodes=mesh.nodes - np.array([0.0, 0.0, lowest_node]))
    cell_area = (x_lines[1] - x_lines[0]) * (y_lines[1] - y_lines[0])
    summary = SlabSummary(window_length_m=length, width_m=float(y_lines[-1] - y_lines[0]),
                          lowest_point_m=lowest_node, column_count=int(columns.sum()),
                          plan_area_m2=float(columns.sum() * cell_area), inconsistent_line_count=inconsistent)
    return mesh, summary
