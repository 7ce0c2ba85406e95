"""Where results go when no output is named, and where the sub-studies a run reuses are kept.

The one place these folders are spelled: a study, a diagnosis and a verification all keep their
reusable sub-studies (micro sweeps, heel contacts, wear chains) in `cache/` beside their results file,
so two studies written to one folder share them.
"""

from __future__ import annotations

from pathlib import Path

RESULTS_FOLDER = Path("shoetrib-results")
"""Default folder of results files, relative to the working directory."""

CACHE_FOLDER_NAME = "cache"
"""Name of the folder, beside a results file, that holds its sub-studies by config hash."""

DEFAULT_CACHE_DIR = RESULTS_FOLDER / CACHE_FOLDER_NAME
"""The cache of results written to the default folder (`cache_dir_beside` of any file in it)."""


def cache_dir_beside(results_path: str | Path) -> Path:
    """The sub-study cache folder of the results file `results_path` (not created here)."""
    return Path(results_path).parent / CACHE_FOLDER_NAME
