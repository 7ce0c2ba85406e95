"""Wear benchmark: wall time per wear iteration of the parametric treaded heel, remeshing included."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

EXAMPLE = {
    "study": {"kind": "wear", "name": "bench-wear"},
    "geometry": {"source": "parametric-heel", "heel_length_mm": 80.0, "heel_width_mm": 70.0,
                 "heel_thickness_mm": 20.0, "bevel_angle_deg": 10.0, "bevel_length_mm": 15.0,
                 "block_length_mm": 10.0, "block_width_mm": 10.0, "groove_width_mm": 3.0, "groove_depth_mm": 3.0},
    "material": {"preset": "S1"},
    "wear": {"law": "archard", "k_mm3_nm": 0.005},
    "schedule": {"normal_force_n": 40.0, "angles_deg": [2.0, 7.0, 17.0], "speed_m_s": 2.4, "duration_s": 20.0},
    "reference": {"normal_force_n": 250.0, "angle_deg": 7.0},
    "loop": {"mode": "location", "iterations": 30, "depth_cap_mm": 0.2},
    "mesh": {"element_size_mm": 4.0, "contact_refinement": 2.0},
}


def wear_iterations(*, device: str = "cpu", iterations: int = 30) -> list[dict[str, Any]]:
    """Run the treaded-heel wear study (the example's heel and schedule) and time it per iteration."""
    from shoetrib.results.kind_outputs.wear import ELEMENT_COUNT, REMESH_COUNT, STOPPED, VOLUME
    from shoetrib.results.reader import open_results
    from shoetrib.runner.study import run_study

    config = {**EXAMPLE, "loop": {**EXAMPLE["loop"], "iterations": iterations}}
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        result = run_study(config, output=Path(folder) / "bench-wear.h5", device=device)
        wall = time.perf_counter() - started
        runs = open_results(result.path).runs
    worn = [run for run in runs[1:] if run.scalar(STOPPED.name) == 0.0]
    seconds = [run.provenance["wall_s"] for run in worn]
    last = worn[-1] if worn else runs[0]
    return [{
        "kernel": "wear-iteration",
        "device": device,
        "elements": int(runs[0].scalar(ELEMENT_COUNT.name)),
        "iterations": len(worn),
        "seconds_total": wall,
        "seconds_unworn_state": runs[0].provenance["wall_s"],
        "seconds_per_iteration": sum(seconds) / len(seconds) if seconds else float("nan"),
        "seconds_per_iteration_max": max(seconds, default=float("nan")),
        "remeshes": int(last.scalar(REMESH_COUNT.name)),
        "volume_lost_mm3": (runs[0].scalar(VOLUME.name) - last.scalar(VOLUME.name)) * 1e9,
        "stopped": bool(len(worn) < iterations),
    }]
