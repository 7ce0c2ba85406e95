"""Run a study: validate everything, then execute each run not yet stored and commit it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shoetrib.inputs.config import PluginTable, StudyConfig, config_hash, load_study, resolve_study
from shoetrib.foundation.errors import InputError, ShoetribError
from shoetrib.runner.executors import RunTask, make_executor
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import PluginKind
from shoetrib.results.folders import RESULTS_FOLDER, cache_dir_beside


@dataclass
class StudyResult:
    path: Path
    run_ids: list[str] = field(default_factory=list)
    skipped: int = 0
    executed: int = 0


def warp_runtime():
    """Warp, initialised once without its start-up banner."""
    import shoetrib.kernels  # noqa: F401  (sets Warp's log level)
    import warp as wp

    wp.init()
    return wp


def check_device(device: str) -> str:
    if device == "cpu":
        return device
    if device.startswith("cuda"):
        if warp_runtime().get_cuda_device_count() == 0:
            raise InputError("no CUDA device on this machine", key="--device", value=device, valid="cpu")
        return device
    raise InputError("unknown device", key="--device", value=device, valid="cpu, cuda:0, cuda:1, ...")


def registered_plugins(registry: PluginRegistry, study: StudyConfig, run_config: dict[str, Any]) -> list:
    """The study kind and every plugin a run's tables select, as registered (record, distribution, module)."""
    record = registry.get(PluginKind.STUDY_KIND, study.kind)
    used = [registry.registered(PluginKind.STUDY_KIND, study.kind)]
    for table, spec in (record.schema or {}).items():
        if isinstance(spec, PluginTable):
            entries = run_config[table] if spec.many else [run_config[table]] if run_config[table] else []
            used.extend(registry.registered(spec.kind, entry[spec.selector]) for entry in entries)
    return used


def plugins_used(registry: PluginRegistry, study: StudyConfig, run_config: dict[str, Any]) -> list[dict]:
    return [{"name": p.record.name, "kind": p.record.kind.value, "version": p.version,
             "distribution": p.distribution} for p in registered_plugins(registry, study, run_config)]


def run_model_version(registry: PluginRegistry, study: StudyConfig, run_config: dict[str, Any]) -> dict[str, Any]:
    """The model version of one run (see provenance.model_version): what a cache compares before reuse."""
    from shoetrib.results.provenance import model_version

    return model_version(registry, registered_plugins(registry, study, run_config))


def default_output(study: StudyConfig) -> Path:
    """`shoetrib-results/<name>.h5`; the study-name rule (config.STUDY_NAME_RULE) keeps it in that folder."""
    path = RESULTS_FOLDER / f"{study.name}.h5"
    if path.parent != RESULTS_FOLDER:  # pragma: no cover - the name rule forbids separators
        raise InputError("the study name would leave the results folder", file=study.path, key="study.name",
                         value=study.name)
    return path


def run_study(study: str | Path | dict | StudyConfig, *, output: str | Path | None = None,
              resume: bool = False, overwrite: bool = False, device: str | None = None,
              quiet: bool = True, registry: PluginRegistry | None = None, workers: int | None = None,
              scheduler: str | None = None) -> StudyResult:
    """Validate a study (file path, dict or StudyConfig) completely, then run what is not stored yet.

    Nothing is written when validation fails. Each completed run is committed atomically, so an
    interrupted study keeps every finished run and `resume=True` completes the rest. With `workers`
    (> 1) or `scheduler`, runs execute as Dask tasks; this process stays the only writer. A failed
    run is reported with its config after the others have finished and been stored.
    """
    from shoetrib.results.store import ResultsFile

    registry = registry or PluginRegistry.default()
    if isinstance(study, StudyConfig):
        config = study
    elif isinstance(study, dict):
        config = resolve_study(study, registry)
    else:
        config = load_study(study, registry)
    device = check_device(device or config.study["device"])
    if workers is not None and not 1 <= workers <= 1024:
        raise InputError("worker count out of range", key="--workers", value=workers, valid="1 to 1024")
    record = registry.get(PluginKind.STUDY_KIND, config.kind)
    path = Path(output) if output else default_output(config)
    # Checked, created and locked before any compute: refused here, nothing has been written.
    store = ResultsFile(path, study_name=config.name, study_kind=config.kind, study_source=config.source,
                        resume=resume, overwrite=overwrite, outputs=record.outputs)
    with store:
        return _run_locked(store, config, record, registry, device=device, quiet=quiet, workers=workers,
                           scheduler=scheduler)


def _run_locked(store, config: StudyConfig, record, registry: PluginRegistry, *, device: str, quiet: bool,
                workers: int | None, scheduler: str | None) -> StudyResult:
    """The runs and summary of a study whose results file `store` is open and locked."""
    from shoetrib.results.provenance import provenance
    from shoetrib.results.store import utc_now

    path = store.path
    result = StudyResult(path=path)
    done = store.completed_hashes()
    tasks = [RunTask(index=index, run_config=run_config, study=config, device=device, cache_dir=cache_dir_beside(path))
             for index, run_config in enumerate(config.runs) if config_hash(run_config) not in done]
    result.skipped = len(config.runs) - len(tasks)
    _warn_of_other_models(store, config, registry, done)
    executor = make_executor(workers=workers, scheduler=scheduler, registry=registry)
    bar = None
    if not quiet:
        from tqdm import tqdm

        bar = tqdm(total=len(config.runs), initial=result.skipped, desc=config.name, unit="run")
    failures = []
    try:
        for finished in executor.run(tasks):
            if bar:
                bar.update(1)
            if finished.error is not None:
                failures.append(finished)
                continue
            run_config = finished.task.run_config
            run_id = store.commit_run(
                index=finished.task.index, config=run_config, output=finished.output,
                provenance=provenance(device=device, started_utc=finished.started_utc, finished_utc=utc_now(),
                                      wall_s=finished.wall_s, plugins=plugins_used(registry, config, run_config),
                                      model=run_model_version(registry, config, run_config)))
            result.run_ids.append(run_id)
            result.executed += 1
    finally:
        executor.close()
        if bar:
            bar.close()
    if failures:
        raise_failures(failures, path)
    if record.summarize:
        from shoetrib.results.reader import open_results

        hashes = [config_hash(run_config) for run_config in config.runs]
        stored = {run.config_hash: run for run in open_results(path).runs}
        store.commit_summary(record.summarize([stored[h] for h in hashes], config), run_hashes=hashes)
    return result


def _warn_of_other_models(store, config: StudyConfig, registry: PluginRegistry, done: set[str]) -> None:
    """One line on stderr when resumed runs were computed by another model version than this one."""
    import sys

    other = [run for run in config.runs if config_hash(run) in done
             and store.stored_model_version(config_hash(run)) != run_model_version(registry, config, run)]
    if other:
        print(f"shoetrib: warning: {len(other)} kept run(s) of {store.path} were computed by another model "
              "version (shoetrib, its code or a plugin changed since); --overwrite recomputes them",
              file=sys.stderr)


def raise_failures(failures, path: Path) -> None:
    """Re-raise a lone user-facing error as is; otherwise list every failed run with its config."""
    from shoetrib.inputs.config import canonical_json

    if len(failures) == 1 and isinstance(failures[0].error, ShoetribError):
        raise failures[0].error
    lines = [f"{len(failures)} run(s) failed; the completed ones are stored in {path} (use --resume):"]
    for failed in failures:
        lines.append(f"  run {failed.task.index}: {type(failed.error).__name__}: {failed.error}\n"
                     f"    config: {canonical_json(failed.task.run_config)}")
    error = RunFailures("\n".join(lines))
    error.failures = failures
    raise error from failures[0].error


class RunFailures(ShoetribError):
    """Some runs of a study failed; the others are stored."""
