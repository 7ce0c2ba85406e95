"""Persson's theory against the 2-D FE micro model on a self-affine floor the mesh resolves in full.

Run from the repository root:
    python examples/mechanisms/persson_against_fe.py [--workers 2] [--element-um 2] [--quick]

The floor: an isotropic self-affine realisation (H 0.8, 100 um roll-off down to a short cutoff of
10 elements unless given, rms height 1 um, seed 1), so the micro mesh carries every wavelength and
filters nothing (with --floor-short-cutoff-um and a smaller element, the same floor on a finer mesh); the compound: the tread-like family (20 C). Persson's line form (the form a plane-strain
model slides on) uses the same realisation's own profile (`spectrum_source = "samples"`) and the
full broadband series; the FE runs use the band-cut series (its error is stored with each run).
The FE block is one floor period long and tall, with the quickstart's settings (averaging one
creep time after sliding starts, mass scaled to Mach 0.05, hourglass stiffness on the modulus at the
run's duration).

Prints, at 3 pressures x 3 speeds, the FE COF_hyst, Persson's mu and their ratio, and the FE runs'
numerical share; the issue's criterion is agreement within 30 %. Writes OUTPUT/persson_against_fe.json.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

PRESSURES_KPA = (100.0, 300.0, 1000.0)
SPEEDS_M_S = (0.03, 0.3, 3.0)


def floor_table(short_cutoff_um: float) -> dict:
    return {"surface": "self-affine", "rms_height_um": 1.0, "hurst": 0.8, "long_cutoff_um": 100.0,
            "short_cutoff_um": short_cutoff_um, "seed": 1}


def fe_sweep(speed: float, element_um: float, short_cutoff_um: float, pressures, output: Path, workers: int) -> list:
    from shoetrib.results.reader import open_results
    from shoetrib.runner.study import run_study

    config = {"study": {"kind": "micro-sweep", "name": "persson-against-fe"},
              "material": {"preset": "tread-like"}, "shoe_surface": {"surface": "flat"},
              "floor_surface": floor_table(short_cutoff_um),
              "loading": {"pressures_kpa": list(pressures), "speed_m_s": speed, "steady_skip_creep_times": 1.0},
              "block": {"contact_element_um": element_um, "length_um": 100.0, "height_um": 100.0},
              "solver": {"mass_scaling_mach": 0.05, "hourglass_modulus": "run-duration"}}
    result = run_study(config, output=output, overwrite=True, workers=workers if workers > 1 else None)
    runs = sorted(open_results(result.path).runs, key=lambda run: run.config["loading"]["pressure_kpa"])
    return [(run.scalar("cof_hysteresis"), run.scalar("audit_non_material"),
             "floor_surface_cutoff_wavenumber" in run.scalars) for run in runs]


def persson_mu(short_cutoff_um: float, pressures, speed: float) -> np.ndarray:
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.plugins.mechanisms.persson import MechanismPersson
    from shoetrib.studies import micro_sweep

    registry = PluginRegistry.default()

    def build(spec, table, where):
        resolved = resolve_plugin_table(spec, table, where, registry, base_dir=Path("."))
        return build_plugin(registry, spec.kind, spec.selector, resolved, where=where)

    material = build(micro_sweep.MATERIAL, {"preset": "tread-like"}, "material")
    floor = build(micro_sweep.FLOOR_SURFACE, floor_table(short_cutoff_um), "floor_surface")
    persson = MechanismPersson(gamma=0.5, form="line", spectrum_source="samples").bind_study(
        material, floor, temperature_c=20.0)
    return persson.friction(np.asarray(pressures) * 1e3, speed).friction_coefficient


def main(argv=None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--element-um", type=float, default=2.0)
    parser.add_argument("--floor-short-cutoff-um", type=float, default=None,
                        help="the floor's short cutoff (default: 10 elements, the shortest the mesh resolves)")
    parser.add_argument("--speeds-m-s", type=float, nargs="+", default=list(SPEEDS_M_S))
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="300 kPa at 0.3 m/s only")
    parser.add_argument("--output", default="shoetrib-results/persson-against-fe")
    args = parser.parse_args(argv)
    pressures, speeds = ((300.0,), (0.3,)) if args.quick else (PRESSURES_KPA, args.speeds_m_s)
    short_cutoff = args.floor_short_cutoff_um or 10.0 * args.element_um
    output = Path(args.output)
    output.mkdir(parents=True, exist_ok=True)
    rows = []
    for speed in speeds:
        fe = fe_sweep(speed, args.element_um, short_cutoff, pressures, output / f"fe-{speed:g}.h5", args.workers)
        mu = persson_mu(short_cutoff, pressures, speed)
        for pressure, (cof, share, filtered), persson in zip(pressures, fe, mu):
            rows.append({"pressure_kpa": pressure, "speed_m_s": speed, "fe_cof": cof, "persson_mu": float(persson),
                         "ratio": cof / float(persson), "fe_non_material_share": share, "fe_floor_filtered": filtered})
    print(f"\nelement {args.element_um:g} um, floor 100 um to {short_cutoff:g} um (10 elements: {10 * args.element_um:g} um)")
    print("| p (kPa) | v (m/s) | FE COF_hyst | Persson mu (line) | FE / Persson | FE non-material share |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        print(f"| {row['pressure_kpa']:g} | {row['speed_m_s']:g} | {row['fe_cof']:.4f} | {row['persson_mu']:.4f} "
              f"| {row['ratio']:.2f} | {row['fe_non_material_share']:.2%} |")
    (output / "persson_against_fe.json").write_text(json.dumps(rows, indent=1))
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
