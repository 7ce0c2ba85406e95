"""Check a results file against the layout in `shoetrib.results.schema`."""

from __future__ import annotations

import re
from pathlib import Path

from shoetrib.results import hdf5
from shoetrib.results.schema import FORMAT_MAJOR, LAYOUT, format_major


def _pattern(path: str) -> re.Pattern:
    escaped = re.escape(path).replace(re.escape("<run>"), r"[^/@]+").replace(re.escape("<name>"), r"[^/@]+")
    escaped = escaped.replace(re.escape("<parameter>"), r"[^/@]+")
    return re.compile("^" + escaped + "$")


def _all_paths(handle) -> tuple[set[str], list[str]]:
    """Every group, dataset and attribute path, and the links that point elsewhere (never followed)."""
    h5py = hdf5.h5py()
    paths = {f"/@{key}" for key in handle.attrs}
    links = []

    def visit(name, link):
        if not isinstance(link, h5py.HardLink):
            links.append(f"/{name} is a {'soft' if isinstance(link, h5py.SoftLink) else 'external'} link, "
                         "which is not part of the layout")
            return
        paths.add("/" + name)
        for key in handle[name].attrs:
            paths.add(f"/{name}/@{key}")
    handle.visititems_links(visit)
    return paths, links


def validate(path: str | Path) -> list[str]:
    """Problems found in the file (an empty list means it follows the layout)."""
    h5py = hdf5.h5py()
    try:
        with h5py.File(path, "r") as handle:
            return _problems(handle)
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as error:
        return [f"cannot be read as a whole: {type(error).__name__}: {error}"]


def _problems(handle) -> list[str]:
    h5py = hdf5.h5py()
    problems = []
    version = handle.attrs.get("format_version", "0.0.0")
    if format_major(version) != FORMAT_MAJOR:
        return [f"format_version {version!r} has an unknown major version"]
    present, links = _all_paths(handle)
    problems.extend(links)
    runs = handle.get("runs", getlink=True)
    if isinstance(runs, h5py.HardLink) and not isinstance(handle["runs"], h5py.Group):
        problems.append("/runs is not a group")
        run_ids = []
    else:
        run_ids = list(handle["runs"]) if isinstance(runs, h5py.HardLink) else []
    patterns = [(_pattern(entry.path), entry) for entry in LAYOUT]
    # Groups on the way to a layout entry (`/runs/<run>/series/<name>`) are part of it too.
    ancestors = {_pattern("/".join(entry.path.split("/")[:depth]))
                 for entry in LAYOUT for depth in range(2, entry.path.count("/") + 1)}
    for entry in LAYOUT:
        if not entry.required:
            continue
        targets = [entry.path.replace("<run>", run) for run in run_ids] if "<run>" in entry.path else [entry.path]
        for target in targets:
            if target not in present:
                problems.append(f"missing required {entry.kind} {target}")
    for path_in_file in sorted(present):
        matches = [entry for pattern, entry in patterns if pattern.match(path_in_file)]
        # A dataset's `unit`, and its `meaning` where its study kind declares it (shoetrib.results.declared).
        is_unit_attribute = path_in_file.endswith("/@unit") or path_in_file.endswith("/@meaning")
        is_group_of_entries = any(pattern.match(path_in_file) for pattern in ancestors)
        if not matches and not is_unit_attribute and not is_group_of_entries:
            problems.append(f"{path_in_file} is not part of the layout")
        for entry in matches:
            if entry.kind == "dataset" and entry.unit == "per dataset":
                if "unit" not in handle[path_in_file].attrs:
                    problems.append(f"{path_in_file} has no unit attribute")
    return problems
