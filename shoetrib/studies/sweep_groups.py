"""Groups of runs in a sweep that differ only in one swept key (a load sweep per heel design, say)."""

from __future__ import annotations

import json

import numpy as np


def groups_apart_from(runs, key: str) -> tuple[dict[str, list[int]], np.ndarray]:
    """Runs grouped by every swept value except `key`: {label: run indices} and each run's group number.

    The label is the JSON of the group's other swept values, so a fit's model text says which
    runs it covers.
    """
    groups: dict[str, list[int]] = {}
    for index, run in enumerate(runs):
        others = {k: v for k, v in run.config["sweep"].items() if k != key}
        groups.setdefault(json.dumps(others, sort_keys=True), []).append(index)
    group_of_run = np.zeros(len(runs), dtype=np.int64)
    for number, members in enumerate(groups.values()):
        group_of_run[members] = number
    return groups, group_of_run
