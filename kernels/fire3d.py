"""FIRE, the fast inertial relaxation engine (Bitzek et al., PRL 97, 170201, 2006), as a velocity correction
applied after each explicit step of the 3-D solid: the same element, contact and integration kernels,
steered to the static solution instead of damped towards it.

Each step, after the central-difference update has produced v(n+1/2) from the force f(n), three
launches act on the free nodes and the load-controlled last (one more degree of freedom of mass M
pushed by `load - F_body.n`):

1. `fire_sums_kernel` reduces the power P = sum f.v, the mass-weighted speed |v|_M^2 = sum m v.v and
   the mass-weighted force |f|_{M^-1}^2 = sum f.f / m over the free node components, and the body's
   force on the top nodes along the normal (for the last's net force);
2. `fire_decide_kernel` (one thread) adds the last's terms and decides: when P > 0 the velocity is
   mixed towards the force, v <- (1 - alpha) v + alpha |v|_M f / (m |f|_{M^-1}) (mass-weighted, so
   the mix keeps the kinetic energy's scale with non-uniform, scaled masses), and after N_min such
   steps in a row alpha shrinks by f_alpha; when P <= 0 the motion has passed an energy valley
   along its path and every velocity is zeroed (a restart, alpha back to alpha_start);
3. `fire_mix_kernel` applies the decision to each node and recomputes u(n+1) = u(n) + dt v(n+1/2).

Optionally (translation_speedup beta > 1) the rigid translation along the normal, the heel's slowest
motion while it travels to its contact, is accelerated beta times: the inverse fictitious mass gets a
rank-one term along that translation (symmetric positive definite, so the static solution is the same).
The ledger books kinetic energy with the diagonal mass, so it reads up to beta times the true kinetic
energy of that motion: beta must stay well below the ledger's blow-up factor. Optionally too
(translation_restart) that translation restarts on its own power R_n V_n: its mean velocity is taken
out when it moves against its net force, which the global power misses when faster modes set its sign.

The time step stays the explicit stable step (FIRE's dt growth is left out: dt is already at the
stability limit of the bulk wave). The energy FIRE removes at a restart is not booked in the
ledger's damping sum: a FIRE run is a route to the static state, not a dynamic history.
"""

import warp as wp

from .integrate3d import PRESCRIBED_FULL, PRESCRIBED_NONE, PRESCRIBED_NORMAL
from .last3d import LAST_LOAD, LastParameters
from .reductions3d import SUM_BOUNDARY_FORCE_X, SUM_BOUNDARY_FORCE_Y, SUM_BOUNDARY_FORCE_Z, TOTAL_TIME

# Slots of the (4,) float64 sums array and of the (4,) float64 FIRE state array.
FIRE_POWER = wp.constant(0)          # W
FIRE_SPEED_SQ = wp.constant(1)       # sum m v.v, kg m^2/s^2
FIRE_FORCE_SQ = wp.constant(2)       # sum f.f / m, N^2/kg
FIRE_NORMAL_FORCE = wp.constant(3)   # sum f.n over the free nodes, N
FIRE_FREE_MASS = wp.constant(4)      # sum m over the free nodes, kg
FIRE_NORMAL_MOMENTUM = wp.constant(5)  # sum m v.n over the free nodes, kg m/s
FIRE_SUM_SLOTS = 6
FIRE_ALPHA = wp.constant(0)          # current mixing fraction
FIRE_POSITIVE_STEPS = wp.constant(1)  # steps with P > 0 since the last restart
FIRE_KEEP = wp.constant(2)           # factor on v this step (1 - alpha, or 0 at a restart)
FIRE_STEER = wp.constant(3)          # factor on f / m this step, s (alpha |v|_M / |f|_{M^-1}, or 0)
FIRE_RESTARTS = wp.constant(4)       # restarts so far (diagnostic)
FIRE_BOOST = wp.constant(5)          # extra velocity of the rigid translation along n this step, m/s
FIRE_STATE_SLOTS = 6


@wp.struct
class FireParameters:
    """alpha_start: mixing fraction after a restart. alpha_shrink: f_alpha. minimum_steps: N_min, steps
    with P > 0 before alpha shrinks. time_step: s. normal: unit floor normal. translation_speedup: beta,
    the rigid translation along the normal is accelerated beta times its share of the net force (1: off)."""

    alpha_start: float
    alpha_shrink: float
    minimum_steps: int
    time_step: float
    normal: wp.vec3
    translation_speedup: float
    translation_restart: int


@wp.kernel
def fire_sums_kernel(
    node_mass: wp.array(dtype=float),
    node_prescribed: wp.array(dtype=int),
    node_free_mask: wp.array(dtype=wp.vec3),
    force_in: wp.array(dtype=wp.vec3),
    velocity_out: wp.array(dtype=wp.vec3),
    parameters: FireParameters,
    sums: wp.array(dtype=wp.float64),
):
    i = wp.tid()
    kind = node_prescribed[i]
    if kind == PRESCRIBED_FULL:
        return
    f = wp.cw_mul(force_in[i], node_free_mask[i])
    v = wp.cw_mul(velocity_out[i], node_free_mask[i])
    if kind == PRESCRIBED_NORMAL:  # the normal component belongs to the last
        n = parameters.normal
        f = f - n * wp.dot(f, n)
        v = v - n * wp.dot(v, n)
    mass = node_mass[i]
    wp.atomic_add(sums, FIRE_POWER, wp.float64(wp.dot(f, v)))
    wp.atomic_add(sums, FIRE_SPEED_SQ, wp.float64(mass * wp.dot(v, v)))
    wp.atomic_add(sums, FIRE_FORCE_SQ, wp.float64(wp.dot(f, f) / mass))
    if kind == PRESCRIBED_NONE:
        wp.atomic_add(sums, FIRE_NORMAL_FORCE, wp.float64(wp.dot(f, parameters.normal)))
        wp.atomic_add(sums, FIRE_FREE_MASS, wp.float64(mass))
        wp.atomic_add(sums, FIRE_NORMAL_MOMENTUM, wp.float64(mass * wp.dot(v, parameters.normal)))


@wp.kernel
def fire_decide_kernel(
    last: LastParameters,
    parameters: FireParameters,
    totals: wp.array(dtype=wp.float64),
    step_sums: wp.array(dtype=float),
    sums: wp.array(dtype=wp.float64),
    fire_state: wp.array(dtype=wp.float64),
    last_velocity: wp.array(dtype=wp.vec3),
    last_displacement: wp.array(dtype=wp.vec3),
):
    dt = parameters.time_step
    n = parameters.normal
    power = sums[FIRE_POWER]
    speed_sq = sums[FIRE_SPEED_SQ]
    force_sq = sums[FIRE_FORCE_SQ]
    w = last_velocity[0]
    push = -wp.dot(w, n)
    net = float(0.0)
    if last.mode == LAST_LOAD:
        # The load as the last kernel applied it this step (same ramp, same mid-step time: the totals
        # are advanced by the ledger, which runs after this kernel).
        time = float(totals[TOTAL_TIME]) + 0.5 * dt
        ramp_load = wp.clamp((time - last.load_start_time) / last.load_ramp_time, 0.0, 1.0)
        load = last.load_initial + (last.load - last.load_initial) * ramp_load
        body = wp.vec3(step_sums[SUM_BOUNDARY_FORCE_X], step_sums[SUM_BOUNDARY_FORCE_Y],
                       step_sums[SUM_BOUNDARY_FORCE_Z])
        net = load - wp.dot(body, n)
        power = power + wp.float64(net * push)
        speed_sq = speed_sq + wp.float64(last.mass * push * push)
        force_sq = force_sq + wp.float64(net * net / last.mass)
    alpha = fire_state[FIRE_ALPHA]
    keep = wp.float64(0.0)
    steer = wp.float64(0.0)
    if power > wp.float64(0.0):
        keep = wp.float64(1.0) - alpha
        if force_sq > wp.float64(0.0):
            steer = alpha * wp.sqrt(speed_sq / force_sq)
        positive = fire_state[FIRE_POSITIVE_STEPS] + wp.float64(1.0)
        fire_state[FIRE_POSITIVE_STEPS] = positive
        if positive > wp.float64(parameters.minimum_steps):
            fire_state[FIRE_ALPHA] = alpha * wp.float64(parameters.alpha_shrink)
    else:
        fire_state[FIRE_POSITIVE_STEPS] = wp.float64(0.0)
        fire_state[FIRE_ALPHA] = wp.float64(parameters.alpha_start)
        fire_state[FIRE_RESTARTS] = fire_state[FIRE_RESTARTS] + wp.float64(1.0)
    fire_state[FIRE_KEEP] = keep
    fire_state[FIRE_STEER] = steer
    # The rigid translation along n: net force R_n = sum f.n + (body on last).n - load, total mass M. The
    # step gave it dt R_n / M; add (beta - 1) times that (a rank-one change of the fictitious inverse mass,
    # symmetric positive definite, so the static solution is unchanged). Nothing at a restart.
    boost = float(0.0)
    if last.mode == LAST_LOAD and power > wp.float64(0.0):
        total_mass = float(sums[FIRE_FREE_MASS]) + last.mass
        boost = dt * (float(sums[FIRE_NORMAL_FORCE]) - net) * (parameters.translation_speedup - 1.0) / total_mass
    # The rigid translation's own restart: when its power R_n V_n is negative (the body bouncing on its
    # contact, a slow motion whose sign the faster modes hide from the global power), its mean velocity
    # V_n is taken out of every node and of the last.
    if last.mode == LAST_LOAD and parameters.translation_restart != 0 and power > wp.float64(0.0):
        total_mass = float(sums[FIRE_FREE_MASS]) + last.mass
        mean_speed = (float(sums[FIRE_NORMAL_MOMENTUM]) * float(keep) - last.mass * push * float(keep)) / total_mass
        if (float(sums[FIRE_NORMAL_FORCE]) - net) * mean_speed < 0.0:
            boost = boost - mean_speed
    fire_state[FIRE_BOOST] = wp.float64(boost)
    if last.mode == LAST_LOAD:
        push_new = float(keep) * push + float(steer) * net / last.mass - boost
        w_new = w + n * (push - push_new)  # the tangential (sliding) part is left as prescribed
        last_velocity[0] = w_new
        last_displacement[0] = last_displacement[0] + (w_new - w) * dt
    for k in range(FIRE_SUM_SLOTS):
        sums[k] = wp.float64(0.0)


@wp.kernel
def fire_mix_kernel(
    node_mass: wp.array(dtype=float),
    node_prescribed: wp.array(dtype=int),
    node_free_mask: wp.array(dtype=wp.vec3),
    displacement_in: wp.array(dtype=wp.vec3),
    force_in: wp.array(dtype=wp.vec3),
    last_velocity: wp.array(dtype=wp.vec3),
    fire_state: wp.array(dtype=wp.float64),
    parameters: FireParameters,
    displacement_out: wp.array(dtype=wp.vec3),
    velocity_out: wp.array(dtype=wp.vec3),
):
    i = wp.tid()
    kind = node_prescribed[i]
    keep = float(fire_state[FIRE_KEEP])
    steer = float(fire_state[FIRE_STEER])
    mask = node_free_mask[i]
    boost = float(fire_state[FIRE_BOOST])
    v = velocity_out[i] * keep + force_in[i] * (steer / node_mass[i]) + parameters.normal * boost
    if kind == PRESCRIBED_FULL:
        v = last_velocity[0]
    elif kind == PRESCRIBED_NORMAL:
        n = parameters.normal
        v = v + n * wp.dot(last_velocity[0] - v, n)
    v = wp.cw_mul(v, mask)
    velocity_out[i] = v
    displacement_out[i] = displacement_in[i] + v * parameters.time_step


def launch_fire(model, state_in, state_out, control, parameters, sums, fire_state, ledger, *, device=None,
                record_cmd=False):
    """The three FIRE launches of one step (after the central-difference update, before the ledger)."""
    common = {"device": device, "record_cmd": record_cmd}
    return [
        wp.launch(fire_sums_kernel, dim=model.node_count,
                  inputs=[model.node_mass, model.node_prescribed, model.node_free_mask, state_in.force,
                          state_out.velocity, parameters], outputs=[sums], **common),
        wp.launch(fire_decide_kernel, dim=1,
                  inputs=[control.last, parameters, ledger.totals, ledger.step_sums],
                  outputs=[sums, fire_state, control.last_velocity, control.last_displacement], **common),
        wp.launch(fire_mix_kernel, dim=model.node_count,
                  inputs=[model.node_mass, model.node_prescribed, model.node_free_mask, state_in.displacement,
                          state_in.force, control.last_velocity, fire_state, parameters],
                  outputs=[state_out.displacement, state_out.velocity], **common),
    ]
