"""Reading a solid mesh (tetrahedra or hexahedra) through meshio, for geometry given as a volume mesh.

This module and `export` are the only ones that import meshio.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.elements import ElementType

_MESHIO_TYPES = {"tetra": ElementType.TET4, "hexahedron": ElementType.HEX8}


@dataclass(frozen=True)
class VolumeRead:
    """Nodes (file units) and elements of one linear element type, VTK node order."""

    nodes: np.ndarray  # (n, 3) float64
    elements: np.ndarray  # (m, 4) or (m, 8) int64
    element_type: ElementType


def read_volume(path: str | Path) -> VolumeRead:
    """Read the tetra or hexahedron cells of a mesh file; other cell types (faces, lines) are ignored."""
    import meshio

    file = str(path)
    if not Path(path).is_file():
        raise InputError("file not found", file=file, key="path")
    try:
        mesh = meshio.read(file)
    except SystemExit:  # meshio exits instead of raising when no reader accepts the file
        raise InputError("cannot read as a volume mesh: no meshio reader accepts it", file=file) from None
    except Exception as error:  # meshio raises ReadError, KeyError, ValueError ... for bad files
        raise InputError(f"cannot read as a volume mesh: {error}", file=file) from None
    found = {block.type for block in mesh.cells}
    solid = sorted(found & set(_MESHIO_TYPES))
    if not solid:
        raise InputError(f"no tetra or hexahedron cells (found: {', '.join(sorted(found)) or 'none'})",
                         file=file, valid="a mesh of linear tetrahedra or hexahedra")
    if len(solid) > 1:
        raise InputError("mixed tetra and hexahedron cells are not supported", file=file,
                         valid="one linear element type")
    elements = np.concatenate([np.asarray(block.data, dtype=np.int64)
                               for block in mesh.cells if block.type == solid[0]])
    nodes = np.asarray(mesh.points, dtype=np.float64)
    if nodes.shape[1] != 3:
        raise InputError(f"points have {nodes.shape[1]} coordinates, expected 3", file=file)
    return VolumeRead(nodes=nodes, elements=elements, element_type=_MESHIO_TYPES[solid[0]])
