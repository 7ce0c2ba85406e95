"""Per-step force, area and energy sums of the 3-D explicit solid model, and their time ledger.

The design is that of the 2-D micro ledger (kernels.reductions2d): every physics kernel adds its
share of this step's totals into one small float32 array (`step_sums`, slots SUM_*); once per step
the single-thread ledger kernel folds them into float64 running totals (slots TOTAL_*), writes one
row of the series ring buffer every `record_interval` steps (channels SERIES_*), checks for NaN and
energy blow-up and clears the step sums. The element kernel sums the free and hourglass energies
on record steps only (kernels.element_hex), so the energy blow-up check runs on those steps; the
check for non-finite work, force and kinetic energy runs every step. Nothing is read back inside the time loop. Status codes
(kernels.status) are shared with the 2-D solver. Quantities are whole-body: forces N, energies J, areas m^2.
"""

import warp as wp

from .status import STATUS_ELEMENT_INVERTED, STATUS_ENERGY_BLOWUP, STATUS_NOT_FINITE, STATUS_OK

__all__ = ["STATUS_ELEMENT_INVERTED", "STATUS_ENERGY_BLOWUP", "STATUS_NOT_FINITE", "STATUS_OK"]

# Slots of `step_sums` (float32), refilled every step.
SUM_CONTACT_NORMAL_FORCE = wp.constant(0)   # floor's force along the last's normal, N (plane: f.n; map: f_z)
SUM_CONTACT_FORCE_X = wp.constant(1)        # sum of contact force components on the body, N
SUM_CONTACT_FORCE_Y = wp.constant(2)
SUM_CONTACT_FORCE_Z = wp.constant(3)
SUM_CONTACT_NODES = wp.constant(4)          # number of nodes in contact
SUM_CONTACT_AREA = wp.constant(5)           # real contact area (only when the face kernels run), m^2
SUM_KINETIC_ENERGY = wp.constant(6)         # 1/2 m v(n-1/2).v(n+1/2), J
SUM_FREE_ENERGY = wp.constant(7)            # material free energy, J (record steps only)
SUM_HOURGLASS_ENERGY = wp.constant(8)       # hourglass spring energy, J (record steps only)
SUM_CONTACT_ENERGY = wp.constant(9)         # penalty spring energy, J
SUM_VISCOUS_POWER = wp.constant(10)         # material dissipation rate, W
SUM_BULK_VISCOUS_POWER = wp.constant(11)    # bulk-viscosity dissipation rate, W
SUM_DAMPING_POWER = wp.constant(12)         # dynamic-relaxation (mass-proportional) damping power, W
SUM_BOUNDARY_FORCE_X = wp.constant(13)      # net force of the body on the last's (top) nodes, N
SUM_BOUNDARY_FORCE_Y = wp.constant(14)
SUM_BOUNDARY_FORCE_Z = wp.constant(15)
SUM_BOUNDARY_WORK = wp.constant(16)         # work done on the body through the top nodes this step, J
SUM_RESIDUAL_SQ = wp.constant(17)           # sum of |net force|^2 over the free directions, N^2
SUM_CONTACT_POWER = wp.constant(18)         # power of the floor's contact forces on the body, W
SUM_RELATIVE_KINETIC_ENERGY = wp.constant(19)  # kinetic energy in the frame of the last, J
SUM_SLOTS = 20

# Slots of `totals` (float64), running since the start of the run.
TOTAL_TIME = wp.constant(0)                 # s
TOTAL_STEPS = wp.constant(1)                # steps taken
TOTAL_EXTERNAL_WORK = wp.constant(2)        # J
TOTAL_VISCOUS_DISSIPATION = wp.constant(3)  # J
TOTAL_BULK_VISCOUS_DISSIPATION = wp.constant(4)  # J
TOTAL_DAMPING_DISSIPATION = wp.constant(5)  # J
TOTAL_NORMAL_IMPULSE = wp.constant(6)       # integral of the contact normal force dt, N s
TOTAL_CONTACT_X_IMPULSE = wp.constant(7)    # integral of contact force x dt, N s
TOTAL_CONTACT_Y_IMPULSE = wp.constant(8)    # integral of contact force y dt, N s
TOTAL_CONTACT_Z_IMPULSE = wp.constant(9)    # integral of contact force z dt, N s
TOTAL_CONTACT_AREA_TIME = wp.constant(10)   # integral of contact area dt, m^2 s
TOTAL_CONTACT_WORK = wp.constant(11)        # work of the floor's contact forces on the body, J
TOTAL_SLOTS = 12

SERIES_NAMES = (
    "time", "step", "contact_normal_force", "contact_force_x", "contact_force_y", "contact_force_z",
    "contact_nodes", "contact_area", "kinetic_energy", "free_energy", "hourglass_energy", "contact_energy",
    "external_work", "viscous_dissipation", "bulk_viscous_dissipation", "damping_dissipation",
    "last_displacement_x", "last_displacement_y", "last_displacement_z", "last_velocity_x", "last_velocity_y",
    "last_velocity_z", "last_reaction_x", "last_reaction_y", "last_reaction_z", "last_force_normal",
    "last_push", "normal_impulse", "contact_x_impulse", "contact_y_impulse", "contact_z_impulse",
    "contact_area_time", "residual_force", "contact_work", "relative_kinetic_energy",
)
"""Channels of one series row (float64). Units: s, 1, N, N, N, N, 1, m^2, J x 4, J x 4, m x 3, m/s x 3,
N x 3; last_force_normal: the body's force on the last along the floor normal, N (positive when
the body is compressed); last_push: the last's displacement towards the floor (along -normal), m;
impulses N s; contact_area_time m^2 s; residual_force: the out-of-balance force, the root sum of
squares of the net nodal forces in the free directions, N (zero at static equilibrium); contact_work:
the work of the floor's contact forces on the body since the start, J (minus the penalty energy it
stored: the contact's discretisation loss); relative_kinetic_energy: the kinetic energy in the frame
of the last, the motion that is not the imposed sliding, J."""
SERIES_CHANNELS = len(SERIES_NAMES)


@wp.struct
class LedgerParameters:
    """record_interval: steps between series rows. row_count: rows in the (ring) series buffer.
    blowup_factor: flag when the mechanical energy exceeds this many times the work put in plus
    energy_floor (J), a scale below which energies are round-off. normal: unit floor normal (for
    last_force_normal and last_push)."""

    record_interval: int
    row_count: int
    blowup_factor: float
    energy_floor: float
    normal: wp.vec3


@wp.kernel
def boundary_force_sum_kernel(
    # model
    boundary_nodes: wp.array(dtype=int),
    # state in
    force: wp.array(dtype=wp.vec3),
    # out
    step_sums: wp.array(dtype=float),
):
    """Net force of the body (internal + contact) on the last's nodes."""
    i = wp.tid()
    f = force[boundary_nodes[i]]
    wp.atomic_add(step_sums, SUM_BOUNDARY_FORCE_X, f[0])
    wp.atomic_add(step_sums, SUM_BOUNDARY_FORCE_Y, f[1])
    wp.atomic_add(step_sums, SUM_BOUNDARY_FORCE_Z, f[2])


@wp.kernel
def ledger_kernel(
    # control state in
    last_velocity: wp.array(dtype=wp.vec3),
    last_displacement: wp.array(dtype=wp.vec3),
    last_reaction: wp.array(dtype=wp.vec3),
    # parameters
    time_step: float,
    parameters: LedgerParameters,
    # in/out: this step's sums (cleared here), running totals, series buffer, status
    step_sums: wp.array(dtype=float),
    totals: wp.array(dtype=wp.float64),
    series: wp.array2d(dtype=wp.float64),
    status: wp.array(dtype=int),
):
    """Fold one step's sums into the float64 totals; one thread."""
    dt = wp.float64(time_step)
    normal_force = step_sums[SUM_CONTACT_NORMAL_FORCE]
    contact_area = step_sums[SUM_CONTACT_AREA]
    kinetic = step_sums[SUM_KINETIC_ENERGY]
    free_energy = step_sums[SUM_FREE_ENERGY]
    hourglass = step_sums[SUM_HOURGLASS_ENERGY]
    contact_energy = step_sums[SUM_CONTACT_ENERGY]

    totals[TOTAL_TIME] = totals[TOTAL_TIME] + dt
    totals[TOTAL_STEPS] = totals[TOTAL_STEPS] + wp.float64(1.0)
    totals[TOTAL_EXTERNAL_WORK] = totals[TOTAL_EXTERNAL_WORK] + wp.float64(step_sums[SUM_BOUNDARY_WORK])
    totals[TOTAL_VISCOUS_DISSIPATION] = totals[TOTAL_VISCOUS_DISSIPATION] + dt * wp.float64(
        step_sums[SUM_VISCOUS_POWER])
    totals[TOTAL_BULK_VISCOUS_DISSIPATION] = totals[TOTAL_BULK_VISCOUS_DISSIPATION] + dt * wp.float64(
        step_sums[SUM_BULK_VISCOUS_POWER])
    totals[TOTAL_DAMPING_DISSIPATION] = totals[TOTAL_DAMPING_DISSIPATION] + dt * wp.float64(
        step_sums[SUM_DAMPING_POWER])
    totals[TOTAL_NORMAL_IMPULSE] = totals[TOTAL_NORMAL_IMPULSE] + dt * wp.float64(normal_force)
    totals[TOTAL_CONTACT_X_IMPULSE] = totals[TOTAL_CONTACT_X_IMPULSE] + dt * wp.float64(step_sums[SUM_CONTACT_FORCE_X])
    totals[TOTAL_CONTACT_Y_IMPULSE] = totals[TOTAL_CONTACT_Y_IMPULSE] + dt * wp.float64(step_sums[SUM_CONTACT_FORCE_Y])
    totals[TOTAL_CONTACT_Z_IMPULSE] = totals[TOTAL_CONTACT_Z_IMPULSE] + dt * wp.float64(step_sums[SUM_CONTACT_FORCE_Z])
    totals[TOTAL_CONTACT_AREA_TIME] = totals[TOTAL_CONTACT_AREA_TIME] + dt * wp.float64(contact_area)
    totals[TOTAL_CONTACT_WORK] = totals[TOTAL_CONTACT_WORK] + dt * wp.float64(step_sums[SUM_CONTACT_POWER])

    mechanical = wp.float64(kinetic) + wp.float64(free_energy) + wp.float64(hourglass) + wp.float64(contact_energy)
    work = totals[TOTAL_EXTERNAL_WORK]
    step = int(totals[TOTAL_STEPS])
    record = step % parameters.record_interval == 0  # the steps whose free and hourglass energies were summed
    if not wp.isfinite(mechanical) or not wp.isfinite(work) or not wp.isfinite(normal_force):
        if status[0] == STATUS_OK:
            status[0] = STATUS_NOT_FINITE
    elif record and mechanical > wp.float64(parameters.blowup_factor) * (
            wp.abs(work) + wp.float64(parameters.energy_floor)):
        if status[0] == STATUS_OK:
            status[0] = STATUS_ENERGY_BLOWUP

    if record:
        row = (step // parameters.record_interval - 1) % parameters.row_count
        velocity = last_velocity[0]
        displacement = last_displacement[0]
        reaction = last_reaction[0]
        boundary = wp.vec3(step_sums[SUM_BOUNDARY_FORCE_X], step_sums[SUM_BOUNDARY_FORCE_Y],
                           step_sums[SUM_BOUNDARY_FORCE_Z])
        series[row, 0] = totals[TOTAL_TIME]
        series[row, 1] = totals[TOTAL_STEPS]
        series[row, 2] = wp.float64(normal_force)
        series[row, 3] = wp.float64(step_sums[SUM_CONTACT_FORCE_X])
        series[row, 4] = wp.float64(step_sums[SUM_CONTACT_FORCE_Y])
        series[row, 5] = wp.float64(step_sums[SUM_CONTACT_FORCE_Z])
        series[row, 6] = wp.float64(step_sums[SUM_CONTACT_NODES])
        series[row, 7] = wp.float64(contact_area)
        series[row, 8] = wp.float64(kinetic)
        series[row, 9] = wp.float64(free_energy)
        series[row, 10] = wp.float64(hourglass)
        series[row, 11] = wp.float64(contact_energy)
        series[row, 12] = work
        series[row, 13] = totals[TOTAL_VISCOUS_DISSIPATION]
        series[row, 14] = totals[TOTAL_BULK_VISCOUS_DISSIPATION]
        series[row, 15] = totals[TOTAL_DAMPING_DISSIPATION]
        for k in range(3):
            series[row, 16 + k] = wp.float64(displacement[k])
            series[row, 19 + k] = wp.float64(velocity[k])
            series[row, 22 + k] = wp.float64(reaction[k])
        series[row, 25] = wp.float64(wp.dot(boundary, parameters.normal))
        series[row, 26] = wp.float64(-wp.dot(displacement, parameters.normal))
        series[row, 27] = totals[TOTAL_NORMAL_IMPULSE]
        series[row, 28] = totals[TOTAL_CONTACT_X_IMPULSE]
        series[row, 29] = totals[TOTAL_CONTACT_Y_IMPULSE]
        series[row, 30] = totals[TOTAL_CONTACT_Z_IMPULSE]
        series[row, 31] = totals[TOTAL_CONTACT_AREA_TIME]
        series[row, 32] = wp.float64(wp.sqrt(step_sums[SUM_RESIDUAL_SQ]))
        series[row, 33] = totals[TOTAL_CONTACT_WORK]
        series[row, 34] = wp.float64(step_sums[SUM_RELATIVE_KINETIC_ENERGY])

    for slot in range(SUM_SLOTS):
        step_sums[slot] = 0.0


def launch_boundary_force_sum(model, state, ledger, *, device=None, record_cmd=False):
    """Add the force on `model.boundary_nodes` from `state.force` into `ledger.step_sums`."""
    return wp.launch(boundary_force_sum_kernel, dim=model.boundary_node_count,
                     inputs=[model.boundary_nodes, state.force], outputs=[ledger.step_sums], device=device,
                     record_cmd=record_cmd)


def launch_ledger(control, time_step, ledger, *, device=None, record_cmd=False):
    """Close the step: totals, series row, status, cleared sums (containers of shoetrib.solid3d.model)."""
    return wp.launch(ledger_kernel, dim=1,
                     inputs=[control.last_velocity, control.last_displacement, control.last_reaction, time_step,
                             ledger.parameters],
                     outputs=[ledger.step_sums, ledger.totals, ledger.series, ledger.status], device=device,
                     record_cmd=record_cmd)
