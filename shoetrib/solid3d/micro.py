"""The dissertation's micro loading in 3-D: press a periodic block onto a height-map floor to a mean nominal
pressure, slide it, and average the hysteresis friction over whole floor periods.

The design is the 2-D driver's (shoetrib.micro.driver): pressure control through the rigid last,
a steady window of whole floor periods after a skipped transient, exact window means from the
float64 time integrals of the ledger. Pressing uses dynamic relaxation (shoetrib.solid3d.relaxation)
instead of a constant-speed approach; the relaxation damping is switched off before sliding (mass-
proportional damping would drag on every node moving with the block and pass for friction), and
the last then keeps the load through a dashpot critically damping the block on its contact,
c = 2 sqrt(k m) with k the secant contact stiffness F_N / travel and m the block mass.

Every run is audited over its averaging window by the 2-D micro model's rule (shoetrib.explicit.audit):
the shares of the window's friction work W_f = F_T V T (J here, the whole block) taken by the
material, bulk viscosity, hourglass springs, the contact discretisation and the kinetic energy; a
run whose numerical shares exceed 5 % of W_f is not physical, and says why. The window is also checked
as the 2-D driver checks it (shoetrib.explicit.window.WindowCheck): its stationarity, the largest relative
change of the means of F_N, F_T and A_c from the window of equal length just before it (flagged above
STATIONARITY_LIMIT), and the load held, F_N's window mean against the target (flagged above LOAD_LIMIT).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from shoetrib.foundation.errors import InputError, SimulationError
from shoetrib.explicit.audit import DissipationAudit, audit_window
from shoetrib.explicit.checks import EnergyAccount, energy_account, window_mean
from shoetrib.explicit.window import LOAD_LIMIT, STATIONARITY_LIMIT, WindowCheck, creep_time

from .floor import HeightMapFloor
from .mesh import SolidMesh
from .options import Solid3DOptions, TopConstraint
from .relaxation import RelaxationOptions, RelaxationReport, relax_to_normal_force
from .solver import SolidSolver3D


# Pressing only has to reach the load: the transient it leaves is skipped before averaging, and a
# viscoelastic block would otherwise be waited on until its creep under load has stopped.
PRESSING = RelaxationOptions(force_tolerance=0.02, kinetic_energy_tolerance=1e-3, travel_tolerance=1e-3)


@dataclass(frozen=True)
class MicroResult3D:
    """Steady-sliding averages of one 3-D micro run (whole-block values, SI units).

    coefficient_of_friction: COF_hyst = F_T / F_N. normal_force_n, tangential_force_n: N (F_T resists
    the sliding). contact_area_m2: A_c, m^2. contact_area_per_normal_force: A_c / F_N, m^2/N.
    shear_stress_pa: F_T / A_nominal. mean_pressure_pa: F_N / A_nominal. nominal_area_m2: m^2.
    window_s: (start, end) of the averaging window, s. loaded_time_s: s, when sliding began.
    time_step_s: s (last step taken). step_count. wall_time_s: s. added_mass_fraction.
    pressing: the dynamic-relaxation report of the pressing phase. energy: the run's energy account
    (J), from the start of pressing. series: the recorded series by name
    (kernels.reductions3d.SERIES_NAMES). audit: the window's dissipation audit (shoetrib.explicit.audit;
    its friction_work is in J for the whole block). window_check: the window's rule, stationarity and load
    error (shoetrib.explicit.window.WindowCheck).
    """

    coefficient_of_friction: float
    normal_force_n: float
    tangential_force_n: float
    contact_area_m2: float
    contact_area_per_normal_force: float
    shear_stress_pa: float
    mean_pressure_pa: float
    nominal_area_m2: float
    window_s: tuple[float, float]
    loaded_time_s: float
    time_step_s: float
    step_count: int
    wall_time_s: float
    added_mass_fraction: float
    pressing: RelaxationReport
    energy: EnergyAccount
    series: dict = field(repr=False, default_factory=dict)
    audit: DissipationAudit | None = None
    window_check: WindowCheck | None = None

    @property
    def physical(self) -> bool:
        """The window's numerical shares stayed within the audit's limit, and the window was steady with the
        load held (the 2-D rule, shoetrib.micro.driver.MicroResult2D)."""
        return bool(self.audit and self.audit.physical and self.window_check and self.window_check.stationary
                    and self.window_check.load_held)

    @property
    def flags(self) -> str:
        """'' for a physical run; else why not, in words."""
        if self.audit is None:
            return "no audit"
        reasons = [self.audit.reason] if not self.audit.physical else []
        window = self.window_check
        if window is None:
            reasons.append("no window check")
        else:
            if not window.stationary:
                reasons.append(f"window not stationary ({100.0 * window.stationarity:.1f} % change of the "
                               f"means > {100.0 * STATIONARITY_LIMIT:.0f} %)")
            if not window.load_held:
                reasons.append(f"load off target by {100.0 * window.load_error:+.1f} % "
                               f"(> {100.0 * LOAD_LIMIT:.0f} %)")
        return "; ".join(reasons)

    def audit_line(self) -> str:
        """One printable line: the audit's shares of the window's friction work (J), the window's
        stationarity and load error, and the verdict."""
        audit = self.audit
        shares = ", ".join(f"{name} {100.0 * getattr(audit, name):.1f} %" for name in DissipationAudit.SHARES)
        window = ""
        if self.window_check is not None:
            window = (f"; window stationarity {100.0 * self.window_check.stationarity:.2f} %, load error "
                      f"{100.0 * self.window_check.load_error:+.2f} %")
        verdict = "physical" if self.physical else f"NOT physical ({self.flags})"
        return f"friction work {audit.friction_work:.3e} J: {shares}{window}; {verdict}"


def press_block(solver: SolidSolver3D, pressure_pa: float, *,
                relaxation: RelaxationOptions = PRESSING) -> RelaxationReport:
    """Relax the block onto the floor at the mean nominal pressure `pressure_pa` (Pa) over mesh.nominal_area."""
    return relax_to_normal_force(solver, pressure_pa * solver.model.mesh.nominal_area, options=relaxation)


def run_micro_3d(mesh: SolidMesh, material, floor: HeightMapFloor, *, pressure: float, sliding_speed: float,
                 sliding_direction=(1.0, 0.0, 0.0), steady_skip_periods: float = 1.0, averaging_periods: int = 1,
                 fixed_directions=None, options: Solid3DOptions = Solid3DOptions(),
                 relaxation: RelaxationOptions = PRESSING, device: str = "cpu") -> MicroResult3D:
    """Press `mesh` (periodic block, top held by the last) onto `floor` at `pressure` (Pa), slide at m/s.

    sliding_direction: (3,) along which the last slides (in the floor plane); the floor period
    along it sets the skip and averaging windows (x or y). `options` are the explicit solver's
    (contact area is tracked every step regardless); `relaxation` the pressing phase's.
    """
    direction = np.asarray(sliding_direction, dtype=float)
    checks = [("pressure", pressure > 0.0, "> 0 Pa"), ("sliding_speed", sliding_speed > 0.0, "> 0 m/s"),
              ("averaging_periods", int(averaging_periods) >= 1, "an integer >= 1"),
              ("steady_skip_periods", steady_skip_periods >= 0.0, ">= 0"),
              ("sliding_direction", direction.shape == (3,) and abs(direction[2]) < 1e-12
               and np.linalg.norm(direction) > 0.0, "a non-zero (x, y, 0)")]
    for key, ok, valid in checks:
        if not ok:
            raise InputError("micro run parameter out of range", key=key,
                             value=direction.tolist() if key == "sliding_direction" else locals().get(key),
                             valid=valid)
    direction = direction / np.linalg.norm(direction)
    period = floor.period_x if abs(direction[0]) >= abs(direction[1]) else floor.period_y
    started = time.perf_counter()
    solver_options = dataclasses.replace(options, track_contact_area=True)
    solver = SolidSolver3D(mesh, material, floor, options=solver_options, top_constraint=TopConstraint.FULL,
                           fixed_directions=fixed_directions, device=device)
    pressing = press_block(solver, pressure, relaxation=relaxation)
    target = pressure * mesh.nominal_area
    loaded_time = solver.time

    mass = float(solver.model.node_mass.numpy().sum())
    stiffness = target / max(pressing.last_push_m, 1e-30)
    solver.set_damping(0.0)
    solver.set_last_load(target, damping=2.0 * math.sqrt(stiffness * mass))
    ramp_time = 0.05 * period / sliding_speed
    solver.set_sliding(sliding_speed * direction, ramp_time=ramp_time)
    window_start = loaded_time + (steady_skip_periods * period) / sliding_speed + ramp_time
    window_end = window_start + averaging_periods * period / sliding_speed
    while solver.time < window_end + solver.time_step * solver.options.record_interval:
        remaining = (window_end - solver.time) / solver.time_step + solver.options.record_interval
        solver.advance(int(min(max(remaining, 1), 20_000)))
    series = solver.series()

    def means(start, end):
        """(F_N, F_T along the sliding, A_c) means over (start, end): N, N, m^2."""
        return (window_mean(series, "normal_impulse", start, end),
                -(direction[0] * window_mean(series, "contact_x_impulse", start, end)
                  + direction[1] * window_mean(series, "contact_y_impulse", start, end)),
                window_mean(series, "contact_area_time", start, end))

    normal, tangential, area = means(window_start, window_end)
    if not normal > 0.0:
        raise SimulationError(f"the block lost contact while sliding (mean normal force {normal:.3e} N); remedy: "
                              "raise the pressure or lower the sliding speed")
    nominal = mesh.nominal_area
    # The audit reads the friction force along the sliding direction from the x-impulse channel.
    along = dict(series)
    along["contact_x_impulse"] = direction[0] * series["contact_x_impulse"] + direction[1] * series["contact_y_impulse"]
    audit = audit_window(along, window_start, window_end, sliding_speed)
    # The 2-D window check: the window of equal length just before (not before sliding began).
    previous = means(max(window_start - (window_end - window_start), loaded_time), window_start)
    stationarity = float(max(abs(mean - before) / max(abs(mean), 1e-300)
                             for mean, before in zip((normal, tangential, area), previous)))
    load_error = normal / target - 1.0
    skip_distance = steady_skip_periods * period + 0.5 * ramp_time * sliding_speed
    window_check = WindowCheck(
        rule=f"skip {skip_distance:.4e} m of sliding ({steady_skip_periods:g} floor periods after the start-up "
             f"ramp), then average over {int(averaging_periods)} floor periods",
        skip_distance=skip_distance, stationarity=stationarity, stationary=stationarity <= STATIONARITY_LIMIT,
        load_error=load_error, load_held=abs(load_error) <= LOAD_LIMIT, creep_time=creep_time(material))
    return MicroResult3D(
        coefficient_of_friction=tangential / normal, normal_force_n=normal, tangential_force_n=tangential,
        contact_area_m2=area, contact_area_per_normal_force=area / normal, shear_stress_pa=tangential / nominal,
        mean_pressure_pa=normal / nominal, nominal_area_m2=nominal, window_s=(window_start, window_end),
        loaded_time_s=loaded_time, time_step_s=solver.time_step, step_count=solver.step_count,
        wall_time_s=time.perf_counter() - started, added_mass_fraction=solver.model.added_mass_fraction,
        pressing=pressing, energy=energy_account(series, loaded_time), series=series, audit=audit,
        window_check=window_check)


# -- frictionless normal contact on a height map (the micro-contact study) ---------------------------

# Normal contact is the answer itself, not a start for sliding: relaxed to 0.5 % in force and with
# the travel still by 1e-4 between checks.
NORMAL_CONTACT = RelaxationOptions(force_tolerance=0.005, kinetic_energy_tolerance=1e-4, travel_tolerance=1e-4)


def periodic_block_on_floor(floor: HeightMapFloor, *, element_m: float, height_m: float,
                            grading_ratio: float = 1.3, gap_m: float = 1e-9) -> SolidMesh:
    """A flat block over one period of `floor` (periodic in x and y), elements of about `element_m` (m) in
    plan (a whole number per period), graded in height to `height_m` (m), its bottom `gap_m` above the
    floor's highest sample."""
    from shoetrib.micro import graded_lines

    from .mesh import structured_solid_mesh

    lines = []
    for period in (floor.period_x, floor.period_y):
        columns = max(2, int(round(period / element_m)))
        lines.append(floor.origin_x + np.linspace(0.0, period, columns + 1) if not lines
                     else floor.origin_y + np.linspace(0.0, period, columns + 1))
    first = min(floor.period_x / (len(lines[0]) - 1), floor.period_y / (len(lines[1]) - 1))
    z_lines = graded_lines(height_m, first, grading_ratio, start=floor.peak + gap_m)
    return structured_solid_mesh(lines[0], lines[1], z_lines, periodic_x=True, periodic_y=True)


@dataclass(frozen=True)
class NormalContactResult3D:
    """Frictionless normal contact of a periodic block on a height map at one mean nominal pressure (SI).

    mean_pressure_pa: F_N / A_nominal. normal_force_n: N. contact_area_m2: the faces' overlap with the
    floor (kernels.contact3d). contact_fraction: contact area / nominal area. mean_gap_m: the mean
    separation of the block's bottom from the floor over the nominal area (the bottom nodes' z - z_f,
    averaged; zero in full contact, up to the penalty's penetration). face_pressure_pa (faces,):
    Pa; face_area_m2 (faces,): m^2; face_centroid_m (faces, 3): m. pressure_map_pa: (columns_x,
    columns_y) the face pressures on the plan grid of the block (x index first), Pa. relaxation:
    the dynamic-relaxation report. nominal_area_m2: m^2.
    """

    mean_pressure_pa: float
    normal_force_n: float
    contact_area_m2: float
    contact_fraction: float
    mean_gap_m: float
    face_pressure_pa: np.ndarray
    face_area_m2: np.ndarray
    face_centroid_m: np.ndarray
    pressure_map_pa: np.ndarray
    nominal_area_m2: float
    relaxation: RelaxationReport


def normal_contact_3d(solver: SolidSolver3D, pressure: float, *,
                      relaxation: RelaxationOptions = NORMAL_CONTACT) -> NormalContactResult3D:
    """Relax the solver's periodic block onto its height map at mean nominal pressure `pressure` (Pa).

    The solver may already hold the equilibrium of a lower pressure (loads in rising order start
    from the last one's state, which is the same body under less load)."""
    from .heel import contact_summary

    if not (math.isfinite(pressure) and pressure > 0.0):
        raise InputError("the pressure must be positive", key="pressure", value=pressure, valid="> 0 Pa")
    mesh = solver.model.mesh
    report = relax_to_normal_force(solver, pressure * mesh.nominal_area, options=relaxation)
    summary = contact_summary(solver)
    positions = solver.current_positions()
    bottom = mesh.contact_nodes
    floor = solver.model.floor_geometry
    gap = positions[bottom, 2] - floor.height(positions[bottom, 0], positions[bottom, 1])
    centroid = summary["face_centroid_m"]
    reference = mesh.contact_face_positions.mean(axis=1)
    columns = [np.unique(np.round(reference[:, axis] / (floor.spacing_x if axis == 0 else floor.spacing_y), 6))
               for axis in (0, 1)]
    index_x = np.searchsorted(columns[0], np.round(reference[:, 0] / floor.spacing_x, 6))
    index_y = np.searchsorted(columns[1], np.round(reference[:, 1] / floor.spacing_y, 6))
    pressure_map = np.zeros((len(columns[0]), len(columns[1])))
    pressure_map[index_x, index_y] = summary["face_pressure_pa"]
    nominal = mesh.nominal_area
    return NormalContactResult3D(
        mean_pressure_pa=report.contact_normal_force_n / nominal, normal_force_n=report.contact_normal_force_n,
        contact_area_m2=summary["contact_area_m2"], contact_fraction=summary["contact_area_m2"] / nominal,
        mean_gap_m=float(gap.mean()), face_pressure_pa=summary["face_pressure_pa"],
        face_area_m2=summary["face_area_m2"], face_centroid_m=centroid, pressure_map_pa=pressure_map,
        nominal_area_m2=nominal, relaxation=report)
