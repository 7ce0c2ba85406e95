"""Micro benchmarks: element-steps per second of the 2-D (and 3-D) kernels against the numpy step, and
the wall time of one dissertation-sized micro run and of a pressure sweep."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

# Three meshes spanning 10x in element count (and a 100x one for the cache-size trend).
MESH_CELLS_2D = ((32, 32), (64, 160), (128, 256))


def _material(name: str):
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.studies.micro_sweep import MATERIAL

    registry = PluginRegistry.default()
    table = {"preset": name} if name != "neo-hookean" else {"law": "elastic", "youngs_modulus_mpa": 5.0}
    resolved = resolve_plugin_table(MATERIAL, table, "material", registry, base_dir=Path("."))
    return build_plugin(registry, MATERIAL.kind, MATERIAL.selector, resolved, where="material")


# Hex meshes of cells^3 elements: 1 000, 3 375 and 10 648 (10x).
MESH_CELLS_3D = (10, 15, 22)


def kernel_throughput(*, device: str = "cpu") -> list[dict[str, Any]]:
    """Element-steps/s of the quad and hex kernels for an elastic (Neo-Hookean) and a 5-term Prony
    material, each next to the numpy step of its own element (quad or hex, Neo-Hookean) measured in
    the same run on the same mesh."""
    from shoetrib.micro.benchmark import element_throughput
    from shoetrib.solid3d.benchmark import hex_throughput

    records = []
    for material_name in ("neo-hookean", "neolite"):
        material = _material(material_name)
        for cells_x, cells_z in MESH_CELLS_2D:
            result = element_throughput(cells_x, cells_z, material, device=device)
            numpy_rate = result.numpy_element
            records.append({
                "kernel": f"quad2d-{material_name}",
                "device": device,
                "elements": result.element_count,
                "element_steps_per_s": result.warp_element,
                "element_steps_per_s_without_energy": result.warp_element_no_energy,
                "full_step_element_steps_per_s": result.warp_full_step,
                "numpy_element_steps_per_s": numpy_rate,
                "ratio": result.warp_element / numpy_rate if numpy_rate else None,
            })
    records += arm_cost(device=device)
    # The numpy hex step has no Maxwell arms: the Prony records are compared with the elastic step on the
    # same mesh (the arms are extra work the kernel does and the reference does not).
    numpy_rates = {cells: numpy_hex_throughput(cells, _material("neo-hookean")) for cells in MESH_CELLS_3D}
    for material_name in ("neo-hookean", "neolite"):
        material = _material(material_name)
        for cells in MESH_CELLS_3D:
            result = hex_throughput(cells, material, device=device)
            numpy_rate = numpy_rates[cells]
            records.append({
                "kernel": f"hex3d-{material_name}",
                "device": device,
                "elements": result.element_count,
                "element_steps_per_s": result.element_kernel,
                "full_step_element_steps_per_s": result.full_step,
                "numpy_element_steps_per_s": numpy_rate,
                "numpy_reference": "3-D hex Neo-Hookean step, same mesh",
                "ratio": result.element_kernel / numpy_rate,
            })
    return records


def numpy_hex_throughput(cells: int, material, *, steps: int = 10, repeats: int = 3) -> float:
    """Element-steps/s of the vectorised numpy hex step (shoetrib.solid3d.numpy_reference, float64, energies
    every step) on the cells^3 block of 1 mm cubes that `hex_throughput` times, under the same small
    compression plus a small random velocity; best of `repeats`."""
    import numpy as np

    from shoetrib.solid3d.floor import PlaneFloor
    from shoetrib.solid3d.mesh import structured_solid_mesh
    from shoetrib.solid3d.numpy_reference import HexElementArrays, hex_forces_neo_hookean
    from shoetrib.solid3d.solver import SolidSolver3D

    lines = np.arange(cells + 1) * 1e-3
    mesh = structured_solid_mesh(lines, lines, lines)
    solver = SolidSolver3D(mesh, material, PlaneFloor(np.array([0.0, 0.0, 1e-6]), np.array([0.0, 0.0, 1.0])))
    arrays = HexElementArrays.from_model(solver.model)
    displacement = np.zeros_like(mesh.node_positions)
    displacement[:, 2] = -1e-3 * mesh.node_positions[:, 2]
    velocity = np.random.default_rng(0).uniform(-1e-3, 1e-3, displacement.shape)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            hex_forces_neo_hookean(arrays, displacement, velocity, shear_modulus=material.long_term_shear_modulus,
                                   bulk_modulus=material.bulk_modulus,
                                   bulk_viscosity_linear=solver.element_parameters.bulk_viscosity_linear,
                                   bulk_viscosity_quadratic=solver.element_parameters.bulk_viscosity_quadratic)
        best = min(best, time.perf_counter() - start)
    return mesh.element_count * steps / best


ARM_COUNTS = (0, 1, 2, 4, 8)
ARM_COST_CELLS = (64, 160)


def _arms_material(count: int):
    """A Prony solid with `count` arms (1 MPa spread over them, times a decade apart) on G_inf = 1 MPa."""
    from shoetrib.materials.prony import MaterialProny

    return MaterialProny([1e6 / max(count, 1)] * count, [1e-2 * 10.0 ** -m for m in range(count)],
                         long_term_shear_modulus_pa=1e6)


def arm_cost(*, device: str = "cpu") -> list[dict[str, Any]]:
    """The 2-D quad kernel's cost per Maxwell arm: element-steps/s at 0, 1, 2, 4 and 8 arms in one run, and
    a straight-line fit of seconds per element-step against the arm count (its slope is the cost of one
    arm, its intercept the Neo-Hookean element); ratios are against the 0-arm rate of the same run."""
    import numpy as np

    from shoetrib.micro.benchmark import element_throughput

    records, with_energy, without_energy = [], [], []
    for count in ARM_COUNTS:
        result = element_throughput(*ARM_COST_CELLS, _arms_material(count), device=device)
        with_energy.append(result.warp_element)
        without_energy.append(result.warp_element_no_energy)
        records.append({"kernel": f"quad2d-{count}-arms", "device": device, "elements": result.element_count,
                        "arms": count, "element_steps_per_s": result.warp_element,
                        "element_steps_per_s_without_energy": result.warp_element_no_energy,
                        "full_step_element_steps_per_s": result.warp_full_step,
                        "ratio_to_0_arms": result.warp_element / with_energy[0],
                        "ratio_to_0_arms_without_energy": result.warp_element_no_energy / without_energy[0]})
    counts = np.array(ARM_COUNTS, dtype=float)
    slope, intercept = np.polyfit(counts, 1.0 / np.array(with_energy), 1)
    slope_plain, intercept_plain = np.polyfit(counts, 1.0 / np.array(without_energy), 1)
    records.append({"benchmark": "quad2d_cost_per_arm", "device": device, "elements": records[0]["elements"],
                    "ns_per_arm_element_step": 1e9 * slope, "ns_per_element_step_0_arms": 1e9 * intercept,
                    "ns_per_arm_element_step_without_energy": 1e9 * slope_plain,
                    "ns_per_element_step_0_arms_without_energy": 1e9 * intercept_plain,
                    "note": "energy every step (element_steps_per_s) and without energies (the other steps of a run)"})
    return records


DISSERTATION_RUN = {
    "study": {"kind": "micro-sweep", "name": "bench-micro"},
    "material": {"preset": "rubber"},
    # The dissertation's sharp tips, which no mesh resolves: allowed, and flagged in the results.
    "shoe_surface": {"preset": "shoe-rubber", "tip_radius_um": 0.0, "allow_unresolved": True},
    "floor_surface": {"preset": "floor-medium", "tip_radius_um": 0.0, "allow_unresolved": True},
    "loading": {"speed_m_s": 0.1, "pressures_kpa": [160.0]},
    "block": {"contact_element_um": 20.0},
}


def micro_run_times(*, device: str = "cpu", sweep: bool = True, workers: int = 2) -> list[dict[str, Any]]:
    """Wall time of one 2-D micro run at 160 kPa, and of the 16-pressure sweep on `workers` processes."""
    import tempfile

    from shoetrib.runner.study import run_study

    records = []
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        run_study(DISSERTATION_RUN, output=Path(folder) / "one.h5", device=device)
        records.append({"benchmark": "micro_run_2d", "device": device, "pressures": 1,
                        "wall_s": time.perf_counter() - start})
        if sweep:
            config = {**DISSERTATION_RUN, "loading": {"speed_m_s": 0.1}}  # the default 16 pressures
            start = time.perf_counter()
            run_study(config, output=Path(folder) / "sweep.h5", device=device, workers=workers)
            records.append({"benchmark": "micro_sweep_2d", "device": device, "pressures": 16,
                            "workers": workers, "wall_s": time.perf_counter() - start})
    return records


RESOLVED_PRESSURE_KPA = 300.0
RESOLVED_SWEEP_PRESSURES_KPA = [50.0, 73.0, 107.0, 156.0, 228.0, 333.0, 486.0, 710.0, 1030.0, 1500.0]  # geometric


def resolved_run_config(pressures_kpa: list[float], *, physical_masses: bool = False) -> dict[str, Any]:
    """The quickstart's micro sweep (examples/quickstart.toml, as the whole-shoe study passes it on) at
    these pressures: a broadband compound on a self-affine floor the mesh resolves, its runs physical by
    the dissipation audit. `physical_masses` drops its Mach-limited mass scaling (the reference)."""
    from shoetrib.bench.study import QUICKSTART
    from shoetrib.inputs.config import load_study
    from shoetrib.multiscale.orchestrator import micro_config
    from shoetrib.foundation.plugin_registry import PluginRegistry

    study = load_study(QUICKSTART, PluginRegistry.default())
    run = study.runs[0]
    config = micro_config(run, run["gait"]["speed_m_s"])
    config["study"] = {"kind": "micro-sweep", "name": "bench-micro-resolved"}
    config["loading"] = {**config["loading"], "pressures_kpa": list(pressures_kpa)}
    if physical_masses:
        config["solver"] = {key: value for key, value in config.get("solver", {}).items() if key != "mass_scaling_mach"}
    return config


def resolved_run_times(*, device: str = "cpu", sweep: bool = True, workers: int = 2) -> list[dict[str, Any]]:
    """Wall time of one resolved micro run (the quickstart's, at 300 kPa) with its mass scaling and, as the
    reference in the same run, at the physical masses (their COF and A_c/F_N compared); and of a
    10-pressure sweep of it on `workers` processes."""
    import tempfile

    from shoetrib.results.reader import open_results
    from shoetrib.runner.study import run_study

    from shoetrib.results.kind_outputs import checks, micro_sweep as micro_outputs

    records, runs = [], {}
    with tempfile.TemporaryDirectory() as folder:
        for physical in (False, True):
            config = resolved_run_config([RESOLVED_PRESSURE_KPA], physical_masses=physical)
            start = time.perf_counter()
            path = run_study(config, output=Path(folder) / f"one-{physical}.h5", device=device).path
            wall = time.perf_counter() - start
            runs[physical] = run = open_results(path).runs[0]
            records.append({"benchmark": "micro_run_2d_resolved" + ("_physical_masses" if physical else ""),
                            "device": device, "pressures": 1, "wall_s": wall,
                            "steps": run.scalar(micro_outputs.STEP_COUNT.name),
                            "cof_hysteresis": run.scalar(micro_outputs.COF_HYSTERESIS.name),
                            "contact_area_per_normal_force_m2_n": run.scalar(
                                micro_outputs.CONTACT_AREA_PER_NORMAL_FORCE.name),
                            "audit_non_material": run.scalar(checks.AUDIT_NON_MATERIAL.name)})
        scaled, physical = records[-2], records[-1]
        scaled["speedup_against_physical_masses"] = physical["wall_s"] / scaled["wall_s"]
        scaled["cof_change_against_physical_masses"] = scaled["cof_hysteresis"] / physical["cof_hysteresis"] - 1.0
        scaled["area_change_against_physical_masses"] = (scaled["contact_area_per_normal_force_m2_n"]
                                                         / physical["contact_area_per_normal_force_m2_n"] - 1.0)
        if sweep:
            start = time.perf_counter()
            run_study(resolved_run_config(RESOLVED_SWEEP_PRESSURES_KPA), output=Path(folder) / "sweep.h5",
                      device=device, workers=workers)
            records.append({"benchmark": "micro_sweep_2d_resolved", "device": device,
                            "pressures": len(RESOLVED_SWEEP_PRESSURES_KPA), "workers": workers,
                            "wall_s": time.perf_counter() - start})
    return records
