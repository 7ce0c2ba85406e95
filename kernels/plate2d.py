"""The rigid top plate that drives the block's top nodes: sliding velocity in x, load or velocity in z.

All top nodes move with the plate. Horizontally the plate follows a prescribed sliding speed,
ramped linearly from zero over `ramp_time` after `slide_start_time`. Vertically it either moves at
a prescribed velocity (PLATE_VELOCITY) or is load-controlled (PLATE_LOAD): a rigid body of mass
M = (mass of the top nodes) + added_mass pushed down by `load` and held by a dashpot `damping`
to ground,

    M (v+ - v-) / dt = F_block,z - load - damping v+      (dashpot implicit: stable for any damping),

so the block's normal force settles on `load` whatever its stiffness (the system is passive, which
a gain-tuned controller on the displacement would not be for a nearly incompressible confined
block). While the plate is above the floor the dashpot caps its speed at load / damping: that is
the approach speed. The work done on the block through the top nodes, with the reaction
R = M_top (v+ - v-) / dt - F_block, is R . (v+ + v-) / 2 dt per step, the leapfrog-consistent form.

The kernel also moves the sliding frame (shoetrib.micro.model.State) with the plate: its offset
along x is a float64 sum of the plate's x steps, so it is exact to ~1e-16 of the distance slid, and
it keeps the plate's previous velocity, from which the integrator takes the frame's acceleration.
"""

import warp as wp

from .reductions2d import SUM_BOUNDARY_FORCE_X, SUM_BOUNDARY_FORCE_Z, SUM_BOUNDARY_WORK, TOTAL_TIME

PLATE_VELOCITY = wp.constant(0)
PLATE_LOAD = wp.constant(1)


@wp.struct
class PlateParameters:
    """mode: PLATE_VELOCITY or PLATE_LOAD. sliding_speed: m/s (x). slide_start_time: s.
    ramp_time: s (> 0). vertical_velocity: m/s (z, PLATE_VELOCITY). load: N/m, downward force on
    the plate (PLATE_LOAD). damping: N s/m per m of depth. added_mass: kg/m. boundary_mass: kg/m,
    total mass of the top nodes."""

    mode: int
    sliding_speed: float
    slide_start_time: float
    ramp_time: float
    vertical_velocity: float
    load: float
    damping: float
    added_mass: float
    boundary_mass: float


@wp.kernel
def plate_kernel(
    # parameters
    plate: PlateParameters,
    time_step: float,
    totals: wp.array(dtype=wp.float64),
    # in/out: plate state (one thread, read before write), step sums
    plate_velocity: wp.array(dtype=wp.vec2),
    plate_velocity_previous: wp.array(dtype=wp.vec2),
    plate_displacement: wp.array(dtype=wp.vec2),
    frame_offset: wp.array(dtype=wp.float64),
    plate_reaction: wp.array(dtype=wp.vec2),
    step_sums: wp.array(dtype=float),
):
    # The velocity being set acts over (t, t + dt); ramp at its midpoint.
    time = float(totals[TOTAL_TIME]) + 0.5 * time_step
    ramp = wp.clamp((time - plate.slide_start_time) / plate.ramp_time, 0.0, 1.0)
    v_old = plate_velocity[0]
    force_block = wp.vec2(step_sums[SUM_BOUNDARY_FORCE_X], step_sums[SUM_BOUNDARY_FORCE_Z])

    vz = plate.vertical_velocity
    if plate.mode == PLATE_LOAD:
        mass = plate.boundary_mass + plate.added_mass
        vz = (mass * v_old[1] + time_step * (force_block[1] - plate.load)) / (mass + plate.damping * time_step)
    v_new = wp.vec2(plate.sliding_speed * ramp, vz)

    reaction = (v_new - v_old) * (plate.boundary_mass / time_step) - force_block
    plate_velocity_previous[0] = v_old
    plate_velocity[0] = v_new
    plate_displacement[0] = plate_displacement[0] + v_new * time_step
    frame_offset[0] = frame_offset[0] + wp.float64(v_new[0]) * wp.float64(time_step)
    plate_reaction[0] = reaction
    step_sums[SUM_BOUNDARY_WORK] = wp.dot(reaction, v_new + v_old) * (0.5 * time_step)


def launch_plate(control, time_step, ledger, *, device=None):
    """Set this step's plate velocity in `control` from the force on the top nodes in `ledger.step_sums`."""
    wp.launch(plate_kernel, dim=1, inputs=[control.plate, time_step, ledger.totals],
              outputs=[control.plate_velocity, control.plate_velocity_previous, control.plate_displacement,
                       control.frame_offset, control.plate_reaction, ledger.step_sums],
              device=device)
