"""Central-difference (leapfrog) update of 3-D nodal velocities and displacements: prescribed nodes of the
rigid last, fixed directions, and mass-proportional damping for dynamic relaxation.

    v(n+1/2) (1 + c dt/2) = v(n-1/2) (1 - c dt/2) + dt f(n) / m,    u(n+1) = u(n) + dt v(n+1/2)

The 2-D kernel (kernels.integrate2d) works on vec2 and has neither damping nor constraints, so it is
not reused. With c = 0 the scheme is the plain undamped leapfrog; the damping term is the
time-centred one, whose force -c m (v(n-1/2) + v(n+1/2)) / 2 does the work tracked in
SUM_DAMPING_POWER (the mass is a fictitious, possibly scaled, one in dynamic relaxation). Nodes
held by the last (PRESCRIBED_FULL) take its velocity; PRESCRIBED_NORMAL nodes take its velocity
component along the floor normal and move freely in the tangent plane (a lubricated platen). Fixed
directions are zeroed by a per-node mask (symmetry planes, plane-strain constraints). The kinetic
energy added to the sums is the leapfrog form 1/2 m v(n-1/2).v(n+1/2), which with the potential at
u(n) is conserved to round-off by the undamped scheme for a linear system; a second sum holds the
same in the frame of the last (the deformation's kinetic energy, which the quasi-static check looks
at). The power of the bulk-viscous nodal forces (the element kernel's `viscous_force`) is taken
with the mid-step velocity, -f_v . (v(n-1/2) + v(n+1/2)) / 2, the form in which the leapfrog's
balance closes (kernels.integrate2d explains why). The kernel also clears the force buffers of the
outgoing state, so the next step starts from zero.

Velocities and displacements are relative to the frame that slides with the last (kernels.last3d,
velocity F(t); at rest unless the last's sliding_frame is set). A free node's relative velocity also
takes the frame's acceleration, -(F(n+1/2) - F(n-1/2)); a prescribed node's relative velocity is the
last's less the frame's; the damping acts on the relative velocity (the frame is at rest in dynamic
relaxation). The absolute velocity, relative + F, enters the kinetic energies (and the contact power,
kernels.contact3d). The bulk-viscous forces of an element sum to zero, so their power is the same
in either frame; it is taken with the relative velocities, which round off less. With the frame at
rest every quantity is bit for bit the one without it.
"""

import warp as wp

from .reductions3d import (
    SUM_BULK_VISCOUS_POWER,
    SUM_DAMPING_POWER,
    SUM_KINETIC_ENERGY,
    SUM_RELATIVE_KINETIC_ENERGY,
    SUM_RESIDUAL_SQ,
)

PRESCRIBED_NONE = wp.constant(0)
PRESCRIBED_FULL = wp.constant(1)
PRESCRIBED_NORMAL = wp.constant(2)


@wp.struct
class IntegratorParameters:
    """time_step: s. damping: c, 1/s, mass-proportional damping rate (0 for a dynamic run).
    normal: wp.vec3, the unit floor normal (for PRESCRIBED_NORMAL nodes)."""

    time_step: float
    damping: float
    normal: wp.vec3


@wp.kernel
def central_difference_3d_kernel(
    # model
    node_mass: wp.array(dtype=float),
    node_prescribed: wp.array(dtype=int),
    node_free_mask: wp.array(dtype=wp.vec3),
    # state in
    displacement_in: wp.array(dtype=wp.vec3),
    velocity_in: wp.array(dtype=wp.vec3),
    force_in: wp.array(dtype=wp.vec3),
    viscous_force: wp.array(dtype=wp.vec3),
    last_velocity: wp.array(dtype=wp.vec3),
    frame_velocity: wp.array(dtype=wp.vec3),
    frame_velocity_previous: wp.array(dtype=wp.vec3),
    # parameters
    parameters: IntegratorParameters,
    # state out
    displacement_out: wp.array(dtype=wp.vec3),
    velocity_out: wp.array(dtype=wp.vec3),
    force_out: wp.array(dtype=wp.vec3),
    step_sums: wp.array(dtype=float),
):
    i = wp.tid()
    mass = node_mass[i]
    dt = parameters.time_step
    half_damping = 0.5 * parameters.damping * dt
    frame_old = frame_velocity_previous[0]
    frame_new = frame_velocity[0]
    v_old = velocity_in[i]
    v_new = (v_old * (1.0 - half_damping) + force_in[i] * (dt / mass)) / (1.0 + half_damping) - (
        frame_new - frame_old)
    kind = node_prescribed[i]
    mask = node_free_mask[i]
    last_relative = last_velocity[0] - frame_new
    if kind == PRESCRIBED_FULL:
        v_new = last_relative
    elif kind == PRESCRIBED_NORMAL:
        v_new = v_new + parameters.normal * wp.dot(last_relative - v_new, parameters.normal)
    v_new = wp.cw_mul(v_new, mask)
    velocity_out[i] = v_new
    displacement_out[i] = displacement_in[i] + v_new * dt
    force_out[i] = wp.vec3(0.0)

    # Damping and the out-of-balance force concern the free components only.
    v_damped = wp.cw_mul(v_old + v_new, mask) * 0.5
    residual = wp.cw_mul(force_in[i], mask)
    if kind == PRESCRIBED_FULL:
        v_damped = wp.vec3(0.0)
        residual = wp.vec3(0.0)
    elif kind == PRESCRIBED_NORMAL:
        v_damped = v_damped - parameters.normal * wp.dot(v_damped, parameters.normal)
        residual = residual - parameters.normal * wp.dot(residual, parameters.normal)
    wp.atomic_add(step_sums, SUM_RESIDUAL_SQ, wp.dot(residual, residual))
    absolute_old = v_old + frame_old
    absolute_new = v_new + frame_new
    wp.atomic_add(step_sums, SUM_KINETIC_ENERGY, 0.5 * mass * wp.dot(absolute_old, absolute_new))
    last = last_velocity[0]
    wp.atomic_add(step_sums, SUM_RELATIVE_KINETIC_ENERGY,
                  0.5 * mass * wp.dot(absolute_old - last, absolute_new - last))
    viscous = viscous_force[i]
    if viscous[0] != 0.0 or viscous[1] != 0.0 or viscous[2] != 0.0:
        wp.atomic_add(step_sums, SUM_BULK_VISCOUS_POWER, -0.5 * wp.dot(viscous, v_old + v_new))
        viscous_force[i] = wp.vec3(0.0)
    wp.atomic_add(step_sums, SUM_DAMPING_POWER, parameters.damping * mass * wp.dot(v_damped, v_damped))


def launch_central_difference_3d(model, state_in, control, parameters, state_out, ledger, *, device=None,
                                 record_cmd=False):
    """Advance every node of `model` from `state_in` to `state_out` (containers of shoetrib.solid3d.model)."""
    return wp.launch(
        central_difference_3d_kernel,
        dim=model.node_count,
        inputs=[model.node_mass, model.node_prescribed, model.node_free_mask, state_in.displacement,
                state_in.velocity, state_in.force, state_in.viscous_force, control.last_velocity, control.frame_velocity,
                control.frame_velocity_previous, parameters],
        outputs=[state_out.displacement, state_out.velocity, state_out.force, ledger.step_sums],
        device=device,
        record_cmd=record_cmd,
    )
