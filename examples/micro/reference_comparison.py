"""The 2-D FE micro block against the viscoelastic half-plane boundary-element reference: sinusoid and cylinder.

Run from the repository root:  python examples/micro/reference_comparison.py [--quick] [--device cuda:0]

Material: a standard linear solid in the form shoetrib's `prony` law has, G(t) = G_inf + G_1
exp(-t/tau) at constant bulk modulus K (nu = 0.49 at the glassy modulus); the reference uses the same
G-form (tests/reference/viscoelastic_material.py, ShearRelaxation), so E*(w) = 4G(3K + G)/(3K + 4G) in
both. `ratio` is G_glassy / G_relaxed.

1. Sinusoid in partial contact: rigid floor z = h cos(kx), k h = 0.1, wavelength 100 um, one period,
   periodic block 1 wavelength thick on a rigid top; p_mean = load_fraction x p*_relaxed
   (p* = pi E* h / lambda, the elastic full-contact pressure). FE mu / (k h) and contact fraction
   against the reference on the same geometry (periodic, layer of the block's thickness bonded to
   a rigid base) and on the half-plane, at the FE's own mean pressure.
2. Cylinder (radius 1 mm, relaxed Hertz half-width a0 = 50 um) on a periodic block of length
   `period_half_widths` a0 and thickness `thickness_half_widths` a0: FE mu R / a0 against the
   reference on the FE's geometry and on the free half-plane (Hunter's problem), at the FE's own
   normal force (a0 and zeta = v tau / a0 from it). The boundary-element reference tells how far
   the finite block is from a half-plane; the FE against it on the same geometry isolates the FE's
   own error.

The sliding speed is held at `speed_m_s` and tau = zeta a0 / v (or k v tau / (k v)) sets the
viscoelastic time scale, so the mass-scaled block stays quasi-static at every point. The steady
window skips max(one floor period, 5 creep times ratio x tau of sliding) and averages one period.
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPOSITORY = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPOSITORY / "tests"))

from reference.sliding_cylinder import relaxed_half_width, sliding_cylinder  # noqa: E402
from reference.viscoelastic_half_plane import element_centres, periodic_influence, solve_contact  # noqa: E402
from reference.viscoelastic_material import ShearRelaxation, relaxed_plane_strain_modulus  # noqa: E402
from shoetrib.micro import (  # noqa: E402
    SolverOptions,
    cylinder_floor,
    graded_lines,
    run_micro_2d,
    sinusoid_floor,
    structured_block_mesh,
)
from shoetrib.materials.prony import MaterialProny  # noqa: E402

RELAXED_SHEAR_MODULUS = 1e6   # Pa
POISSON_RATIO = 0.49          # at the glassy modulus
DENSITY = 1000.0              # kg/m^3
WAVELENGTH = 100e-6           # m
WAVENUMBER = 2.0 * math.pi / WAVELENGTH
AMPLITUDE = 0.1 / WAVENUMBER  # m, k h = 0.1
RADIUS = 1e-3                 # m
HALF_WIDTH = 50e-6            # m, relaxed Hertz a0 at the target load
# Mass scaling at 3e-8 s per 3.125 um of element (the full-contact sinusoid test's setting, whose
# unscaled check changed the COF by 0.3 %), i.e. a scaled P-wave of ~100 m/s.
MASS_SCALING_STEP_PER_METRE = 3e-8 / 3.125e-6  # s/m
# Cylinder block settings: (elements per a0, period / a0, thickness / a0). The coarse block is what a
# shared CPU affords for a table (about 1.5 min of one core per point); its finite size costs the
# reference 0.3-1.5 % at zeta <= 0.3 (printed in the 'geom' column at every point).
CYLINDER_BLOCKS = {"coarse": (8, 20.0, 10.0), "fine": (10, 40.0, 20.0)}
# Table points: a decade below the peak, the peak x {1/2, 1, 2} (0.135 at ratio 10, 0.38 at ratio 3),
# and one above, where the block's finite size shows.
CYLINDER_POINTS = [(10.0, 0.01), (10.0, 0.0675), (10.0, 0.135), (10.0, 0.27), (10.0, 1.0),
                   (3.0, 0.01), (3.0, 0.19), (3.0, 0.38), (3.0, 0.76)]


def fe_material(ratio: float, relaxation_time: float) -> MaterialProny:
    return MaterialProny([(ratio - 1.0) * RELAXED_SHEAR_MODULUS], [relaxation_time],
                         long_term_shear_modulus_pa=RELAXED_SHEAR_MODULUS, poisson_ratio=POISSON_RATIO,
                         density_kg_m3=DENSITY)


def reference_material(ratio: float, relaxation_time: float) -> ShearRelaxation:
    return ShearRelaxation.with_glassy_poisson_ratio(RELAXED_SHEAR_MODULUS, ((ratio - 1.0) * RELAXED_SHEAR_MODULUS,),
                                                    (relaxation_time,), POISSON_RATIO)


def audit_text(result) -> str:
    """Energy shares and steadiness of the run: the closure of the whole run, the window audit where the
    driver has one, and the normal force and contact length over the window's recorded rows (relative
    standard deviation), which show a block that rings or bounces."""
    energy = result.energy
    text = f"closure {energy.closure_error:.1e}"
    audit = getattr(result, "audit", None)
    if audit is not None:
        text += (f", window: material {audit.material:.3f} non-material {audit.non_material:.3f}"
                 f"{'' if audit.physical else ' (' + audit.reason + ')'}")
    else:
        dissipated = max(energy.viscous_dissipation, 1e-300)
        text += (f", bulk-visc/visc {energy.bulk_viscous_dissipation / dissipated:.2f}, "
                 f"contact-loss/visc {energy.contact_discretisation_loss / dissipated:+.2f}")
    touching = getattr(result, "touching_area", 0.0)
    if touching:  # the full facets the floor pushes: an upper bound of the contact length
        text += f", touching/contact {touching / max(result.contact_area, 1e-300):.2f}"
    series = result.series
    if "time" in series and "normal_force" in series and "contact_length" in series:
        t = np.asarray(series["time"])
        inside = (t >= result.window[0]) & (t <= result.window[1])
        if np.count_nonzero(inside) > 2:
            force = np.asarray(series["normal_force"])[inside]
            length = np.asarray(series["contact_length"])[inside]
            text += (f", F_N sd {force.std() / force.mean():.1%}, A_c sd {length.std() / max(length.mean(), 1e-300):.1%}"
                     f" (min {length.min() / max(length.mean(), 1e-300):.2f} of mean)")
    return text


def commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPOSITORY, capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


@dataclass
class SinusoidRow:
    ratio: float
    load_fraction: float
    omega_tau: float
    fe_friction: float            # mu / (k h)
    fe_contact_fraction: float
    layer_friction: float         # reference on the FE's geometry
    layer_contact_fraction: float
    half_plane_friction: float
    half_plane_contact_fraction: float
    pressure_error: float         # FE mean pressure / target - 1
    audit: str
    wall_time: float
    steps: int

    @property
    def friction_error(self) -> float:
        return self.fe_friction / self.layer_friction - 1.0

    @property
    def contact_error(self) -> float:
        return self.fe_contact_fraction / self.layer_contact_fraction - 1.0


def sinusoid_case(ratio: float, load_fraction: float, omega_tau: float, *, cells: int = 64,
                  speed_m_s: float = 0.16, device: str = "cpu", options: dict | None = None) -> SinusoidRow:
    """One FE run of the partial-contact sinusoid and its references (see the module docstring)."""
    relaxation_time = omega_tau / (WAVENUMBER * speed_m_s)
    law = fe_material(ratio, relaxation_time)
    reference = reference_material(ratio, relaxation_time)
    thickness = WAVELENGTH
    element = WAVELENGTH / cells
    target = load_fraction * math.pi * relaxed_plane_strain_modulus(reference) * AMPLITUDE / WAVELENGTH
    mesh = structured_block_mesh(np.linspace(0.0, WAVELENGTH, cells + 1), graded_lines(thickness, element, 1.2),
                                 periodic=True)
    floor = sinusoid_floor(WAVELENGTH, AMPLITUDE, mean_height=-1.02 * AMPLITUDE)
    solver_options = SolverOptions(**{"mass_scaling_time_step": MASS_SCALING_STEP_PER_METRE * element, **(options or {})})
    result = run_micro_2d(mesh, law, floor, pressure=target, sliding_speed=speed_m_s,
                          steady_skip_time=5.0 * ratio * relaxation_time, options=solver_options, device=device)

    count = 512
    x = element_centres(-0.5 * WAVELENGTH, WAVELENGTH, count)

    def reference_solution(layer):
        influence = periodic_influence(reference, WAVELENGTH, count, speed_m_s, thickness=layer)
        return solve_contact(influence, x, lambda s: AMPLITUDE * np.cos(WAVENUMBER * s),
                             result.mean_pressure * WAVELENGTH)

    layer, half_plane = reference_solution(thickness), reference_solution(None)
    kh = WAVENUMBER * AMPLITUDE
    return SinusoidRow(ratio, load_fraction, omega_tau, result.coefficient_of_friction / kh,
                       result.contact_area / WAVELENGTH, layer.friction_coefficient / kh,
                       layer.contact_length / WAVELENGTH, half_plane.friction_coefficient / kh,
                       half_plane.contact_length / WAVELENGTH, result.mean_pressure / target - 1.0,
                       audit_text(result), result.wall_time, result.step_count)


@dataclass
class CylinderRow:
    ratio: float
    zeta: float                   # v tau / a0 at the FE's normal force
    fe_friction: float            # mu R / a0
    fe_contact: float             # contact length / a0
    layer_friction: float         # reference on the FE's geometry
    layer_contact: float
    half_plane_friction: float    # Hunter's problem
    half_plane_contact: float
    pressure_error: float
    audit: str
    wall_time: float
    steps: int

    @property
    def friction_error(self) -> float:
        return self.fe_friction / self.half_plane_friction - 1.0

    @property
    def geometry_error(self) -> float:
        return self.layer_friction / self.half_plane_friction - 1.0


def cylinder_case(ratio: float, zeta: float, *, elements_per_half_width: int = 10, period_half_widths: float = 40.0,
                  thickness_half_widths: float = 20.0, speed_m_s: float = 0.25, device: str = "cpu",
                  options: dict | None = None) -> CylinderRow:
    """One FE run of the sliding cylinder and its references (see the module docstring)."""
    relaxation_time = zeta * HALF_WIDTH / speed_m_s
    law = fe_material(ratio, relaxation_time)
    reference = reference_material(ratio, relaxation_time)
    modulus = relaxed_plane_strain_modulus(reference)
    load = math.pi * modulus * HALF_WIDTH ** 2 / (4.0 * RADIUS)  # N/m
    period = period_half_widths * HALF_WIDTH
    element = HALF_WIDTH / elements_per_half_width
    columns = int(round(period / element))
    mesh = structured_block_mesh(np.linspace(0.0, period, columns + 1),
                                 graded_lines(thickness_half_widths * HALF_WIDTH, element, 1.2), periodic=True)
    floor = cylinder_floor(RADIUS, 0.5 * period, element / 4.0, top_height=-0.01 * HALF_WIDTH ** 2 / RADIUS)
    solver_options = SolverOptions(**{"mass_scaling_time_step": MASS_SCALING_STEP_PER_METRE * element, **(options or {})})
    result = run_micro_2d(mesh, law, floor, pressure=load / period, sliding_speed=speed_m_s,
                          steady_skip_time=5.0 * ratio * relaxation_time, options=solver_options, device=device)

    half_width = relaxed_half_width(result.normal_force, RADIUS, reference)
    actual_zeta = speed_m_s * relaxation_time / half_width
    common = dict(relaxation_time=relaxation_time, radius=RADIUS, half_width=half_width)
    layer = sliding_cylinder(reference, actual_zeta, elements_per_half_width=50, domain="periodic",
                             period_half_widths=period / half_width,
                             thickness_half_widths=thickness_half_widths * HALF_WIDTH / half_width, **common)
    free = sliding_cylinder(reference, actual_zeta, elements_per_half_width=100, **common)
    return CylinderRow(ratio, actual_zeta, result.coefficient_of_friction * RADIUS / half_width,
                       result.contact_area / half_width, layer.friction, layer.right - layer.left, free.friction,
                       free.right - free.left, result.normal_force / load - 1.0, audit_text(result),
                       result.wall_time, result.step_count)


def hunter_table(ratios=(3.0, 10.0), zetas=tuple(np.logspace(-3, 2, 16))):
    """mu R / a0 and the contact edges against zeta on the free half-plane (the reference alone)."""
    print("Reference: rigid cylinder on an SLS half-plane, G(t) at constant K (nu 0.49 glassy), 100 elements per a0")
    print(f"{'ratio':>5} {'zeta':>9} {'mu R/a0':>9} {'left/a0':>8} {'right/a0':>8}")
    for ratio in ratios:
        material = reference_material(ratio, 1e-4)
        for zeta in zetas:
            point = sliding_cylinder(material, float(zeta), relaxation_time=1e-4)
            print(f"{ratio:5.0f} {zeta:9.4f} {point.friction:9.5f} {point.left:8.3f} {point.right:8.3f}")


def print_sinusoid(rows, *, header=True):
    if header:
        print(f"{'ratio':>5} {'p/p*r':>5} {'kv tau':>6} | {'FE mu/kh':>8} {'ref':>8} {'err':>7} {'half-pl':>8} | "
              f"{'FE A/A0':>7} {'ref':>7} {'err':>7} {'half-pl':>7} | {'load err':>8} | audit")
    for r in rows:
        print(f"{r.ratio:5.0f} {r.load_fraction:5.2f} {r.omega_tau:6.2f} | {r.fe_friction:8.5f} {r.layer_friction:8.5f} "
              f"{r.friction_error:+7.1%} {r.half_plane_friction:8.5f} | {r.fe_contact_fraction:7.4f} "
              f"{r.layer_contact_fraction:7.4f} {r.contact_error:+7.1%} {r.half_plane_contact_fraction:7.4f} | "
              f"{r.pressure_error:+8.1%} | {r.audit}; {r.steps} steps {r.wall_time:.0f} s")


def print_cylinder(rows, *, header=True):
    if header:
        print(f"{'ratio':>5} {'zeta':>7} | {'FE muR/a0':>9} {'layer':>8} {'half-pl':>8} {'FE err':>7} {'geom':>7} | "
              f"{'FE 2a/a0':>8} {'layer':>7} {'half-pl':>7} | {'load err':>8} | audit")
    for r in rows:
        print(f"{r.ratio:5.0f} {r.zeta:7.4f} | {r.fe_friction:9.5f} {r.layer_friction:8.5f} {r.half_plane_friction:8.5f} "
              f"{r.friction_error:+7.1%} {r.geometry_error:+7.1%} | {r.fe_contact:8.4f} {r.layer_contact:7.4f} "
              f"{r.half_plane_contact:7.4f} | {r.pressure_error:+8.1%} | {r.audit}; {r.steps} steps {r.wall_time:.0f} s")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--quick", action="store_true", help="two sinusoid points and one cylinder point")
    parser.add_argument("--part", choices=["all", "reference", "sinusoid", "cylinder"], default="all")
    parser.add_argument("--cylinder-block", choices=sorted(CYLINDER_BLOCKS), default="coarse")
    parser.add_argument("--ratio", type=float, default=None, help="only this E_glassy / E_relaxed")
    args = parser.parse_args(argv)
    print(f"commit {commit()}, device {args.device}")
    start = time.perf_counter()
    if args.part in ("all", "reference") and not args.quick:
        hunter_table()
    if args.part in ("all", "sinusoid"):
        cases = [(3.0, f, 1.0) for f in (0.25, 0.5)] if args.quick else [
            (ratio, f, w) for ratio in (3.0, 10.0) for f in (0.25, 0.5) for w in (0.1, 0.3, 1.0, 3.0)
            if args.ratio in (None, ratio)]
        for i, case in enumerate(cases):
            print_sinusoid([sinusoid_case(*case, device=args.device)], header=i == 0)
            sys.stdout.flush()
    if args.part in ("all", "cylinder"):
        cases = [(10.0, 0.1)] if args.quick else [c for c in CYLINDER_POINTS if args.ratio in (None, c[0])]
        elements, period, thickness = CYLINDER_BLOCKS[args.cylinder_block]
        print(f"cylinder block: {elements} elements per a0, period {period:.0f} a0, thickness {thickness:.0f} a0")
        for i, case in enumerate(cases):
            row = cylinder_case(*case, elements_per_half_width=elements, period_half_widths=period,
                                thickness_half_widths=thickness, device=args.device)
            print_cylinder([row], header=i == 0)
            sys.stdout.flush()
    print(f"total {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
