"""The run store: write, validate and read back; SIGKILL mid-study keeps completed runs; resume."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from shoetrib.results.reader import open_results
from shoetrib.results.schema import LAYOUT, describe
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

sys.path.insert(0, str(Path(__file__).parent))
import slow_study  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parents[2]


def test_write_validate_read_back(tmp_path):
    path = tmp_path / "tiny.h5"
    result = run_study(slow_study.study(3, 0.0), output=path, registry=slow_study.registry())
    assert result.executed == 3 and len(result.run_ids) == 3
    assert validate(path) == []
    results = open_results(path)
    assert results.attributes["format_version"].startswith("1.")
    assert [run.scalar("value") for run in results.runs] == [0.0, 1.0, 2.0]
    series = results.runs[2].series("signal")
    assert series["unit"] == "N" and series["time_unit"] == "s"
    np.testing.assert_allclose(series["value"], 2.0 * np.sin(series["time"]))
    assert results.runs[0].config["settings"]["value"] == 0.0
    assert results.runs[0].provenance["device"] == "cpu"
    # Plain h5py sees the same thing, every dataset with its unit.
    with h5py.File(path, "r") as handle:
        run = handle["runs"][results.runs[1].run_id]
        assert run["series/signal/value"].attrs["unit"] == "N"
        assert run.attrs["status"] == "complete"


def test_validate_finds_a_dataset_without_unit(tmp_path):
    path = tmp_path / "tiny.h5"
    run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    with h5py.File(path, "a") as handle:
        run = next(iter(handle["runs"].values()))
        run.create_group("fields").create_dataset("bare", data=[1.0, 2.0])
    assert any("no unit" in problem for problem in validate(path))


def test_readme_documents_the_layout():
    readme = (REPO_ROOT / "README.md").read_text()
    assert describe() in readme, "README's results-file table is out of date: paste schema.describe()"
    assert all(entry.path in readme for entry in LAYOUT)


def test_existing_output_is_refused_without_resume_or_overwrite(tmp_path):
    from shoetrib.foundation.errors import InputError

    path = tmp_path / "tiny.h5"
    run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    with pytest.raises(InputError, match="--resume"):
        run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    again = run_study(slow_study.study(2, 0.0), output=path, registry=slow_study.registry(), resume=True)
    assert (again.skipped, again.executed) == (1, 1)


def test_sigkill_in_the_middle_keeps_completed_runs_and_resume_finishes(tmp_path):
    path = tmp_path / "killed.h5"
    run_count = 12
    process = subprocess.Popen([sys.executable, str(Path(__file__).parent / "slow_study.py"), str(path),
                                str(run_count), "0.25"])
    deadline = time.time() + 120
    completed = 0
    try:
        while time.time() < deadline and completed < 4:
            time.sleep(0.05)
            if path.exists():
                try:
                    completed = len(open_results(path).runs)
                except Exception as error:  # the file must never be unreadable
                    pytest.fail(f"results file unreadable while being written: {error}")
        assert completed >= 4, "study did not progress"
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=30)
    assert process.returncode == -signal.SIGKILL
    survivors = open_results(path)
    assert validate(path) == []
    kept = {run.config_hash: run.scalar("value") for run in survivors.runs}
    assert 4 <= len(kept) < run_count
    for run in survivors.runs:  # every surviving run is whole
        np.testing.assert_allclose(run.series("signal")["value"][-1], run.scalar("value") * np.sin(1.0))
    resumed = run_study(slow_study.study(run_count, 0.25), output=path, registry=slow_study.registry(),
                        resume=True)
    assert resumed.skipped == len(kept) and resumed.executed == run_count - len(kept)
    final = open_results(path)
    assert sorted(run.scalar("value") for run in final.runs) == [float(v) for v in range(run_count)]
    assert {run.config_hash: run.scalar("value") for run in final.runs if run.config_hash in kept} == kept
