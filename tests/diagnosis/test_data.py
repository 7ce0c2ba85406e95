"""Bad measurement files are refused by line and column, with exit code 2 and nothing written."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from shoetrib.diagnosis import diagnose, read_measurements
from shoetrib.foundation.errors import EXIT_BAD_INPUT, InputError

sys.path.insert(0, str(Path(__file__).parent))
import hidden_effects  # noqa: E402
import third_party  # noqa: E402

HEADER = "shoe,floor,contaminant,viscosity_pa_s,speed_m_s,normal_force_n,angle_deg,measured_cof"
GOOD_ROW = "S1,vinyl,water,0.00089,0.3,200,7,0.18"


def write(tmp_path: Path, *lines: str, name: str = "data.csv") -> Path:
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_good_file_reads_in_si(tmp_path):
    path = write(tmp_path, "# measured on the slip tester", HEADER + ",measured_cof_sd,n_trials,operator",
                 GOOD_ROW + ",0.02,5,AB", "", "S4,ceramic,dry,0,1.0,400,4.5,0.30,0.04,5,AB")
    data = read_measurements(path)
    assert data.row_count == 2
    first, second = data.conditions
    assert (first.line, second.line) == (3, 5)
    assert first.angle == pytest.approx(math.radians(7.0))
    assert second.viscosity == 0.0 and second.contaminant == "dry"
    np.testing.assert_allclose(data.measured_cof, [0.18, 0.30])
    # weights are inverse variances of the means, normalised to mean 1: sd 0.02 weighs 4x sd 0.04
    weights = data.weights()
    assert weights.mean() == pytest.approx(1.0) and weights[0] / weights[1] == pytest.approx(4.0)
    assert data.ignored_columns == ("operator",)


CASES = [
    # (id, lines, line, column, words in the message)
    ("negative-viscosity", [HEADER, GOOD_ROW, "S1,vinyl,water,-0.001,0.3,200,7,0.18"], 3, "viscosity_pa_s",
     ["impossible value", ">= 0"]),
    ("nan", [HEADER, "S1,vinyl,water,0.00089,0.3,200,7,NaN"], 2, "measured_cof", ["not a finite number"]),
    ("missing-value", [HEADER, GOOD_ROW, GOOD_ROW, "S1,vinyl,water,0.00089,,200,7,0.18"], 4, "speed_m_s",
     ["missing value"]),
    ("zero-speed", [HEADER, "S1,vinyl,water,0.00089,0,200,7,0.18"], 2, "speed_m_s", ["impossible value", "> 0"]),
    ("text-in-number", [HEADER, "S1,vinyl,water,0.00089,0.3,two hundred,7,0.18"], 2, "normal_force_n",
     ["not a number"]),
    ("angle-90", [HEADER, "S1,vinyl,water,0.00089,0.3,200,90,0.18"], 2, "angle_deg", ["< 90"]),
    ("short-row", [HEADER, "S1,vinyl,water,0.00089,0.3,200"], 2, None, ["6 fields", "header has 8"]),
    ("missing-column", [HEADER.replace(",angle_deg", ""), "S1,vinyl,water,0.00089,0.3,200,0.18"], 1, "angle_deg",
     ["missing required column"]),
    ("misspelt-column", [HEADER.replace("speed_m_s", "speed_ms"), GOOD_ROW], 1, "speed_ms",
     ["did you mean 'speed_m_s'"]),
    ("trials-without-sd", [HEADER + ",n_trials", GOOD_ROW + ",5"], 1, "n_trials", ["without measured_cof_sd"]),
    ("fractional-trials", [HEADER + ",measured_cof_sd,n_trials", GOOD_ROW + ",0.02,2.5"], 2, "n_trials",
     ["not an integer"]),
    ("header-only", [HEADER], 1, None, ["no data rows"]),
]


@pytest.mark.parametrize("lines,line,column,words", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_rows_are_located(tmp_path, lines, line, column, words):
    path = write(tmp_path, *lines)
    with pytest.raises(InputError) as caught:
        read_measurements(path)
    error = caught.value
    assert error.exit_code == EXIT_BAD_INPUT
    assert error.file == str(path) and error.line == line
    if column:
        assert error.key == column
    text = str(error)
    assert f"{path}:{line}" in text
    for word in words:
        assert word in text


def test_every_bad_cell_is_listed(tmp_path):
    path = write(tmp_path, HEADER, "S1,vinyl,water,-1,0.3,200,7,0.18", GOOD_ROW, "S1,vinyl,water,0.001,0.3,200,7,nan")
    with pytest.raises(InputError) as caught:
        read_measurements(path)
    assert caught.value.problems == [(2, "viscosity_pa_s", "impossible value"),
                                     (4, "measured_cof", "not a finite number")]
    assert "line 4 measured_cof" in str(caught.value)


def test_empty_and_missing_files(tmp_path):
    with pytest.raises(InputError, match="no header row"):
        read_measurements(write(tmp_path, "# only a comment"))
    with pytest.raises(InputError, match="not found"):
        read_measurements(tmp_path / "absent.csv")


def test_unknown_shoe_is_refused_by_line_before_anything_is_written(tmp_path):
    lines = [HEADER] + [GOOD_ROW] * 9 + ["S9,vinyl,water,0.00089,0.3,200,7,0.18",
                                         "S1,terrazzo,water,0.00089,0.3,200,7,0.18"]
    path = write(tmp_path, *lines)
    output = tmp_path / "out" / "diagnosis.h5"
    with pytest.raises(InputError) as caught:
        diagnose(hidden_effects.model_document(), path, output=output, registry=third_party.registry())
    error = caught.value
    assert (error.line, error.key, error.value) == (11, "shoe", "S9")
    assert "S1, S4, S6" in str(error) and "1 more row(s): lines 12" in str(error)
    assert not output.parent.exists()


def test_bad_model_file_is_refused(tmp_path):
    document = hidden_effects.model_document()
    document["pairs"][0]["area_exponent"] = 1.5
    path = write(tmp_path, HEADER, *[GOOD_ROW] * 10)
    with pytest.raises(InputError) as caught:
        diagnose(document, path, output=tmp_path / "d.h5", registry=third_party.registry())
    assert caught.value.key == "pairs[0].area_exponent" and "out of range" in str(caught.value)
    document = hidden_effects.model_document()
    document["mechanisms"] = [{"name": "hydrodinamic-wedge"}]
    with pytest.raises(InputError, match="did you mean 'hydrodynamic-wedge'"):
        diagnose(document, path, output=tmp_path / "d.h5", registry=third_party.registry())
    assert not (tmp_path / "d.h5").exists()
