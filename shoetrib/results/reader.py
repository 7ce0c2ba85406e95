"""Read a results file into numpy arrays: `open_results(path).runs[0].series("normal_force")`."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.results import hdf5
from shoetrib.results.schema import FORMAT_MAJOR, format_major


class _DatasetAccess:
    """Value lookups shared by a run and the summary (each stores (value, unit) pairs)."""

    def scalar(self, name: str) -> float:
        return self.scalars[name][0]

    def field(self, name: str) -> np.ndarray:
        return self.fields[name][0]

    def series(self, name: str) -> dict[str, Any]:
        """{'step', 'time', 'value'} arrays plus 'time_unit' and 'unit'."""
        return self.series_data[name]


@dataclass
class RunView(_DatasetAccess):
    """One completed run, read eagerly: config, provenance and every dataset as numpy with its unit."""

    run_id: str
    config_hash: str
    index: int
    config: dict[str, Any]
    provenance: dict[str, Any]
    scalars: dict[str, tuple[float, str]]
    inputs: dict[str, tuple[np.ndarray, str]]
    fields: dict[str, tuple[np.ndarray, str]]
    series_data: dict[str, dict[str, Any]]
    fits: dict[str, dict[str, Any]]


@dataclass
class SummaryView(_DatasetAccess):
    """The study-level `/summary` group: fits and fields across runs."""

    attributes: dict[str, Any]
    scalars: dict[str, tuple[float, str]]
    fields: dict[str, tuple[np.ndarray, str]]
    series_data: dict[str, dict[str, Any]]
    fits: dict[str, dict[str, Any]]


@dataclass
class Results:
    path: Path
    attributes: dict[str, Any]
    runs: list[RunView]
    summary: SummaryView | None = None

    def run(self, run_id: str) -> RunView:
        for view in self.runs:
            if view.run_id == run_id:
                return view
        raise KeyError(run_id)


MAX_DATASET_BYTES = 256 * 2**20
"""Largest dataset read (256 MiB); a bigger one is refused before a byte of it is read."""
MAX_ATTRIBUTE_BYTES = 2**20
"""Largest attribute read (1 MiB); shoetrib writes attributes of a few kB at most."""

_VALID_FILE = "a results file written by shoetrib (see `shoetrib inspect` and the README's layout)"


class _Malformed(Exception):
    """A part of the file that does not follow the layout; `where` is its path in the file."""

    def __init__(self, where: str, message: str, value: Any = None):
        super().__init__(message)
        self.where, self.message, self.value = where, message, value


def _member(group, name: str, where: str):
    """`group[name]`, refusing anything but a hard link (an external link is never followed)."""
    h5py = hdf5.h5py()
    link = group.get(name, getlink=True)
    if link is None:
        return None
    if isinstance(link, h5py.ExternalLink):
        raise _Malformed(f"{where}/{name}", "is an external link to another file; shoetrib never follows one",
                         f"{link.filename}:{link.path}")
    if not isinstance(link, h5py.HardLink):
        raise _Malformed(f"{where}/{name}", "is a soft link; a results file holds none")
    return group[name]


def _members(group, where: str):
    for name in list(group):
        yield name, _member(group, name, where)


def _subgroup(group, name: str, where: str, *, required: bool = False):
    h5py = hdf5.h5py()
    member = _member(group, name, where)
    if member is None:
        if required:
            raise _Malformed(f"{where}/{name}", "is missing")
        return None
    if not isinstance(member, h5py.Group):
        raise _Malformed(f"{where}/{name}", "should be a group, not a dataset")
    return member


def _bounded(value: Any, where: str) -> Any:
    if isinstance(value, bytes):
        try:
            value = value.decode("utf-8")
        except UnicodeDecodeError:
            raise _Malformed(where, "is not UTF-8 text") from None
    if isinstance(value, str) and len(value) > MAX_ATTRIBUTE_BYTES:
        raise _Malformed(where, f"holds {len(value)} characters, more than the {MAX_ATTRIBUTE_BYTES} read")
    if isinstance(value, np.ndarray) and value.dtype.kind == "O":
        return [_bounded(v, where) for v in value.tolist()]
    return value.item() if isinstance(value, np.generic) else value


def _attrs(obj, where: str) -> dict[str, Any]:
    out = {}
    for key in list(obj.attrs):
        attribute = obj.attrs.get_id(key)
        size = int(np.prod(attribute.shape or (), dtype=np.int64)) * attribute.dtype.itemsize
        if size > MAX_ATTRIBUTE_BYTES:
            raise _Malformed(f"{where}/@{key}", f"is {size} bytes, more than the {MAX_ATTRIBUTE_BYTES} read")
        out[key] = _bounded(obj.attrs[key], f"{where}/@{key}")
    return out


def _read_dataset(dataset, where: str) -> Any:
    """The dataset's value, refused before reading when it is larger than MAX_DATASET_BYTES."""
    h5py = hdf5.h5py()
    if not isinstance(dataset, h5py.Dataset):
        raise _Malformed(where, "should be a dataset, not a group")
    if dataset.shape is None:
        raise _Malformed(where, "is an empty dataset")
    kind = dataset.dtype.kind
    if kind not in "biufSOU":
        raise _Malformed(where, f"has an unsupported type {dataset.dtype}")
    size = int(np.prod(dataset.shape, dtype=np.float64)) * dataset.dtype.itemsize
    if size > MAX_DATASET_BYTES:
        raise _Malformed(where, f"is {size / 2**20:.0f} MiB ({' x '.join(map(str, dataset.shape))} values), "
                                f"more than the {MAX_DATASET_BYTES // 2**20} MiB a reader takes")
    value = dataset[()]
    if kind in "SOU":
        if np.ndim(value) != 0:
            raise _Malformed(where, "is an array of strings; only a single string is read")
        return _bounded(value, where)
    return value


def _number_or_array(dataset, where: str) -> float | np.ndarray:
    value = _read_dataset(dataset, where)
    if isinstance(value, str):
        raise _Malformed(where, "holds text where a number or array is expected", value[:80])
    return float(value) if np.ndim(value) == 0 else np.asarray(value)


def _unit(dataset, where: str) -> str:
    unit = _attrs(dataset, where).get("unit", "")
    return unit if isinstance(unit, str) else str(unit)


def _quantities(group, name: str, where: str) -> dict[str, tuple[Any, str]]:
    section = _subgroup(group, name, where)
    if section is None:
        return {}
    out = {}
    for key, dataset in _members(section, f"{where}/{name}"):
        path = f"{where}/{name}/{key}"
        out[key] = (_number_or_array(dataset, path), _unit(dataset, path))
    return out


def _series_and_fits(group, where: str) -> tuple[dict, dict]:
    series = {}
    section = _subgroup(group, "series", where)
    for name, sgroup in _members(section, f"{where}/series") if section is not None else ():
        path = f"{where}/series/{name}"
        if not isinstance(sgroup, hdf5.h5py().Group):
            raise _Malformed(path, "should be a group of step, time and value")
        parts = {}
        for part in ("step", "time", "value"):
            dataset = _member(sgroup, part, path)
            if dataset is None:
                raise _Malformed(f"{path}/{part}", "is missing")
            parts[part] = np.atleast_1d(_number_or_array(dataset, f"{path}/{part}"))
        series[name] = {**parts, "time_unit": _unit(sgroup["time"], f"{path}/time"),
                        "unit": _unit(sgroup["value"], f"{path}/value")}
    fits = {}
    section = _subgroup(group, "fits", where)
    for name, fgroup in _members(section, f"{where}/fits") if section is not None else ():
        path = f"{where}/fits/{name}"
        if not isinstance(fgroup, hdf5.h5py().Group):
            raise _Malformed(path, "should be a group of fitted parameters")
        fits[name] = {"model": str(_attrs(fgroup, path).get("model", "")),
                      **{k: (_number_or_array(d, f"{path}/{k}"), _unit(d, f"{path}/{k}"))
                         for k, d in _members(fgroup, path)}}
    return series, fits


def _read_run(run_id: str, group, attributes: dict[str, Any]) -> RunView:
    where = f"/runs/{run_id}"
    series, fits = _series_and_fits(group, where)
    config_dataset = _member(group, "config", where)
    if config_dataset is None:
        raise _Malformed(f"{where}/config", "is missing")
    text = _read_dataset(config_dataset, f"{where}/config")
    try:
        config = json.loads(text) if isinstance(text, str) else None
    except (json.JSONDecodeError, RecursionError):
        config = None
    if not isinstance(config, dict):
        raise _Malformed(f"{where}/config", "is not a JSON object (the resolved run config)",
                         str(text)[:80])
    if "config_hash" not in attributes or "index" not in attributes:
        raise _Malformed(where, "lacks its config_hash or index attribute")
    index = attributes["index"]
    if isinstance(index, bool) or not isinstance(index, (int, np.integer, float)) or index != int(index):
        raise _Malformed(f"{where}/@index", "is not an integer", index)
    provenance = _subgroup(group, "provenance", where)
    return RunView(
        run_id=run_id,
        config_hash=str(attributes["config_hash"]),
        index=int(index),
        config=config,
        provenance=_attrs(provenance, f"{where}/provenance") if provenance is not None else {},
        scalars=_quantities(group, "scalars", where),
        inputs=_quantities(group, "inputs", where),
        fields=_quantities(group, "fields", where),
        series_data=series,
        fits=fits,
    )


def open_results(path: str | Path) -> Results:
    """Read every completed run of a results file. Refuses a file of an unknown major version.

    Reads are bounded (MAX_DATASET_BYTES, MAX_ATTRIBUTE_BYTES) and external links are refused, not
    followed; a file that does not follow the layout raises InputError naming the path inside it.
    """
    h5py = hdf5.h5py()
    path = Path(path)
    if path.is_dir():
        raise InputError("is a folder, not a results file", file=str(path), valid=_VALID_FILE)
    try:
        handle = h5py.File(path, "r")
    except (OSError, ValueError) as error:
        raise InputError(f"cannot open results file: {error}", file=str(path), valid=_VALID_FILE) from None
    try:
        with handle:
            return _read_results(path, handle)
    except _Malformed as problem:
        raise InputError(f"results file does not follow the layout: {problem.where} {problem.message}",
                         file=str(path), value=problem.value, valid=_VALID_FILE) from None
    except (OSError, KeyError, ValueError, TypeError, AttributeError, RuntimeError) as error:
        raise InputError(f"cannot read results file: {type(error).__name__}: {error}", file=str(path),
                         valid=_VALID_FILE) from None


def _read_results(path: Path, handle) -> Results:
    attributes = _attrs(handle, "")
    version = attributes.get("format_version")
    if format_major(version) != FORMAT_MAJOR:
        raise InputError("not a shoetrib results file of a known format version", file=str(path),
                         value=version, valid=f"{FORMAT_MAJOR}.x.y")
    runs_group = _subgroup(handle, "runs", "", required=True)
    runs = []
    for run_id, group in _members(runs_group, "/runs"):
        if not isinstance(group, hdf5.h5py().Group):
            raise _Malformed(f"/runs/{run_id}", "should be a group")
        run_attributes = _attrs(group, f"/runs/{run_id}")
        if run_attributes.get("status") == "complete":
            runs.append(_read_run(run_id, group, run_attributes))
    summary = None
    group = _subgroup(handle, "summary", "")
    if group is not None:
        series, fits = _series_and_fits(group, "/summary")
        summary = SummaryView(attributes=_attrs(group, "/summary"), scalars=_quantities(group, "scalars", "/summary"),
                              fields=_quantities(group, "fields", "/summary"), series_data=series, fits=fits)
    runs.sort(key=lambda view: view.index)
    return Results(path=path, attributes=attributes, runs=runs, summary=summary)
