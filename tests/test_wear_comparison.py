"""Wear comparison tools: Spearman rank correlation of wear-through order, untreaded area at equal volume lost."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.stats

from shoetrib.foundation.errors import InputError
from shoetrib.wear.comparison import (NOT_WORN_THROUGH, average_ranks, model_area_at_volumes,
                                      read_untreaded_area_csv, read_wear_order_csv,
                                      rectangular_untreaded_area_m2, spearman_rank_correlation,
                                      untreaded_area_agreement, wear_through_iterations)

BLOCKS = ["heel-lateral", "heel-medial", "heel-centre", "toe-lateral", "toe-medial", "toe-centre"]


def test_identical_and_reversed_orders_give_plus_and_minus_one():
    order = {block: i + 1 for i, block in enumerate(BLOCKS)}
    reversed_order = {block: len(BLOCKS) - i for i, block in enumerate(BLOCKS)}
    assert spearman_rank_correlation(order, order) == pytest.approx(1.0, abs=1e-15)
    assert spearman_rank_correlation(order, reversed_order) == pytest.approx(-1.0, abs=1e-15)
    # Only the order matters, not the iteration numbers.
    assert spearman_rank_correlation(order, {b: 10.0 * v**2 for b, v in order.items()}) == pytest.approx(1.0)


def test_ties_take_average_ranks_and_match_scipy():
    assert average_ranks([3.0, 1.0, 3.0, 2.0, 3.0]).tolist() == [4.0, 1.0, 4.0, 2.0, 4.0]
    model = dict(zip(BLOCKS, [1, 2, 2, 3, 5, NOT_WORN_THROUGH]))
    measured = dict(zip(BLOCKS, [2, 1, 3, 3, NOT_WORN_THROUGH, NOT_WORN_THROUGH]))
    expected = scipy.stats.spearmanr([1, 2, 2, 3, 5, 99], [2, 1, 3, 3, 99, 99]).statistic
    assert spearman_rank_correlation(model, measured) == pytest.approx(expected, abs=1e-12)
    # A hand value: ranks (1, 2.5, 2.5, 4, 5, 6) vs (2, 1, 3.5, 3.5, 5.5, 5.5).
    x, y = np.array([1, 2.5, 2.5, 4, 5, 6]), np.array([2, 1, 3.5, 3.5, 5.5, 5.5])
    assert spearman_rank_correlation(model, measured) == pytest.approx(np.corrcoef(x, y)[0, 1], abs=1e-12)


def test_spearman_refuses_mismatched_or_degenerate_orders():
    with pytest.raises(InputError, match="different tread blocks"):
        spearman_rank_correlation({"a": 1, "b": 2}, {"a": 1, "c": 2})
    with pytest.raises(InputError, match="at least two"):
        spearman_rank_correlation({"a": 1}, {"a": 1})
    with pytest.raises(InputError, match="undefined"):
        spearman_rank_correlation({"a": 1, "b": 1}, {"a": 1, "b": 2})


def test_wear_through_iterations_from_a_depth_history():
    # Three nodes in two blocks; tread depth 1 mm. Block b wears through at iteration 2, a never.
    depth = np.array([[0.2, 0.5, 0.6], [0.4, 1.0, 0.9], [0.6, 1.2, 1.4]]) * 1e-3
    assert wear_through_iterations(depth, ["a", "b", "b"], 1e-3) == {"a": NOT_WORN_THROUGH, "b": 2.0}
    assert wear_through_iterations(depth, ["a", "b", "b"], {"a": 0.5e-3, "b": 1.5e-3}) == \
        {"a": 3.0, "b": NOT_WORN_THROUGH}
    with pytest.raises(InputError, match="tread_depth_m.a"):
        wear_through_iterations(depth, ["a", "b", "b"], {"b": 1e-3})


def test_read_wear_order_csv(tmp_path):
    path = tmp_path / "order.csv"
    path.write_text("Block,Iteration\nheel-lateral,3\nheel-medial,1\n\ntoe-centre,\n")
    assert read_wear_order_csv(path) == {"heel-lateral": 3.0, "heel-medial": 1.0, "toe-centre": NOT_WORN_THROUGH}


@pytest.mark.parametrize("text, line, key", [
    ("block,order\na,1\nb,x\n", 3, "order"),
    ("block,order\na,1\nb,-2\n", 3, "order"),
    ("block,order\na,1\n,2\n", 3, "block"),
    ("block,order\na,1\nb,2\na,3\n", 4, "block"),
    ("name,order\na,1\nb,2\n", 1, None),
    ("block,order,iteration\na,1,1\nb,2,2\n", 1, None),
])
def test_bad_wear_order_rows_name_the_line(tmp_path, text, line, key):
    path = tmp_path / "order.csv"
    path.write_text(text)
    with pytest.raises(InputError) as error:
        read_wear_order_csv(path)
    assert error.value.line == line and error.value.key == key and error.value.file == str(path)
    assert f"{path}:{line}" in str(error.value)


def test_area_on_an_exact_line_gives_r_squared_one_and_the_slope():
    model_volume = np.array([0.0, 10.0, 20.0, 40.0, 80.0]) * 1e-9  # m^3
    model_area = np.array([0.0, 1.0, 1.5, 2.5, 4.0]) * 1e-4  # m^2
    measured_volume = np.array([5.0, 15.0, 30.0, 60.0]) * 1e-9
    interpolated = model_area_at_volumes(model_volume, model_area, measured_volume)
    assert interpolated == pytest.approx(np.array([0.5, 1.25, 2.0, 3.25]) * 1e-4, rel=1e-12)
    # Measured = 1.6 x model exactly: both fits give slope 1.6 and R^2 = 1.
    result = untreaded_area_agreement(model_volume, model_area, measured_volume, 1.6 * interpolated)
    assert result.slope == pytest.approx(1.6, rel=1e-12)
    assert result.intercept == pytest.approx(0.0, abs=1e-15)
    assert result.r_squared == pytest.approx(1.0, abs=1e-12)
    assert result.slope_through_origin == pytest.approx(1.6, rel=1e-12)
    assert result.r_squared_through_origin == pytest.approx(1.0, abs=1e-12)
    # With an offset the line with intercept still fits exactly, the one through the origin does not.
    offset = untreaded_area_agreement(model_volume, model_area, measured_volume, 2.0 * interpolated + 1e-4)
    assert offset.slope == pytest.approx(2.0) and offset.intercept == pytest.approx(1e-4)
    assert offset.r_squared == pytest.approx(1.0) and offset.r_squared_through_origin < 1.0


def test_area_agreement_matches_a_least_squares_fit():
    model_volume = np.linspace(0.0, 100e-9, 11)
    model_area = np.sqrt(model_volume) * 1e-1
    measured_volume = np.array([12e-9, 33e-9, 50e-9, 71e-9, 95e-9])
    measured_area = np.array([1.3e-5, 1.7e-5, 2.4e-5, 2.6e-5, 3.3e-5])
    result = untreaded_area_agreement(model_volume, model_area, measured_volume, measured_area)
    fit = scipy.stats.linregress(result.model_area_m2, measured_area)
    assert result.slope == pytest.approx(fit.slope, rel=1e-10)
    assert result.intercept == pytest.approx(fit.intercept, rel=1e-8)
    assert result.r_squared == pytest.approx(fit.rvalue**2, rel=1e-10)


def test_area_tools_refuse_bad_inputs():
    with pytest.raises(InputError, match="outside the model's range"):
        model_area_at_volumes([0.0, 1.0], [0.0, 1.0], [2.0])
    with pytest.raises(InputError, match="increase strictly"):
        model_area_at_volumes([0.0, 1.0, 1.0], [0.0, 1.0, 2.0], [0.5])
    with pytest.raises(InputError, match="all equal"):
        untreaded_area_agreement([0.0, 1.0, 2.0], [1.0, 2.0, 3.0], [0.5, 1.5], [2.0, 2.0])


def test_read_untreaded_area_csv_in_si(tmp_path):
    path = tmp_path / "area.csv"
    path.write_text("volume_mm3,untreaded_area_cm2\n10,1.5\n25,2.0\n")
    volume, area = read_untreaded_area_csv(path)
    assert volume == pytest.approx([10e-9, 25e-9]) and area == pytest.approx([1.5e-4, 2.0e-4])
    path.write_text("volume_mm3,untreaded_area_cm2\n10,1.5\n25,big\n")
    with pytest.raises(InputError) as error:
        read_untreaded_area_csv(path)
    assert error.value.line == 3 and error.value.key == "untreaded_area_cm2"
    assert rectangular_untreaded_area_m2(0.04, 0.03) == pytest.approx(1.2e-3)
