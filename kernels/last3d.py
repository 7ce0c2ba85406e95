"""The rigid last that drives the body's top nodes: a prescribed push along the floor normal, or a normal
load held by a massive, damped last; plus an optional tangential sliding velocity.

The last moves along -n (n the unit floor normal) by `push`. In LAST_VELOCITY mode it moves at a
prescribed push speed. In LAST_LOAD mode it is a rigid body of mass M (the top nodes' mass plus any
added mass) pushed towards the floor by `load` and held by a dashpot `damping` to ground,

    M (w+ - w-) / dt = load - F_body.n - damping w+      (dashpot implicit: stable for any damping),

with w the push speed and F_body the net force of the body on the top nodes, so the normal force
settles on `load` whatever the body's stiffness (the system is passive: this is the 2-D micro
plate's controller, kernels.plate2d, applied along a tilted normal). In dynamic relaxation
the host sets damping = c M, the same mass-proportional rate as the nodes, which makes the last
one more critically damped degree of freedom. Tangentially the last follows `sliding_velocity`
(projected on the floor plane), ramped linearly from zero over `ramp_time` after
`slide_start_time`. The reaction R = M_top (v+ - v-) / dt - F_body and the work R . (v+ + v-) dt / 2
are those of the 2-D plate; with normal_only set (top nodes free in the tangent plane) only the
normal part of R acts.

With sliding_frame set (the height-map micro path, shoetrib.solid3d.model.Control) the kernel also
moves the frame that slides with the last: the frame's velocity is the last's tangential velocity
of the step, and its offset (x, y) is a float64 sum of the frame's steps, exact to ~1e-16 of the
distance slid. The body's displacements and velocities are kept relative to that frame
(kernels.integrate3d), so float32 nodal state no longer carries millimetres of sliding. The frame's
previous velocity is kept too, from which the integrator takes the frame's acceleration. With
sliding_frame = 0 (heel contact on a plane) the frame stays at rest and nothing changes.
"""

import warp as wp

from .reductions3d import (
    SUM_BOUNDARY_FORCE_X,
    SUM_BOUNDARY_FORCE_Y,
    SUM_BOUNDARY_FORCE_Z,
    SUM_BOUNDARY_WORK,
    TOTAL_TIME,
)

LAST_VELOCITY = wp.constant(0)
LAST_LOAD = wp.constant(1)


@wp.struct
class LastParameters:
    """mode: LAST_VELOCITY or LAST_LOAD. normal: wp.vec3, unit floor normal. push_speed: m/s towards the
    floor (LAST_VELOCITY). load: N towards the floor (LAST_LOAD). mass: kg, inertia of the last in
    LAST_LOAD mode (top nodes + added mass). damping: N s/m. boundary_mass: kg, mass of the top
    nodes. sliding_velocity: wp.vec3, m/s. slide_start_time, ramp_time: s (ramp_time > 0).
    load_initial: N; load_start_time, load_ramp_time: s (> 0): the load goes linearly from
    load_initial to load over the ramp.
    normal_only: 1 when the top nodes are held along the normal only.
    sliding_frame: 1 when the body's state is relative to a frame sliding with the last."""

    mode: int
    normal: wp.vec3
    push_speed: float
    load: float
    mass: float
    damping: float
    boundary_mass: float
    sliding_velocity: wp.vec3
    slide_start_time: float
    ramp_time: float
    load_initial: float
    load_start_time: float
    load_ramp_time: float
    normal_only: int
    sliding_frame: int


@wp.kernel
def last_kernel(
    # parameters
    last: LastParameters,
    time_step: float,
    totals: wp.array(dtype=wp.float64),
    # in/out: last state (one thread, read before write), step sums
    last_velocity: wp.array(dtype=wp.vec3),
    last_displacement: wp.array(dtype=wp.vec3),
    last_reaction: wp.array(dtype=wp.vec3),
    frame_velocity: wp.array(dtype=wp.vec3),
    frame_velocity_previous: wp.array(dtype=wp.vec3),
    frame_offset: wp.array(dtype=wp.float64),
    step_sums: wp.array(dtype=float),
):
    # The velocity being set acts over (t, t + dt); ramp at its midpoint.
    time = float(totals[TOTAL_TIME]) + 0.5 * time_step
    ramp = wp.clamp((time - last.slide_start_time) / last.ramp_time, 0.0, 1.0)
    n = last.normal
    v_old = last_velocity[0]
    force_body = wp.vec3(step_sums[SUM_BOUNDARY_FORCE_X], step_sums[SUM_BOUNDARY_FORCE_Y],
                         step_sums[SUM_BOUNDARY_FORCE_Z])

    push = last.push_speed
    if last.mode == LAST_LOAD:
        ramp_load = wp.clamp((time - last.load_start_time) / last.load_ramp_time, 0.0, 1.0)
        load = last.load_initial + (last.load - last.load_initial) * ramp_load
        push_old = -wp.dot(v_old, n)
        push = (last.mass * push_old + time_step * (load - wp.dot(force_body, n))) / (
            last.mass + last.damping * time_step)
    sliding = last.sliding_velocity - n * wp.dot(last.sliding_velocity, n)
    v_new = sliding * ramp - n * push

    reaction = (v_new - v_old) * (last.boundary_mass / time_step) - force_body
    if last.normal_only != 0:
        reaction = n * wp.dot(reaction, n)
    last_velocity[0] = v_new
    last_displacement[0] = last_displacement[0] + v_new * time_step
    last_reaction[0] = reaction
    if last.sliding_frame != 0:
        frame = sliding * ramp
        frame_velocity_previous[0] = frame_velocity[0]
        frame_velocity[0] = frame
        frame_offset[0] = frame_offset[0] + wp.float64(frame[0]) * wp.float64(time_step)
        frame_offset[1] = frame_offset[1] + wp.float64(frame[1]) * wp.float64(time_step)
    step_sums[SUM_BOUNDARY_WORK] = wp.dot(reaction, v_new + v_old) * (0.5 * time_step)


def launch_last(control, time_step, ledger, *, device=None, record_cmd=False):
    """Set this step's last velocity in `control` from the force on the top nodes in `ledger.step_sums`."""
    return wp.launch(last_kernel, dim=1, inputs=[control.last, time_step, ledger.totals],
                     outputs=[control.last_velocity, control.last_displacement, control.last_reaction,
                              control.frame_velocity, control.frame_velocity_previous, control.frame_offset,
                              ledger.step_sums],
                     device=device, record_cmd=record_cmd)
