"""A Dask worker killed mid-sweep loses no finished point, and resume completes the rest.

The scheduler is told to give up on a task the first time its worker dies (allowed-failures 0),
so the killed worker's task fails instead of being retried quietly: the study must keep every
point finished before the kill, report the lost one, and a resumed run must fill in exactly the
missing points with the numbers a serial run gives.
"""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

from shoetrib.results.reader import open_results
from shoetrib.runner.study import RunFailures, run_study

pytestmark = pytest.mark.slow

# Material-point runs long enough (about a second each) that a kill lands while both workers compute.
STUDY = {
    "study": {"kind": "material-point", "name": "killed-worker"},
    "relaxation": {"hold_s": 240.0, "step_count": 300_000},
    "frequency": {"point_count": 11},
    "sweep": {"material.preset": ["neolite", "rubber", "hardness-high", "hardness-low"],
              "relaxation.compression_strain": [0.05, 0.1]},
}


def _stored_count(path) -> int:
    try:
        return len(open_results(path).runs)
    except Exception:  # not written yet
        return 0


def _kill_one_worker_after_first_point(client, path, killed: list[int]) -> None:
    deadline = time.monotonic() + 120.0
    while _stored_count(path) < 1 and time.monotonic() < deadline:
        time.sleep(0.05)
    pids = client.run(os.getpid)  # worker address -> pid
    victim = sorted(pids.values())[0]
    os.kill(victim, signal.SIGKILL)
    killed.append(victim)


def test_killing_a_worker_mid_sweep_keeps_finished_points_and_resume_completes(tmp_path):
    dask = pytest.importorskip("dask")
    from dask.distributed import Client, LocalCluster

    serial = open_results(run_study(STUDY, output=tmp_path / "serial.h5").path)
    total = len(serial.runs)
    path = tmp_path / "killed.h5"
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        try:
            killed: list[int] = []
            killer = threading.Thread(target=_kill_one_worker_after_first_point, args=(client, path, killed))
            killer.start()
            failure = None
            try:
                run_study(STUDY, output=path, scheduler=cluster.scheduler_address)
            except RunFailures as error:
                failure = error
            killer.join()
        finally:
            client.close()
            cluster.close()
    assert killed, "no worker was killed"
    kept = open_results(path).runs
    assert failure is not None and len(kept) < total, "the kill did not cost a point: nothing was tested"
    assert "--resume" in str(failure)
    assert len(kept) >= 1

    resumed = run_study(STUDY, output=path, resume=True)
    assert resumed.skipped == len(kept) and resumed.executed == total - len(kept)
    final = {run.config_hash: run for run in open_results(path).runs}
    assert sorted(final) == sorted(run.config_hash for run in serial.runs)
    for reference in serial.runs:
        run = final[reference.config_hash]
        assert run.scalars == reference.scalars
        np.testing.assert_array_equal(run.series("apparent_shear_modulus")["value"],
                                      reference.series("apparent_shear_modulus")["value"])
