"""Internal forces of 8-node hexahedra: one-point finite-strain stress, Flanagan-Belytschko stiffness hourglass
control and bulk viscosity, with the element's share of this step's energy sums.

Why one-point integration with hourglass control (and not F-bar / selective integration): a fully
integrated trilinear hex locks at nu -> 0.5 (eight volumetric constraints per element against three
net degrees of freedom per node). One Gauss point carries a single volumetric constraint per
element, the same count as mean dilatation, so it does not lock at nu = 0.499; it also costs one
call of the material law per element per step instead of eight, which for a viscoelastic law with
several Maxwell arms is most of the element's work, and it keeps one history point per element
(the 2-D quad kernel does the same, so 2-D and 3-D micro runs share one set of numerics). The price
is the four hourglass patterns per displacement component, stabilised with the Flanagan-Belytschko
(IJNME 17, 1981) orthogonal vectors in the stiffness form

    q_a = sum_I gamma_aI u_I,   gamma_aI = (h_aI - (h_a . X_j) b_jI) / 8,   a = 1..4,

with h_a the base vectors xi eta, eta zeta, zeta xi, xi eta zeta at the nodes and b_I the mean
gradient vectors of the reference element, b_I = (1/V0) dV/dX_I. gamma is orthogonal to every affine
field of the reference coordinates, so q vanishes for any homogeneous deformation, finite rigid
rotations included: the patch test is passed exactly on distorted meshes. The hourglass energy
k/2 sum_a |q_a|^2 is a potential of the displacements, so the stiffness form conserves energy (a
viscous form would dissipate and pass for hysteresis friction), and it is tracked in the energy
sums. The stiffness k is set at model build time (shoetrib.solid3d.model).

Kinematics are total Lagrangian at the element centre: F = I + sum_I u_I (x) b_I, which with the
mean gradients is the volume average of the deformation gradient over the element; the law returns
Cauchy stress sigma(F) and the nodal forces are f_I = V0 P b_I with P = J sigma F^-T, the exact
derivative of V0 psi(F) with respect to the node positions. A hyperelastic (or Maxwell) law of F is
objective, so the element is objective under finite rotations.

Bulk viscosity (LS-DYNA form, compression only): with the volumetric strain rate d = tr(F' F^-1),
q_b = rho L (c_q L d^2 - c_l c d) for d < 0, added as a pressure. Its nodal forces are also written on
their own (`viscous_force`), and the integrator takes their power with the mid-step velocity
(kernels.integrate3d): the element's own rate -q_b d J V0 uses v(n-1/2), which in a strongly
dynamic run (snaps over sharp asperities) misses a few per cent of the energy balance, as the 2-D
kernel showed (kernels.element_quad).

The free and hourglass energies are state functions of u(n), read only where the ledger records a
row and checks for blow-up (every `energy_interval` steps, the record interval); summing them on the
other steps cost about a sixth of the kernel (the law's free energy is a second determinant, cube
root and logarithm per element) for sums the ledger clears unread. The material's dissipation power
and the bulk-viscous forces are rates integrated over every step, so they are written every step. Which step is which comes from the
ledger's step count (an input), so the kernel stays a function of its arguments.

Displacements, not coordinates, are the state, and each element works with displacements relative
to its node 0 (sum_I b_I = 0 and sum_I gamma_aI = 0, so nothing changes in exact arithmetic): in
float32 a large common translation then adds no round-off to the strain.
"""

import functools
from typing import Any

import warp as wp

from .law_hooks import energy_and_dissipation_func
from .reductions3d import (
    STATUS_ELEMENT_INVERTED,
    SUM_FREE_ENERGY,
    SUM_HOURGLASS_ENERGY,
    SUM_VISCOUS_POWER,
    TOTAL_STEPS,
)

vec8i = wp.types.vector(length=8, dtype=wp.int32)
"""Node indices of one hexahedron, VTK order."""


@wp.struct
class HexParameters:
    """time_step: s. bulk_viscosity_linear, bulk_viscosity_quadratic: dimensionless LS-DYNA Q2 (0.06)
    and Q1 (1.5); zero turns bulk viscosity off."""

    time_step: float
    bulk_viscosity_linear: float
    bulk_viscosity_quadratic: float


@wp.func
def _zero_energy(material: Any, deformation_gradient: wp.mat33, point: int,
                 history: wp.array2d(dtype=wp.mat33)) -> float:
    return 0.0


@functools.cache
def make_hex_force_kernel(material_struct_type, stress_func, free_energy_func=None, dissipation_func=None):
    """Build (once per law) the hex force kernel around a law's struct type and Warp functions.

    stress_func(material, F, dt, point, history_in, history_out) -> Cauchy stress (wp.mat33, Pa);
    free_energy_func / dissipation_func(material, F, point, history) -> J/m^3, W/m^3 per reference
    volume, evaluated on the updated history; None gives zeros. Launch with `launch_hex_forces`.
    A law's fused `energy_and_dissipation` function (kernels.law_hooks) takes the place of the two
    on the steps that sample the free energy; the other steps call the dissipation function alone.
    """
    energy_and_dissipation = energy_and_dissipation_func(free_energy_func, dissipation_func)
    free_energy_func = free_energy_func or _zero_energy
    dissipation_func = dissipation_func or _zero_energy

    @wp.kernel(module="unique", enable_backward=False)
    def hex_force_kernel(
        # model
        element_nodes: wp.array(dtype=vec8i),
        element_gradient: wp.array2d(dtype=wp.vec3),
        element_hourglass_shape: wp.array2d(dtype=wp.vec4),
        element_volume: wp.array(dtype=float),
        element_hourglass_stiffness: wp.array(dtype=float),
        element_length: wp.array(dtype=float),
        element_density: wp.array(dtype=float),
        element_wave_speed: wp.array(dtype=float),
        material: material_struct_type,
        # state in
        displacement: wp.array(dtype=wp.vec3),
        velocity: wp.array(dtype=wp.vec3),
        history_in: wp.array2d(dtype=wp.mat33),
        totals: wp.array(dtype=wp.float64),
        # parameters
        parameters: HexParameters,
        energy_interval: int,
        # state out
        history_out: wp.array2d(dtype=wp.mat33),
        stress_out: wp.array(dtype=wp.mat33),
        force: wp.array(dtype=wp.vec3),
        viscous_force: wp.array(dtype=wp.vec3),
        step_sums: wp.array(dtype=float),
        status: wp.array(dtype=int),
    ):
        e = wp.tid()
        nodes = element_nodes[e]
        u0 = displacement[nodes[0]]
        v0 = velocity[nodes[0]]
        displacement_gradient = wp.mat33(0.0)
        rate = wp.mat33(0.0)
        q0 = wp.vec3(0.0)
        q1 = wp.vec3(0.0)
        q2 = wp.vec3(0.0)
        q3 = wp.vec3(0.0)
        for i in range(1, 8):  # node 0 contributes nothing to relative values
            du = displacement[nodes[i]] - u0
            b = element_gradient[e, i]
            displacement_gradient += wp.outer(du, b)
            rate += wp.outer(velocity[nodes[i]] - v0, b)
            g = element_hourglass_shape[e, i]
            q0 += du * g[0]
            q1 += du * g[1]
            q2 += du * g[2]
            q3 += du * g[3]

        identity = wp.identity(n=3, dtype=float)
        deformation_gradient = identity + displacement_gradient
        jacobian = wp.determinant(deformation_gradient)
        if jacobian <= 0.0:
            wp.atomic_max(status, 0, STATUS_ELEMENT_INVERTED)
            return

        cauchy = stress_func(material, deformation_gradient, parameters.time_step, e, history_in, history_out)
        stress_out[e] = cauchy

        inverse = wp.inverse(deformation_gradient)
        dilatation_rate = wp.trace(rate * inverse)
        bulk_pressure = float(0.0)
        if dilatation_rate < 0.0:
            length = element_length[e]
            bulk_pressure = element_density[e] * length * (
                parameters.bulk_viscosity_quadratic * length * dilatation_rate * dilatation_rate
                - parameters.bulk_viscosity_linear * element_wave_speed[e] * dilatation_rate)

        volume = element_volume[e]
        # V0 * P = V0 J (sigma - q_b I) F^-T
        scaled_first_pk = (cauchy - identity * bulk_pressure) * wp.transpose(inverse) * (jacobian * volume)

        stiffness = element_hourglass_stiffness[e]
        for i in range(8):
            g = element_hourglass_shape[e, i]
            hourglass = (q0 * g[0] + q1 * g[1] + q2 * g[2] + q3 * g[3]) * stiffness
            wp.atomic_sub(force, nodes[i], scaled_first_pk * element_gradient[e, i] + hourglass)
        if bulk_pressure != 0.0:
            # The bulk-viscous part of the forces above, -V0 J (-q_b) F^-T b_I, for its power.
            scaled_viscous = wp.transpose(inverse) * (-bulk_pressure * jacobian * volume)
            for i in range(8):
                wp.atomic_sub(viscous_force, nodes[i], scaled_viscous * element_gradient[e, i])

        dissipation = float(0.0)
        if (int(totals[TOTAL_STEPS]) + 1) % energy_interval == 0:  # this step's number, as the ledger counts
            hourglass_energy = 0.5 * stiffness * (wp.dot(q0, q0) + wp.dot(q1, q1) + wp.dot(q2, q2) + wp.dot(q3, q3))
            free_energy = float(0.0)
            # A law's fused function reads each Maxwell arm once for both (chosen when the kernel is built).
            if wp.static(energy_and_dissipation is not None):
                energies = wp.static(energy_and_dissipation)(material, deformation_gradient, e, history_out)
                free_energy = energies[0]
                dissipation = energies[1]
            else:
                free_energy = free_energy_func(material, deformation_gradient, e, history_out)
                dissipation = dissipation_func(material, deformation_gradient, e, history_out)
            wp.atomic_add(step_sums, SUM_FREE_ENERGY, volume * free_energy)
            wp.atomic_add(step_sums, SUM_HOURGLASS_ENERGY, hourglass_energy)
        else:
            dissipation = dissipation_func(material, deformation_gradient, e, history_out)
        wp.atomic_add(step_sums, SUM_VISCOUS_POWER, volume * dissipation)

    return hex_force_kernel


def launch_hex_forces(kernel, model, state_in, parameters, state_out, ledger, *, energy_interval: int = 1,
                      device=None, record_cmd=False):
    """Subtract the internal forces at `state_in` from `state_in.force` (their bulk-viscous part also from
    `state_in.viscous_force`); advance the history into `state_out`.

    `kernel` from `make_hex_force_kernel`; `model`, the states and `ledger` are the containers of
    shoetrib.solid3d.model (duck-typed here: this module does not import shoetrib). The free and
    hourglass energies go into `ledger.step_sums` on steps whose number (ledger.totals' step count
    + 1) is a multiple of `energy_interval` (1: every step; the solver passes its record interval).
    """
    return wp.launch(
        kernel,
        dim=model.element_count,
        inputs=[model.element_nodes, model.element_gradient, model.element_hourglass_shape, model.element_volume,
                model.element_hourglass_stiffness, model.element_length, model.element_density,
                model.element_wave_speed, model.material,
                state_in.displacement, state_in.velocity, state_in.history, ledger.totals, parameters,
                int(energy_interval)],
        outputs=[state_out.history, state_out.stress, state_in.force, state_in.viscous_force, ledger.step_sums,
                 ledger.status],
        device=device,
        record_cmd=record_cmd,
    )


@wp.kernel
def element_time_step_kernel(
    # model
    element_nodes: wp.array(dtype=vec8i),
    element_gradient: wp.array2d(dtype=wp.vec3),
    element_length: wp.array(dtype=float),
    element_wave_speed: wp.array(dtype=float),
    element_extra_omega_sq: wp.array(dtype=float),
    # state in
    displacement: wp.array(dtype=wp.vec3),
    # parameters
    bulk_viscosity_linear: float,
    # out
    min_time_step: wp.array(dtype=float),
):
    """Stable step of each element in its current shape, folded into min_time_step[0] (s; set it high first).

    The dilatational term uses the current length L0 lambda_min, lambda_min the smallest principal
    stretch (a compressed element rings faster); the hourglass and contact terms do not change.
    """
    e = wp.tid()
    nodes = element_nodes[e]
    u0 = displacement[nodes[0]]
    deformation_gradient = wp.identity(n=3, dtype=float)
    for i in range(1, 8):
        deformation_gradient += wp.outer(displacement[nodes[i]] - u0, element_gradient[e, i])
    if wp.determinant(deformation_gradient) <= 0.0:
        return
    vectors, values = wp.eig3(wp.transpose(deformation_gradient) * deformation_gradient)
    stretch_sq = wp.min(wp.min(values[0], values[1]), values[2])
    length = element_length[e] * wp.sqrt(wp.max(stretch_sq, 1.0e-12))
    c = element_wave_speed[e]
    q = bulk_viscosity_linear * c
    step = length / (q + wp.sqrt(q * q + c * c))
    omega_sq = 4.0 / (step * step) + element_extra_omega_sq[e]
    wp.atomic_min(min_time_step, 0, 2.0 / wp.sqrt(omega_sq))


def launch_element_time_step(model, state, bulk_viscosity_linear, min_time_step, *, device=None):
    """Fold the current stable step of every element of `model` at `state` into `min_time_step[0]`, s."""
    return wp.launch(element_time_step_kernel, dim=model.element_count,
                     inputs=[model.element_nodes, model.element_gradient, model.element_length,
                             model.element_wave_speed, model.element_extra_omega_sq, state.displacement,
                             float(bulk_viscosity_linear)],
                     outputs=[min_time_step], device=device)
