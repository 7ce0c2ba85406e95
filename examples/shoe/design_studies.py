"""The dissertation's design studies, run and read back: do its trends come out of the physics?

    python examples/shoe/design_studies.py [--output DIR] [--workers N] [--only NAME,...]
                                           [--micro-solver KEY=VALUE ...] [--broadband]

Runs the whole-shoe studies of this folder (hardness, load x angle for a flat and a beveled heel,
texture on and off on vinyl and on two floors, speed x viscosity), all into one results folder so they share
its cache of micro sweeps and heel contacts, then prints each trend beside the dissertation's
statement and writes them to DIR/design-trends.json. Nothing here is tuned: a trend that does not
appear is printed as such. `--micro-solver 'contact_rule="nodes"'` runs every study's micro
sweeps with that solver setting (here: nodes-only contact), to see which trends hang on it; use a
separate --output folder for each setting.

`--broadband` runs the same studies from `broadband/`: the outsoles get a high-frequency branch (an
assumption each file states), the floor's rounded sawtooth tips are resolved by the micro mesh, and
the micro block and solver take the quickstart's settings, so the hysteresis is the material's loss
rather than numerical damping. Each study's trend then also gives the COF's terms, the numerical
share of its hysteresis, the heel's contact area and mean pressure, and each micro sweep's COF_micro
and A_c/F_N per pressure. The broadband texture-and-floor study is two files (texture_vinyl and
texture_ceramic: ceramic needs its own micro mesh), read together.
"""

from __future__ import annotations

import argparse
import json
import tomllib
from pathlib import Path

import numpy as np

from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study

HERE = Path(__file__).resolve().parent
BROADBAND = HERE / "broadband"
STUDIES = ("hardness", "load_angle_flat_vs_beveled", "texture_vinyl", "texture_and_floor", "speed_viscosity")
# The files each study runs from broadband/ (the seed-material studies: one file of the study's own name).
BROADBAND_FILES = {name: (name,) for name in STUDIES} | {"texture_and_floor": ("texture_vinyl", "texture_ceramic")}


def study_files(name: str, *, broadband: bool = False) -> list[Path]:
    """The TOML files a design study runs (two for the broadband texture-and-floor study)."""
    if not broadband:
        return [HERE / f"{name}.toml"]
    return [BROADBAND / f"{stem}.toml" for stem in BROADBAND_FILES[name]]


def study_configs(name: str, *, broadband: bool = False, micro_solver: dict | None = None) -> list[dict | Path]:
    """What run_study gets for each of the study's files: the file, or its tables with [micro_solver] merged."""
    configs = []
    for path in study_files(name, broadband=broadband):
        if micro_solver:
            study = tomllib.loads(path.read_text())
            study["micro_solver"] = {**study.get("micro_solver", {}), **micro_solver}
            configs.append(study)
        else:
            configs.append(path)
    return configs


def _runs(path: Path, **selected):
    """Runs whose swept values include `selected` (dotted keys written with __ for .)."""
    wanted = {key.replace("__", "."): value for key, value in selected.items()}
    return [run for run in open_results(path).runs
            if all(run.config["sweep"].get(k) == v for k, v in wanted.items())]


def _cof(run) -> float:
    return run.scalar("cof")


def breakdown(run) -> dict:
    """A run's COF by term (the stored cof_<term> scalars: the friction work per unit of normal force and
    sliding distance each mechanism takes), the numerical share of its hysteresis, and its heel contact."""
    out = {"cof": _cof(run), "terms": {key[4:]: run.scalar(key) for key in sorted(run.scalars)
                                       if key.startswith("cof_")}}
    for key in ("hysteresis_numerical_share", "hysteresis_total_numerical_share", "micro_runs_not_physical",
                "micro_runs_audited", "micro_surface_resolved", "load_share_outside_micro_pressures",
                "solid_load_fraction"):
        if key in run.scalars:
            out[key] = run.scalar(key)
    out["contact_area_cm2"] = run.scalar("nominal_contact_area") * 1e4
    out["mean_pressure_kpa"] = run.scalar("mean_pressure") / 1e3
    return out


def micro_sweeps(folder: Path) -> dict:
    """Every micro sweep in the results folder's cache: per pressure COF_micro, A_c/F_N, the audit's
    non-material share of the dissipation and `physical`, with the sweep's material, floor and speed."""
    sweeps = {}
    for path in sorted((folder / "cache").glob("micro-*.h5")):
        results = open_results(path)
        if not results.runs:
            continue
        config = results.runs[0].config
        sweeps[path.stem] = {
            "material": {k: v for k, v in config["material"].items() if k != "_origin"},
            "floor_surface": {k: v for k, v in config["floor_surface"].items() if k != "_origin"},
            "speed_m_s": config["loading"]["speed_m_s"],
            "contact_element_um": config["block"]["contact_element_um"],
            "points": [{"pressure_kpa": run.scalar("target_pressure") / 1e3,
                        "cof_hysteresis": run.scalar("cof_hysteresis"),
                        "contact_area_per_normal_force_mm2_n": run.scalar("contact_area_per_normal_force") * 1e6,
                        "audit_non_material": run.scalar("audit_non_material"),
                        "physical": bool(run.scalar("physical"))}
                       for run in sorted(results.runs, key=lambda r: r.scalar("target_pressure"))]}
    return sweeps


def _hardness_name(swept: dict) -> str:
    """Table 5-1's name of a hardness run: its preset, or for an inline material (the broadband study's
    seed with a branch) the preset whose long-term modulus G_inf it carries."""
    if "material.preset" in swept:
        return swept["material.preset"]
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind, PresetKind

    registry = PluginRegistry.default()
    long_term = swept["material"]["long_term_shear_modulus_mpa"]
    for name in ("hardness-high", "hardness-medium", "hardness-low"):
        values = registry.get(PluginKind.PRESET, name, preset_kind=PresetKind.MATERIAL).values
        if abs(values["ginf_mpa"] - long_term) <= 1e-9 * values["ginf_mpa"]:
            return name
    raise ValueError(f"no Table 5-1 outsole has G_inf = {long_term} MPa")


def hardness(path: Path) -> dict:
    rows = {_hardness_name(run.config["sweep"]): breakdown(run) for run in open_results(path).runs}
    order = ["hardness-high", "hardness-medium", "hardness-low"]
    cof = [rows[name]["cof"] for name in order]
    return {"values": rows, "softer_raises_cof": bool(cof[0] < cof[1] < cof[2]),
            "softer_raises_area": bool(rows[order[0]]["contact_area_cm2"] < rows[order[1]]["contact_area_cm2"]
                                       < rows[order[2]]["contact_area_cm2"]),
            "dissertation": "softer: larger area, lower pressure, higher COF (about 0.2; robot 0.15-0.2)"}


def load_and_angle(path: Path) -> dict:
    results = open_results(path)
    summary = results.summary
    out = {"heels": {}}
    for radius, heel in ((0.0, "flat"), (15.0, "beveled")):
        runs = _runs(path, geometry__bevel_radius_mm=radius)
        table = {(r.config["gait"]["normal_force_n"], r.config["gait"]["angle_deg"]): _cof(r) for r in runs}
        contact = {f"{r.config['gait']['normal_force_n']:g} N, {r.config['gait']['angle_deg']:g} deg": breakdown(r)
                   for r in sorted(runs, key=lambda r: (r.config["gait"]["normal_force_n"], r.config["gait"]["angle_deg"]))}
        loads = sorted({f for f, _ in table})
        angles = sorted({a for _, a in table})
        lambdas = {}
        for name, fit in summary.fits.items():
            if not name.startswith("cof_load_"):
                continue
            group = json.loads(fit["model"].split(" with ", 1)[1])  # the group's other swept values
            if group["geometry.bevel_radius_mm"] == radius:
                lambdas[group["gait.angle_deg"]] = {"lambda_per_n": fit["lambda"][0], "standard_error": fit["lambda_standard_error"][0],
                                  "r_squared": fit["r_squared"][0]}
        falls_with_load = [table[(loads[0], a)] > table[(loads[-1], a)] for a in angles]
        falls_with_angle = [table[(f, angles[0])] > table[(f, angles[-1])] for f in loads]
        out["heels"][heel] = {
            "cof": {f"{f:g} N, {a:g} deg": c for (f, a), c in sorted(table.items())},
            "load_drop_percent": {f"{a:g} deg": 100 * (1 - table[(loads[-1], a)] / table[(loads[0], a)]) for a in angles},
            "angle_drop_percent": {f"{f:g} N": 100 * (1 - table[(f, angles[-1])] / table[(f, angles[0])]) for f in loads},
            "falls_with_load_at_every_angle": bool(all(falls_with_load)),
            "falls_with_angle_at_every_load": bool(all(falls_with_angle)),
            "eq_5_2_lambda": lambdas,
            "breakdown": contact,
        }
    flat, beveled = out["heels"]["flat"]["eq_5_2_lambda"], out["heels"]["beveled"]["eq_5_2_lambda"]
    seven = 7.0
    if seven in flat and seven in beveled:
        out["beveled_more_load_sensitive_at_7_deg"] = bool(beveled[seven]["lambda_per_n"] > flat[seven]["lambda_per_n"])
    out["dissertation"] = ("COF falls with load (flat 1-30 %, beveled 7-39 %) and with angle (flat 13-34 %, beveled "
                           "5-18 %); Table 5-3 lambda flat 0.0035-0.0044, beveled 0.0045-0.0054 1/N")
    return out


def texture_vinyl(path: Path) -> dict:
    runs = {r.config["sweep"]["geometry.texture"]: r for r in open_results(path).runs}
    return {"cof": {f"texture {'on' if t else 'off'}": _cof(r) for t, r in runs.items()},
            "breakdown": {f"texture {'on' if t else 'off'}": breakdown(r) for t, r in runs.items()},
            "contact_area_cm2": {f"texture {'on' if t else 'off'}": r.scalar("nominal_contact_area") * 1e4
                                 for t, r in runs.items()},
            "load_share_outside_micro_pressures": {f"texture {'on' if t else 'off'}":
                                                   r.scalar("load_share_outside_micro_pressures") for t, r in runs.items()},
            "texture_off_raises_cof": bool(_cof(runs[False]) > _cof(runs[True])),
            "dissertation": "S6 0.14 on vinyl, S6' without texture 0.16"}


def texture_and_floor(*paths: Path) -> dict:
    """One file with the floor swept (the seed-material study), or one file per floor (the broadband
    study's texture_vinyl and texture_ceramic, each floor named in its file)."""
    runs = {}
    for path in paths:
        for r in open_results(path).runs:
            floor = r.config["sweep"].get("floor_surface.preset") or ("ceramic" if "ceramic" in path.stem else "vinyl")
            runs[(r.config["sweep"]["geometry.texture"], floor)] = r
    table = {key: _cof(r) for key, r in runs.items()}
    return {"cof": {f"texture {'on' if t else 'off'}, {floor}": c for (t, floor), c in sorted(table.items())},
            "breakdown": {f"texture {'on' if t else 'off'}, {floor}": breakdown(r) for (t, floor), r in sorted(runs.items())},
            "texture_off_raises_cof": {floor: bool(table[(False, floor)] > table[(True, floor)])
                                       for floor in ("vinyl", "ceramic")},
            "ceramic_above_vinyl": {f"texture {'on' if t else 'off'}": bool(table[(t, "ceramic")] > table[(t, "vinyl")])
                                    for t in (True, False)},
            "dissertation": "S6 0.14 / 0.19 (vinyl / ceramic), S6' without texture 0.16 / 0.21"}


def speed_and_viscosity(path: Path) -> dict:
    out = {}
    for depth, heel in ((0.0, "untreaded"), (3.0, "treaded")):
        runs = _runs(path, geometry__groove_depth_mm=depth)
        cof = {(r.config["gait"]["speed_m_s"], r.scalar("viscosity")): _cof(r) for r in runs}
        solid = {(r.config["gait"]["speed_m_s"], r.scalar("viscosity")): r.scalar("solid_load_fraction") for r in runs}
        speeds = sorted({s for s, _ in cof})
        viscosities = sorted({v for _, v in cof})
        out[heel] = {
            "cof": {f"{s:g} m/s, {v:g} Pa s": c for (s, v), c in sorted(cof.items())},
            "solid_load_fraction": {f"{s:g} m/s, {v:g} Pa s": c for (s, v), c in sorted(solid.items())},
            "falls_with_speed_at_top_viscosity": bool(cof[(speeds[0], viscosities[-1])] > cof[(speeds[-1], viscosities[-1])]),
            "falls_with_viscosity_at_top_speed": bool(cof[(speeds[-1], viscosities[0])] > cof[(speeds[-1], viscosities[-1])]),
            "largest_drop_percent": 100 * (1 - min(cof.values()) / max(cof.values())),
            "lowest_solid_load_fraction": float(min(solid.values())),
            "breakdown": {f"{r.config['gait']['speed_m_s']:g} m/s, {r.scalar('viscosity'):g} Pa s": breakdown(r)
                          for r in sorted(runs, key=lambda r: (r.config["gait"]["speed_m_s"], r.scalar("viscosity")))},
        }
    out["dissertation"] = ("Eq. 7-2: a hydrodynamic wedge lowers COF with speed and viscosity; measured COF fell with "
                           "speed while the hysteresis-only model barely changed (ch. 3-4)")
    return out


READERS = {"hardness": hardness, "load_angle_flat_vs_beveled": load_and_angle, "texture_vinyl": texture_vinyl,
           "texture_and_floor": texture_and_floor, "speed_viscosity": speed_and_viscosity}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", default="shoetrib-results/design", help="results folder (shared cache)")
    parser.add_argument("--workers", type=int, default=None, help="local Dask workers per study")
    parser.add_argument("--only", default=",".join(STUDIES), help="comma-separated subset of " + ", ".join(STUDIES))
    parser.add_argument("--micro-solver", action="append", default=[], metavar="KEY=VALUE",
                        help="a [micro_solver] setting for every study, as TOML (e.g. 'contact_rule=\"nodes\"')")
    parser.add_argument("--broadband", action="store_true",
                        help="run the broadband-material studies of broadband/ (resolved floors, audited micro runs)")
    args = parser.parse_args(argv)
    micro_solver = tomllib.loads("\n".join(args.micro_solver))
    folder = Path(args.output)
    trends = {}
    for name in args.only.split(","):
        files = study_files(name, broadband=args.broadband)
        paths = [run_study(config, output=folder / f"{path.stem}.h5", resume=True, workers=args.workers).path
                 for path, config in zip(files, study_configs(name, broadband=args.broadband, micro_solver=micro_solver))]
        trends[name] = READERS[name](*paths)
        print(f"== {name}\n{json.dumps(trends[name], indent=2, default=float)}", flush=True)
    if args.broadband:
        trends["micro_sweeps"] = micro_sweeps(folder)
    (folder / "design-trends.json").write_text(json.dumps(trends, indent=2, default=float))
    return trends


if __name__ == "__main__":
    main()
