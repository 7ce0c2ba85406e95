"""The dissertation's micro loading in 3-D: press a periodic block onto a height-map floor to a mean nominal
pressure, slide it, and average the hysteresis friction over whole floor periods.

The design is the 2-D driver's (shoetrib.micro.driver): pressure control through the rigid last,
a steady window of whole floor periods after a skipped transient, exact window means from the
float64 time integrals of the ledger. Pressing uses dynamic relaxation (shoetrib.solid3d.relaxation)
instead of a constant-speed approach; the relaxation damping is switched off before sliding (mass-
proportional damping would drag on every node moving with the block and pass for friction), and
the last then keeps the load through a dashpot critically damping the block on its contact,
c = 2 sqrt(k m) with k the secant contact stiffness F_N / travel and m the block mass.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from shoetrib.errors import InputError, SimulationError
from shoetrib.explicit_checks import EnergyAccount, energy_account, window_mean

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
    (kernels.reductions3d.SERIES_NAMES).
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
    normal = window_mean(series, "normal_impulse", window_start, window_end)
    tangential = -(direction[0] * window_mean(series, "contact_x_impulse", window_start, window_end)
                   + direction[1] * window_mean(series, "contact_y_impulse", window_start, window_end))
    area = window_mean(series, "contact_area_time", window_start, window_end)
    if not normal > 0.0:
        raise SimulationError(f"the block lost contact while sliding (mean normal force {normal:.3e} N); remedy: "
                              "raise the pressure or lower the sliding speed")
    nominal = mesh.nominal_area
    return MicroResult3D(
        coefficient_of_friction=tangential / normal, normal_force_n=normal, tangential_force_n=tangential,
        contact_area_m2=area, contact_area_per_normal_force=area / normal, shear_stress_pa=tangential / nominal,
        mean_pressure_pa=normal / nominal, nominal_area_m2=nominal, window_s=(window_start, window_end),
        loaded_time_s=loaded_time, time_step_s=solver.time_step, step_count=solver.step_count,
        wall_time_s=time.perf_counter() - started, added_mass_fraction=solver.model.added_mass_fraction,
        pressing=pressing, energy=energy_account(series, loaded_time), series=series)
