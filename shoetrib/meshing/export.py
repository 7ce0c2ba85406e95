"""Writing a volume mesh to VTU or XDMF through meshio, with its quality and contact data attached."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.meshing.quality import element_scaled_jacobians, element_volumes_m3
from shoetrib.meshing.volume_mesh import VolumeMesh

EXPORT_SUFFIXES = (".vtu", ".xdmf")


def write_mesh(mesh: VolumeMesh, path: str | Path, *, cell_data: dict[str, np.ndarray] | None = None,
               point_data: dict[str, np.ndarray] | None = None) -> Path:
    """Write `mesh` to `path` (.vtu, or .xdmf with its .h5 beside it); coordinates in m.

    Always written: cell data `volume_m3` and `scaled_jacobian`, point data `top_node` and
    `contact_node` (1 on those nodes, else 0). `cell_data` arrays have one value (or row) per
    element, `point_data` one per node.
    """
    import meshio

    path = Path(path)
    if path.suffix.lower() not in EXPORT_SUFFIXES:
        raise InputError("unsupported mesh export format", file=str(path), value=path.suffix,
                         valid=", ".join(EXPORT_SUFFIXES))
    cells = {"volume_m3": element_volumes_m3(mesh.nodes, mesh.elements, mesh.element_type),
             "scaled_jacobian": element_scaled_jacobians(mesh.nodes, mesh.elements, mesh.element_type)}
    for name, values in (cell_data or {}).items():
        values = np.asarray(values)
        if values.shape[0] != mesh.element_count:
            raise ValueError(f"cell data {name!r} has {values.shape[0]} rows for {mesh.element_count} elements")
        cells[name] = values
    points = {"top_node": np.zeros(mesh.node_count, dtype=np.int32),
              "contact_node": np.zeros(mesh.node_count, dtype=np.int32)}
    points["top_node"][mesh.top_nodes] = 1
    points["contact_node"][mesh.contact_nodes] = 1
    for name, values in (point_data or {}).items():
        values = np.asarray(values)
        if values.shape[0] != mesh.node_count:
            raise ValueError(f"point data {name!r} has {values.shape[0]} rows for {mesh.node_count} nodes")
        points[name] = values
    output = meshio.Mesh(mesh.nodes, [(mesh.element_type.meshio_name, mesh.elements)],
                         point_data=points, cell_data={name: [values] for name, values in cells.items()})
    path.parent.mkdir(parents=True, exist_ok=True)
    output.write(str(path))
    return path
