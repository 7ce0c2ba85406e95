"""A worn outsole as a column mesh: the plan grid kept, the bottom moved by wear, the layers regraded on remeshing.

The parametric heel is meshed in columns (`shoetrib.meshing.hex_structured`): grid lines in x and
y, vertical edges, layer k of every column at height z[i, j, k]. Its levels fall in two zones: the
tread zone, levels 0..k_t between the block face and the groove floor, and the body, levels
k_t..k_top up to the last. A block cell has elements in both zones; a groove cell only in the body.

Wear recedes the surface, so the state of the worn outsole is, per column of nodes (i, j), the
height H of its lowest node (block face, or groove floor where no block cell touches the column)
and the height F of its groove-floor level; and per cell, whether its tread is still there.
Between remeshes only the surface nodes move. A remesh regenerates the same graded layers between
the current H, F and the top: the plan grid does not change, so the node-column fields (wear
depth, slip) map to the new mesh exactly, column for column. A block cell whose remaining tread
is thinner than `wear_through_m` on average has worn through: its sliver is removed (the volume is
reported) and the groove floor level becomes its surface.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.elements import ElementType
from shoetrib.meshing.hex_structured import extrude_columns
from shoetrib.meshing.volume_mesh import VolumeMesh

# The lowest nodes of a column whose cells still carry tread stay at least this fraction of the
# wear-through thickness below its groove-floor level, so no tread element is ever flat.
MIN_TREAD_FRACTION = 0.25


@dataclass(frozen=True)
class ColumnDesign:
    """The unworn column structure of an outsole mesh (m).

    x_lines (nx+1,), y_lines (ny+1,): grid lines. tread_fraction (k_t+1,): relative height of each
    tread level between the block face (0) and the groove floor (1). body_fraction (nx+1, ny+1,
    k_top-k_t+1): the same for the body levels between the groove floor and the top. floor_m,
    top_m (nx+1, ny+1): design heights of the groove-floor level and of the top. face_m (nx+1, ny+1):
    design height of the block face (level 0), where a block cell touches the column, else NaN.
    block_cell (nx, ny): cells with tread. active_body (nx, ny): cells with body elements (all of
    the heel's plan). tread_depth_m: design groove depth (0 for an untreaded outsole).
    """

    x_lines: np.ndarray
    y_lines: np.ndarray
    tread_fraction: np.ndarray
    body_fraction: np.ndarray
    floor_m: np.ndarray
    top_m: np.ndarray
    face_m: np.ndarray
    block_cell: np.ndarray
    active_body: np.ndarray
    tread_depth_m: float

    @property
    def tread_levels(self) -> int:
        """k_t: number of element layers in the tread zone (0 for an untreaded outsole)."""
        return self.tread_fraction.size - 1

    @property
    def grid_shape(self) -> tuple[int, int]:
        return self.x_lines.size, self.y_lines.size


@dataclass
class ColumnState:
    """The worn outsole: lowest-node height H and groove-floor height F per node column (m), and the
    cells whose tread remains (bool (nx, ny))."""

    surface_m: np.ndarray
    floor_m: np.ndarray
    tread_cell: np.ndarray

    def copy(self) -> "ColumnState":
        return ColumnState(self.surface_m.copy(), self.floor_m.copy(), self.tread_cell.copy())


@dataclass(frozen=True)
class ColumnMesh:
    """A volume mesh with the column index of every node: grid_i, grid_j, level (nodes,) int64."""

    mesh: VolumeMesh
    grid_i: np.ndarray
    grid_j: np.ndarray
    level: np.ndarray

    def column_index(self, nodes: np.ndarray) -> np.ndarray:
        """Flat column index i * (ny+1) + j of the given nodes."""
        ny1 = int(self.grid_j.max()) + 1
        return self.grid_i[nodes] * ny1 + self.grid_j[nodes]


def _not_a_column_mesh(reason: str) -> InputError:
    return InputError(f"the wear loop needs a structured column mesh (the parametric heel's): {reason}",
                      key="geometry.source", valid="parametric-heel")


def design_from_mesh(mesh: VolumeMesh) -> ColumnDesign:
    """Recover the column structure of a mesh built by `extrude_columns` (vertical edges on a plan grid)."""
    if mesh.element_type is not ElementType.HEX8:
        raise _not_a_column_mesh("hexahedra expected")
    nodes, elements = mesh.nodes, mesh.elements
    x_lines, y_lines = np.unique(nodes[:, 0]), np.unique(nodes[:, 1])
    gi, gj = np.searchsorted(x_lines, nodes[:, 0]), np.searchsorted(y_lines, nodes[:, 1])
    ci, cj = gi[elements[:, 0]], gj[elements[:, 0]]
    corner_di, corner_dj = np.array([0, 1, 1, 0]), np.array([0, 0, 1, 1])
    for corner in range(8):
        if not (np.all(gi[elements[:, corner]] == ci + corner_di[corner % 4])
                and np.all(gj[elements[:, corner]] == cj + corner_dj[corner % 4])):
            raise _not_a_column_mesh("element edges are not on a plan grid with vertical edges")
    nx, ny = x_lines.size - 1, y_lines.size - 1
    cell = ci * ny + cj
    order = np.lexsort((nodes[elements[:, 0], 2], cell))
    counts = np.bincount(cell, minlength=nx * ny)
    level_count = int(counts.max())
    rank = np.empty(elements.shape[0], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    rank[order] = np.arange(elements.shape[0]) - np.repeat(starts, counts)
    element_level = level_count - counts[cell] + rank
    z = np.full((nx + 1, ny + 1, level_count + 1), np.nan)
    z[gi[elements[:, :4]], gj[elements[:, :4]], element_level[:, None]] = nodes[elements[:, :4], 2]
    z[gi[elements[:, 4:]], gj[elements[:, 4:]], element_level[:, None] + 1] = nodes[elements[:, 4:], 2]
    active_counts = counts.reshape(nx, ny)
    block_cell = active_counts == level_count
    if not active_counts.all():
        raise _not_a_column_mesh("every plan cell needs elements (no holes through the outsole)")
    tread_levels = level_count - int(active_counts.min())
    floor, top = z[:, :, tread_levels], z[:, :, -1]
    if np.isnan(floor).any() or np.isnan(top).any():
        raise _not_a_column_mesh("the groove floor or top level is missing in some column")
    body_fraction = (z[:, :, tread_levels:] - floor[:, :, None]) / (top - floor)[:, :, None]
    face = z[:, :, 0]
    if tread_levels > 0:
        full = np.all(np.isfinite(z), axis=2)
        i, j = np.argwhere(full)[0]
        tread_fraction = (z[i, j, :tread_levels + 1] - z[i, j, 0]) / (z[i, j, tread_levels] - z[i, j, 0])
        depth = (floor - face)[full]
        if np.ptp(depth) > 1e-9 * max(1.0, float(depth.max())):
            raise _not_a_column_mesh("the groove depth varies over the outsole")
        tread_depth = float(depth.mean())
    else:
        tread_fraction, tread_depth = np.zeros(1), 0.0
    return ColumnDesign(x_lines=x_lines, y_lines=y_lines, tread_fraction=tread_fraction,
                        body_fraction=body_fraction, floor_m=floor, top_m=top, face_m=face,
                        block_cell=block_cell if tread_levels > 0 else np.zeros_like(block_cell),
                        active_body=np.ones_like(block_cell), tread_depth_m=tread_depth)


def design_state(design: ColumnDesign) -> ColumnState:
    """The unworn state: surface at the block faces (or the groove floor where no block cell is)."""
    surface = np.where(np.isfinite(design.face_m), design.face_m, design.floor_m)
    return ColumnState(surface_m=surface.copy(), floor_m=design.floor_m.copy(), tread_cell=design.block_cell.copy())


def touches(cells: np.ndarray) -> np.ndarray:
    """Which node columns (nx+1, ny+1) touch a True cell of (nx, ny)."""
    nodes = np.zeros((cells.shape[0] + 1, cells.shape[1] + 1), dtype=bool)
    for di in (0, 1):
        for dj in (0, 1):
            nodes[di:di + cells.shape[0], dj:dj + cells.shape[1]] |= cells
    return nodes


def remaining_tread_m(state: ColumnState) -> np.ndarray:
    """Mean remaining tread height (m) of every cell over its four corners (F - H)."""
    gap = state.floor_m - state.surface_m
    return 0.25 * (gap[:-1, :-1] + gap[1:, :-1] + gap[1:, 1:] + gap[:-1, 1:])


def regraded(design: ColumnDesign, state: ColumnState, *, wear_through_m: float) -> tuple[ColumnState, float]:
    """The state a remesh meshes: worn-through cells lose their tread, tread columns keep a minimum
    height. Returns the new state and the plan-volume estimate (m^3) of the slivers removed."""
    state = state.copy()
    through = state.tread_cell & (remaining_tread_m(state) < wear_through_m)
    sliver = 0.0
    if through.any():
        cell_area = np.outer(np.diff(design.x_lines), np.diff(design.y_lines))
        sliver = float(np.sum(np.clip(remaining_tread_m(state), 0.0, None)[through] * cell_area[through]))
        state.tread_cell &= ~through
    tread_nodes = touches(state.tread_cell)
    # Columns left without tread take the groove-floor level as their surface (the sliver is gone).
    state.floor_m = np.where(tread_nodes, np.maximum(state.floor_m, state.surface_m + MIN_TREAD_FRACTION *
                                                     wear_through_m), np.maximum(state.floor_m, state.surface_m))
    state.surface_m = np.where(tread_nodes, state.surface_m, state.floor_m)
    return state, sliver


def build_mesh(design: ColumnDesign, state: ColumnState) -> ColumnMesh:
    """The graded column mesh of a state; contact faces are the bottom faces of every column of cells."""
    nx, ny = design.block_cell.shape
    k_t = design.tread_levels
    tread_nodes = touches(state.tread_cell)
    height = state.floor_m - state.surface_m
    tread_z = state.surface_m[:, :, None] + design.tread_fraction[None, None, :] * height[:, :, None]
    # Columns without tread have no tread nodes in use; any increasing heights below the floor do.
    filler = state.floor_m[:, :, None] - (k_t - np.arange(k_t + 1))[None, None, :] * 1e-6
    tread_z = np.where(tread_nodes[:, :, None], tread_z, filler)
    body_z = state.floor_m[:, :, None] + design.body_fraction * (design.top_m - state.floor_m)[:, :, None]
    z_nodes = np.concatenate([tread_z[:, :, :-1], body_z], axis=2)
    level_count = z_nodes.shape[2] - 1
    active = np.zeros((nx, ny, level_count), dtype=bool)
    active[:, :, k_t:] = design.active_body[:, :, None]
    active[:, :, :k_t] = state.tread_cell[:, :, None]
    base = extrude_columns(design.x_lines, design.y_lines, z_nodes, active)
    ci, cj, ck = np.nonzero(active)  # the element order extrude_columns uses
    lowest = np.where(state.tread_cell, 0, k_t)
    bottom = np.nonzero(ck == lowest[ci, cj])[0]
    elements = base.elements
    mesh = VolumeMesh.assemble(base.nodes, elements, ElementType.HEX8, contact_faces=elements[bottom][:, [0, 3, 2, 1]],
                               contact_face_elements=bottom, top_nodes=base.top_nodes)
    grid_i = np.empty(mesh.node_count, dtype=np.int64)
    grid_j = np.empty(mesh.node_count, dtype=np.int64)
    level = np.empty(mesh.node_count, dtype=np.int64)
    corner_di, corner_dj = np.array([0, 1, 1, 0] * 2), np.array([0, 0, 1, 1] * 2)
    corner_dk = np.array([0] * 4 + [1] * 4)
    grid_i[elements] = ci[:, None] + corner_di
    grid_j[elements] = cj[:, None] + corner_dj
    level[elements] = ck[:, None] + corner_dk
    return ColumnMesh(mesh=mesh, grid_i=grid_i, grid_j=grid_j, level=level)


def state_from_mesh(design: ColumnDesign, column_mesh: ColumnMesh, tread_cell: np.ndarray) -> ColumnState:
    """Read H and F back from a (moved) column mesh's node heights."""
    shape = design.grid_shape
    z = column_mesh.mesh.nodes[:, 2]
    floor = np.full(shape, np.nan)
    surface = np.full(shape, np.nan)
    k_t = design.tread_levels
    at_floor = column_mesh.level == k_t
    floor[column_mesh.grid_i[at_floor], column_mesh.grid_j[at_floor]] = z[at_floor]
    at_face = column_mesh.level == 0
    surface[column_mesh.grid_i[at_face], column_mesh.grid_j[at_face]] = z[at_face]
    surface = np.where(np.isnan(surface), floor, surface)
    return ColumnState(surface_m=surface, floor_m=floor, tread_cell=tread_cell.copy())
