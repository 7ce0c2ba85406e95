"""Mesh convergence and numerical sensitivity of the micro hysteresis on resolved sawtooth floors.

Run from the repository root:
    python examples/micro/hysteresis_convergence.py [--floors vinyl ceramic] [--levels 3] [--workers 2]
    python examples/micro/hysteresis_convergence.py --quick          # one case, two meshes (the CI case)

The case: the tread-like broadband compound (20 C), a flat rubber block, on the vinyl and ceramic
sawtooth floors with the default 2.5 um tip radius, at 50, 300 and 1000 kPa and 0.1 and 1 m/s. The
block is one floor period long (periodic) and one period tall, graded from the contact element up;
the averaging starts one creep time of the band-cut compound after sliding starts; the mass is scaled
so that v is 5 % of the long-term shear wave speed (inertia enters at 0.25 %); the hourglass stiffness
scales on the compound's modulus at the run's duration.

Level 0 is the largest element the resolution check accepts on that floor (5 elements per tip arc,
at every pressure of the table), times 0.98; each level halves it. For each case the table gives
COF_hyst and A_c/F_N at every level and their change at the last refinement (the issue's criterion:
less than 3 %), and every run's non-material share of the window's friction work. With
--sensitivity, the level-0 runs are repeated with the hourglass coefficient x0.5 and x2 and the bulk
viscosity off and x2, and the table gives COF_hyst's change against the default (criterion: 3 %).

Writes OUTPUT/convergence.json and prints the tables as markdown.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

FLOORS = ("vinyl", "ceramic")
PRESSURES_KPA = (50.0, 300.0, 1000.0)
SPEEDS_M_S = (0.1, 1.0)
SENSITIVITY = {"hourglass x0.5": {"hourglass_coefficient": 0.5}, "hourglass x2": {"hourglass_coefficient": 2.0},
               "bulk viscosity off": {"bulk_viscosity": False},
               "bulk viscosity x2": {"bulk_viscosity_linear": 0.12, "bulk_viscosity_quadratic": 3.0}}


def largest_resolving_element_um(floor: str, pressures_kpa) -> float:
    """um: the largest contact element the resolution check accepts on `floor` at every pressure."""
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.studies import micro_sweep
    from shoetrib.studies.micro_block_surfaces import surface_reports

    registry = PluginRegistry.default()
    built = {}
    for name, spec, table in (("material", micro_sweep.MATERIAL, {"preset": "tread-like"}),
                              ("shoe", micro_sweep.SHOE_SURFACE, {"surface": "flat"}),
                              ("floor", micro_sweep.FLOOR_SURFACE, {"preset": floor})):
        resolved = resolve_plugin_table(spec, table, name, registry, base_dir=Path("."))
        built[name] = build_plugin(registry, spec.kind, spec.selector, resolved, where=name)
    trial_um = 100.0
    required = []
    for pressure in pressures_kpa:
        config = {"block": {"contact_element_um": trial_um}, "loading": {"pressure_kpa": pressure}}
        for report in surface_reports(config, built["material"], built["shoe"], built["floor"]):
            required.append(report.required_element_m * 1e6)
    return min(required)


def case_config(floor: str, speed: float, pressures_kpa, element_um: float, period_um: float,
                solver: dict | None = None) -> dict:
    return {
        "study": {"kind": "micro-sweep", "name": f"convergence-{floor}"},
        "material": {"preset": "tread-like"},
        "shoe_surface": {"surface": "flat"},
        "floor_surface": {"preset": floor},
        "loading": {"pressures_kpa": list(pressures_kpa), "speed_m_s": speed, "steady_skip_creep_times": 1.0},
        "block": {"contact_element_um": element_um, "length_um": period_um, "height_um": period_um},
        "solver": {"mass_scaling_mach": 0.05, "hourglass_modulus": "run-duration", **(solver or {})},
    }


def sawtooth_period_um(floor: str) -> float:
    """um: the floor preset's period (the sawtooth's wavelength)."""
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.studies import micro_sweep

    registry = PluginRegistry.default()
    resolved = resolve_plugin_table(micro_sweep.FLOOR_SURFACE, {"preset": floor}, "floor_surface", registry,
                                    base_dir=Path("."))
    return build_plugin(registry, micro_sweep.FLOOR_SURFACE.kind, "surface", resolved,
                        where="floor_surface").period_m * 1e6


def run_sweep(config: dict, output: Path, workers: int) -> list[dict]:
    from shoetrib.results.reader import open_results
    from shoetrib.runner.study import run_study

    started = time.perf_counter()
    result = run_study(config, output=output, overwrite=True, workers=workers if workers > 1 else None)
    wall = time.perf_counter() - started
    rows = []
    for run in open_results(result.path).runs:
        rows.append({"pressure_kpa": run.config["loading"]["pressure_kpa"],
                     "cof": run.scalar("cof_hysteresis"),
                     "area_per_force_m2_n": run.scalar("contact_area_per_normal_force"),
                     "non_material_share": run.scalar("audit_non_material"),
                     "physical": bool(run.scalar("physical")) if "physical" in run.scalars else None,
                     "steps": run.scalar("step_count"), "sweep_wall_s": wall})
    return sorted(rows, key=lambda row: row["pressure_kpa"])


def change(finer: float, coarser: float) -> float:
    return finer / coarser - 1.0


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--floors", nargs="+", default=list(FLOORS))
    parser.add_argument("--pressures-kpa", nargs="+", type=float, default=list(PRESSURES_KPA))
    parser.add_argument("--speeds-m-s", nargs="+", type=float, default=list(SPEEDS_M_S))
    parser.add_argument("--levels", type=int, default=3)
    parser.add_argument("--sensitivity", action="store_true")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="vinyl, 300 kPa, 0.1 m/s, two meshes")
    parser.add_argument("--output", default="shoetrib-results/hysteresis-convergence")
    args = parser.parse_args(argv)
    if args.quick:
        args.floors, args.pressures_kpa, args.speeds_m_s, args.levels = ["vinyl"], [300.0], [0.1], 2
    output = Path(args.output)
    output.mkdir(parents=True, exist_ok=True)
    table = {"cases": [], "sensitivity": []}
    for floor in args.floors:
        period = sawtooth_period_um(floor)
        base_element = 0.98 * largest_resolving_element_um(floor, args.pressures_kpa)
        for speed in args.speeds_m_s:
            levels = []
            for level in range(args.levels):
                element = base_element / 2 ** level
                rows = run_sweep(case_config(floor, speed, args.pressures_kpa, element, period),
                                 output / f"{floor}-{speed:g}-L{level}.h5", args.workers)
                levels.append({"element_um": element, "rows": rows})
                print(f"{floor} {speed:g} m/s, {element:.3f} um: "
                      + ", ".join(f"{r['pressure_kpa']:g} kPa COF {r['cof']:.4f} A/F {r['area_per_force_m2_n']:.3e}"
                                  for r in rows), flush=True)
            table["cases"].append({"floor": floor, "period_um": period, "speed_m_s": speed, "levels": levels})
            if args.sensitivity:
                reference = levels[0]["rows"]
                for name, solver in SENSITIVITY.items():
                    rows = run_sweep(case_config(floor, speed, args.pressures_kpa, base_element, period, solver),
                                     output / f"{floor}-{speed:g}-{name.replace(' ', '-')}.h5", args.workers)
                    table["sensitivity"].append({"floor": floor, "speed_m_s": speed, "setting": name,
                                                 "element_um": base_element, "rows": rows,
                                                 "cof_change": [change(r["cof"], ref["cof"])
                                                                for r, ref in zip(rows, reference)]})
    (output / "convergence.json").write_text(json.dumps(table, indent=1))
    print_tables(table)
    return table


def print_tables(table: dict) -> None:
    print("\n| floor | v (m/s) | p (kPa) | elements (um) | COF_hyst | A_c/F_N (m^2/N) | last change COF / A_c/F_N "
          "| non-material share (max) |")
    print("|---|---|---|---|---|---|---|---|")
    for case in table["cases"]:
        levels = case["levels"]
        for i, pressure_row in enumerate(levels[0]["rows"]):
            rows = [level["rows"][i] for level in levels]
            cof = " / ".join(f"{r['cof']:.4f}" for r in rows)
            area = " / ".join(f"{r['area_per_force_m2_n']:.3e}" for r in rows)
            last = (f"{change(rows[-1]['cof'], rows[-2]['cof']):+.1%} / "
                    f"{change(rows[-1]['area_per_force_m2_n'], rows[-2]['area_per_force_m2_n']):+.1%}"
                    if len(rows) > 1 else "-")
            elements = " / ".join(f"{level['element_um']:.3f}" for level in levels)
            share = max(r["non_material_share"] for r in rows)
            print(f"| {case['floor']} | {case['speed_m_s']:g} | {pressure_row['pressure_kpa']:g} | {elements} | {cof} "
                  f"| {area} | {last} | {share:.2%} |")
    if table["sensitivity"]:
        print("\n| floor | v (m/s) | setting | COF_hyst change at each pressure |")
        print("|---|---|---|---|")
        for entry in table["sensitivity"]:
            changes = ", ".join(f"{r['pressure_kpa']:g} kPa {c:+.2%}" for r, c in zip(entry["rows"], entry["cof_change"]))
            print(f"| {entry['floor']} | {entry['speed_m_s']:g} | {entry['setting']} | {changes} |")


if __name__ == "__main__":
    main(sys.argv[1:])
