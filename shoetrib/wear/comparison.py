"""Compare predicted outsole wear with an experiment: wear-through order and untreaded area vs volume lost.

The dissertation's two wear metrics (ch. 6): the Spearman rank correlation between the orders in
which tread blocks wear through in model and experiment (0.74-0.98 there), and the rectangular
untreaded area (longest untreaded length anteroposterior times mediolateral) compared at equal
volume lost, since model iterations and experimental wear intervals do not share a clock.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from shoetrib.foundation.errors import InputError

NOT_WORN_THROUGH = math.inf  # order of a block that never wore through: after all others, tied

_ORDER_COLUMNS = ("order", "iteration")
_VOLUME_COLUMNS = {"volume_mm3": 1e-9, "volume_cm3": 1e-6}
_AREA_COLUMNS = {"untreaded_area_mm2": 1e-6, "untreaded_area_cm2": 1e-4}


# --- wear-through order ---------------------------------------------------------------------------

def average_ranks(values: Sequence[float]) -> np.ndarray:
    """Ranks 1..n of `values` (smallest first), tied values sharing the mean of their ranks."""
    values = np.asarray(values, dtype=np.float64)
    order = np.argsort(values, kind="stable")
    sorted_values = values[order]
    ranks = np.empty(values.size)
    start = 0
    while start < values.size:
        stop = start + 1
        while stop < values.size and sorted_values[stop] == sorted_values[start]:
            stop += 1
        ranks[order[start:stop]] = 0.5 * (start + 1 + stop)  # mean of ranks start+1 .. stop
        start = stop
    return ranks


def spearman_rank_correlation(model_order: Mapping[str, float], measured_order: Mapping[str, float]) -> float:
    """Spearman's rho between two wear-through orders, block name -> order (or iteration).

    Ties take average ranks and rho is the Pearson correlation of the ranks (the tie-correct form,
    equal to scipy.stats.spearmanr). Blocks that never wore through carry `NOT_WORN_THROUGH`.
    Both sides must name the same blocks, at least two, and neither may rank them all equal.
    """
    only_model = sorted(set(model_order) - set(measured_order))
    only_measured = sorted(set(measured_order) - set(model_order))
    if only_model or only_measured:
        raise InputError("model and experiment name different tread blocks", key="block",
                         value={"model only": only_model, "experiment only": only_measured},
                         valid="the same block names on both sides")
    blocks = sorted(model_order)
    if len(blocks) < 2:
        raise InputError("a rank correlation needs at least two blocks", key="block", value=len(blocks),
                         valid=">= 2 blocks")
    model = average_ranks([model_order[b] for b in blocks])
    measured = average_ranks([measured_order[b] for b in blocks])
    model, measured = model - model.mean(), measured - measured.mean()
    norm = math.sqrt(float(np.dot(model, model) * np.dot(measured, measured)))
    if norm == 0.0:
        raise InputError("every block has the same wear-through order on one side, so the rank "
                         "correlation is undefined", key="order", valid="at least two distinct orders per side")
    return float(np.dot(model, measured) / norm)


def wear_through_iterations(cumulative_depth_m: Any, node_blocks: Sequence[str],
                            tread_depth_m: Mapping[str, float] | float) -> dict[str, float]:
    """The model's wear-through order: block name -> first iteration (1-based) it wore through.

    `cumulative_depth_m` has shape (iterations, nodes): total wear depth (m) of each surface node
    after each iteration; `node_blocks` names the tread block of each node; `tread_depth_m` is the
    block height (m), one for all or per block. A block wears through at the first iteration where
    its deepest-worn node reaches the tread depth; never is `NOT_WORN_THROUGH`.
    """
    depth = np.asarray(cumulative_depth_m, dtype=np.float64)
    if depth.ndim != 2 or depth.shape[1] != len(node_blocks):
        raise InputError("cumulative wear depth must have shape (iterations, nodes)", key="cumulative_depth_m",
                         value=list(depth.shape), valid=f"(iterations, {len(node_blocks)})")
    labels = np.asarray(node_blocks, dtype=object)
    iterations = {}
    for block in sorted(set(node_blocks)):
        height = tread_depth_m if isinstance(tread_depth_m, (int, float)) else tread_depth_m.get(block)
        if height is None or not (math.isfinite(height) and height > 0.0):
            raise InputError("tread depth must be a positive length", key=f"tread_depth_m.{block}",
                             value=height, valid="> 0 m")
        worn = np.flatnonzero(depth[:, labels == block].max(axis=1) >= height)
        iterations[block] = float(worn[0] + 1) if worn.size else NOT_WORN_THROUGH
    return iterations


def read_wear_order_csv(path: str | Path) -> dict[str, float]:
    """Read an experiment's wear-through order: columns `block` and `order` (or `iteration`).

    One row per block; an empty order means the block did not wear through during the test
    (`NOT_WORN_THROUGH`). Bad rows raise InputError with the file and line.
    """
    file, rows = _read_csv(path)
    header = rows[0][1]
    if "block" not in header:
        raise InputError("no `block` column", file=file, line=1, value=",".join(header),
                         valid="columns block, order (or iteration)")
    order_columns = [c for c in _ORDER_COLUMNS if c in header]
    if len(order_columns) != 1:
        raise InputError("need exactly one of the columns `order` and `iteration`", file=file, line=1,
                         value=",".join(header), valid="columns block, order (or iteration)")
    block_index, order_index, column = header.index("block"), header.index(order_columns[0]), order_columns[0]
    orders: dict[str, float] = {}
    first_line: dict[str, int] = {}
    for line, cells in rows[1:]:
        block = _cell(cells, block_index)
        if not block:
            raise InputError("empty block name", file=file, line=line, key="block", valid="a block name")
        if block in orders:
            raise InputError(f"block listed twice (first on line {first_line[block]})", file=file, line=line,
                             key="block", value=block, valid="one row per block")
        text = _cell(cells, order_index)
        orders[block] = NOT_WORN_THROUGH if text == "" else _number(text, file, line, column, minimum=0.0)
        first_line[block] = line
    if len(orders) < 2:
        raise InputError("fewer than two blocks", file=file, valid="at least two data rows")
    return orders


# --- untreaded area at equal volume lost ----------------------------------------------------------

def rectangular_untreaded_area_m2(length_anteroposterior_m: float, length_mediolateral_m: float) -> float:
    """The dissertation's untreaded-area metric: longest untreaded lengths AP x ML (m^2)."""
    return float(length_anteroposterior_m) * float(length_mediolateral_m)


def model_area_at_volumes(model_volume_m3: Any, model_area_m2: Any, volume_m3: Any) -> np.ndarray:
    """The model's untreaded area (m^2) at the given volumes lost, by linear interpolation.

    The model curve must have strictly increasing cumulative volume lost; volumes outside its
    range are refused rather than extrapolated.
    """
    model_volume = np.asarray(model_volume_m3, dtype=np.float64)
    model_area = np.asarray(model_area_m2, dtype=np.float64)
    volume = np.asarray(volume_m3, dtype=np.float64)
    if model_volume.ndim != 1 or model_volume.shape != model_area.shape or model_volume.size < 2:
        raise InputError("model volume and area must be 1-D of one length, at least two iterations",
                         key="model_volume_m3", value=[list(model_volume.shape), list(model_area.shape)])
    if not (np.all(np.isfinite(model_volume)) and np.all(np.isfinite(model_area))):
        raise InputError("model volume and area must be finite", key="model_volume_m3")
    if np.any(np.diff(model_volume) <= 0.0):
        raise InputError("model volume lost must increase strictly from iteration to iteration",
                         key="model_volume_m3", valid="strictly increasing cumulative volume (m^3)")
    outside = volume[(volume < model_volume[0]) | (volume > model_volume[-1]) | ~np.isfinite(volume)]
    if outside.size:
        raise InputError("measured volume lost outside the model's range (no extrapolation)",
                         key="measured_volume_m3", value=float(outside[0]),
                         valid=f"{model_volume[0]:g} to {model_volume[-1]:g} m^3")
    return np.interp(volume, model_volume, model_area)


@dataclass(frozen=True)
class AreaAgreement:
    """Measured vs model untreaded area at the measured volumes lost (m^3, m^2).

    Regressions of measured (y) on model (x): `slope`, `intercept` and `r_squared` of the least-
    squares line y = a x + b (r_squared is the squared Pearson correlation); `slope_through_origin`
    and `r_squared_through_origin` of y = c x, where R^2 = 1 - SS_res / SS_tot about the mean of y
    (so comparable with the line with intercept, and negative when y = c x fits worse than the mean).
    """

    measured_volume_m3: np.ndarray
    measured_area_m2: np.ndarray
    model_area_m2: np.ndarray
    slope: float
    intercept: float
    r_squared: float
    slope_through_origin: float
    r_squared_through_origin: float


def untreaded_area_agreement(model_volume_m3: Any, model_area_m2: Any, measured_volume_m3: Any,
                             measured_area_m2: Any) -> AreaAgreement:
    """Pair the model's untreaded area with measurements by volume lost, and regress one on the other."""
    measured_volume = np.asarray(measured_volume_m3, dtype=np.float64)
    measured = np.asarray(measured_area_m2, dtype=np.float64)
    if measured_volume.ndim != 1 or measured.shape != measured_volume.shape or measured.size < 2:
        raise InputError("measured volume and area must be 1-D of one length, at least two points",
                         key="measured_area_m2", value=[list(measured_volume.shape), list(measured.shape)])
    if not np.all(np.isfinite(measured)):
        raise InputError("measured areas must be finite", key="measured_area_m2")
    model = model_area_at_volumes(model_volume_m3, model_area_m2, measured_volume)
    x_dev, y_dev = model - model.mean(), measured - measured.mean()
    sxx, syy = float(np.dot(x_dev, x_dev)), float(np.dot(y_dev, y_dev))
    if sxx == 0.0 or syy == 0.0:
        raise InputError("model or measured areas are all equal at the measured volumes, so the fit is "
                         "undefined", key="measured_area_m2", valid="areas that vary with volume lost")
    slope = float(np.dot(x_dev, y_dev)) / sxx
    intercept = float(measured.mean() - slope * model.mean())
    residual = measured - (slope * model + intercept)
    origin_slope = float(np.dot(model, measured) / np.dot(model, model))
    origin_residual = measured - origin_slope * model
    return AreaAgreement(
        measured_volume_m3=measured_volume, measured_area_m2=measured, model_area_m2=model,
        slope=slope, intercept=intercept, r_squared=1.0 - float(np.dot(residual, residual)) / syy,
        slope_through_origin=origin_slope,
        r_squared_through_origin=1.0 - float(np.dot(origin_residual, origin_residual)) / syy)


def read_untreaded_area_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read measured (volume lost, untreaded area) pairs in SI: m^3 and m^2.

    Columns `volume_mm3` (or `volume_cm3`) and `untreaded_area_mm2` (or `untreaded_area_cm2`);
    every value a finite number >= 0. Bad rows raise InputError with the file and line.
    """
    file, rows = _read_csv(path)
    header = rows[0][1]
    volume_column = next((c for c in _VOLUME_COLUMNS if c in header), None)
    area_column = next((c for c in _AREA_COLUMNS if c in header), None)
    if volume_column is None or area_column is None:
        raise InputError("missing volume or area column", file=file, line=1, value=",".join(header),
                         valid=f"one of {', '.join(_VOLUME_COLUMNS)} and one of {', '.join(_AREA_COLUMNS)}")
    volume_index, area_index = header.index(volume_column), header.index(area_column)
    volumes, areas = [], []
    for line, cells in rows[1:]:
        volumes.append(_number(_cell(cells, volume_index), file, line, volume_column, minimum=0.0))
        areas.append(_number(_cell(cells, area_index), file, line, area_column, minimum=0.0))
    if len(volumes) < 2:
        raise InputError("fewer than two data rows", file=file, valid="at least two rows")
    return (np.array(volumes) * _VOLUME_COLUMNS[volume_column], np.array(areas) * _AREA_COLUMNS[area_column])


# --- CSV reading ----------------------------------------------------------------------------------

def _read_csv(path: str | Path) -> tuple[str, list[tuple[int, list[str]]]]:
    """(file name, [(line number, cells)]) with the header first, blank lines dropped, names stripped."""
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except OSError as error:
        raise InputError(f"cannot read data file: {error.strerror}", file=file) from None
    rows = [(number, [cell.strip() for cell in cells])
            for number, cells in enumerate(csv.reader(text.splitlines()), start=1)
            if any(cell.strip() for cell in cells)]
    if not rows:
        raise InputError("empty file", file=file, valid="a header line and data rows")
    rows[0] = (rows[0][0], [name.lower() for name in rows[0][1]])
    return file, rows


def _cell(cells: list[str], index: int) -> str:
    return cells[index] if index < len(cells) else ""


def _number(text: str, file: str, line: int, column: str, *, minimum: float) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= minimum):
        message = "not a number" if not math.isfinite(value) else f"below {minimum:g}"
        raise InputError(message, file=file, line=line, key=column, value=text,
                         valid=f"a finite number >= {minimum:g}")
    return value
