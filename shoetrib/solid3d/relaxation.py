"""Quasi-static answers by dynamic relaxation: the body, damped near critically, settles under a normal load
held by the rigid last, until force balance and kinetic energy say it is static.

Damping. Mass-proportional damping c critically damps the lowest mode, c = 2 zeta omega_0, with
omega_0 the model's estimate of its sway mode, (pi / 2) c_s / H for a body of height H held at its
top (c_s the shear wave speed of the scaled mass). Once the body carries load, the mode in which
it bounces on its contact can be lower still: its frequency sqrt(K / M) is measured between checks
from the load path (K = dF / d push, M the whole moving mass) and c follows the lower of the two
(never below `minimum_damping_fraction` of the sway value), which is Underwood's adaptive
dynamic relaxation with the stiffness taken from the one load-carrying degree of freedom.

Load control. The last is a massive degree of freedom pushed with the target force and damped at
the same rate c (kernels.last3d), so the system is passive and the normal force settles on the
target whatever the contact stiffness.

Convergence, checked every `check_interval` steps: the contact force balance
|sum_i p_i A_i - F_N| / F_N, the last's force balance |F_last - F_N| / F_N (both below
`force_tolerance`), the kinetic energy over the stored (internal) energy (below
`kinetic_energy_tolerance`) and the relative change of the last's travel since the previous check
(below `travel_tolerance`), on two checks in a row. Mass scaling is allowed (the mass is
fictitious here); by default elements whose stable step is below the median are scaled up to it.

FIRE (relaxation = "fire"). Instead of damping, the undamped steps are steered by the fast inertial
relaxation engine (Bitzek et al. 2006; kernels.fire3d): each step the velocities of the free nodes and
of the last are mixed towards the force direction while the power F.v is positive, and zeroed when it
turns negative. The reductions and the decision run on the device inside the step (no host read), the
time step stays the stable explicit step, and the convergence checks are those above. Measured on the
4 mm treaded heel of the macro bench (6 223 hexes, 7 deg, default checks): 4 000 / 6 400 / 4 800 steps
at 250 / 50 / 1100 N against 8 600 / 8 400 / 7 800 damped, the same contact area within 0.01 % and
the face pressures within 0.5 % (L2). On the 2.5 mm heel (13 676 hexes, 250 N) it took 29 200 steps
against 8 200 damped: it comes within 0.5 % of the force balance in about 3 000 steps, then a slow
motion of the body between the last and the floor (the last's travel swinging by about 2 um over
some 3 600 steps, with kinetic energy near 1e-5 of the internal) survives its restarts, because the
global power F.v is set by the faster modes, and the travel check does not pass. A light damping
(`fire_damping_fraction` 0.1) brings that to 9 400 steps (5 200 on the 4 mm heel). So the damped
relaxation stays the default; FIRE is an option.

FIRE handed over (relaxation = "fire-damped"). FIRE brings the load on fast, and the damped driver
settles what FIRE's restarts miss: once `fire_stall_checks` checks in a row pass both force balances
without converging (the kinetic energy or the travel still failing), the FIRE launches are removed and the damped driver goes
on from that state, its rate starting from the bounce of the moving mass on the secant stiffness
F / travel and adapting as above. Measured on the macro-bench heel (7 deg, cold starts, steps):

    mesh, load          damped   FIRE      fire-damped
    4 mm,   50 N         8 400    6 400     7 200
    4 mm,  250 N         8 600    4 000     5 200
    4 mm, 1100 N         7 800    4 800     5 200
    2.5 mm,  50 N        8 200    > 15 000  7 200
    2.5 mm, 250 N        8 200    29 200    6 400
    2.5 mm, 1100 N       7 600    4 600     4 600

(the 2.5 mm runs at 1100 N, and FIRE's at 50 N, from a warm start that struck and was redone cold,
or stopped at 15 000 steps). So it keeps most of FIRE's gain where FIRE works and does not lose to
the damped driver where FIRE does. Every answer agreed with the damped one within 0.03 % in contact
area and 0.4 % in face pressures (L2).

Warm start. A solve may start from a previous converged state of the same body (`RelaxedState`:
node displacements, the last's displacement and the damping it converged with) instead of from
rest: the load is then applied at once (no ramp, the body already carries about that load) and
the damping starts where the previous solve ended. The convergence checks are the same, so a warm
solve stops at the same equilibrium to within the tolerances; it gets there in fewer steps when
the body has changed little (a worn surface, a nearby load).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from shoetrib.foundation.errors import InputError, SimulationError, require_fields
from shoetrib.kernels.reductions3d import SERIES_NAMES

from .options import Solid3DOptions

CHANNEL = {name: i for i, name in enumerate(SERIES_NAMES)}
RELAXATION_METHODS = ("damped", "fire", "fire-damped")


@dataclass(frozen=True)
class RelaxationOptions:
    """Settings of a dynamic-relaxation solve (dimensionless unless a unit is given).

    force_tolerance: relative force-balance error accepted (0.01 = 1%).
    kinetic_energy_tolerance: kinetic over internal energy accepted.
    travel_tolerance: relative change of the last's travel between two checks accepted; it stops a
        slow creep that has a small kinetic energy from passing for equilibrium (the contact area
        counts whole nodes, so a creep of 1e-3 of the travel can still move it by a node ring).
    max_steps: SimulationError when not converged after this many steps.
    check_interval: steps between convergence checks (rounded up to whole record intervals).
    damping_ratio: zeta, fraction of critical damping of the lowest mode.
    minimum_damping_fraction: floor of the adaptive damping, as a fraction of the sway-mode value.
    max_push_fraction: SimulationError when the last has moved this fraction of the body height.
    load_ramp_periods: the load rises linearly over this many periods of the sway mode.
    solver: the explicit solver's settings; by default mass scaling to the median element step.
    relaxation: "damped" (mass-proportional damping, adaptive as above), "fire" (undamped steps
        steered by FIRE, kernels.fire3d; the damping settings are then unused) or "fire-damped"
        (FIRE, handed over to the damped driver once it stalls: `fire_stall_checks` checks in a row
        with both force balances passed but not yet converged (kinetic energy or travel failing);
        the damped rate starts from the bounce on the secant stiffness F / travel).
    fire_alpha_start, fire_alpha_shrink, fire_minimum_steps: FIRE's alpha_start, f_alpha and N_min
        (Bitzek et al. 2006's standard values).
    fire_translation_speedup: beta >= 1, FIRE only: the rigid translation along the floor normal is
        accelerated beta times (kernels.fire3d); 1 (off) by default. With load_ramp_periods = 0 and
        beta = 10 the 4 mm heel at 250 N took 3 000-3 200 steps instead of 4 000; beta is bounded
        by 8 because the ledger's blow-up check reads the boosted kinetic energy (beta = 50 tripped it).
    fire_damping_fraction: FIRE only: a mass-proportional damping of this fraction of the damped
        driver's initial rate is kept under FIRE (0: none).
    fire_translation_restart: FIRE only: the rigid translation along the normal also restarts on its
        own power (kernels.fire3d). Measured (4 mm heel 50 / 250 / 1100 N, 2.5 mm at 250 N): 10 200 /
        4 000 / 4 800 and 5 200 steps, against 8 400 / 8 600 / 7 800 and 8 200 damped: a gain at three
        of the four, a loss at 50 N.
    fire_stall_checks: "fire-damped" only, >= 1: the stalled checks in a row that hand FIRE over to the
        damped driver (5 by default: FIRE's converging runs on the bench heel never stalled that long).
    """

    force_tolerance: float = 0.01
    kinetic_energy_tolerance: float = 1e-4
    travel_tolerance: float = 1e-4
    max_steps: int = 200_000
    check_interval: int = 200
    damping_ratio: float = 1.0
    minimum_damping_fraction: float = 0.1
    max_push_fraction: float = 0.5
    load_ramp_periods: float = 0.5
    solver: Solid3DOptions = field(default_factory=lambda: Solid3DOptions(mass_scaling_quantile=0.5))
    relaxation: str = "damped"
    fire_alpha_start: float = 0.1
    fire_alpha_shrink: float = 0.99
    fire_minimum_steps: int = 5
    fire_translation_speedup: float = 1.0
    fire_damping_fraction: float = 0.0
    fire_translation_restart: bool = False
    fire_stall_checks: int = 5

    def __post_init__(self):
        checks = [
            ("force_tolerance", 0.0 < self.force_tolerance < 1.0, "0 < value < 1"),
            ("kinetic_energy_tolerance", 0.0 < self.kinetic_energy_tolerance < 1.0, "0 < value < 1"),
            ("travel_tolerance", 0.0 < self.travel_tolerance < 1.0, "0 < value < 1"),
            ("max_steps", self.max_steps >= 1, ">= 1"),
            ("check_interval", self.check_interval >= 1, ">= 1"),
            ("damping_ratio", 0.0 < self.damping_ratio <= 10.0, "0 < value <= 10"),
            ("minimum_damping_fraction", 0.0 < self.minimum_damping_fraction <= 1.0, "0 < value <= 1"),
            ("max_push_fraction", 0.0 < self.max_push_fraction <= 1.0, "0 < value <= 1"),
            ("load_ramp_periods", self.load_ramp_periods >= 0.0, ">= 0"),
            ("relaxation", self.relaxation in RELAXATION_METHODS, " or ".join(f'"{m}"' for m in RELAXATION_METHODS)),
            ("fire_alpha_start", 0.0 < self.fire_alpha_start < 1.0, "0 < value < 1"),
            ("fire_alpha_shrink", 0.0 < self.fire_alpha_shrink <= 1.0, "0 < value <= 1"),
            ("fire_minimum_steps", self.fire_minimum_steps >= 0, ">= 0"),
            ("fire_translation_speedup", 1.0 <= self.fire_translation_speedup <= 8.0, "1 to 8"),
            ("fire_damping_fraction", 0.0 <= self.fire_damping_fraction <= 1.0, "0 to 1"),
            ("fire_stall_checks", isinstance(self.fire_stall_checks, int) and not isinstance(
                self.fire_stall_checks, bool) and self.fire_stall_checks >= 1, "an integer >= 1"),
        ]
        require_fields(self, checks, what="relaxation option")


@dataclass(frozen=True)
class RelaxationReport:
    """How a dynamic-relaxation solve ended.

    converged: both criteria met. step_count: steps taken. wall_time_s: s. force_balance_error:
    |sum p_i A_i - F_N| / F_N from the contact forces. last_force_error: |F_last - F_N| / F_N.
    kinetic_energy_ratio: kinetic / internal energy. contact_normal_force_n, last_force_n: N.
    last_push_m: m, the last's travel towards the floor. damping_rate: 1/s, final c.
    lowest_mode_estimate: rad/s, the model's sway-mode estimate. element_steps_per_second: 1/s.
    """

    converged: bool
    step_count: int
    wall_time_s: float
    force_balance_error: float
    last_force_error: float
    kinetic_energy_ratio: float
    contact_normal_force_n: float
    last_force_n: float
    last_push_m: float
    damping_rate: float
    lowest_mode_estimate: float
    element_steps_per_second: float


@dataclass(frozen=True)
class RelaxedState:
    """A converged state to warm-start a solve from (SI): node_displacement_m (nodes, 3) float64, m;
    last_displacement_m (3,), m; damping_rate, 1/s. The material history is not kept: it starts
    relaxed (exact for the elastic outsole of the heel contact)."""

    node_displacement_m: np.ndarray
    last_displacement_m: np.ndarray
    damping_rate: float


def relaxed_state(solver, damping_rate: float) -> RelaxedState:
    """The solver's current displacements and last position, with `damping_rate` (1/s), as a RelaxedState."""
    return RelaxedState(node_displacement_m=solver.state.displacement.numpy().astype(np.float64),
                        last_displacement_m=solver.control.last_displacement.numpy()[0].astype(np.float64),
                        damping_rate=float(damping_rate))


def _row_measures(row: np.ndarray, target: float) -> tuple[float, float, float]:
    internal = row[CHANNEL["free_energy"]] + row[CHANNEL["hourglass_energy"]] + row[CHANNEL["contact_energy"]]
    kinetic_ratio = abs(row[CHANNEL["kinetic_energy"]]) / internal if internal > 0.0 else math.inf
    return (abs(row[CHANNEL["contact_normal_force"]] - target) / target,
            abs(row[CHANNEL["last_force_normal"]] - target) / target, kinetic_ratio)


def _install_fire(solver, options: RelaxationOptions) -> None:
    """Hook FIRE's three launches (kernels.fire3d) into every step of `solver`, starting from alpha_start."""
    import warp as wp

    from shoetrib.kernels.fire3d import FIRE_ALPHA, FIRE_STATE_SLOTS, FIRE_SUM_SLOTS, FireParameters, launch_fire

    device = solver.device
    sums = wp.zeros(FIRE_SUM_SLOTS, dtype=wp.float64, device=device)
    state = np.zeros(FIRE_STATE_SLOTS, dtype=np.float64)
    state[FIRE_ALPHA] = options.fire_alpha_start
    fire_state = wp.array(state, dtype=wp.float64, device=device)
    model = solver.model

    def hook(state_in, state_out):
        # Rebuilt at every recording, so the time step and the last's struct are the current ones.
        parameters = FireParameters()
        parameters.alpha_start = options.fire_alpha_start
        parameters.alpha_shrink = options.fire_alpha_shrink
        parameters.minimum_steps = options.fire_minimum_steps
        parameters.time_step = solver.time_step
        parameters.normal = wp.vec3(*model.floor_normal.astype(np.float32))
        parameters.translation_speedup = options.fire_translation_speedup
        parameters.translation_restart = int(options.fire_translation_restart)
        return launch_fire(model, state_in, state_out, solver.control, parameters, sums, fire_state, solver.ledger,
                           device=device, record_cmd=True)

    solver.set_step_hook(hook)


def relax_to_normal_force(solver, target_force_n: float, *, options: RelaxationOptions = RelaxationOptions(),
                          start: RelaxedState | None = None) -> RelaxationReport:
    """Drive `solver` (a SolidSolver3D) to static equilibrium under the normal force `target_force_n` (N).

    `start`: a converged state of this body to begin from (a warm start, see the module docstring);
    ignored (a cold start from rest) when its node count differs from the model's. The solver must
    be fresh (no steps taken) for a warm start.

    Raises SimulationError, naming the cause and a remedy, when the body cannot carry the load
    (the last travels more than max_push_fraction of the body height), when it is not converged
    after max_steps, or when the explicit scheme goes unstable.
    """
    if not (isinstance(target_force_n, (int, float)) and math.isfinite(target_force_n) and target_force_n > 0.0):
        raise InputError("the normal force must be a positive number", key="normal_force_n", value=target_force_n,
                         valid="> 0 N")
    model = solver.model
    sway = model.lowest_mode_estimate
    moving_mass = float(model.node_mass.numpy().sum())
    fire = options.relaxation in ("fire", "fire-damped")
    hand_over = options.relaxation == "fire-damped"
    damping = 2.0 * options.damping_ratio * sway * (options.fire_damping_fraction if fire else 1.0)

    def apply(rate: float, ramp_time: float | None = None) -> None:
        solver.set_damping(rate)
        solver.set_last_load(target_force_n, damping=rate * model.boundary_mass, ramp_time=ramp_time)

    # The load rises over load_ramp_periods periods of the sway mode: a step load would strike a
    # body that starts touching the floor and could invert the first elements in contact. A warm
    # start already carries about the load, so it takes it at once.
    ramp_time = options.load_ramp_periods * 2.0 * math.pi / sway
    warm = start is not None and np.shape(start.node_displacement_m) == (model.node_count, 3)
    if warm:
        if solver.step_count:
            raise ValueError("a warm start needs a fresh solver (no steps taken)")
        solver.state.displacement.assign(np.asarray(start.node_displacement_m, dtype=np.float32))
        solver.control.last_displacement.assign(np.asarray(start.last_displacement_m, dtype=np.float32)[None])
        # A start from a FIRE solve carries no damping rate (0): a damped solve then starts from its own.
        damping = damping if fire else (float(start.damping_rate) if start.damping_rate > 0.0 else damping)
        ramp_time = 0.0
    apply(damping, ramp_time or None)
    if fire:
        _install_fire(solver, options)
    if warm:
        # The body starts with about F_N times the last's travel stored and no work done on it: that is
        # the scale below which the blow-up check must not read its energy as created.
        push = -float(np.dot(start.last_displacement_m, model.floor_normal))
        solver.set_energy_floor(float(target_force_n) * abs(push))
    interval = solver.options.record_interval
    chunk = max(1, -(-options.check_interval // interval)) * interval
    start_steps = solver.step_count
    start_time = solver.time
    started = time.perf_counter()
    passes = 0
    stalled = 0
    previous = None
    creep = math.inf
    measures = (math.inf, math.inf, math.inf)
    row = None
    while solver.step_count - start_steps < options.max_steps:
        try:
            row = solver.advance(chunk)[-1]
        except SimulationError as error:
            last_row = solver.series()
            force = float(last_row["contact_normal_force"][-1]) if len(last_row["time"]) else 0.0
            raise SimulationError(
                f"pressing to {target_force_n:g} N failed after {solver.step_count - start_steps} steps, with the "
                f"contact carrying {force:.4g} N: {error}") from error
        measures = _row_measures(row, target_force_n)
        push = row[CHANNEL["last_push"]]
        if push > options.max_push_fraction * model.height:
            raise SimulationError(
                f"the body cannot carry {target_force_n:g} N: the last has moved {push * 1e3:.3g} mm towards the "
                f"floor, more than {options.max_push_fraction:g} of the body height ({model.height * 1e3:.3g} mm), "
                f"with the contact carrying {row[CHANNEL['contact_normal_force']]:.4g} N; remedy: lower the "
                "normal force, use a stiffer material or a thicker body")
        creep = abs(push - previous[1]) / abs(push) if previous is not None and push != 0.0 else math.inf
        passes = passes + 1 if max(measures[:2]) < options.force_tolerance and \
            measures[2] < options.kinetic_energy_tolerance and creep < options.travel_tolerance else 0
        if passes >= 2:
            break
        stalled = stalled + 1 if max(measures[:2]) < options.force_tolerance else 0  # balanced, not converged
        if fire and hand_over and stalled >= options.fire_stall_checks and push > 0.0:
            # FIRE carries the load but the body still swings: the slow bounce its restarts miss. The
            # damped driver settles it, starting from the bounce of the moving mass on the secant F / push.
            solver.set_step_hook(None)
            fire = False
            bounce = math.sqrt(max(row[CHANNEL["contact_normal_force"]], 0.0) / push / moving_mass)
            damping = 2.0 * options.damping_ratio * max(min(sway, bounce), options.minimum_damping_fraction * sway)
            ramp_left = ramp_time - (solver.time - start_time)
            apply(damping, ramp_left if ramp_left > solver.time_step else None)
            previous = (row[CHANNEL["contact_normal_force"]], push)
            continue
        if fire:
            previous = (row[CHANNEL["contact_normal_force"]], push)
            continue
        force = row[CHANNEL["contact_normal_force"]]
        if previous is not None and force > 0.1 * target_force_n and push - previous[1] > 1e-9 * model.height:
            stiffness = (force - previous[0]) / (push - previous[1])
            if stiffness > 0.0:
                bounce = math.sqrt(stiffness / moving_mass)
                rate = 2.0 * options.damping_ratio * max(min(sway, bounce), options.minimum_damping_fraction * sway)
                if abs(rate - damping) > 0.05 * damping:
                    damping = rate
                    ramp_left = ramp_time - (solver.time - start_time)
                    apply(damping, ramp_left if ramp_left > solver.time_step else None)
        previous = (row[CHANNEL["contact_normal_force"]], push)
    wall = time.perf_counter() - started
    steps = solver.step_count - start_steps
    if fire:
        solver.set_step_hook(None)
    converged = passes >= 2
    report = RelaxationReport(
        converged=converged, step_count=steps, wall_time_s=wall, force_balance_error=measures[0],
        last_force_error=measures[1], kinetic_energy_ratio=measures[2],
        contact_normal_force_n=float(row[CHANNEL["contact_normal_force"]]) if row is not None else 0.0,
        last_force_n=float(row[CHANNEL["last_force_normal"]]) if row is not None else 0.0,
        last_push_m=float(row[CHANNEL["last_push"]]) if row is not None else 0.0,
        damping_rate=damping, lowest_mode_estimate=sway,
        element_steps_per_second=model.element_count * steps / wall if wall > 0.0 else 0.0)
    if not converged:
        raise SimulationError(
            f"dynamic relaxation did not converge to {target_force_n:g} N in {steps} steps ({wall:.1f} s): force "
            f"balance error {measures[0]:.2%}, last force error {measures[1]:.2%}, kinetic/internal energy "
            f"{measures[2]:.2e}, travel change {creep:.1e} (tolerances {options.force_tolerance:.0%}, "
            f"{options.kinetic_energy_tolerance:.0e}, {options.travel_tolerance:.0e}), last travel "
            f"{report.last_push_m * 1e3:.3g} mm; remedy: raise max_steps, allow more mass scaling or "
            "coarsen the mesh, or lower the normal force if the travel keeps growing")
    return report
