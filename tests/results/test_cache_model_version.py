"""Cached sub-studies know which model made them: another model version is recomputed, and says so."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import h5py

import shoetrib.results.provenance as provenance
from shoetrib.multiscale.cache import cached_study

sys.path.insert(0, str(Path(__file__).parent))
import slow_study  # noqa: E402


def _cached(tmp_path):
    return cached_study(slow_study.study(2, 0.0), cache_dir=tmp_path, prefix="slow",
                        registry=slow_study.registry(), device="cpu")


def _stored_versions(results) -> set:
    return {run.provenance["model_version_json"] for run in results.runs}


def test_same_model_reuses_another_model_recomputes(tmp_path, capsys, monkeypatch):
    results, reused = _cached(tmp_path)
    assert not reused and len(results.runs) == 2
    version = json.loads(next(iter(_stored_versions(results))))
    assert version["shoetrib_version"] and len(version["code_sha256"]) == 64
    results, reused = _cached(tmp_path)
    assert reused and "recomputing" not in capsys.readouterr().err

    # An upgrade: another shoetrib version computes the same config.
    monkeypatch.setattr(provenance, "__version__", "999.0.0")
    results, reused = _cached(tmp_path)
    message = capsys.readouterr().err
    assert not reused and "recomputing the cached slow sub-study" in message and "999.0.0" in message
    assert {json.loads(v)["shoetrib_version"] for v in _stored_versions(results)} == {"999.0.0"}
    assert _cached(tmp_path)[1]  # and then it is reused again


def test_changed_code_or_a_file_without_model_version_is_recomputed(tmp_path, capsys):
    results, _ = _cached(tmp_path)
    path = Path(results.path)
    with h5py.File(path, "a") as handle:  # as if an older kernel had computed the first run
        run = handle["runs"][results.runs[0].run_id]
        stored = json.loads(run["provenance"].attrs["model_version_json"])
        run["provenance"].attrs["model_version_json"] = json.dumps({**stored, "code_sha256": "0" * 64})
    assert not _cached(tmp_path)[1]
    assert "code 000000000000" in capsys.readouterr().err
    with h5py.File(path, "a") as handle:  # written before model versions were recorded
        del handle["runs"][results.runs[1].run_id]["provenance"].attrs["model_version_json"]
    assert not _cached(tmp_path)[1]
    assert "unknown (stored before model versions were recorded)" in capsys.readouterr().err


def test_resume_warns_of_runs_from_another_model(tmp_path, capsys, monkeypatch):
    from shoetrib.runner.study import run_study

    path = tmp_path / "resumed.h5"
    run_study(slow_study.study(1, 0.0), output=path, registry=slow_study.registry())
    run_study(slow_study.study(2, 0.0), output=path, registry=slow_study.registry(), resume=True)
    assert "another model" not in capsys.readouterr().err
    monkeypatch.setattr(provenance, "__version__", "999.0.0")
    again = run_study(slow_study.study(3, 0.0), output=path, registry=slow_study.registry(), resume=True)
    assert again.skipped == 2
    assert "2 kept run(s)" in capsys.readouterr().err
