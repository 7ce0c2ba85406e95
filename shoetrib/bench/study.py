"""Whole-shoe benchmark: the quickstart cold and cached, and a 16-point load sweep serial against 2 Dask workers.

Each timing starts from its own empty results folder, so "cold" means no cached sub-study. The load
sweep reuses the quickstart's micro sweep (copied into both folders): what it times is the heel
contacts, the part of a design sweep that runs as independent tasks; the serial and the Dask run
do the same work, and their COFs are compared point by point.

On a shared machine the cores' speed drifts over minutes, which moves the speed-up more than any
change of ours: with `repeat` the serial and the parallel sweep alternate that many times and the
fastest of each is kept. `task_slowdown_2_workers` (mean run time on the workers over the mean run
time in the serial sweep) tells the two causes of a low speed-up apart: near 1, the time went to
scheduling or idle workers; well above 1, the runs themselves ran slower with both cores busy.
"""

from __future__ import annotations

import shutil
import tempfile
import time
import tomllib
from pathlib import Path
from typing import Any

from shoetrib.results.folders import cache_dir_beside

QUICKSTART = Path(__file__).resolve().parents[2] / "examples" / "quickstart.toml"
SWEEP_LOADS_N = [50.0 + 70.0 * i for i in range(16)]  # 50 to 1100 N
QUICK_LOADS_N = [150.0, 400.0, 700.0, 1000.0]


def _timed_run(study, output: Path, **options) -> float:
    from shoetrib.runner.study import run_study

    started = time.perf_counter()
    run_study(study, output=output, **options)
    return time.perf_counter() - started


def _sweep_outcome(path: Path) -> tuple[dict[float, float], float]:
    """The sweep's COF by load (N), and the mean wall time (s) of its runs."""
    from shoetrib.results.kind_outputs.shoe_cof import COF
    from shoetrib.results.reader import open_results

    runs = open_results(path).runs
    cof = {run.config["gait"]["normal_force_n"]: run.scalar(COF.name) for run in runs}
    return cof, sum(float(run.provenance["wall_s"]) for run in runs) / len(runs)


def study_wall_times(*, device: str = "cpu", quick: bool = False, study: dict | None = None,
                     repeat: int = 1) -> list[dict[str, Any]]:
    """Quickstart cold and cached, then the load sweep serial and on a local cluster of 2 workers.

    `study` replaces the quickstart (a smaller shoe-cof study dict, for tests); `repeat` runs the
    two sweeps that many times, alternating, and keeps the fastest of each.
    """
    if not (isinstance(repeat, int) and repeat >= 1):
        raise ValueError(f"repeat must be a whole number >= 1, not {repeat!r}")
    quickstart = study or tomllib.loads(QUICKSTART.read_text())
    loads = QUICK_LOADS_N if quick else SWEEP_LOADS_N
    sweep = {**quickstart, "study": {**quickstart["study"], "name": "bench-load-sweep"},
             "sweep": {"gait.normal_force_n": loads}}
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        cold = _timed_run(quickstart, root / "quickstart" / "quickstart.h5", device=device)
        cached = _timed_run(quickstart, root / "quickstart" / "again.h5", device=device)
        micro = sorted(cache_dir_beside(root / "quickstart" / "quickstart.h5").glob("micro-*.h5"))
        times = {"serial": [], "2_workers": []}
        run_times = {"serial": [], "2_workers": []}
        cofs = []
        for attempt in range(repeat):
            for label, workers in (("serial", None), ("2_workers", 2)):
                folder = root / f"{label}-{attempt}"
                cache = cache_dir_beside(folder / "sweep.h5")
                cache.mkdir(parents=True)
                for path in micro:
                    shutil.copy2(path, cache / path.name)
                times[label].append(_timed_run(sweep, folder / "sweep.h5", device=device, workers=workers))
                cof, run_time = _sweep_outcome(folder / "sweep.h5")
                cofs.append(cof)
                run_times[label].append(run_time)
    serial, parallel = min(times["serial"]), min(times["2_workers"])
    return [{
        "kernel": "shoe-cof-study",
        "device": device,
        "quickstart_cold_s": cold,
        "quickstart_cached_s": cached,
        "sweep_points": len(loads),
        "sweep_serial_s": serial,
        "sweep_2_workers_s": parallel,
        "speedup": serial / parallel,
        "task_slowdown_2_workers": min(run_times["2_workers"]) / min(run_times["serial"]),
        "repeats": repeat,
        "sweep_serial_samples_s": times["serial"],
        "sweep_2_workers_samples_s": times["2_workers"],
        "sweep_results_identical": all(cof == cofs[0] for cof in cofs),
    }]
