"""The whole-shoe study's load-weighted share of its micro response read from runs whose mesh under-resolved
their contact (shoetrib.studies.shoe_cof.under_resolved_contact_share), computed here by hand."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shoetrib.studies.shoe_cof import under_resolved_contact_share


class _Run:
    def __init__(self, pressure_pa: float, resolved: float | None):
        self.scalars = {"mean_pressure": (pressure_pa, "Pa")}
        if resolved is not None:
            self.scalars["contact_resolved"] = (resolved, "1")

    def scalar(self, name: str) -> float:
        return self.scalars[name][0]


def _contact(runs, face_pressure, face_area):
    field = SimpleNamespace(face_pressure=np.asarray(face_pressure), face_area=np.asarray(face_area), speed=1.0)
    return SimpleNamespace(micro_sweeps=((1.0, SimpleNamespace(runs=runs)),), field=field)


def test_the_share_is_the_load_weighted_flag_interpolated_between_the_swept_pressures():
    """Runs at 4e5 (resolved) and 1e5 Pa (not), listed unsorted. Faces of equal area at 1e5, 2.5e5 (halfway:
    half its response from the under-resolved run) and 4e5 Pa, one unloaded face:
    (1e5 x 1 + 2.5e5 x 0.5 + 4e5 x 0) / 7.5e5 = 0.3 (to rounding)."""
    runs = [_Run(4e5, 1.0), _Run(1e5, 0.0)]
    pressure = [0.0, 1e5, 2.5e5, 4e5]
    contact = _contact(runs, pressure, [1e-4] * 4)
    assert under_resolved_contact_share(contact, np.array(pressure)) == pytest.approx(0.3, rel=1e-12)
    assert under_resolved_contact_share(_contact([_Run(4e5, 1.0), _Run(1e5, 1.0)], pressure, [1e-4] * 4),
                                        np.array(pressure)) == 0.0


def test_runs_without_the_flag_give_nan():
    """3-D runs and sweeps cached before the flag existed store none: nothing to weigh."""
    contact = _contact([_Run(1e5, None), _Run(4e5, None)], [1e5, 4e5], [1e-4, 1e-4])
    assert math.isnan(under_resolved_contact_share(contact, np.array([1e5, 4e5])))


def test_the_whole_shoe_study_stores_and_prints_the_share_of_its_sweep(tmp_path):
    """shoe_small.toml: 50 um micro elements on 2.5 um tips, so every micro run is under-resolved (checked in its
    cached sweep) and the whole load is read from them: share 1, in the file and the printed line."""
    import tomllib
    from pathlib import Path

    from shoetrib.results.reader import open_results
    from shoetrib.results.validate import validate
    from shoetrib.runner.study import run_study
    from shoetrib.studies.shoe_cof import headline

    study = tomllib.loads((Path(__file__).parent / "shoe_small.toml").read_text())
    path = run_study(study, output=tmp_path / "shoe.h5").path
    assert validate(path) == []
    (sweep,) = (tmp_path / "cache").glob("micro-*.h5")
    assert [run.scalar("contact_resolved") for run in open_results(sweep).runs] == [0.0] * 5
    run = open_results(path).runs[0]
    assert run.scalar("micro_contact_under_resolved_share") == 1.0
    assert "100 % of the load read from micro runs with under-resolved contact" in headline(run)
