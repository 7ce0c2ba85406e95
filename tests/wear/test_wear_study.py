"""The wear study kind end to end: bad input refused before compute, a stop kept with its reason, the example."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study
from shoetrib.wear.loop import StopReason

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "wear" / "treaded_heel_wear.toml"

SMALL = {
    "study": {"kind": "wear", "name": "wear-small"},
    "geometry": {"source": "parametric-heel", "heel_length_mm": 30.0, "heel_width_mm": 30.0,
                 "heel_thickness_mm": 10.0},
    "material": {"law": "elastic", "youngs_modulus_mpa": 8.0, "poisson_ratio": 0.49},
    "wear": {"law": "archard", "k_mm3_nm": 0.005},
    "schedule": {"angles_deg": [0.0]},
    "reference": {"normal_force_n": 40.0, "angle_deg": 0.0},
    "loop": {"iterations": 1},
    "mesh": {"element_size_mm": 6.0},
}


def with_changes(**tables):
    config = copy.deepcopy(SMALL)
    for table, values in tables.items():
        if table == "wear" and "law" in values:  # another law: its own parameters only
            config["wear"] = {}
        config.setdefault(table, {}).update(values)
    return config


@pytest.mark.parametrize("table, values, key", [
    ("wear", {"k_mm3_nm": -0.001}, "wear.k_mm3_nm"),
    ("wear", {"law": "power-law", "n": 3.5}, "wear.n"),
    ("schedule", {"speed_m_s": 0.0}, "schedule.speed_m_s"),
    ("schedule", {"duration_s": 0.0}, "schedule.duration_s"),
    ("loop", {"mode": "fast"}, "loop.mode"),
    ("wear", {"law": "frictional-energy"}, "loop.shear_cof"),
    ("geometry", {"texture": True}, "geometry.texture"),
])
def test_bad_input_is_refused_before_compute(tmp_path, table, values, key):
    with pytest.raises(InputError) as raised:
        run_study(with_changes(**{table: values}), output=tmp_path / "bad.h5")
    assert raised.value.key == key
    assert not (tmp_path / "bad.h5").exists()


def test_mesh_turned_inside_out_stops_and_keeps_the_last_good_iteration(tmp_path):
    # A 3 mm cap through a 3 mm first layer with remeshing off inverts the first layer at once.
    config = with_changes(loop={"iterations": 2, "depth_cap_mm": 3.0, "remesh": False},
                          mesh={"element_size_mm": 6.0, "contact_refinement": 2.0})
    results = open_results(run_study(config, output=tmp_path / "stop.h5").path)
    assert [run.scalar("stopped") for run in results.runs] == [0.0, 1.0, 1.0]
    assert results.runs[1].scalar("stop_reason") == StopReason.MESH_INVERTED
    assert results.runs[1].scalar("last_good_iteration") == 0
    assert "node_positions" in results.runs[0].fields
    assert results.summary.scalar("stop_reason") == StopReason.MESH_INVERTED


def test_mesh_turned_inside_out_is_remeshed_and_the_study_goes_on(tmp_path):
    """A step deeper than the first layer with remeshing on: the inverted moved mesh is regenerated, not pressed."""
    config = with_changes(loop={"iterations": 1, "depth_cap_mm": 5.0, "remesh": True},
                          mesh={"element_size_mm": 6.0, "contact_refinement": 2.0})
    results = open_results(run_study(config, output=tmp_path / "remeshed.h5").path)
    worn = results.runs[1]
    assert worn.scalar("stopped") == 0.0 and worn.scalar("remeshed") == 1.0
    assert worn.scalar("scaled_jacobian_min") > 0.0 and worn.scalar("contact_area") > 0.0


def test_resume_recomputes_from_checkpoints_with_the_same_numbers(tmp_path):
    config = with_changes(loop={"iterations": 2})
    first = open_results(run_study(config, output=tmp_path / "a.h5").path)
    # A fresh output and cache: every iteration recomputed from the design, the same numbers.
    import shutil
    shutil.rmtree(tmp_path / "cache")
    again = open_results(run_study(config, output=tmp_path / "b.h5").path)
    for one, two in zip(first.runs, again.runs):
        assert one.scalar("volume") == two.scalar("volume")
    lost = first.summary.series("volume_lost")["value"]
    assert lost[0] == 0.0 and np.all(np.diff(lost) > 0.0)
    from shoetrib.report.page import make_report

    names = [path.name for path in make_report(tmp_path / "a.h5", tmp_path / "report")]
    assert names[:5] == ["wear-history.png", "wear-depth-0000.png", "wear-depth-0001.png", "wear-depth-0002.png",
                         "wear-progression.gif"]
    assert names[5] == "material-0.png"  # the outsole's E'(f), tan delta(f)
    assert names[6] == "index.html" and "outsole-0002.stl" in names and "outsole-0002.vtu" in names


@pytest.mark.slow
def test_example_study_runs_shortened(tmp_path):
    config = tomllib.loads(EXAMPLE.read_text())
    config["loop"]["iterations"] = 1
    config["mesh"]["element_size_mm"] = 6.0
    for table in ("shoe_surface", "floor_surface", "contaminant", "micro", "mechanisms"):
        config.pop(table)  # the COF over life has its own test, on a coarse micro model
    results = open_results(run_study(config, output=tmp_path / "example.h5").path)
    worn = results.runs[1]
    assert worn.scalar("volume_balance_error") < 0.02
    assert worn.scalar("peak_wear_depth_iteration") == pytest.approx(2e-4, rel=1e-9)
    assert worn.field("wear_depth").max() == pytest.approx(2e-4, rel=1e-9)
    assert worn.field("block_worn_through").sum() == 0  # 0.2 mm of a 3 mm tread
