"""Tread blocks found on the outsole plan, their wear-through, and the rectangular untreaded area of a worn outsole.

A tread block is a connected raised region of the outsole: the cells with tread, joined across
shared edges (4-connectivity on the plan grid). It has worn through once its deepest-worn node has
lost the tread depth (the rule of `shoetrib.wear.comparison.wear_through_iterations`). The
untreaded region is the worn surface that no longer carries tread (worn-through blocks, and grooves
worn level with them); the study kind marks its faces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from shoetrib.meshing.patches import untreaded_patches


@dataclass(frozen=True)
class TreadBlocks:
    """label (nx, ny) int64: block number of each cell, -1 off the blocks; centroid_m (b, 2): plan
    centroid of each block (x, y); node_block (nx+1, ny+1) int64: block of each node column, -1 for
    none (a column touching two blocks cannot happen: grooves separate them)."""

    label: np.ndarray
    centroid_m: np.ndarray
    node_block: np.ndarray

    @property
    def count(self) -> int:
        return int(self.centroid_m.shape[0])

    def max_depth_m(self, wear_depth_m: np.ndarray) -> np.ndarray:
        """Deepest accumulated wear (m) over each block's node columns."""
        depth = np.full(self.count, 0.0)
        inside = self.node_block >= 0
        np.maximum.at(depth, self.node_block[inside], np.asarray(wear_depth_m)[inside])
        return depth


def find_blocks(block_cell: np.ndarray, x_lines: np.ndarray, y_lines: np.ndarray) -> TreadBlocks:
    """Label the connected regions of tread cells, numbered from the posterior end (x, then y)."""
    labels, count = ndimage.label(block_cell)
    cell_area = np.outer(np.diff(x_lines), np.diff(y_lines))
    x_mid, y_mid = 0.5 * (x_lines[:-1] + x_lines[1:]), 0.5 * (y_lines[:-1] + y_lines[1:])
    index = np.arange(1, count + 1)
    area = ndimage.sum(cell_area, labels, index)
    cx = ndimage.sum(cell_area * x_mid[:, None], labels, index) / area if count else np.empty(0)
    cy = ndimage.sum(cell_area * y_mid[None, :], labels, index) / area if count else np.empty(0)
    order = np.lexsort((np.round(cy, 9), np.round(cx, 9)))
    renumber = np.full(count + 1, -1, dtype=np.int64)
    renumber[order + 1] = np.arange(count)
    label = renumber[labels]
    node_block = np.full((label.shape[0] + 1, label.shape[1] + 1), -1, dtype=np.int64)
    for di in (0, 1):
        for dj in (0, 1):
            view = node_block[di:di + label.shape[0], dj:dj + label.shape[1]]
            np.copyto(view, label, where=label >= 0)
    centroid = np.stack([cx[order], cy[order]], axis=1) if count else np.empty((0, 2))
    return TreadBlocks(label=label, centroid_m=centroid, node_block=node_block)


@dataclass(frozen=True)
class UntreadedArea:
    """The dissertation's rectangular untreaded area (m^2) and its two lengths (m), of the untreaded
    patch where their product is largest; total_m2 is the area of all untreaded faces."""

    rectangle_m2: float
    ap_length_m: float
    ml_length_m: float
    total_m2: float


def untreaded_area(nodes: np.ndarray, faces: np.ndarray, face_untreaded: np.ndarray) -> UntreadedArea:
    """The rectangular untreaded area of the faces marked untreaded (joined across shared edges)."""
    patches = untreaded_patches(nodes, faces, np.asarray(face_untreaded, dtype=bool))
    if not patches:
        return UntreadedArea(0.0, 0.0, 0.0, 0.0)
    best = max(patches, key=lambda patch: patch.rectangle_area_m2)
    return UntreadedArea(best.rectangle_area_m2, best.ap_length_m, best.ml_length_m,
                         float(sum(patch.area_m2 for patch in patches)))
