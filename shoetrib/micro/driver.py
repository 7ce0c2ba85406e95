"""The dissertation's micro loading in 2-D: press the block to a mean nominal pressure, hold it, slide, average.

Loading (pressure control through the rigid top plate, kernels.plate2d):
1. approach: the top plate moves down at `approach_speed` until the floor carries 80 % of the
   target normal force;
2. settle: the plate becomes load-controlled, pushed by target pressure x nominal area against a
   dashpot chosen for critical damping of the block on its relaxed contact stiffness,
   c = 2 sqrt(k_r m) (k_r: the secant contact stiffness measured during the approach, which is the
   glassy one at approach rates, times G(T) / G_0 of the law at the loading time limit T, so G_inf / G_0
   for a law that relaxes within the run; m: block mass), until the normal
   force averaged over one period of that mode is within `pressure_tolerance` of the target and the
   dashpot carries less than a quarter of it (the creep of a viscoelastic block has slowed down:
   while it sinks at v, the dashpot holds c v of the load, and sizing c on the glassy stiffness,
   sqrt(G_0 / G_inf) times larger, is what kept the load off its target before);
3. slide: the plate keeps the load and moves in +x at `sliding_speed` (ramped over the first 5 % of a
   floor period).
A target the block cannot reach within `loading_time_limit` raises SimulationError.

Steady window: the first max(`steady_skip_periods` floor periods, `sliding_speed` x `steady_skip_time`,
`sliding_speed` x `steady_skip_creep_times` x the law's creep time) of sliding are skipped as the
transient (the floor pattern has to pass under the block once, and the material's memory of the
static indentation has to fade); forces and the overlap and touching lengths are then averaged exactly
(from the float64 time integrals of the ledger) over `averaging_periods` floor periods, a whole number
of periods so the periodic part averages out; the contact area, which needs the nodal forces, is the
mean of EDGE_SAMPLES snapshots spread evenly over the window. The law's creep time is its mean
relaxation time times G_0 / G_inf
(`creep_time`: for a standard linear solid, its retardation time tau G_0 / G_inf).

Checks stored with the result (WindowCheck, shoetrib.explicit.window): the window's rule; its stationarity, the largest relative
change of the means of F_N, F_T and A_c from the window of equal length just before it to the window
(`stationary` when within STATIONARITY_LIMIT); the load held, F_N's window mean against the target
(`load_held` within LOAD_LIMIT); and the numerical-dissipation audit of the window (shoetrib.explicit.audit).
How well the mesh resolved the contact it had: at each of the EDGE_SAMPLES snapshots, the patches' mean
half-width over the element size at the contact (shoetrib.micro.contact_edges), the window's minimum and mean
(`contact_resolved` when the mean reaches RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH, or in full contact).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from shoetrib.foundation.errors import InputError, SimulationError
from shoetrib.explicit.audit import DissipationAudit, audit_window
from shoetrib.explicit.checks import EnergyAccount, energy_account, window_mean
from shoetrib.explicit.window import LOAD_LIMIT, STATIONARITY_LIMIT, WindowCheck, creep_time
from shoetrib.kernels.reductions2d import (
    SERIES_NORMAL_FORCE,
    SERIES_NORMAL_IMPULSE,
    SERIES_PLATE_DISPLACEMENT_Z,
    SERIES_TIME,
)

from .contact_edges import EdgeFittedContact, edge_fitted_contact
from .floor import SampledFloor
from .mesh import BlockMesh
from .options import SolverOptions
from .resolution import RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH
from .solver import MicroSolver2D

APPROACH_ROWS = 2
APPROACH_FORCE_FRACTION = 0.8
DASHPOT_SHARE_SETTLED = 0.0025   # settled when the dashpot carries less than this share of the load
EDGE_SAMPLES = 40                # snapshots of the edge-fitted contact length over the window


@dataclass(frozen=True)
class MicroResult2D:
    """Steady-sliding averages of one 2-D micro run; forces and areas per metre of depth.

    coefficient_of_friction: COF_hyst = F_T / F_N. normal_force, tangential_force: N/m (F_T resists
    the sliding). contact_area: A_c, m^2/m, the contact length from the nodal forces with each patch's
    edges fitted as square-root edges (shoetrib.micro.contact_edges), the mean of EDGE_SAMPLES snapshots
    over the window: it follows neither the penalty nor the facets' overlap on curved convex floors.
    contact_area_per_normal_force: A_c / F_N, m^2/N. overlap_area: m^2/m, the contact rule's own length,
    an exact time mean: under the facet rule the measure of the facets' overlap with the floor (on a
    curved convex floor it shrinks as the penalty stiffens: a straight facet touches an arc at one
    point), under the node rule half of each facet at a loaded node.
    shear_stress: sigma_f = F_T / A_nominal, Pa. mean_pressure: F_N / A_nominal, Pa. nominal_area:
    m^2/m. window: (start, end) of the averaging window, s. loaded_time: s, when sliding began.
    touching_area: m^2/m, the full length of the facets the floor pushes (kernels.contact2d), up to
    one element per contact edge longer than the contact (short of it only where the penalty pushes
    facets back off a convex tip: -1.7 % on Hertz at nu 0.499, 20 elements per half-width).
    time_step: s. step_count. wall_time: s. added_mass_fraction: from mass scaling.
    contact_elements_per_half_width_min, contact_elements_per_half_width_mean: over the window's snapshots,
    the contact patches' mean half-width (edge-fitted length / 2 / patches) over the element size at
    the contact; contact_patches_mean: patches per snapshot; full_contact: every snapshot had every node loaded.
    series: time series by name (kernels.reductions2d.SERIES_NAMES plus "tangential_force"; SI units, per
    metre of depth; normal_force, tangential_force and contact_length are F_N, F_T and the overlap).
    """

    coefficient_of_friction: float
    normal_force: float
    tangential_force: float
    contact_area: float
    contact_area_per_normal_force: float
    shear_stress: float
    mean_pressure: float
    nominal_area: float
    energy: EnergyAccount
    window: tuple[float, float]
    loaded_time: float
    time_step: float
    step_count: int
    wall_time: float
    added_mass_fraction: float
    audit: DissipationAudit | None = None
    window_check: WindowCheck | None = None
    touching_area: float = 0.0
    overlap_area: float = float("nan")
    contact_elements_per_half_width_min: float = float("nan")
    contact_elements_per_half_width_mean: float = float("nan")
    contact_patches_mean: float = float("nan")
    full_contact: bool = False
    series: dict = field(repr=False, default_factory=dict)

    @property
    def contact_resolved(self) -> bool:
        """The mesh resolved the contact: at least RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH elements per
        contact half-width on the window's mean, or full contact (no edges). Not part of `physical`."""
        return bool(self.full_contact
                    or self.contact_elements_per_half_width_mean >= RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH)

    @property
    def physical(self) -> bool:
        """The audit passed and the window was steady with the load held."""
        return bool(self.audit and self.audit.physical and self.window_check and self.window_check.stationary
                    and self.window_check.load_held)

    @property
    def flags(self) -> str:
        """'' for a physical run; else why not, in words."""
        reasons = []
        if self.audit and not self.audit.physical:
            reasons.append(self.audit.reason)
        if self.window_check and not self.window_check.stationary:
            reasons.append(f"window not stationary ({100.0 * self.window_check.stationarity:.1f} % change of the "
                           f"means > {100.0 * STATIONARITY_LIMIT:.0f} %)")
        if self.window_check and not self.window_check.load_held:
            reasons.append(f"load off target by {100.0 * self.window_check.load_error:+.1f} % "
                           f"(> {100.0 * LOAD_LIMIT:.0f} %)")
        return "; ".join(reasons)


def solver_edge_fitted_contact(solver: MicroSolver2D) -> EdgeFittedContact:
    """The edge-fitted contact (length in m per m of depth, patches, element size) of the solver's state now
    (host copies)."""
    contacts = solver.contacts
    x, _ = solver.contact_pressure()
    return edge_fitted_contact(x, contacts.node_forces()[:, 1], contacts.neighbor_index, contacts.node_lengths(),
                               solver.model.mesh.periodic_length)


def solver_edge_fitted_length(solver: MicroSolver2D) -> float:
    """The edge-fitted contact length (m per m of depth) of the solver's state now (host copies)."""
    return solver_edge_fitted_contact(solver).length


def _advance_rows(solver: MicroSolver2D, rows: int) -> np.ndarray:
    return solver.advance(rows * solver.options.record_interval)


def load_to_pressure(solver: MicroSolver2D, pressure: float, *, approach_speed: float = 0.05,
                     pressure_tolerance: float = 0.02, time_limit: float | None = None) -> float:
    """Bring the floor's normal force to pressure x nominal area (phases 1-2 above); returns the time, s.

    Leaves the plate load-controlled at the target. Raises SimulationError when the target is not
    held within `time_limit` (s; default from the travel the roughness needs, see `loading_time_limit`).
    """
    model = solver.model
    target = pressure * model.nominal_length
    if time_limit is None:
        time_limit = loading_time_limit(solver, approach_speed)
    solver.set_plate_velocity(vertical_velocity=-approach_speed)

    def fail(phase: str, force: float):
        raise SimulationError(
            f"the block did not reach the target mean pressure {pressure:.4g} Pa ({phase}): the floor carried "
            f"{force / model.nominal_length:.4g} Pa after {solver.time:.4e} s (limit {time_limit:.4e} s); remedy: "
            "raise loading_time_limit or approach_speed, lower the target pressure, or move the block closer "
            "to the floor")

    # 1. approach at constant speed, checking the force every APPROACH_ROWS rows (no overshoot)
    history = []
    while True:
        rows = _advance_rows(solver, APPROACH_ROWS)
        force = float(rows[-1, SERIES_NORMAL_FORCE])
        history.append((float(rows[-1, SERIES_PLATE_DISPLACEMENT_Z]), force))
        if force >= APPROACH_FORCE_FRACTION * target:
            break
        if solver.time > time_limit:
            fail("approach", force)
    # Secant contact stiffness (N/m per m of plate travel) over the upper half of the approach.
    first = next(i for i, (_, f) in enumerate(history) if f >= 0.5 * APPROACH_FORCE_FRACTION * target)
    (z0, f0), (z1, f1) = history[first - 1] if first > 0 else (0.0, 0.0), history[-1]
    stiffness = max(abs(f1 - f0) / max(abs(z1 - z0), 1e-30), 1e-30)
    # The stiffness the plate has to hold over the loading horizon: relaxed as far as the law relaxes in it
    # (a law whose relaxation is far slower than the run stays glassy, and keeps the glassy sizing).
    law = model.material_law
    relaxed_ratio = float(np.asarray(law.relaxation_modulus(time_limit))) / float(law.instantaneous_shear_modulus)
    stiffness *= min(1.0, max(relaxed_ratio, 1e-3))
    mass = model.physical_mass * (1.0 + model.added_mass_fraction)
    damping = 2.0 * math.sqrt(stiffness * mass)
    solver.set_plate_load(target, damping=damping)

    # 2. settle under load control: mean force over one period of the block-on-contact mode
    period = 2.0 * math.pi * math.sqrt(mass / stiffness)
    window_rows = max(4, int(math.ceil(period / (solver.time_step * solver.options.record_interval))))
    recent = []
    while True:
        rows = _advance_rows(solver, window_rows)
        recent.append(rows)
        block = np.concatenate(recent[-2:])[-window_rows:]
        t = block[:, SERIES_TIME]
        impulse = block[:, SERIES_NORMAL_IMPULSE]
        mean_force = float((impulse[-1] - impulse[0]) / (t[-1] - t[0]))
        settled = abs(mean_force / target - 1.0) < pressure_tolerance
        sinking = block[:, SERIES_PLATE_DISPLACEMENT_Z]
        dashpot_force = damping * abs(float(sinking[-1] - sinking[0]) / (t[-1] - t[0]))
        if settled and abs(block[-1, SERIES_NORMAL_FORCE] / target - 1.0) < 0.2 \
                and dashpot_force < DASHPOT_SHARE_SETTLED * target:
            return solver.time
        if solver.time > time_limit:
            fail("settling under load", mean_force)


def loading_time_limit(solver: MicroSolver2D, approach_speed: float) -> float:
    """Default time allowed for loading, s: three times the travel the roughness may need at approach_speed,
    plus 50 shear-wave transits of the block and 5 creep times of the law for settling.

    travel = gap to the floor + min(floor and block roughness peak-to-valley, block height) + 5 % of the
    block height (bulk compression and the flattening of the asperities).
    """
    model = solver.model
    mesh = model.mesh
    floor = model.floor_samples
    bottom = mesh.node_positions[mesh.bottom_nodes]
    gap = float(bottom[:, 1].min() - floor.peak)
    roughness = float(np.ptp(floor.heights) + np.ptp(bottom[:, 1]))
    travel = max(gap, 0.0) + min(roughness, mesh.height) + 0.05 * mesh.height
    law = model.material_law
    shear_speed = math.sqrt(max(law.long_term_shear_modulus, 1e-3 * law.instantaneous_shear_modulus)
                            / (law.density * (1.0 + model.added_mass_fraction)))
    return 3.0 * travel / approach_speed + 50.0 * mesh.height / shear_speed + 5.0 * creep_time(law)


def run_micro_2d(mesh: BlockMesh, material, floor: SampledFloor, *, pressure: float, sliding_speed: float,
                 approach_speed: float = 0.05, steady_skip_periods: float = 1.0, steady_skip_time: float = 0.0,
                 steady_skip_creep_times: float = 0.0, averaging_periods: int = 1, pressure_tolerance: float = 0.02,
                 loading_time_limit: float | None = None, options: SolverOptions = SolverOptions(),
                 device: str = "cpu") -> MicroResult2D:
    """Press `mesh` (material: shoetrib.contracts.material.MaterialLaw) onto `floor` at `pressure` (Pa), slide at m/s.

    Returns the steady-sliding averages and the energy account (see the module docstring for the
    loading and the steady-window rule).
    """
    checks = [("pressure", pressure > 0.0, "> 0 Pa"), ("sliding_speed", sliding_speed > 0.0, "> 0 m/s"),
              ("approach_speed", approach_speed > 0.0, "> 0 m/s"),
              ("averaging_periods", int(averaging_periods) >= 1, "an integer >= 1"),
              ("steady_skip_periods", steady_skip_periods >= 0.0, ">= 0"),
              ("steady_skip_time", steady_skip_time >= 0.0, ">= 0 s"),
              ("steady_skip_creep_times", steady_skip_creep_times >= 0.0, ">= 0")]
    for key, ok, valid in checks:
        if not ok:
            raise InputError("micro run parameter out of range", key=key,
                             value=locals().get(key, None), valid=valid)
    start = time.perf_counter()
    solver = MicroSolver2D(mesh, material, floor, options=options, device=device)
    model = solver.model
    loaded_time = load_to_pressure(solver, pressure, approach_speed=approach_speed,
                                   pressure_tolerance=pressure_tolerance, time_limit=loading_time_limit)
    target = pressure * model.nominal_length
    ramp_time = 0.05 * floor.period / sliding_speed
    solver.set_plate_load(target, damping=solver.control.plate.damping, sliding_speed=sliding_speed,
                          ramp_time=ramp_time)
    creep = creep_time(material)
    rules = {f"{steady_skip_periods:g} floor periods": steady_skip_periods * floor.period,
             f"{steady_skip_time:g} s": sliding_speed * steady_skip_time,
             f"{steady_skip_creep_times:g} creep times of {creep:.3e} s":
                 sliding_speed * steady_skip_creep_times * creep}
    rule, skip_distance = max(rules.items(), key=lambda item: item[1])
    skip = skip_distance + 0.5 * ramp_time * sliding_speed
    window_start = loaded_time + skip / sliding_speed + 0.5 * ramp_time
    window_end = window_start + averaging_periods * floor.period / sliding_speed
    interval = solver.options.record_interval
    rows_left = -(-(int(math.ceil((window_end - solver.time) / solver.time_step)) + interval) // interval)
    rows_to_window = min(max(int((window_start - solver.time) / solver.time_step) // interval, 0), rows_left)
    solver.advance(rows_to_window * interval)
    rows_left -= rows_to_window
    # The window in EDGE_SAMPLES equal chunks of whole record rows (the same steps as one advance), the
    # edge-fitted contact length sampled after each: a snapshot mean, as it needs the nodal forces.
    # (The window's stationarity check keeps the overlap's exact time means.)
    snapshots = []
    for chunk in np.diff(np.linspace(0, rows_left, min(EDGE_SAMPLES, max(rows_left, 1)) + 1).astype(int)):
        solver.advance(int(chunk) * interval)
        snapshots.append(solver_edge_fitted_contact(solver))
    edge_lengths = [snapshot.length for snapshot in snapshots]
    elements_per_half_width = [snapshot.elements_per_half_width for snapshot in snapshots]
    series = solver.series()
    series["tangential_force"] = -series["contact_force_x"]  # N/m, resisting the +x sliding

    normal = window_mean(series, "normal_impulse", window_start, window_end)
    tangential = -window_mean(series, "contact_x_impulse", window_start, window_end)
    overlap = window_mean(series, "contact_length_time", window_start, window_end)
    touching = window_mean(series, "touching_length_time", window_start, window_end)
    area = float(np.mean(edge_lengths))
    if not normal > 0.0:
        raise SimulationError(f"the block lost contact while sliding (mean normal force {normal:.3e} N/m); remedy: "
                              "raise the pressure or lower the sliding speed")
    energy = energy_account(series, loaded_time)
    duration = window_end - window_start
    before = max(window_start - duration, loaded_time)
    changes = []
    means = (("normal_impulse", normal), ("contact_x_impulse", -tangential), ("contact_length_time", overlap))
    for channel, mean in means:
        previous = window_mean(series, channel, before, window_start)
        changes.append(abs(mean - previous) / max(abs(mean), 1e-300))
    stationarity = float(max(changes))
    load_error = normal / target - 1.0
    window_check = WindowCheck(rule=f"skip {skip_distance:.4e} m of sliding (the largest of: {', '.join(rules)}: "
                                    f"{rule}), then average over {int(averaging_periods)} floor periods",
                               skip_distance=skip_distance, stationarity=stationarity,
                               stationary=stationarity <= STATIONARITY_LIMIT, load_error=load_error,
                               load_held=abs(load_error) <= LOAD_LIMIT, creep_time=creep)
    audit = audit_window(series, window_start, window_end, sliding_speed)
    return MicroResult2D(
        coefficient_of_friction=tangential / normal,
        normal_force=normal,
        tangential_force=tangential,
        contact_area=area,
        contact_area_per_normal_force=area / normal,
        shear_stress=tangential / model.nominal_length,
        mean_pressure=normal / model.nominal_length,
        nominal_area=model.nominal_length,
        energy=energy,
        window=(window_start, window_end),
        loaded_time=loaded_time,
        time_step=solver.time_step,
        step_count=solver.step_count,
        wall_time=time.perf_counter() - start,
        added_mass_fraction=model.added_mass_fraction,
        audit=audit,
        window_check=window_check,
        touching_area=touching,
        overlap_area=overlap,
        contact_elements_per_half_width_min=float(np.min(elements_per_half_width)),
        contact_elements_per_half_width_mean=float(np.mean(elements_per_half_width)),
        contact_patches_mean=float(np.mean([snapshot.patches for snapshot in snapshots])),
        full_contact=all(snapshot.full for snapshot in snapshots),
        series=series,
    )
