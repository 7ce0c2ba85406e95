"""The face rule's penalty energy written from its definition in numpy (float64), independent of the kernel:
E = sum over faces of sum over the sub-cell Gauss points of w J0 k/2 <z_f(x, y) - z>^2 (kernels.contact3d (c))."""

from __future__ import annotations

import numpy as np

CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])  # (xi, eta) of face corners 0..3


def gauss_points(subdivisions: int):
    """(xi, eta, weight) of the m x m sub-cells with 2 x 2 Gauss points each on [-1, 1]^2."""
    g = 1.0 / np.sqrt(3.0)
    centres = -1.0 + (2.0 * np.arange(subdivisions) + 1.0) / subdivisions
    one_d = (centres[:, None] + np.array([-g, g])[None, :] / subdivisions).ravel()
    xi, eta = np.meshgrid(one_d, one_d, indexing="ij")
    return xi.ravel(), eta.ravel(), np.full(xi.size, 1.0 / subdivisions ** 2)


def shape(xi, eta):
    """(points, 4) bilinear shape functions and their (points, 4) xi and eta derivatives."""
    n = 0.25 * (1.0 + np.outer(xi, CORNERS[:, 0])) * (1.0 + np.outer(eta, CORNERS[:, 1]))
    dxi = 0.25 * CORNERS[:, 0][None, :] * (1.0 + np.outer(eta, CORNERS[:, 1]))
    deta = 0.25 * CORNERS[:, 1][None, :] * (1.0 + np.outer(xi, CORNERS[:, 0]))
    return n, dxi, deta


def face_energy(face_reference, face_nodes, displacement, penalty, floor, subdivisions) -> float:
    """J. face_reference (faces, 4, 3) m; face_nodes (faces, 4); displacement (nodes, 3) m; penalty
    (faces,) Pa/m; floor: a HeightMapFloor (its float64 `height`)."""
    xi, eta, weight = gauss_points(subdivisions)
    n, dxi, deta = shape(xi, eta)
    energy = 0.0
    for k in range(len(face_nodes)):
        reference = face_reference[k]
        current = reference + displacement[face_nodes[k]]
        j0 = np.linalg.norm(np.cross(dxi @ reference, deta @ reference), axis=1)
        x = n @ current
        d = np.maximum(floor.height(x[:, 0], x[:, 1]) - x[:, 2], 0.0)
        energy += float(np.sum(weight * j0 * 0.5 * penalty[k] * d * d))
    return energy
