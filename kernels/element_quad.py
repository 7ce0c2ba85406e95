"""Internal forces of plane-strain 4-node quadrilaterals: one-point finite-strain stress, stiffness hourglass
control and bulk viscosity, with the element's share of this step's energy sums.

Why one-point integration with hourglass control: at nu = 0.499 a fully integrated bilinear quad
locks (four volumetric constraints per element against two net degrees of freedom per node). A
single Gauss point carries one volumetric constraint per element, the same count as mean dilatation
(F-bar), so it does not lock, and it is the cheapest stress evaluation an explicit code can make:
one call of the material law per element per step. The price is the two hourglass modes
(u = h * a, h = (1, -1, 1, -1)), which we stabilise with a Flanagan-Belytschko stiffness:

    q = sum_I gamma_I u_I,   gamma_I = (h_I - (h . X) b_xI - (h . Z) b_zI) / 4,

with the gradient vectors b of the reference element. gamma is orthogonal to every affine field of
the reference coordinates, so q vanishes for any homogeneous deformation including finite rigid
rotations (the patch test is passed exactly), and the hourglass energy k |q|^2 / 2 is a true
potential of the displacements: the stiffness form conserves energy, which a viscous form would
not, and it adds no damping that would pass for hysteresis friction. The stiffness k is set at
model build time (see shoetrib.micro.model).

Kinematics are total Lagrangian at the element centre: F = I + sum_I u_I (x) b0_I with the
reference gradients b0, the law returns Cauchy stress sigma(F), and the nodal forces are
f_I = A0 P b0_I with P = J sigma F^-T, the exact derivative of A0 psi(F) with respect to the node
positions, so internal forces, stress power and the law's free energy are consistent.

Bulk viscosity (LS-DYNA form, compression only): with the volumetric strain rate d = tr(F' F^-1),
q_b = rho L (c_q L d^2 - c_l c d) for d < 0, added as a pressure. On energy steps its nodal forces are
also written on their own (`viscous_force`), so the integrator can take their power with the
leapfrog's mid-step velocity (v(n-1/2) + v(n+1/2)) / 2, the form in which the scheme's energy balance
closes; the rate -q_b d J A0 from v(n-1/2) alone overstates the loss of the fast modes a snap excites.

Displacements, not coordinates, are the state: F - I is formed from small numbers, which keeps
float32 strains accurate to ~1e-7 of the displacement scale instead of the coordinate scale.
"""

import functools
from typing import Any

import warp as wp

from .law_hooks import energy_and_dissipation_func
from .reductions2d import (
    STATUS_ELEMENT_INVERTED,
    SUM_FREE_ENERGY,
    SUM_HOURGLASS_ENERGY,
    SUM_VISCOUS_POWER,
)


@wp.struct
class ElementParameters:
    """time_step: s. bulk_viscosity_linear, bulk_viscosity_quadratic: dimensionless LS-DYNA Q2 (0.06)
    and Q1 (1.5); zero turns bulk viscosity off. energy_step: 1 to add this step's energies and
    dissipation rates to the sums, 0 to skip them (they cost as much as the stress; the ledger
    integrates the sampled rates, so sampling every few steps is exact to far below the closure
    tolerance whenever the loading period spans many samples)."""

    time_step: float
    bulk_viscosity_linear: float
    bulk_viscosity_quadratic: float
    energy_step: int


@wp.func
def _zero_energy(material: Any, deformation_gradient: wp.mat33, point: int,
                 history: wp.array2d(dtype=wp.mat33)) -> float:
    return 0.0


@wp.func
def plane_gradient(values: wp.array(dtype=wp.vec2), nodes: wp.vec4i, gradient_x: wp.vec4,
                   gradient_z: wp.vec4) -> wp.mat22:
    """sum_I v_I (x) b_I for four nodal 2-vectors: the in-plane gradient, 1/m times the value unit."""
    g = wp.mat22(0.0, 0.0, 0.0, 0.0)
    for i in range(4):
        v = values[nodes[i]]
        g += wp.outer(v, wp.vec2(gradient_x[i], gradient_z[i]))
    return g


@wp.func
def hourglass_amplitude(values: wp.array(dtype=wp.vec2), nodes: wp.vec4i, shape: wp.vec4) -> wp.vec2:
    """q = sum_I gamma_I v_I, the amplitude of the hourglass pattern in the nodal 2-vectors."""
    q = wp.vec2(0.0, 0.0)
    for i in range(4):
        q += values[nodes[i]] * shape[i]
    return q


@functools.cache
def make_element_force_kernel(material_struct_type, stress_func, free_energy_func=None, dissipation_func=None):
    """Build (once per law) the quad force kernel around a law's struct type and Warp functions.

    stress_func(material, F, dt, point, history_in, history_out) -> Cauchy stress (wp.mat33, Pa);
    free_energy_func / dissipation_func(material, F, point, history) -> J/m^3, W/m^3 per reference
    volume, evaluated on the updated history; None gives zeros. Launch with `launch_element_forces`.

    Optional law hooks, read as attributes of the Warp functions: `plane_strain_variant`, a function
    of the same signature valid for plane-strain F (F02 = F12 = F20 = F21 = 0), which the kernel
    calls instead (every F it forms is plane strain); and, on the stress function,
    `prepare_time_step(material, time_step)`, which `launch_element_forces` calls on the host before
    each launch (a law caches its time-step constants there). On the energy functions,
    `energy_and_dissipation` (kernels.law_hooks), which the kernel calls in their place.
    """
    prepare_time_step = getattr(stress_func, "prepare_time_step", None)
    stress_func = getattr(stress_func, "plane_strain_variant", stress_func)
    energy_and_dissipation = energy_and_dissipation_func(free_energy_func, dissipation_func)
    energy_and_dissipation = getattr(energy_and_dissipation, "plane_strain_variant", energy_and_dissipation)
    free_energy_func = getattr(free_energy_func, "plane_strain_variant", free_energy_func) or _zero_energy
    dissipation_func = getattr(dissipation_func, "plane_strain_variant", dissipation_func) or _zero_energy

    @wp.kernel(module="unique", enable_backward=False, module_options={"optimization_level": 3}, grid_stride=False)
    def element_force_kernel(
        # model
        element_nodes: wp.array(dtype=wp.vec4i),
        element_gradient_x: wp.array(dtype=wp.vec4),
        element_gradient_z: wp.array(dtype=wp.vec4),
        element_hourglass_shape: wp.array(dtype=wp.vec4),
        element_area: wp.array(dtype=float),
        element_hourglass_stiffness: wp.array(dtype=float),
        element_length: wp.array(dtype=float),
        element_density: wp.array(dtype=float),
        element_wave_speed: wp.array(dtype=float),
        material: material_struct_type,
        # state in
        displacement: wp.array(dtype=wp.vec2),
        velocity: wp.array(dtype=wp.vec2),
        history_in: wp.array2d(dtype=wp.mat33),
        # parameters
        parameters: ElementParameters,
        # state out
        history_out: wp.array2d(dtype=wp.mat33),
        stress_out: wp.array(dtype=wp.mat33),
        force: wp.array(dtype=wp.vec2),
        viscous_force: wp.array(dtype=wp.vec2),
        step_sums: wp.array(dtype=float),
        status: wp.array(dtype=int),
    ):
        e = wp.tid()
        nodes = element_nodes[e]
        bx = element_gradient_x[e]
        bz = element_gradient_z[e]
        area = element_area[e]

        h = plane_gradient(displacement, nodes, bx, bz)
        f00 = 1.0 + h[0, 0]
        f11 = 1.0 + h[1, 1]
        deformation_gradient = wp.mat33(f00, h[0, 1], 0.0, h[1, 0], f11, 0.0, 0.0, 0.0, 1.0)
        jacobian = f00 * f11 - h[0, 1] * h[1, 0]
        if jacobian <= 0.0:
            wp.atomic_max(status, 0, STATUS_ELEMENT_INVERTED)
            return

        cauchy = stress_func(material, deformation_gradient, parameters.time_step, e, history_in, history_out)
        stress_out[e] = cauchy

        # F^-1 of the in-plane block, and the volumetric strain rate tr(F' F^-1).
        inverse = wp.mat22(f11, -h[0, 1], -h[1, 0], f00) / jacobian
        rate = plane_gradient(velocity, nodes, bx, bz)
        dilatation_rate = wp.ddot(rate, wp.transpose(inverse))
        bulk_pressure = float(0.0)
        if dilatation_rate < 0.0:
            length = element_length[e]
            bulk_pressure = element_density[e] * length * (
                parameters.bulk_viscosity_quadratic * length * dilatation_rate * dilatation_rate
                - parameters.bulk_viscosity_linear * element_wave_speed[e] * dilatation_rate)

        sigma = wp.mat22(cauchy[0, 0] - bulk_pressure, cauchy[0, 1], cauchy[1, 0], cauchy[1, 1] - bulk_pressure)
        # A0 * P = A0 J sigma F^-T
        scaled_first_pk = sigma * wp.transpose(inverse) * (jacobian * area)

        shape = element_hourglass_shape[e]
        stiffness = element_hourglass_stiffness[e]
        amplitude = hourglass_amplitude(displacement, nodes, shape)
        for i in range(4):
            f = scaled_first_pk * wp.vec2(bx[i], bz[i]) + amplitude * (stiffness * shape[i])
            wp.atomic_sub(force, nodes[i], f)

        if parameters.energy_step == 0:
            return
        # A law's fused function reads each Maxwell arm once for both sums (chosen when the kernel is built).
        free_energy = float(0.0)
        dissipation = float(0.0)
        if wp.static(energy_and_dissipation is not None):
            energies = wp.static(energy_and_dissipation)(material, deformation_gradient, e, history_out)
            free_energy = energies[0]
            dissipation = energies[1]
        else:
            free_energy = free_energy_func(material, deformation_gradient, e, history_out)
            dissipation = dissipation_func(material, deformation_gradient, e, history_out)
        wp.atomic_add(step_sums, SUM_FREE_ENERGY, area * free_energy)
        wp.atomic_add(step_sums, SUM_VISCOUS_POWER, area * dissipation)
        wp.atomic_add(step_sums, SUM_HOURGLASS_ENERGY, 0.5 * stiffness * wp.dot(amplitude, amplitude))
        if bulk_pressure != 0.0:
            # The bulk-viscous share of the nodal forces: its power is taken by the integrator.
            scaled_viscous = wp.transpose(inverse) * (-bulk_pressure * jacobian * area)
            for i in range(4):
                wp.atomic_sub(viscous_force, nodes[i], scaled_viscous * wp.vec2(bx[i], bz[i]))

    element_force_kernel.prepare_time_step = prepare_time_step
    return element_force_kernel


def launch_element_forces(kernel, model, state_in, parameters, state_out, ledger, *, device=None):
    """Add the internal forces at `state_in` into `state_in.force`; advance the history into `state_out`.

    `kernel` from `make_element_force_kernel`; `model`, the states and `ledger` are the containers of
    shoetrib.micro.model (duck-typed here: this module does not import shoetrib).
    """
    prepare_time_step = getattr(kernel, "prepare_time_step", None)
    if prepare_time_step is not None:
        prepare_time_step(model.material, parameters.time_step)
    wp.launch(
        kernel,
        dim=model.element_count,
        inputs=[model.element_nodes, model.element_gradient_x, model.element_gradient_z, model.element_hourglass_shape,
                model.element_area, model.element_hourglass_stiffness, model.element_length, model.element_density,
                model.element_wave_speed, model.material,
                state_in.displacement, state_in.velocity, state_in.history, parameters],
        outputs=[state_out.history, state_out.stress, state_in.force, state_in.viscous_force, ledger.step_sums,
                 ledger.status],
        device=device,
    )
