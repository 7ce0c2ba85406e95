"""A vectorised NumPy (float64) version of the hex element-force step: the benchmark reference of the hex kernel.

It repeats, array-wise over all elements, what shoetrib.kernels.element_hex does for the elastic case
of the generalised-Maxwell law (no arms: compressible Neo-Hookean, tau = G dev(b_bar) + J p I with
p = K/2 (J - 1/J), psi = G/2 (tr b_bar - 3) + K/4 (J^2 - 1 - 2 ln J)): F = I + sum_I u_I (x) b_I at
the element centre, nodal forces f_I = -V0 J (sigma - q_b I) F^-T b_I, Flanagan-Belytschko stiffness
hourglass forces -k sum_a q_a gamma_aI with q_a = sum_I gamma_aI u_I, LS-DYNA bulk viscosity in
compression, scattered to the nodes, and the free and hourglass energies of the step (the kernel's
benchmark launch sums them every step too). The element arrays are the model's own (gradients,
hourglass vectors, volumes, stiffnesses), so the two steps do the same work on the same mesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HexElementArrays:
    """Host float64 copies of a 3-D Model's element arrays (see shoetrib.solid3d.model for units)."""

    element_nodes: np.ndarray        # (E, 8) int
    gradient: np.ndarray             # (E, 8, 3) 1/m, mean gradient vectors b_I
    hourglass_shape: np.ndarray      # (E, 8, 4) Flanagan-Belytschko gamma_aI
    volume: np.ndarray               # (E,) m^3
    hourglass_stiffness: np.ndarray  # (E,) N/m
    length: np.ndarray               # (E,) m
    density: np.ndarray              # (E,) kg/m^3
    wave_speed: np.ndarray           # (E,) m/s
    node_count: int

    @classmethod
    def from_model(cls, model) -> "HexElementArrays":
        f64 = lambda a: np.asarray(a.numpy(), dtype=np.float64)  # noqa: E731
        return cls(model.element_nodes.numpy().astype(np.int64), f64(model.element_gradient),
                   f64(model.element_hourglass_shape), f64(model.element_volume),
                   f64(model.element_hourglass_stiffness), f64(model.element_length), f64(model.element_density),
                   f64(model.element_wave_speed), model.node_count)


@dataclass(frozen=True)
class HexElementStep:
    """force: (nodes, 3) N. stress: (E, 3, 3) Pa, Cauchy. free_energy, hourglass_energy: J (summed)."""

    force: np.ndarray
    stress: np.ndarray
    free_energy: float
    hourglass_energy: float


def hex_forces_neo_hookean(arrays: HexElementArrays, displacement: np.ndarray, velocity: np.ndarray, *,
                           shear_modulus: float, bulk_modulus: float, bulk_viscosity_linear: float = 0.0,
                           bulk_viscosity_quadratic: float = 0.0) -> HexElementStep:
    """Nodal internal forces (N) of one hex element-force step for displacement (m) and velocity (m/s), (nodes, 3)."""
    nodes = arrays.element_nodes
    u = displacement[nodes]                              # (E, 8, 3)
    v = velocity[nodes]
    b = arrays.gradient
    f = np.eye(3) + np.einsum("eia,eib->eab", u, b)
    rate = np.einsum("eia,eib->eab", v, b)
    jacobian = np.linalg.det(f)
    if np.any(jacobian <= 0.0):
        raise ValueError("an element is inverted (J <= 0)")
    inverse = np.linalg.inv(f)
    b_bar = np.einsum("eab,ecb->eac", f, f) * jacobian[:, None, None] ** (-2.0 / 3.0)
    trace = np.trace(b_bar, axis1=1, axis2=2)
    deviator = b_bar - np.eye(3) * (trace / 3.0)[:, None, None]
    pressure = 0.5 * bulk_modulus * (jacobian - 1.0 / jacobian)
    stress = shear_modulus * deviator / jacobian[:, None, None] + np.eye(3) * pressure[:, None, None]

    dilatation_rate = np.einsum("eab,eba->e", rate, inverse)
    bulk_pressure = np.where(dilatation_rate < 0.0, arrays.density * arrays.length * (
        bulk_viscosity_quadratic * arrays.length * dilatation_rate ** 2
        - bulk_viscosity_linear * arrays.wave_speed * dilatation_rate), 0.0)
    sigma = stress - np.eye(3) * bulk_pressure[:, None, None]
    scaled_pk = np.einsum("eab,ecb->eac", sigma, inverse) * (jacobian * arrays.volume)[:, None, None]  # V0 J s F^-T

    amplitude = np.einsum("eia,eib->eab", arrays.hourglass_shape, u)  # (E, 4 patterns, 3 components)
    element_force = (np.einsum("eab,eib->eia", scaled_pk, b)
                     + arrays.hourglass_stiffness[:, None, None]
                     * np.einsum("eia,eab->eib", arrays.hourglass_shape, amplitude))
    force = np.zeros((arrays.node_count, 3))
    flat = nodes.ravel()
    for a in range(3):
        force[:, a] = -np.bincount(flat, weights=element_force[..., a].ravel(), minlength=arrays.node_count)
    psi = 0.5 * shear_modulus * (trace - 3.0) + 0.25 * bulk_modulus * (jacobian ** 2 - 1.0 - 2.0 * np.log(jacobian))
    return HexElementStep(force=force, stress=stress, free_energy=float((psi * arrays.volume).sum()),
                          hourglass_energy=float((0.5 * arrays.hourglass_stiffness
                                                  * (amplitude ** 2).sum(axis=(1, 2))).sum()))
