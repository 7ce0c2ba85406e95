"""`shoetrib bench --study` measures what it names, on a small whole-shoe study (speed is reported, never asserted)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from shoetrib.bench.study import study_wall_times

HERE = Path(__file__).parent


@pytest.mark.slow
def test_study_benchmark_records_cold_cached_serial_and_parallel_times():
    small = tomllib.loads((HERE / "shoe_small.toml").read_text())
    record, = study_wall_times(quick=True, study=small)
    for key in ("quickstart_cold_s", "quickstart_cached_s", "sweep_serial_s", "sweep_2_workers_s", "speedup",
                "task_slowdown_2_workers"):
        assert record[key] > 0.0, key
    assert record["sweep_serial_samples_s"] == [record["sweep_serial_s"]] and record["repeats"] == 1
    assert record["quickstart_cached_s"] < record["quickstart_cold_s"]  # the cached run composes only
    assert record["sweep_results_identical"] is True
    assert record["sweep_points"] == 4


def test_a_repeat_count_below_one_is_refused_before_any_run(capsys):
    from shoetrib.cli import main

    assert main(["bench", "--micro", "--study", "--repeat", "0"]) == 2
    assert "--repeat" in capsys.readouterr().err
