"""Shared set-ups of the 3-D solid solver tests: the material and the symmetry planes of quarter models."""

from __future__ import annotations

import numpy as np

from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import PluginKind

YOUNGS_MODULUS = 5e6  # Pa
POISSON_RATIO = 0.49
DENSITY = 1200.0      # kg/m^3


def elastic(youngs_modulus=YOUNGS_MODULUS, poisson_ratio=POISSON_RATIO, density=DENSITY):
    """The registered `elastic` law (compressible Neo-Hookean)."""
    record = PluginRegistry.default().get(PluginKind.MATERIAL_LAW, "elastic")
    return record.factory(youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio, density=density)


def symmetry_planes(mesh, *, x=True, y=True):
    """(nodes, 3) bool: u_x held on the plane x = 0 and u_y on y = 0 (a quarter model)."""
    positions = mesh.node_positions
    fixed = np.zeros((mesh.node_count, 3), dtype=bool)
    if x:
        fixed[np.isclose(positions[:, 0], 0.0), 0] = True
    if y:
        fixed[np.isclose(positions[:, 1], 0.0), 1] = True
    return fixed
