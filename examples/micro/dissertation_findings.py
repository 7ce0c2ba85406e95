"""The dissertation's chapter-3 findings, computed with the micro model (findings, not gates).

    python examples/micro/dissertation_findings.py [--element-um 20] [--workers 2] [--quick]

1. COF_hyst of the rubber shoe on the low, medium and high roughness floors (Table 3-1) at 160 kPa
   and 0.1 m/s: does it rise with floor roughness?
2. A_c/F_N at 0.1 and 1 m/s for the rubber shoe on floor-medium: does it fall with speed?
3. COF_micro(p) over the default 16 pressures, rubber on floor-medium: does it fall with pressure
   and fit Eq. 4-7 with R^2 >= 0.9?
4. With --mesh-convergence 20,10,5: COF_hyst and A_c/F_N of case 1 (floor-medium) at each contact
   element size (um), the last change against the 3 % the issue asks, with the energy account of
   each. --tip-radius-um R rounds every peak and valley of both sawtooth surfaces with arcs of
   radius R; --material lossy swaps the seed rubber for a standard linear solid whose loss peak sits
   at the asperity frequency (G_0 2.6 MPa, G_inf 0.65 MPa, gamma 5000 1/s: a verification material,
   not a measured one), to see the kernel converge where there is real hysteresis.
Each line also prints the energy account: where the work done by the moving top goes.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from shoetrib.results.reader import open_results
from shoetrib.runner.study import RunFailures, run_study


MATERIALS = {"rubber": {"preset": "rubber"},
             "lossy": {"law": "standard-linear-solid", "g0_mpa": 2.6, "ginf_mpa": 0.65, "gamma_per_s": 5000.0}}


def study(name: str, *, floor: str, element_um: float, speed: float, pressures=None, tip_radius_um: float = 0.0,
          material: str = "rubber") -> dict:
    loading = {"speed_m_s": speed}
    if pressures is not None:
        loading["pressures_kpa"] = pressures
    # The dissertation's sharp tips by default (tip_radius_um 0; the presets' own default is 2.5 um).
    # No mesh resolves a sharp tip, nor these meshes a 2.5 um one, so the runs are allowed unresolved and
    # flagged (surface_resolved = 0 in each run); `shoetrib.micro.resolution` says what a mesh needs.
    rounding = {"tip_radius_um": tip_radius_um, "allow_unresolved": True}
    return {"study": {"kind": "micro-sweep", "name": name}, "material": MATERIALS[material],
            "shoe_surface": {"preset": "shoe-rubber", **rounding}, "floor_surface": {"preset": floor, **rounding},
            "loading": loading, "block": {"contact_element_um": element_um}}


def energy_line(run) -> dict:
    work = run.scalar("energy_external_work")
    return {name: round(run.scalar(f"energy_{name}") / work, 4) for name in
            ("viscous_dissipation", "bulk_viscous_dissipation", "hourglass_energy", "free_energy", "kinetic_energy",
             "contact_discretisation_loss")}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--element-um", type=float, default=20.0)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="coarse mesh and two pressures (a smoke run)")
    parser.add_argument("--output", default=None, help="folder for the results files")
    parser.add_argument("--mesh-convergence", default="", help="comma-separated contact element sizes (um): "
                        "run only the mesh-convergence check of case 1")
    parser.add_argument("--tip-radius-um", type=float, default=0.0,
                        help="round the sawtooth peaks and valleys of shoe and floor (mesh convergence only)")
    parser.add_argument("--material", choices=sorted(MATERIALS), default="rubber", help="mesh convergence only")
    args = parser.parse_args(argv)
    element = 60.0 if args.quick else args.element_um
    pressures = [100.0, 400.0] if args.quick else None
    folder = Path(args.output or tempfile.mkdtemp(prefix="shoetrib-findings-"))
    findings: dict = {}

    def run(config):
        path = folder / f"{config['study']['name']}.h5"
        try:
            run_study(config, output=path, overwrite=True, workers=args.workers)
        except RunFailures as failures:  # e.g. elements inverting at pressures far above G_0
            findings.setdefault("failed_runs", []).extend(
                {"study": config["study"]["name"], "pressure_kpa": f.task.run_config["loading"]["pressure_kpa"],
                 "error": str(f.error).split(";")[0]} for f in failures.failures)
        return open_results(path)

    if args.mesh_convergence:
        convergence = []
        for size in (float(v) for v in args.mesh_convergence.split(",")):
            sample = run(study(f"mesh-{size:g}um", floor="floor-medium", element_um=size, speed=0.1,
                               pressures=[160.0], tip_radius_um=args.tip_radius_um,
                               material=args.material)).runs[0]
            convergence.append({"element_um": size, "cof_hysteresis": sample.scalar("cof_hysteresis"),
                                "contact_area_per_normal_force_mm2_n":
                                    sample.scalar("contact_area_per_normal_force") * 1e6,
                                "kinetic_to_internal_ratio": sample.scalar("kinetic_to_internal_ratio"),
                                "energy_closure_error": sample.scalar("energy_closure_error"),
                                "surface_resolved": bool(sample.scalar("surface_resolved")),
                                "energy_fractions": energy_line(sample)})
        if len(convergence) > 1:
            last, previous = convergence[-1], convergence[-2]
            findings["last_change"] = {key: abs(last[key] / previous[key] - 1.0) for key in
                                       ("cof_hysteresis", "contact_area_per_normal_force_mm2_n")}
        findings["mesh_convergence"] = convergence
        print(json.dumps(findings, indent=2))
        return findings

    findings["element_um"] = element
    roughness = {}
    for floor in ("floor-low", "floor-medium", "floor-high"):
        result = run(study(f"roughness-{floor}", floor=floor, element_um=element, speed=0.1, pressures=[160.0]))
        sample = result.runs[0]
        roughness[floor] = {"cof_hysteresis": sample.scalar("cof_hysteresis"),
                            "contact_area_per_normal_force_mm2_n": sample.scalar("contact_area_per_normal_force") * 1e6,
                            "energy_fractions": energy_line(sample)}
    findings["floor_roughness"] = roughness
    speeds = {}
    for speed in (0.1, 1.0):
        result = run(study(f"speed-{speed}", floor="floor-medium", element_um=element, speed=speed, pressures=[160.0]))
        sample = result.runs[0]
        speeds[str(speed)] = {"cof_hysteresis": sample.scalar("cof_hysteresis"),
                              "contact_area_per_normal_force_mm2_n": sample.scalar("contact_area_per_normal_force") * 1e6}
    findings["speed"] = speeds
    sweep = run(study("pressure-sweep", floor="floor-medium", element_um=element, speed=0.1, pressures=pressures))
    from shoetrib.studies.micro_sweep import summarize

    summary = summarize(sweep.runs, None)  # over the pressures that completed
    findings["pressure_sweep"] = {
        "pressure_kpa": [round(p / 1e3, 1) for p in summary.fields["mean_pressure"].value],
        "cof_hysteresis": [round(c, 4) for c in summary.fields["cof_hysteresis"].value],
        "fit": {name: q.value for name, q in summary.fits["cof_micro"].parameters.items()}
        if "cof_micro" in summary.fits else None,
    }
    print(json.dumps(findings, indent=2))
    return findings


if __name__ == "__main__":
    main()
