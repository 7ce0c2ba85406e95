"""Whole-shoe benchmark: the quickstart cold and cached, and a 16-point load sweep serial against 2 Dask workers.

Each timing starts from its own empty results folder, so "cold" means no cached sub-study. The load
sweep reuses the quickstart's micro sweep (copied into both folders): what it times is the heel
contacts, the part of a design sweep that runs as independent tasks; the serial and the Dask run
do the same work, and their COFs are compared point by point.
"""

from __future__ import annotations

import shutil
import tempfile
import time
import tomllib
from pathlib import Path
from typing import Any

QUICKSTART = Path(__file__).resolve().parents[2] / "examples" / "quickstart.toml"
SWEEP_LOADS_N = [50.0 + 70.0 * i for i in range(16)]  # 50 to 1100 N
QUICK_LOADS_N = [150.0, 400.0, 700.0, 1000.0]


def _timed_run(study, output: Path, **options) -> float:
    from shoetrib.study import run_study

    started = time.perf_counter()
    run_study(study, output=output, **options)
    return time.perf_counter() - started


def _cof_by_load(path: Path) -> dict[float, float]:
    from shoetrib.results.reader import open_results

    return {run.config["gait"]["normal_force_n"]: run.scalar("cof") for run in open_results(path).runs}


def study_wall_times(*, device: str = "cpu", quick: bool = False, study: dict | None = None) -> list[dict[str, Any]]:
    """Quickstart cold and cached, then the load sweep serial and on a local cluster of 2 workers.

    `study` replaces the quickstart (a smaller shoe-cof study dict, for tests).
    """
    quickstart = study or tomllib.loads(QUICKSTART.read_text())
    loads = QUICK_LOADS_N if quick else SWEEP_LOADS_N
    sweep = {**quickstart, "study": {**quickstart["study"], "name": "bench-load-sweep"},
             "sweep": {"gait.normal_force_n": loads}}
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        cold = _timed_run(quickstart, root / "quickstart" / "quickstart.h5", device=device)
        cached = _timed_run(quickstart, root / "quickstart" / "again.h5", device=device)
        micro = sorted((root / "quickstart" / "cache").glob("micro-*.h5"))
        times = {}
        for label, workers in (("serial", None), ("2_workers", 2)):
            folder = root / label
            (folder / "cache").mkdir(parents=True)
            for path in micro:
                shutil.copy2(path, folder / "cache" / path.name)
            times[label] = _timed_run(sweep, folder / "sweep.h5", device=device, workers=workers)
        serial_cof, parallel_cof = _cof_by_load(root / "serial" / "sweep.h5"), _cof_by_load(root / "2_workers" / "sweep.h5")
    return [{
        "kernel": "shoe-cof-study",
        "device": device,
        "quickstart_cold_s": cold,
        "quickstart_cached_s": cached,
        "sweep_points": len(loads),
        "sweep_serial_s": times["serial"],
        "sweep_2_workers_s": times["2_workers"],
        "speedup": times["serial"] / times["2_workers"],
        "sweep_results_identical": serial_cof == parallel_cof,
    }]
