"""One writer per results file: a second writer is refused at once, naming the first, and harms nothing."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.results.lock import ResultsLock, lock_path
from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study

sys.path.insert(0, str(Path(__file__).parent))
import slow_study  # noqa: E402


def _start_writer(path: Path, run_count: int, delay_s: float) -> subprocess.Popen:
    process = subprocess.Popen([sys.executable, str(Path(__file__).parent / "slow_study.py"), str(path),
                                str(run_count), str(delay_s)])
    deadline = time.time() + 60
    while not path.exists() and time.time() < deadline:  # its first commit: it holds the lock by now
        time.sleep(0.05)
    assert path.exists(), "the first writer did not start"
    return process


def test_second_writer_is_refused_at_once_and_the_first_finishes_intact(tmp_path):
    path = tmp_path / "shared.h5"
    run_count = 8
    first = _start_writer(path, run_count, 0.3)
    try:
        for options in ({"resume": True}, {"overwrite": True}, {}):
            started = time.perf_counter()
            with pytest.raises(InputError) as refused:
                run_study(slow_study.study(3, 0.0), output=path, registry=slow_study.registry(), **options)
            # Refused before any run: well under one run of the slow study (0.3 s) plus start-up.
            assert time.perf_counter() - started < 2.0
            assert f"PID {first.pid}" in str(refused.value), refused.value
            assert lock_path(path).exists()  # the holder's lock is left alone
    finally:
        first.wait(timeout=120)
    assert first.returncode == 0
    assert validate(path) == []
    results = open_results(path)
    assert sorted(run.scalar("value") for run in results.runs) == [float(v) for v in range(run_count)]
    for run in results.runs:
        np.testing.assert_allclose(run.series("signal")["value"][-1], run.scalar("value") * np.sin(1.0))
    assert not lock_path(path).exists() and not path.with_name(path.name + ".tmp").exists()


def test_refused_writer_never_deletes_the_temporary_copy(tmp_path):
    # A writer refused because the file exists (no --resume, no --overwrite) must not touch `.tmp`:
    # it may be another writer's commit in progress.
    path = tmp_path / "x.h5"
    run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_bytes(b"a commit in progress")
    with pytest.raises(InputError, match="output file exists"):
        run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    assert temporary.read_bytes() == b"a commit in progress"
    assert not lock_path(path).exists()


def test_lock_names_its_holder_and_is_released(tmp_path):
    path = tmp_path / "y.h5"
    with ResultsLock(path) as held:
        assert held.held
        script = ("import sys; from shoetrib.results.lock import ResultsLock\n"
                  "try:\n    ResultsLock(sys.argv[1]).acquire()\nexcept Exception as e:\n    print(e); sys.exit(2)")
        other = subprocess.run([sys.executable, "-c", script, str(path)], capture_output=True, text=True, timeout=60)
        assert other.returncode == 2 and "PID" in other.stdout, other.stdout + other.stderr
    assert not lock_path(path).exists()
    ResultsLock(path).acquire().release()  # free again
