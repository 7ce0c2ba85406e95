"""Crash-safe writing of a study's results file.

Each completed run is committed by writing a new copy of the file beside it (the previous runs
plus the new one), flushing it to disk, and atomically renaming it over the old file. A process
killed at any moment therefore leaves either the previous file or the new one, never a torn file:
every completed run survives, and `--resume` finds them by config hash.
"""

from __future__ import annotations

import json
import os
import shutil
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib import __version__
from shoetrib.inputs.config import canonical_json, config_hash
from shoetrib.foundation.errors import InputError
from shoetrib.results import hdf5
from shoetrib.results.declared import OutputScope, check_output, meanings
from shoetrib.results.lock import ResultsLock
from shoetrib.results.output import RunOutput
from shoetrib.results.paths import check_output_file, make_parent_folders, remove_folders
from shoetrib.results.schema import FORMAT_MAJOR, FORMAT_VERSION, format_major


def utc_now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def _write_quantity(group, name: str, quantity, meaning: str | None = None) -> None:
    dataset = group.create_dataset(name, data=np.asarray(quantity.value))
    dataset.attrs["unit"] = quantity.unit
    if meaning:
        dataset.attrs["meaning"] = meaning


def write_run(group, output: RunOutput, meaning: dict[tuple[str, str], str] | None = None) -> None:
    """Write a run's output below an open HDF5 group; `meaning` ({(section, name): text}, as
    `shoetrib.results.declared.meanings` gives it) adds a `meaning` attribute to each dataset it names
    (a series: its value)."""
    meaning = meaning or {}
    for section, quantities in (("scalars", output.scalars), ("inputs", output.inputs),
                                ("fields", output.fields)):
        if quantities:
            target = group.create_group(section)
            for name, quantity in quantities.items():
                _write_quantity(target, name, quantity, meaning.get((section, name)))
    if output.series:
        series_group = group.create_group("series")
        for name, series in output.series.items():
            target = series_group.create_group(name)
            step = series.step if series.step is not None else np.arange(len(series.time))
            target.create_dataset("step", data=np.asarray(step, dtype=np.int64))
            target.create_dataset("time", data=np.asarray(series.time, dtype=np.float64)).attrs["unit"] = series.time_unit
            value = target.create_dataset("value", data=np.asarray(series.value, dtype=np.float64))
            value.attrs["unit"] = series.unit
            if meaning.get(("series", name)):
                value.attrs["meaning"] = meaning[("series", name)]
    if output.fits:
        fits_group = group.create_group("fits")
        for name, fit in output.fits.items():
            target = fits_group.create_group(name)
            target.attrs["model"] = fit.model
            for parameter, quantity in fit.parameters.items():
                _write_quantity(target, parameter, quantity, meaning.get(("fits", f"{name}/{parameter}")))


class ResultsFile:
    """The results file of one study, opened for adding completed runs.

    Without `resume` an existing file is refused unless `overwrite` is set (then it is replaced at
    the first commit, never before); with `resume` its completed runs are kept and reported by
    `completed_hashes()`.

    The file is locked for this writer from the constructor until `close()` (or the end of the
    process): a second writer is refused at once, naming this process, and a refused writer never
    touches the file, its `.tmp` copy or its lock. Use it as a context manager or call `close()`.

    `outputs` are the study kind's declared outputs (`StudyKindRecord.outputs`): when given, a run or
    summary that writes a dataset they do not declare, or another unit, is refused before it is written
    (`shoetrib.results.declared.UndeclaredOutputError`), and each dataset gets its declared meaning.
    """

    def __init__(self, path: str | Path, *, study_name: str, study_kind: str,
                 study_source: dict[str, Any], resume: bool = False, overwrite: bool = False,
                 outputs: tuple = ()):
        self.path = check_output_file(path)
        self.outputs = tuple(outputs)
        self.study_attributes = {
            "format_version": FORMAT_VERSION,
            "software": "shoetrib",
            "software_version": __version__,
            "study_name": study_name,
            "study_kind": study_kind,
            "study_source_json": json.dumps(study_source, sort_keys=True, default=str),
        }
        self._fresh = True
        self._completed: dict[str, str] = {}
        self._model_versions: dict[str, str | None] = {}
        self._created_folders = make_parent_folders(self.path)
        self._lock = ResultsLock(self.path)
        try:
            self._lock.acquire()
        except InputError:
            remove_folders(self._created_folders)
            raise
        try:
            if self.path.exists():
                if resume:
                    self._completed = self._read_completed()
                    self._fresh = False
                elif not overwrite:
                    raise InputError("output file exists", file=str(self.path),
                                     valid="pass --resume to finish its study, --overwrite to replace it, "
                                           "or -o another path")
            # Only the lock holder may remove a copy a killed commit left (the real file is intact).
            self._discard_leftover_temporary()
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        """Release the lock (the results file stays as the last commit left it).

        Folders made for a file that was never written are removed again, so a study refused or
        failed before its first commit leaves nothing behind.
        """
        self._lock.release()
        if self._fresh and not self.path.exists():
            remove_folders(self._created_folders)

    def __enter__(self) -> "ResultsFile":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def _temporary(self) -> Path:
        return self.path.with_name(self.path.name + ".tmp")

    def _discard_leftover_temporary(self) -> None:
        if self._temporary.exists():
            self._temporary.unlink()

    def _read_completed(self) -> dict[str, str]:
        h5py = hdf5.h5py()
        try:
            with h5py.File(self.path, "r") as handle:
                version = handle.attrs.get("format_version")
                if format_major(version) != FORMAT_MAJOR:
                    raise InputError("results file has an unknown format major version", file=str(self.path),
                                     value=version, valid=f"{FORMAT_MAJOR}.x.y")
                if handle.attrs.get("study_name") != self.study_attributes["study_name"]:
                    raise InputError("results file belongs to another study", file=str(self.path),
                                     value=handle.attrs.get("study_name"),
                                     valid=self.study_attributes["study_name"])
                runs = handle.get("runs")
                if not isinstance(runs, h5py.Group):
                    raise InputError("results file has no /runs group", file=str(self.path), key="/runs")
                completed = {}
                for name in runs:
                    if not isinstance(runs.get(name, getlink=True), h5py.HardLink):
                        raise InputError("results file links to outside data; it is not resumed",
                                         file=str(self.path), key=f"/runs/{name}")
                    group = runs[name]
                    if group.attrs.get("status") == "complete":
                        digest = str(group.attrs["config_hash"])
                        completed[digest] = name
                        provenance = group.get("provenance")
                        if isinstance(provenance, h5py.Group):
                            self._model_versions[digest] = provenance.attrs.get("model_version_json")
                return completed
        except OSError as error:
            raise InputError(f"cannot read results file to resume: {error}", file=str(self.path)) from None
        except (KeyError, ValueError, TypeError, AttributeError) as error:
            raise InputError(f"results file is malformed, so it cannot be resumed: {error}",
                             file=str(self.path), valid="a file written by shoetrib, or --overwrite") from None

    def completed_hashes(self) -> set[str]:
        return set(self._completed)

    def stored_model_version(self, digest: str) -> dict[str, Any] | None:
        """The model version a kept run was computed by (None if it recorded none)."""
        text = self._model_versions.get(digest)
        try:
            return json.loads(text) if isinstance(text, str) else None
        except json.JSONDecodeError:
            return None

    def _atomic_update(self, write) -> None:
        """Apply `write(handle)` to a copy of the file, flush it to disk, then rename it into place."""
        h5py = hdf5.h5py()
        if not self._lock.held:
            raise RuntimeError(f"{self.path}: results file committed to after close()")
        temporary = self._temporary
        if self._fresh:
            if temporary.exists():
                temporary.unlink()
        else:
            shutil.copyfile(self.path, temporary)
        with h5py.File(temporary, "a") as handle:
            if self._fresh:
                handle.attrs.update(self.study_attributes)
                handle.attrs["created_utc"] = utc_now()
                handle.create_group("runs")
            write(handle)
            handle.flush()
        with open(temporary, "rb+") as raw:
            os.fsync(raw.fileno())
        os.replace(temporary, self.path)
        self._fresh = False

    def _checked(self, output: RunOutput, scope: OutputScope) -> dict[tuple[str, str], str]:
        """The declared meanings of `output`'s datasets, after refusing anything the kind did not declare."""
        if not self.outputs:
            return {}
        check_output(output, self.outputs, scope, kind=self.study_attributes["study_kind"])
        return meanings(output, self.outputs, scope)

    def commit_run(self, *, index: int, config: dict[str, Any], provenance: dict[str, Any],
                   output: RunOutput) -> str:
        """Add one completed run, atomically. Returns its run id."""
        meaning = self._checked(output, OutputScope.RUN)
        digest = config_hash(config)
        run_id = f"run-{index:04d}-{digest[:12]}"

        def write(handle) -> None:
            runs = handle["runs"]
            if run_id in runs:  # a run with this config was committed before: replace it whole
                del runs[run_id]
            group = runs.create_group(run_id)
            group.attrs["config_hash"] = digest
            group.attrs["index"] = index
            group.create_dataset("config", data=canonical_json(config))
            provenance_group = group.create_group("provenance")
            for key, value in provenance.items():
                provenance_group.attrs[key] = value
            write_run(group, output, meaning)
            # Marked complete last: a reader never mistakes a half-written run for a result.
            group.attrs["status"] = "complete"

        self._atomic_update(write)
        self._completed[digest] = run_id
        return run_id

    def commit_summary(self, output: RunOutput, *, run_hashes: list[str]) -> None:
        """Replace the study-level summary (fits across runs), atomically."""
        meaning = self._checked(output, OutputScope.SUMMARY)

        def write(handle) -> None:
            if "summary" in handle:
                del handle["summary"]
            group = handle.create_group("summary")
            group.attrs["run_hashes_json"] = json.dumps(run_hashes)
            group.attrs["finished_utc"] = utc_now()
            write_run(group, output, meaning)

        self._atomic_update(write)
