"""The optional temperature_c column of measured diagnosis data: read per row, 20 C when absent, checked."""

import pytest

from shoetrib.diagnosis.data import read_measurements, write_measurements
from shoetrib.diagnosis.multiscale_model import condition_key
from shoetrib.foundation.errors import InputError

HEADER = "shoe,floor,contaminant,viscosity_pa_s,speed_m_s,normal_force_n,angle_deg,measured_cof"


def test_temperature_column_is_read_per_row_and_defaults_to_20(tmp_path):
    with_column = tmp_path / "cold.csv"
    with_column.write_text(HEADER + ",temperature_c\nS1,vinyl,dry,0,0.3,250,7,0.5,0\nS1,vinyl,dry,0,0.3,250,7,0.6,20\n")
    conditions = read_measurements(with_column).conditions
    assert [c.temperature_c for c in conditions] == [0.0, 20.0]
    # the contact state depends on the temperature: the two rows are two multiscale states
    assert condition_key(conditions[0]) != condition_key(conditions[1])
    without = tmp_path / "plain.csv"
    without.write_text(HEADER + "\nS1,vinyl,dry,0,0.3,250,7,0.5\n")
    assert read_measurements(without).conditions[0].temperature_c == 20.0


def test_impossible_temperature_is_refused_with_line_and_range(tmp_path):
    data = tmp_path / "bad.csv"
    data.write_text(HEADER + ",temperature_c\nS1,vinyl,dry,0,0.3,250,7,0.5,-300\n")
    with pytest.raises(InputError, match="temperature_c") as error:
        read_measurements(data)
    assert error.value.line == 2


def test_writer_keeps_files_without_the_column(tmp_path):
    row = ["S1", "vinyl", "dry", 0.0, 0.3, 250.0, 7.0, 0.5, 0.01, 3]
    path = write_measurements(tmp_path / "w.csv", [row])
    assert "temperature_c" not in path.read_text().splitlines()[0]
    assert read_measurements(path).conditions[0].temperature_c == 20.0
