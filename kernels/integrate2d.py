"""Central-difference (leapfrog) update of nodal velocities and displacements, with prescribed nodes.

    v(n+1/2) = v(n-1/2) + dt f(n) / m,    u(n+1) = u(n) + dt v(n+1/2)

Free nodes follow their net force; prescribed nodes (the top surface) take the rigid top plate's
velocity of this step. Velocities and displacements are relative to the frame that slides with the
plate along x at V(t) (shoetrib.micro.model.State), so a free node's relative velocity also takes
the frame's acceleration, -(V(n+1/2) - V(n-1/2)), and a prescribed node's relative velocity is the
plate's vertical velocity alone; the absolute velocity, relative + (V, 0), enters only the kinetic
energy and the contact power. (The bulk-viscous forces of an element sum to zero, so their power
is the same in either frame; it is taken with the relative velocities, which round off less.)
The kinetic energy added to the sums is the leapfrog form
1/2 m v(n-1/2).v(n+1/2), which together with the potential at u(n) is conserved to round-off by the
scheme for a linear undamped system (the mid-step form 1/2 m |v|^2 oscillates by O((w dt)^2)).
A second sum holds the same in the frame of the plate (the deformation's kinetic energy, which is
what the quasi-static check of mass scaling looks at). The kernel also clears the force buffer of the
outgoing state, so the next step starts from zero.

On energy steps it also takes the power of the bulk-viscous nodal forces (the element kernel's
`viscous_force`) with the mid-step velocity, -f_v . (v(n-1/2) + v(n+1/2)) / 2: in the leapfrog's
balance, 1/2 m v(n-1/2).v(n+1/2) + potential changes by exactly the work of the non-potential forces
in that form, so the account closes for the fast, nearly alternating modes too. The floor's contact
forces (`contact_force`, written by the contact kernel) get the same treatment on every step. Both
buffers are cleared once used.
"""

import warp as wp

from .reductions2d import SUM_BULK_VISCOUS_POWER, SUM_CONTACT_POWER, SUM_KINETIC_ENERGY, SUM_RELATIVE_KINETIC_ENERGY


@wp.kernel
def central_difference_kernel(
    # model
    node_mass: wp.array(dtype=float),
    node_prescribed: wp.array(dtype=int),
    # state in
    displacement_in: wp.array(dtype=wp.vec2),
    velocity_in: wp.array(dtype=wp.vec2),
    force_in: wp.array(dtype=wp.vec2),
    viscous_force: wp.array(dtype=wp.vec2),
    contact_force: wp.array(dtype=wp.vec2),
    plate_velocity: wp.array(dtype=wp.vec2),
    plate_velocity_previous: wp.array(dtype=wp.vec2),
    # parameters
    time_step: float,
    energy_step: int,
    # state out
    displacement_out: wp.array(dtype=wp.vec2),
    velocity_out: wp.array(dtype=wp.vec2),
    force_out: wp.array(dtype=wp.vec2),
    step_sums: wp.array(dtype=float),
):
    i = wp.tid()
    mass = node_mass[i]
    plate = plate_velocity[0]
    frame_old = wp.vec2(plate_velocity_previous[0][0], 0.0)
    frame_new = wp.vec2(plate[0], 0.0)
    v_old = velocity_in[i]
    v_new = v_old + force_in[i] * (time_step / mass) - (frame_new - frame_old)
    if node_prescribed[i] != 0:
        v_new = wp.vec2(0.0, plate[1])
    velocity_out[i] = v_new
    displacement_out[i] = displacement_in[i] + v_new * time_step
    force_out[i] = wp.vec2(0.0, 0.0)
    absolute_old = v_old + frame_old
    absolute_new = v_new + frame_new
    if energy_step != 0:
        wp.atomic_add(step_sums, SUM_KINETIC_ENERGY, 0.5 * mass * wp.dot(absolute_old, absolute_new))
        # The same in the frame of the plate: the part of the motion that is not the imposed sliding.
        wp.atomic_add(step_sums, SUM_RELATIVE_KINETIC_ENERGY,
                      0.5 * mass * wp.dot(absolute_old - plate, absolute_new - plate))
        viscous = viscous_force[i]
        wp.atomic_add(step_sums, SUM_BULK_VISCOUS_POWER, -0.5 * wp.dot(viscous, v_old + v_new))
        viscous_force[i] = wp.vec2(0.0, 0.0)
    contact = contact_force[i]
    if contact[0] != 0.0 or contact[1] != 0.0:
        wp.atomic_add(step_sums, SUM_CONTACT_POWER, 0.5 * wp.dot(contact, absolute_old + absolute_new))
        contact_force[i] = wp.vec2(0.0, 0.0)


def launch_central_difference(model, state_in, control, time_step, energy_step, state_out, ledger, *, device=None):
    """Advance every node of `model` from `state_in` to `state_out` (containers of shoetrib.micro.model).

    energy_step: 1 to add the kinetic energy to the sums this step."""
    wp.launch(
        central_difference_kernel,
        dim=model.node_count,
        inputs=[model.node_mass, model.node_prescribed, state_in.displacement, state_in.velocity, state_in.force,
                state_in.viscous_force, state_in.contact_force, control.plate_velocity,
                control.plate_velocity_previous, time_step, int(energy_step)],
        outputs=[state_out.displacement, state_out.velocity, state_out.force, ledger.step_sums],
        device=device,
    )
