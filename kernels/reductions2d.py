"""Per-step force, area and energy sums of the 2-D explicit micro model, and their time ledger.

Every physics kernel adds its share of this step's totals into one small float32 array
(`step_sums`, slots SUM_*). Once per step the single-thread ledger kernel folds them into
float64 running totals (`totals`, slots TOTAL_*: time integrals need float64, because an
increment of one step is 1e-5 to 1e-7 of the total after 1e5 steps), writes one row of the
series buffer every `record_interval` steps (channels SERIES_*), checks for NaN and energy
blow-up, and clears the step sums. The host copies the series buffer out at a coarse cadence;
nothing is read back inside the time loop.

All quantities are per metre of depth (plane strain): forces N/m, energies J/m, areas m^2/m.
"""

import warp as wp

from .status import STATUS_ELEMENT_INVERTED, STATUS_ENERGY_BLOWUP, STATUS_NOT_FINITE, STATUS_OK

__all__ = ["STATUS_ELEMENT_INVERTED", "STATUS_ENERGY_BLOWUP", "STATUS_NOT_FINITE", "STATUS_OK"]

# Slots of `step_sums` (float32), refilled every step.
SUM_NORMAL_FORCE = wp.constant(0)          # sum of contact force z on the block, N/m
SUM_CONTACT_FORCE_X = wp.constant(1)       # sum of contact force x on the block, N/m
SUM_CONTACT_LENGTH = wp.constant(2)        # real contact area per depth, m
SUM_KINETIC_ENERGY = wp.constant(3)        # 1/2 m v(n-1/2).v(n+1/2), J/m
SUM_FREE_ENERGY = wp.constant(4)           # material free energy, J/m
SUM_HOURGLASS_ENERGY = wp.constant(5)      # hourglass spring energy, J/m
SUM_CONTACT_ENERGY = wp.constant(6)        # penalty spring energy, J/m
SUM_VISCOUS_POWER = wp.constant(7)         # material dissipation rate, W/m
SUM_BULK_VISCOUS_POWER = wp.constant(8)    # bulk-viscosity dissipation rate, W/m
SUM_BOUNDARY_FORCE_X = wp.constant(9)      # force of the block on the prescribed (top) nodes, N/m
SUM_BOUNDARY_FORCE_Z = wp.constant(10)
SUM_BOUNDARY_WORK = wp.constant(11)        # work done on the block through the top nodes this step, J/m
SUM_RELATIVE_KINETIC_ENERGY = wp.constant(12)  # kinetic energy relative to the plate's motion, J/m
SUM_CONTACT_POWER = wp.constant(13)        # power of the floor's contact forces on the block (every step), W/m
SUM_TOUCHING_LENGTH = wp.constant(14)      # length of the bottom facets the floor pushes (whole facets), m
SUM_SLOTS = 15

# Slots of `totals` (float64), running since the start of the run.
TOTAL_TIME = wp.constant(0)                # s
TOTAL_STEPS = wp.constant(1)               # steps taken
TOTAL_EXTERNAL_WORK = wp.constant(2)       # J/m
TOTAL_VISCOUS_DISSIPATION = wp.constant(3) # J/m
TOTAL_BULK_VISCOUS_DISSIPATION = wp.constant(4)  # J/m
TOTAL_NORMAL_IMPULSE = wp.constant(5)      # integral of normal force dt, N s/m
TOTAL_CONTACT_X_IMPULSE = wp.constant(6)   # integral of contact force x dt, N s/m
TOTAL_CONTACT_LENGTH_TIME = wp.constant(7) # integral of contact area dt, m s
TOTAL_CONTACT_WORK = wp.constant(8)        # work of the floor's contact forces on the block, J/m
TOTAL_TOUCHING_LENGTH_TIME = wp.constant(9)  # integral of the touching facets' length dt, m s
TOTAL_SLOTS = 10

# Channels of one series row (float64).
SERIES_TIME = 0
SERIES_NORMAL_FORCE = 1
SERIES_CONTACT_FORCE_X = 2
SERIES_CONTACT_LENGTH = 3
SERIES_KINETIC_ENERGY = 4
SERIES_FREE_ENERGY = 5
SERIES_HOURGLASS_ENERGY = 6
SERIES_CONTACT_ENERGY = 7
SERIES_EXTERNAL_WORK = 8
SERIES_VISCOUS_DISSIPATION = 9
SERIES_BULK_VISCOUS_DISSIPATION = 10
SERIES_PLATE_DISPLACEMENT_X = 11
SERIES_PLATE_DISPLACEMENT_Z = 12
SERIES_PLATE_VELOCITY_X = 13
SERIES_PLATE_VELOCITY_Z = 14
SERIES_REACTION_X = 15
SERIES_REACTION_Z = 16
SERIES_NORMAL_IMPULSE = 17
SERIES_CONTACT_X_IMPULSE = 18
SERIES_CONTACT_LENGTH_TIME = 19
SERIES_STEP = 20
SERIES_RELATIVE_KINETIC_ENERGY = 21
SERIES_CONTACT_WORK = 22
SERIES_TOUCHING_LENGTH_TIME = 23
SERIES_CHANNELS = 24

SERIES_NAMES = (
    "time", "normal_force", "contact_force_x", "contact_length", "kinetic_energy", "free_energy",
    "hourglass_energy", "contact_energy", "external_work", "viscous_dissipation",
    "bulk_viscous_dissipation", "plate_displacement_x", "plate_displacement_z", "plate_velocity_x",
    "plate_velocity_z", "reaction_x", "reaction_z", "normal_impulse", "contact_x_impulse",
    "contact_length_time", "step", "relative_kinetic_energy", "contact_work", "touching_length_time",
)

@wp.struct
class LedgerParameters:
    """record_interval: steps between series rows. row_count: rows in the (ring) series buffer.
    blowup_factor: flag when the mechanical energy exceeds this many times the work put in plus
    energy_floor (J/m), a scale below which energies are round-off."""

    record_interval: int
    row_count: int
    blowup_factor: float
    energy_floor: float


@wp.kernel
def boundary_force_sum_kernel(
    # model
    boundary_nodes: wp.array(dtype=int),
    # state in
    force: wp.array(dtype=wp.vec2),
    # out
    step_sums: wp.array(dtype=float),
):
    """Net force of the block (internal + contact) on the prescribed top nodes."""
    i = wp.tid()
    f = force[boundary_nodes[i]]
    wp.atomic_add(step_sums, SUM_BOUNDARY_FORCE_X, f[0])
    wp.atomic_add(step_sums, SUM_BOUNDARY_FORCE_Z, f[1])


@wp.kernel
def ledger_kernel(
    # control state in
    plate_velocity: wp.array(dtype=wp.vec2),
    plate_displacement: wp.array(dtype=wp.vec2),
    plate_reaction: wp.array(dtype=wp.vec2),
    # parameters
    time_step: float,
    energy_time_step: float,
    parameters: LedgerParameters,
    # in/out: this step's sums (cleared here), running totals, series buffer, status
    step_sums: wp.array(dtype=float),
    totals: wp.array(dtype=wp.float64),
    series: wp.array2d(dtype=wp.float64),
    status: wp.array(dtype=int),
):
    """Fold one step's sums into the float64 totals; one thread.

    energy_time_step: s, the time each sampled dissipation rate stands for (energy interval times
    the step) on steps that sampled energies, 0 on the others."""
    dt = wp.float64(time_step)
    energy_dt = wp.float64(energy_time_step)
    normal_force = step_sums[SUM_NORMAL_FORCE]
    contact_force_x = step_sums[SUM_CONTACT_FORCE_X]
    contact_length = step_sums[SUM_CONTACT_LENGTH]
    kinetic = step_sums[SUM_KINETIC_ENERGY]
    free_energy = step_sums[SUM_FREE_ENERGY]
    hourglass = step_sums[SUM_HOURGLASS_ENERGY]
    contact_energy = step_sums[SUM_CONTACT_ENERGY]

    totals[TOTAL_TIME] = totals[TOTAL_TIME] + dt
    totals[TOTAL_STEPS] = totals[TOTAL_STEPS] + wp.float64(1.0)
    totals[TOTAL_EXTERNAL_WORK] = totals[TOTAL_EXTERNAL_WORK] + wp.float64(step_sums[SUM_BOUNDARY_WORK])
    totals[TOTAL_VISCOUS_DISSIPATION] = (
        totals[TOTAL_VISCOUS_DISSIPATION] + energy_dt * wp.float64(step_sums[SUM_VISCOUS_POWER]))
    totals[TOTAL_BULK_VISCOUS_DISSIPATION] = (
        totals[TOTAL_BULK_VISCOUS_DISSIPATION] + energy_dt * wp.float64(step_sums[SUM_BULK_VISCOUS_POWER]))
    totals[TOTAL_NORMAL_IMPULSE] = totals[TOTAL_NORMAL_IMPULSE] + dt * wp.float64(normal_force)
    totals[TOTAL_CONTACT_X_IMPULSE] = totals[TOTAL_CONTACT_X_IMPULSE] + dt * wp.float64(contact_force_x)
    totals[TOTAL_CONTACT_LENGTH_TIME] = totals[TOTAL_CONTACT_LENGTH_TIME] + dt * wp.float64(contact_length)
    totals[TOTAL_CONTACT_WORK] = totals[TOTAL_CONTACT_WORK] + dt * wp.float64(step_sums[SUM_CONTACT_POWER])
    totals[TOTAL_TOUCHING_LENGTH_TIME] = (
        totals[TOTAL_TOUCHING_LENGTH_TIME] + dt * wp.float64(step_sums[SUM_TOUCHING_LENGTH]))

    mechanical = wp.float64(kinetic) + wp.float64(free_energy) + wp.float64(hourglass) + wp.float64(contact_energy)
    work = totals[TOTAL_EXTERNAL_WORK]
    if not wp.isfinite(mechanical) or not wp.isfinite(work) or not wp.isfinite(normal_force):
        if status[0] == STATUS_OK:
            status[0] = STATUS_NOT_FINITE
    elif energy_time_step > 0.0 and mechanical > wp.float64(parameters.blowup_factor) * (
            wp.abs(work) + wp.float64(parameters.energy_floor)):
        if status[0] == STATUS_OK:
            status[0] = STATUS_ENERGY_BLOWUP

    step = int(totals[TOTAL_STEPS])
    if step % parameters.record_interval == 0:
        row = (step // parameters.record_interval - 1) % parameters.row_count
        velocity = plate_velocity[0]
        displacement = plate_displacement[0]
        reaction = plate_reaction[0]
        series[row, 0] = totals[TOTAL_TIME]
        series[row, 1] = wp.float64(normal_force)
        series[row, 2] = wp.float64(contact_force_x)
        series[row, 3] = wp.float64(contact_length)
        series[row, 4] = wp.float64(kinetic)
        series[row, 5] = wp.float64(free_energy)
        series[row, 6] = wp.float64(hourglass)
        series[row, 7] = wp.float64(contact_energy)
        series[row, 8] = work
        series[row, 9] = totals[TOTAL_VISCOUS_DISSIPATION]
        series[row, 10] = totals[TOTAL_BULK_VISCOUS_DISSIPATION]
        series[row, 11] = wp.float64(displacement[0])
        series[row, 12] = wp.float64(displacement[1])
        series[row, 13] = wp.float64(velocity[0])
        series[row, 14] = wp.float64(velocity[1])
        series[row, 15] = wp.float64(reaction[0])
        series[row, 16] = wp.float64(reaction[1])
        series[row, 17] = totals[TOTAL_NORMAL_IMPULSE]
        series[row, 18] = totals[TOTAL_CONTACT_X_IMPULSE]
        series[row, 19] = totals[TOTAL_CONTACT_LENGTH_TIME]
        series[row, 20] = totals[TOTAL_STEPS]
        series[row, 21] = wp.float64(step_sums[SUM_RELATIVE_KINETIC_ENERGY])
        series[row, 22] = totals[TOTAL_CONTACT_WORK]
        series[row, 23] = totals[TOTAL_TOUCHING_LENGTH_TIME]

    for slot in range(SUM_SLOTS):
        step_sums[slot] = 0.0


def launch_boundary_force_sum(model, state, ledger, *, device=None):
    """Add the force on `model.boundary_nodes` from `state.force` into `ledger.step_sums`."""
    wp.launch(boundary_force_sum_kernel, dim=model.boundary_node_count, inputs=[model.boundary_nodes, state.force],
              outputs=[ledger.step_sums], device=device)


def launch_ledger(control, time_step, energy_time_step, ledger, *, device=None):
    """Close the step: totals, series row, status, cleared sums (`ledger` from shoetrib.micro)."""
    wp.launch(ledger_kernel, dim=1,
              inputs=[control.plate_velocity, control.plate_displacement, control.plate_reaction, time_step,
                      energy_time_step, ledger.parameters],
              outputs=[ledger.step_sums, ledger.totals, ledger.series, ledger.status], device=device)
