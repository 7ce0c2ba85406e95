"""The diagnosis workflow: baseline at every measured condition, residual structure, candidates, the fix.

`diagnose(model, data)` (a) evaluates the baseline model at every row of the data, (b) tests its
residuals against every condition and model-internal quantity, (c) selects, one at a time, the
registered friction mechanisms the baseline lacks that the data carry (forward selection,
`shoetrib.diagnosis.selection`) and reports the structure they leave with a hint of what could
explain it (`shoetrib.diagnosis.remaining`), (d) writes the augmented model file with every named
effect and reruns it from that file, and (e) records the gap before and after (metrics per condition
group, figures, trend tests) in an HDF5 results file and a JSON summary. All input is validated
before anything is computed or written.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.diagnosis.candidates import SkippedCandidate, discover_candidates
from shoetrib.diagnosis.coordinates import build_coordinates
from shoetrib.diagnosis.data import Measurements, read_measurements
from shoetrib.diagnosis.fitting import ModelFitter, make_folds
from shoetrib.diagnosis.remaining import remaining_structure
from shoetrib.diagnosis.selection import Selection, select_effects
from shoetrib.diagnosis.model_file import augmented_document, load_condition_model, model_name, write_model_document
from shoetrib.diagnosis.prediction import ConditionSet
from shoetrib.diagnosis.report import DiagnosisResult, group_metrics, run_output, summary_output
from shoetrib.diagnosis.residuals import DEFAULT_ALPHA, DEFAULT_PERMUTATIONS, residual_trends
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import PluginKind
from shoetrib.results.folders import RESULTS_FOLDER, cache_dir_beside

DEFAULT_FOLD_COUNT = 8
MIN_ROWS = 8
MIN_GROUPS = 4  # below this many condition groups, folds are made of single rows
STUDY_KIND = "diagnosis"


def default_output(model_name: str) -> Path:
    return RESULTS_FOLDER / f"{model_name}-diagnosis.h5"


def companion_paths(output: Path) -> tuple[Path, Path]:
    """The augmented model file and the JSON summary written beside the results file."""
    return (output.with_name(f"{output.stem}-augmented-model.toml"),
            output.with_name(f"{output.stem}-summary.json"))


def diagnose(model: str | Path | dict[str, Any], data: str | Path, *, output: str | Path | None = None,
             registry: PluginRegistry | None = None, seed: int = 0, alpha: float = DEFAULT_ALPHA,
             permutations: int = DEFAULT_PERMUTATIONS, fold_count: int = DEFAULT_FOLD_COUNT,
             figures: bool = True, overwrite: bool = False, device: str = "cpu") -> DiagnosisResult:
    """Diagnose a baseline model (model file path or dict) against measured data (CSV path).

    Writes the results file `output` (default `shoetrib-results/<model name>-diagnosis.h5`), and
    beside it `<stem>-summary.json` and, when effects are named, `<stem>-augmented-model.toml` with
    every one of them.
    A model that runs simulations (kind `multiscale`) keeps them in `cache/` beside the results file,
    as a study does, and runs them on `device`.
    Raises InputError (exit code 2) for bad model or data before anything is written.
    """
    from shoetrib.results.store import ResultsFile, utc_now
    from shoetrib.runner.study import check_device

    started_utc, started = utc_now(), time.perf_counter()
    if not 0.0 < alpha < 0.5:
        raise InputError("significance level out of range", key="alpha", value=alpha, valid="0 to 0.5")
    if not 99 <= permutations <= 10**6:
        raise InputError("permutation count out of range", key="permutations", value=permutations,
                         valid="99 to 1000000")
    device = check_device(device)
    registry = registry or PluginRegistry.default()
    path = Path(output) if output is not None else default_output(model_name(model))
    cache_dir = cache_dir_beside(path)
    condition_model = load_condition_model(model, registry, cache_dir=cache_dir, device=device)
    measurements = read_measurements(data)
    _check_conditions(condition_model, measurements)
    if measurements.row_count < MIN_ROWS:
        raise InputError("too few rows for a diagnosis", file=measurements.file, value=measurements.row_count,
                         valid=f"at least {MIN_ROWS} measured conditions")

    augmented_path, summary_path = companion_paths(path)
    if not overwrite:
        for existing in (augmented_path, summary_path):
            if existing.exists():
                raise InputError("output file exists", file=str(existing), valid="pass overwrite or another output")
    source = {"model": condition_model.document, "data_file": measurements.file,
              "data_sha256": measurements.sha256}
    # Opened (and an existing file refused) before any compute; nothing is written until a commit.
    store = ResultsFile(path, study_name=condition_model.name, study_kind=STUDY_KIND, study_source=source,
                        overwrite=overwrite)
    with store:  # the lock is held until the last commit, and released however the diagnosis ends
        return _diagnose_locked(store, path, condition_model, measurements, registry, cache_dir=cache_dir,
                                device=device, seed=seed, alpha=alpha, permutations=permutations,
                                fold_count=fold_count, figures=figures, started=started, started_utc=started_utc)


def _diagnose_locked(store, path: Path, condition_model, measurements: Measurements, registry, *, cache_dir: Path,
                     device: str, seed: int, alpha: float, permutations: int, fold_count: int, figures: bool,
                     started: float, started_utc: str) -> DiagnosisResult:
    """Steps (a)-(e) of `diagnose`, with the results file `store` open and locked."""
    from shoetrib.inputs.config import config_hash
    from shoetrib.results.provenance import provenance
    from shoetrib.results.store import utc_now

    augmented_path, summary_path = companion_paths(path)

    # (a) the baseline at every condition, (b) the structure of its residuals, (c) the registered
    # mechanisms the baseline lacks, selected one at a time, and what they leave
    conditions = ConditionSet(condition_model, measurements)
    baseline = conditions.predict()
    measured = measurements.measured_cof
    trend_options = dict(weights=measurements.weights(), alpha=alpha, permutations=permutations, seed=seed)
    selection, coordinates, skipped, grouping, folds = run_selection(
        conditions, measurements, registry, seed=seed, alpha=alpha, permutations=permutations,
        fold_count=fold_count, baseline=baseline)
    trends_before = selection.baseline.trends
    remaining = remaining_structure(selection.final.trends, registry=registry,
                                    status=_statuses(condition_model.mechanism_names, selection, skipped),
                                    explained_something=bool(selection.named))

    # (d) the augmented model with every named effect, written and rerun from its file
    path.parent.mkdir(parents=True, exist_ok=True)
    final = selection.final
    after, trends_after, augmented = baseline, None, None
    if not final.effects and augmented_path.exists():
        augmented_path.unlink()  # left by an earlier diagnosis (overwrite is set): it no longer applies
    if final.effects:
        augmented = condition_model.document
        for name in final.names:
            augmented = augmented_document(augmented, name, final.config_values(name))
        write_model_document(augmented_path, augmented, header=(
            f"{condition_model.name} augmented by the diagnosis of {measurements.file}:\n"
            f"{', '.join(final.names)} added with their fitted parameters (config units)."))
        after = ConditionSet(load_condition_model(augmented_path, registry, cache_dir=cache_dir, device=device),
                             measurements).predict()
        if not np.allclose(after.cof, final.predicted, rtol=1e-9, atol=1e-12):
            raise RuntimeError("the augmented model file does not reproduce the fitted prediction")
        trends_after = residual_trends(measured - after.cof, coordinates, **trend_options)

    result = DiagnosisResult(
        model_name=condition_model.name, data_file=measurements.file, data_sha256=measurements.sha256,
        conditions=measurements.conditions, baseline_mechanisms=condition_model.mechanism_names,
        measured=measured, predicted_before=baseline.cof, predicted_after=after.cof, coordinates=coordinates,
        trends_before=trends_before, trends_after=trends_after, selection=selection, remaining=remaining,
        skipped=skipped, cv_grouping=grouping, fold_count=len(folds), seed=seed, alpha=alpha,
        output_path=path, augmented_model_path=augmented_path if final.effects else None,
        summary_path=summary_path)
    result.groups = group_metrics(measurements.conditions, measured, baseline.cof, after.cof)
    if figures:
        result.figures = _figures(result)

    # (e) the record: runs before and after, the summary group, the JSON summary
    runs = [("baseline", condition_model.document, baseline, selection.baseline)]
    if final.effects:
        runs.append(("augmented", augmented, after, final))
    tried = sorted({fit.name for _, fit in selection.tried})
    plugins = _plugins_used(registry, condition_model.mechanism_names, tried)
    hashes = []
    for index, (label, document, prediction, fit) in enumerate(runs):
        config = {"run": label, "model": document, "data_file": measurements.file,
                  "data_sha256": measurements.sha256, "seed": seed,
                  "labels": {c.name: list(c.labels) for c in coordinates if c.labels}}
        store.commit_run(index=index, config=config, output=run_output(result, prediction, fit=fit),
                         provenance=provenance(device=device, plugins=plugins, started_utc=started_utc,
                                               finished_utc=utc_now(), wall_s=time.perf_counter() - started))
        hashes.append(config_hash(config))
    store.commit_summary(summary_output(result), run_hashes=hashes)
    summary_path.write_text(summary_json(result) + "\n", encoding="utf-8")
    return result


def run_selection(conditions: ConditionSet, measurements: Measurements, registry, *, seed: int = 0,
                  alpha: float = DEFAULT_ALPHA, permutations: int = DEFAULT_PERMUTATIONS,
                  fold_count: int = DEFAULT_FOLD_COUNT, baseline=None):
    """Steps (b) and (c) of `diagnose` on evaluated conditions, nothing written.

    Returns the selection, the coordinates, the skipped candidates, the CV grouping and the folds.
    """
    baseline = baseline if baseline is not None else conditions.predict()
    weights = measurements.weights()
    coordinates = build_coordinates(conditions, baseline)
    trend_options = dict(weights=weights, alpha=alpha, permutations=permutations, seed=seed)
    labels = [f"{c.shoe}|{c.floor}|{c.contaminant}" for c in measurements.conditions]
    grouping = "shoe-floor-contaminant"
    if len(set(labels)) < MIN_GROUPS:
        labels, grouping = [str(i) for i in range(measurements.row_count)], "row"
    folds = make_folds(labels, fold_count, seed=seed)
    fitter = ModelFitter(conditions, measurements.measured_cof, weights, folds, seed=seed)
    candidates, skipped = discover_candidates(registry, conditions)
    selection = select_effects(fitter, candidates, lambda residual: residual_trends(residual, coordinates,
                                                                                     **trend_options), alpha)
    return selection, coordinates, skipped, grouping, folds


def _check_conditions(model, measurements: Measurements) -> None:
    """Every row's shoe and floor must be known to the model; all unknown ones are listed."""
    problems = []
    for index, condition in enumerate(measurements.conditions):
        try:
            model.check_condition(condition)
        except InputError as error:
            problems.append(measurements.located(error, index))
    if problems:
        first = problems[0]
        if len(problems) > 1:
            lines = ", ".join(str(p.line) for p in problems[1:11])
            first = InputError(f"{first.message} (and {len(problems) - 1} more row(s): lines {lines}"
                               f"{' ...' if len(problems) > 11 else ''})", file=first.file, key=first.key,
                               value=first.value, valid=first.valid, line=first.line)
        raise first


def _plugins_used(registry, baseline: tuple[str, ...], candidates: list[str]) -> list[dict]:
    used = []
    for registered in registry.plugins(PluginKind.FRICTION_MECHANISM):
        role = "baseline" if registered.record.name in baseline else (
            "candidate" if registered.record.name in candidates else None)
        if role:
            used.append({"name": registered.record.name, "kind": registered.record.kind.value, "role": role,
                         "version": registered.version, "distribution": registered.distribution})
    return used


def _statuses(baseline: tuple[str, ...], selection: Selection, skipped: list[SkippedCandidate]) -> dict[str, str]:
    """Each mechanism's place in this diagnosis, for the hints on what remains."""
    status = {name: "in the baseline" for name in baseline}
    for skip in skipped:
        status[skip.name] = "not a candidate here (see skipped candidates)"
    for number, fit in selection.tried:
        status.setdefault(fit.name, f"tried, not named (CV p {fit.cv.p_value:.2g} at step {number})")
    for effect in selection.named:
        status[effect.name] = f"named at step {effect.step}"
    return status


def _figures(result: DiagnosisResult) -> dict[str, bytes]:
    from shoetrib.diagnosis.figures import measured_vs_predicted_png, residual_vs_condition_png

    named = result.named_effects
    after = result.predicted_after if named else None
    strongest = result.remaining.trends[0].trend if result.remaining.any else result.trends_before.strongest()
    return {
        "measured_vs_predicted": measured_vs_predicted_png(
            result.measured, result.predicted_before, after,
            title_after=f"with {' + '.join(named)}" if named else "augmented"),
        "residual_vs_condition": residual_vs_condition_png(
            result.coordinates, result.measured - result.predicted_before,
            result.measured - after if after is not None else None,
            extra=strongest.name if strongest is not None else None),
    }


def summary_json(result: DiagnosisResult) -> str:
    """The summary as JSON text (non-finite numbers as null), as a CLI would print it."""
    return json.dumps(result.summary(), indent=2, allow_nan=False)
