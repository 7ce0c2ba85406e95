"""Reference geometry of 8-node hexahedra for one-point integration: mean gradients, volumes, hourglass vectors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import InputError

# Natural coordinates of the VTK hex8 nodes.
NODE_XI = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                    [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float)
# Flanagan-Belytschko hourglass base vectors xi eta, eta zeta, zeta xi, xi eta zeta at the nodes: (4, 8).
HOURGLASS_BASE = np.stack([NODE_XI[:, 0] * NODE_XI[:, 1], NODE_XI[:, 1] * NODE_XI[:, 2],
                           NODE_XI[:, 2] * NODE_XI[:, 0], NODE_XI[:, 0] * NODE_XI[:, 1] * NODE_XI[:, 2]])
# Faces with outward right-hand normals (as shoetrib.meshing.elements.HEX8_FACES).
HEX_FACES = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])


@dataclass(frozen=True)
class HexGeometry:
    """Reference geometry of each hexahedron (numpy, float64).

    gradient: (elements, 8, 3), 1/m, the mean gradient b_I = (1/V0) dV/dX_I, the volume average of
    dN_I/dX. volume: (elements,), m^3. length: (elements,), m, characteristic length V / A_max
    (LS-DYNA). hourglass_shape: (elements, 8, 4), 1, Flanagan-Belytschko vectors gamma_aI.
    """

    gradient: np.ndarray
    volume: np.ndarray
    length: np.ndarray
    hourglass_shape: np.ndarray


def _shape_derivatives(point: np.ndarray) -> np.ndarray:
    """dN_I/dxi (8, 3) of the trilinear shape functions at a natural point (3,)."""
    factors = 1.0 + NODE_XI * point[None, :]  # (8, 3)
    derivative = np.empty((8, 3))
    derivative[:, 0] = NODE_XI[:, 0] * factors[:, 1] * factors[:, 2]
    derivative[:, 1] = NODE_XI[:, 1] * factors[:, 0] * factors[:, 2]
    derivative[:, 2] = NODE_XI[:, 2] * factors[:, 0] * factors[:, 1]
    return derivative / 8.0


def quad_areas(corners: np.ndarray) -> np.ndarray:
    """Area (m^2) of quads (..., 4, 3): half the norm of the cross product of the diagonals."""
    return 0.5 * np.linalg.norm(np.cross(corners[..., 2, :] - corners[..., 0, :],
                                         corners[..., 3, :] - corners[..., 1, :]), axis=-1)


def hex_geometry(element_node_positions: np.ndarray) -> HexGeometry:
    """Mean gradients, volumes, lengths and hourglass vectors of hexahedra (elements, 8, 3), m.

    dV/dX_I = integral of dN_I/dX over the element; the integrand (adj J)^T dN/dxi is at most cubic
    in each natural coordinate, so 2 x 2 x 2 Gauss points give it exactly. The Jacobian must be
    positive at every Gauss point.
    """
    x = np.asarray(element_node_positions, dtype=float)
    gradient = np.zeros_like(x)
    volume = np.zeros(x.shape[0])
    g = 1.0 / np.sqrt(3.0)
    for point in np.array(np.meshgrid([-g, g], [-g, g], [-g, g], indexing="ij")).reshape(3, -1).T:
        derivative = _shape_derivatives(point)
        jacobian = np.einsum("eia,ib->eab", x, derivative)  # dx_a / dxi_b
        det = np.linalg.det(jacobian)
        if np.any(det <= 0.0):
            bad = int(np.argmin(det))
            raise InputError("inverted or degenerate hexahedron (nodes must follow the VTK order)", key="mesh",
                             value=f"element {bad}, Jacobian {det[bad]:.3e} m^3", valid="Jacobian > 0")
        inverse = np.linalg.inv(jacobian)
        gradient += det[:, None, None] * np.einsum("ib,eba->eia", derivative, inverse)
        volume += det
    gradient /= volume[:, None, None]
    hourglass_moments = np.einsum("ai,eij->eaj", HOURGLASS_BASE, x)  # h_a . X_j: (elements, 4, 3)
    shape = (HOURGLASS_BASE[None, :, :] - np.einsum("eaj,eij->eai", hourglass_moments, gradient)) / 8.0
    face_area = quad_areas(x[:, HEX_FACES])  # (elements, 6)
    length = volume / face_area.max(axis=1)
    return HexGeometry(gradient, volume, length, np.ascontiguousarray(np.transpose(shape, (0, 2, 1))))
