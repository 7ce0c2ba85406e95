"""Structured quadrilateral meshes of a plane-strain block: graded lines, rough bottom edge, periodic x."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from shoetrib.foundation.errors import InputError


@dataclass(frozen=True)
class BlockMesh:
    """A block of 4-node quads in the (x, z) plane, z up, the contact surface at the bottom.

    node_positions: (nodes, 2) float64, m, reference coordinates. element_nodes: (elements, 4)
    int64, counter-clockwise. element_node_positions: (elements, 4, 2) float64, m, the reference
    coordinates each element sees; in a periodic mesh the last column of elements sees its right
    nodes (merged with the left column) shifted by +periodic_length. bottom_nodes, top_nodes: int64
    node indices ordered by x. periodic_length: m, 0 for a block with free sides.
    """

    node_positions: np.ndarray
    element_nodes: np.ndarray
    element_node_positions: np.ndarray
    bottom_nodes: np.ndarray
    top_nodes: np.ndarray
    periodic_length: float = 0.0

    @property
    def node_count(self) -> int:
        return len(self.node_positions)

    @property
    def element_count(self) -> int:
        return len(self.element_nodes)

    @property
    def width(self) -> float:
        """Length of the block along x, m (the nominal contact length per metre of depth)."""
        if self.periodic_length > 0.0:
            return self.periodic_length
        x = self.node_positions[:, 0]
        return float(x.max() - x.min())

    @property
    def height(self) -> float:
        """Height of the top surface above the lowest node, m."""
        z = self.node_positions[:, 1]
        return float(z[self.top_nodes].mean() - z.min())


def graded_lines(length: float, first_size: float, ratio: float = 1.0, *, start: float = 0.0) -> np.ndarray:
    """Line coordinates from `start` to `start + length` (m): first cell `first_size`, each next `ratio` times larger.

    The cell count is the smallest that reaches the end; the sizes are then scaled slightly so the
    last line falls exactly on the end.
    """
    if not (length > 0.0 and first_size > 0.0 and ratio >= 1.0):
        raise InputError("graded lines need length > 0, first_size > 0 and ratio >= 1",
                         value=(length, first_size, ratio), valid="length > 0, first_size > 0, ratio >= 1")
    sizes = []
    total = 0.0
    size = first_size
    while total < length * (1.0 - 1e-9):
        sizes.append(size)
        total += size
        size *= ratio
    if len(sizes) > 1 and total - length > 0.5 * sizes[-1]:
        total -= sizes.pop()
    sizes = np.asarray(sizes) * (length / total)
    return start + np.concatenate([[0.0], np.cumsum(sizes)])


def centred_lines(half_width: float, core_half_width: float, core_size: float, ratio: float = 1.0) -> np.ndarray:
    """Symmetric lines on [-half_width, half_width] (m): uniform `core_size` cells over |x| < core_half_width,
    then cells growing by `ratio` toward both ends (refinement under a central contact)."""
    core_cells = max(1, int(round(core_half_width / core_size)))
    core = np.linspace(0.0, core_cells * core_size, core_cells + 1)
    if half_width > core[-1] * (1.0 + 1e-9):
        outer = graded_lines(half_width - core[-1], core_size * ratio, ratio, start=core[-1])
        right = np.concatenate([core, outer[1:]])
    else:
        right = core * (half_width / core[-1])
    return np.concatenate([-right[:0:-1], right])


def structured_block_mesh(x_lines, z_lines, *, bottom_profile: Callable[[np.ndarray], np.ndarray] | None = None,
                          periodic: bool = False) -> BlockMesh:
    """A block on the grid x_lines x z_lines (m, increasing; z_lines[0] is the bottom).

    bottom_profile(x) -> dz (m) gives the block its own rough bottom: node z positions are moved
    by dz(x) times a weight falling linearly from 1 at the bottom to 0 at the top, so the top
    stays flat. periodic=True joins the right column of nodes to the left one (the block repeats
    along x with period x_lines[-1] - x_lines[0]); the profile must then be periodic too.
    """
    x_lines = np.asarray(x_lines, dtype=float)
    z_lines = np.asarray(z_lines, dtype=float)
    for name, lines in (("x_lines", x_lines), ("z_lines", z_lines)):
        if lines.ndim != 1 or len(lines) < 2 or np.any(np.diff(lines) <= 0.0):
            raise InputError("mesh lines must be a strictly increasing list of at least two values", key=name,
                             value=lines.tolist() if lines.size < 8 else f"{lines.size} values",
                             valid="increasing coordinates in m")
    period = float(x_lines[-1] - x_lines[0]) if periodic else 0.0
    columns = len(x_lines) - 1 if periodic else len(x_lines)
    rows = len(z_lines)
    xs = x_lines[:columns]
    grid_x, grid_z = np.meshgrid(xs, z_lines)  # (rows, columns)
    if bottom_profile is not None:
        offset = np.asarray(bottom_profile(xs), dtype=float)
        if periodic:
            mismatch = float(np.asarray(bottom_profile(np.array([x_lines[-1]])))[0] - offset[0])
            if abs(mismatch) > 1e-9 * max(period, 1e-30) + 1e-6 * float(np.ptp(offset) + 1e-30):
                raise InputError("the bottom profile of a periodic block must repeat over the block length",
                                 key="bottom_profile", value=mismatch, valid="profile(x0) == profile(x0 + length)")
        weight = (z_lines[-1] - z_lines) / (z_lines[-1] - z_lines[0])
        grid_z = grid_z + weight[:, None] * offset[None, :]
    node_positions = np.stack([grid_x.ravel(), grid_z.ravel()], axis=1)

    def node(row, column):
        return row * columns + column % columns

    element_nodes = []
    element_positions = []
    for row in range(rows - 1):
        for column in range(len(x_lines) - 1):
            corners = [(row, column), (row, column + 1), (row + 1, column + 1), (row + 1, column)]
            ids = [node(r, c) for r, c in corners]
            positions = node_positions[ids].copy()
            for k, (_, c) in enumerate(corners):
                if periodic and c == columns:
                    positions[k, 0] += period
            element_nodes.append(ids)
            element_positions.append(positions)
    element_nodes = np.asarray(element_nodes, dtype=np.int64)
    element_positions = np.asarray(element_positions)
    bottom = np.arange(columns, dtype=np.int64)
    top = (rows - 1) * columns + np.arange(columns, dtype=np.int64)
    return BlockMesh(node_positions, element_nodes, element_positions, bottom, top, period)
