"""Built-in geometry sources: a heel cut from a mesh file, and a parametric heel."""

from __future__ import annotations

from shoetrib.api import hookimpl
from shoetrib.plugins.geometry.mesh_file import MESH_FILE
from shoetrib.plugins.geometry.parametric import PARAMETRIC_HEEL


@hookimpl
def shoetrib_geometry_sources():
    return [MESH_FILE, PARAMETRIC_HEEL]
