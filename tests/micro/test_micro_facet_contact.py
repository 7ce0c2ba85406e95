"""The facet contact in whole runs: where the friction work goes, penalty and drift sensitivity, sharp peaks.

Case A (as tests/micro/test_micro_sinusoid.py, coarser): a standard linear solid (G_inf 1 MPa, G_1 9 MPa,
nu 0.49) slid in full contact over a rigid sinusoid (lambda 100 um, k Delta 0.1) at 3 MPa, 16 elements
per wavelength, at omega tau = 1; the window starts after 3 creep times (tau G_0 / G_inf = 1 ms).
Closed form: tests/reference/viscoelastic_sinusoid.py (VALIDATION.md 1.1-1.2).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from reference import viscoelastic_sinusoid as closed_form
from shoetrib.micro import (
    MicroSolver2D,
    SolverOptions,
    floor_from_function,
    graded_lines,
    load_to_pressure,
    run_micro_2d,
    sawtooth_floor,
    sinusoid_floor,
    structured_block_mesh,
)
from shoetrib.plugins.materials.elastic import MaterialElastic
from shoetrib.materials.prony import MaterialProny

LONG_TERM, ARM, TAU = 1e6, 9e6, 1e-4  # Pa, Pa, s
WAVELENGTH = 100e-6                   # m
WAVENUMBER = 2.0 * math.pi / WAVELENGTH
AMPLITUDE = 0.1 / WAVENUMBER          # m
THICKNESS = 0.5 * WAVELENGTH          # m
PRESSURE = 3e6                        # Pa


def standard_linear_solid(tau=TAU):
    return MaterialProny([ARM], [tau], long_term_shear_modulus_pa=LONG_TERM, poisson_ratio=0.49, density_kg_m3=1000.0)


def sinusoid_block(cells):
    mesh = structured_block_mesh(np.linspace(0.0, WAVELENGTH, cells + 1),
                                 graded_lines(THICKNESS, WAVELENGTH / cells, 1.2), periodic=True)
    return mesh, sinusoid_floor(WAVELENGTH, AMPLITUDE, mean_height=-1.02 * AMPLITUDE)


@functools.lru_cache(maxsize=None)
def sinusoid_run(penalty, device):
    mesh, floor = sinusoid_block(16)
    speed = 1.0 / (WAVENUMBER * TAU)
    result = run_micro_2d(mesh, standard_linear_solid(), floor, pressure=PRESSURE, sliding_speed=speed,
                          steady_skip_creep_times=3.0,
                          options=SolverOptions(mass_scaling_time_step=3e-8, contact_penalty_scale=penalty),
                          device=device)
    return speed, result


def test_steady_sliding_in_full_contact_is_the_materials_and_is_flagged_physical(device):
    """Contact work under 1 % of the window's friction work, window closure within 1 % (measured: both
    below 1e-3), the load held within 1 % and the window stationary; COF within 5 % of the closed form at
    this coarse mesh (measured -2.0 %; second order: -0.4 % at 32 elements, see the note); full contact."""
    speed, result = sinusoid_run(1.0, device)
    audit = result.audit
    window = result.window_check
    print(audit.line(), f"stationarity {window.stationarity:.2e}, load {window.load_error:+.2e}")
    assert abs(audit.contact) < 0.01
    assert abs(audit.closure) < 0.01
    assert audit.material > 0.98
    assert audit.physical and result.physical, result.flags
    assert result.window_check.load_held and abs(result.window_check.load_error) < 0.01
    assert result.window_check.stationary
    assert "creep times" in result.window_check.rule
    law = standard_linear_solid()
    expected = closed_form.hysteresis_friction_coefficient(
        speed, WAVELENGTH, AMPLITUDE, result.mean_pressure,
        lambda w: closed_form.standard_linear_solid_shear_modulus(w, LONG_TERM, ARM, TAU), law.bulk_modulus, THICKNESS)
    assert result.coefficient_of_friction == pytest.approx(float(expected), rel=0.05)
    assert result.contact_area > 0.99 * WAVELENGTH


def test_doubling_the_penalty_moves_friction_and_area_by_less_than_two_percent(device):
    """Measured at 16 elements per wavelength: COF +1.0 %, A_c/F_N -0.00 % (A_c, edge-fitted, is the whole
    period in full contact; the facets' overlap moved -0.9 %). A_c in partial contact: tests/micro/
    test_reference_fe_comparison.py and test_micro_hertz.py."""
    _, single = sinusoid_run(1.0, device)
    _, double = sinusoid_run(2.0, device)
    cof_change = double.coefficient_of_friction / single.coefficient_of_friction - 1.0
    area_change = double.contact_area_per_normal_force / single.contact_area_per_normal_force - 1.0
    print(f"penalty x2: COF {cof_change:+.2%}, A_c/F_N {area_change:+.2%}")
    assert abs(cof_change) < 0.02
    assert abs(area_change) < 0.02


def test_the_account_closes_after_five_millimetres_of_sliding_at_two_metres_per_second(device):
    """Float32 displacements that carried the sliding offset made the bulk-viscous loss grow with the distance
    (1.5 % of the friction work over the last mm after 5 mm, unscaled masses, 16 elements per wavelength).
    Relative to the float64 sliding frame: the run's account closes within 2 % (measured 2e-5) and the
    bulk viscosity takes under 0.1 % of the last millimetre's friction work (measured ~1e-6)."""
    mesh, floor = sinusoid_block(16)
    speed = 2.0
    law = standard_linear_solid(tau=1.0 / (WAVENUMBER * speed))  # omega tau = 1 at 2 m/s
    result = run_micro_2d(mesh, law, floor, pressure=PRESSURE, sliding_speed=speed, steady_skip_periods=49,
                          device=device)
    series = result.series
    slid = series["plate_displacement_x"]
    assert slid[-1] > 5e-3
    assert result.energy.closure_error < 0.02
    last = slid > slid[-1] - 1e-3
    first = int(np.argmax(last))
    bulk = series["bulk_viscous_dissipation"][-1] - series["bulk_viscous_dissipation"][first]
    friction = -(series["contact_x_impulse"][-1] - series["contact_x_impulse"][first]) * speed
    print(f"last mm: bulk viscosity {bulk / friction:.2e} of the friction work; "
          f"closure {result.energy.closure_error:.1e}")
    assert bulk < 1e-3 * friction


def rounded_sawtooth(rz, slope_deg, radius):
    """z(x) of a symmetric sawtooth (peaks and valleys at +-rz/2) whose peaks and valleys are arcs of
    `radius` tangent to the flanks, and its period (m)."""
    slope = math.tan(math.radians(slope_deg))
    period = 2.0 * rz / slope
    reach = radius * math.sin(math.radians(slope_deg))
    drop = radius / math.cos(math.radians(slope_deg))

    def height(x):
        to_peak = np.abs(np.mod(x + 0.5 * period, period) - 0.5 * period)
        to_valley = np.abs(to_peak - 0.5 * period)
        flank = 0.5 * rz - to_peak * slope
        peak = 0.5 * rz - drop + np.sqrt(np.maximum(radius ** 2 - to_peak ** 2, 0.0))
        valley = -0.5 * rz + drop - np.sqrt(np.maximum(radius ** 2 - to_valley ** 2, 0.0))
        return np.where(to_peak < reach, peak, np.where(to_valley < reach, valley, flank))

    return height, period


def test_an_elastic_block_on_a_resolved_rounded_sawtooth_has_no_hysteresis_friction(device):
    """Rz 10 um, 20 deg flanks, 20 um tip arcs (7 um long: 3 elements of 2.5 um; the arc's sagitta per facet
    is 39 nm), 0.3 MPa, 0.1 m/s, default solver: COF_hyst < 0.005 (measured 4e-7)."""
    height, period = rounded_sawtooth(10e-6, 20.0, 20e-6)
    element = 2.5e-6
    floor = floor_from_function(height, period, 256)
    cells = int(round(period / element))
    mesh = structured_block_mesh(np.linspace(0.0, period, cells + 1),
                                 graded_lines(period, element, 1.2, start=floor.peak + 0.1 * element), periodic=True)
    law = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    result = run_micro_2d(mesh, law, floor, pressure=3e5, sliding_speed=0.1, device=device)
    print(f"elastic COF {result.coefficient_of_friction:.2e}; {result.audit.line()}")
    assert abs(result.coefficient_of_friction) < 0.005


def floor_rise_above_facets(solver) -> float:
    """m: how far the floor's samples rise above the block's bottom facets (the deepest, over all facets)."""
    model = solver.model
    floor = model.floor_samples
    bottom = model.mesh.bottom_nodes
    position = model.mesh.node_positions[bottom] + solver.absolute_displacement()[bottom]
    deepest = 0.0
    for a, b in zip(position[:-1], position[1:]):
        x = floor.origin + floor.spacing * np.arange(np.ceil((a[0] - floor.origin) / floor.spacing),
                                                     np.floor((b[0] - floor.origin) / floor.spacing) + 1)
        if len(x):
            facet = a[1] + (x - a[0]) * (b[1] - a[1]) / (b[0] - a[0])
            deepest = max(deepest, float(np.max(floor.height(x) - facet)))
    return deepest


@pytest.mark.parametrize("rule", ["facet", "nodes"])
def test_a_sharp_floor_peak_never_passes_through_a_facet(device, rule):
    """A block with 10 um facets pressed at 0.5 MPa onto a sharp sawtooth (Rz 4 um, 20 deg flanks: period
    22 um, one peak per 2.2 facets) and slid 1.5 periods, checked every tenth of a period. A sharp peak
    carrying the load F = p x period of its period on a facet sinks into the penalty by its wedge's
    depth: k d^2 / s = F (flank slope s, penalty per length k), d = sqrt(F s / k); under the facet rule
    no floor sample rises above a facet by more than 1.2 d (measured 0.97 d = 1.9 um at the default penalty,
    0.83 d at 4 times it: the depth follows the penalty). Under the node rule the peaks pass between the
    nodes by a depth the penalty hardly controls (2.6 and 2.2 um of the 4 um peak, 1.3 and 2.3 d)."""
    floor = sawtooth_floor(rz=4e-6, rms_slope_deg=20.0, samples_per_period=64)
    element = 10e-6
    length = 2 * floor.period
    cells = int(round(length / element))
    mesh = structured_block_mesh(np.linspace(0.0, length, cells + 1),
                                 graded_lines(50e-6, element, 1.3, start=floor.peak + 0.1e-6), periodic=True)
    law = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    depths = []
    for penalty in (1.0, 4.0):
        options = SolverOptions(contact_rule=rule, contact_penalty_scale=penalty)
        solver = MicroSolver2D(mesh, law, floor, options=options, device=device)
        load_to_pressure(solver, 5e5)
        solver.set_plate_load(5e5 * mesh.width, damping=solver.control.plate.damping, sliding_speed=0.1)
        deepest = floor_rise_above_facets(solver)
        steps = int(0.1 * floor.period / 0.1 / solver.time_step)
        for _ in range(15):
            solver.advance(steps)
            deepest = max(deepest, floor_rise_above_facets(solver))
        wedge = math.sqrt(5e5 * floor.period * math.tan(math.radians(20.0))
                          / float(solver.model.facet_stiffness.numpy().max()))
        print(f"{rule}, penalty x{penalty:g}: deepest floor sample above a facet {deepest * 1e9:.0f} nm "
              f"({deepest / wedge:.2f} of the penalty wedge depth {wedge * 1e9:.0f} nm)")
        depths.append((deepest, wedge))
    if rule == "facet":
        assert all(deepest < 1.2 * wedge for deepest, wedge in depths)
    else:
        assert depths[1][0] > 2.0 * depths[1][1]


def bouncing_energy_errors(device, safety):
    """Largest |energy error| and |contact loss| of the bouncing-sliding case below, over its largest plate work."""
    floor = sawtooth_floor(rz=4e-6, rms_slope_deg=20.0, samples_per_period=64)
    length = 4 * floor.period
    cells = int(round(length / 10e-6))
    mesh = structured_block_mesh(np.linspace(0.0, length, cells + 1),
                                 np.linspace(floor.peak + 0.05e-6, floor.peak + 40e-6, 5), periodic=True)
    law = MaterialElastic(3e6, poisson_ratio=0.45, density_kg_m3=1000.0)
    solver = MicroSolver2D(mesh, law, floor, options=SolverOptions(bulk_viscosity=False, energy_interval=1,
                                                                   record_interval=2, time_step_safety=safety),
                           device=device)
    solver.set_plate_load(3e5 * mesh.width, damping=0.0, sliding_speed=2.0, ramp_time=2e-6)
    solver.advance(int(round(1.2e-3 / solver.time_step)))  # 1.2 ms: 2.4 mm of sliding, ~100 peaks passed
    series = solver.series()
    total = series["kinetic_energy"] + series["free_energy"] + series["hourglass_energy"] + series["contact_energy"]
    scale = float(np.max(np.abs(series["external_work"])))
    error = np.abs(total - series["external_work"]).max() / scale
    loss = np.abs(-series["contact_work"] - series["contact_energy"]).max() / scale
    return error, loss, series["contact_energy"].max() / scale


def test_an_undamped_elastic_block_bouncing_and_sliding_on_sharp_peaks_keeps_its_energy(device):
    """Bulk viscosity off: an elastic block dropped by a 0.3 MPa load on an undamped top plate onto a sharp
    sawtooth (Rz 4 um, 20 deg; 10 um facets, so peaks meet facets between nodes) and slid over it at
    2 m/s, bouncing on the peaks. Kinetic + free + hourglass + penalty energy must equal the plate's work.
    The leapfrog keeps that only to O(dt^2) in a nonlinear contact, and the wedge contact of a sharp peak
    runs close to the stable step: measured largest deviation 7.8 % / 2.9 % of the largest plate work at
    safety 0.9 / 0.45, and the contact's own loss 8.7 % / 3.8 %, oscillating, not accumulating (the node
    rule blows up on this case). Checked: both below 5 % at safety 0.45 and falling at least 2x from 0.9
    to 0.45 (a non-conservative contact would leave a loss that does not fall with the step)."""
    coarse_error, coarse_loss, _ = bouncing_energy_errors(device, 0.9)
    fine_error, fine_loss, contact = bouncing_energy_errors(device, 0.45)
    print(f"energy error {coarse_error:.2e} -> {fine_error:.2e}, contact loss {coarse_loss:.2e} -> {fine_loss:.2e}; "
          f"peak penalty energy {contact:.2f} of the plate work")
    assert contact > 0.05  # the block really hits the peaks
    assert fine_error < 0.05 and fine_loss < 0.05
    assert fine_error < 0.5 * coarse_error and fine_loss < 0.5 * coarse_loss
