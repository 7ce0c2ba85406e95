"""Sub-studies a multiscale run depends on, computed once and reused by config hash and model version.

Each sub-study (a micro sweep, a heel contact) is an ordinary study whose results file is named
after the hash of its config; running it with resume keeps every run already stored. A stored run
is reused only when it was computed by the same model (shoetrib version, hash of the computing
source code, plugin distribution versions: `provenance.model_version`); a file with a run of
another model is recomputed whole, and a line on stderr says so. A lock file serialises two
processes that need the same sub-study, so the file keeps one writer at a time.
"""

from __future__ import annotations

import fcntl
import json
import sys
from pathlib import Path

from shoetrib.inputs.config import config_hash
from shoetrib.foundation.errors import InputError


def _stored_model_versions(path: Path) -> tuple[set[str | None], str | None]:
    """The model versions (JSON text, None where missing) of the stored runs, or a reason the file is unusable."""
    from shoetrib.results.reader import open_results

    try:
        results = open_results(path)
    except InputError as error:
        return set(), f"it cannot be read ({error.message})"
    return {run.provenance.get("model_version_json") for run in results.runs}, None


def cached_study(config: dict, *, cache_dir: Path, prefix: str, registry, device: str):
    """Results of `config` from `cache_dir`, computing the runs not stored yet. Returns (Results, reused)."""
    from shoetrib.inputs.config import resolve_study
    from shoetrib.results.provenance import model_version_text
    from shoetrib.results.reader import open_results
    from shoetrib.runner.study import run_model_version, run_study

    study = resolve_study(config, registry)
    current = {json.dumps(run_model_version(registry, study, run), sort_keys=True) for run in study.runs}
    cache_dir.mkdir(parents=True, exist_ok=True)
    path = cache_dir / f"{prefix}-{config_hash(config)[:16]}.h5"
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        recompute = False
        if path.exists():
            stored, unusable = _stored_model_versions(path)
            stale = stored - current
            if unusable or stale:
                recompute = True
                old = unusable or "it was computed by model " + "; ".join(
                    model_version_text(json.loads(v) if v else None) for v in sorted(stale, key=str))
                new = "; ".join(model_version_text(json.loads(v)) for v in sorted(current))
                print(f"shoetrib: recomputing the cached {prefix} sub-study {path}: {old}; this is model {new}",
                      file=sys.stderr)
        result = run_study(study, output=path, resume=not recompute, overwrite=recompute, device=device,
                           registry=registry)
    return open_results(path), result.executed == 0
