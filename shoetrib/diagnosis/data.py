"""Read and check a CSV of measured shoe-floor friction; every bad cell is reported by line and column.

One row is one measured condition (usually the mean over repeated trials):

| column | unit | required | meaning |
|---|---|---|---|
| `shoe` | | yes | shoe name, as the model file names it |
| `floor` | | yes | floor name, as the model file names it |
| `contaminant` | | yes | contaminant name (free text, e.g. `water`, `canola`; `dry` for none) |
| `viscosity_pa_s` | Pa s | yes | contaminant dynamic viscosity, 0 for a dry floor |
| `speed_m_s` | m/s | yes | sliding speed, > 0 |
| `normal_force_n` | N | yes | normal force, > 0 |
| `angle_deg` | deg | yes | shoe-floor angle, 0 to below 90 |
| `measured_cof` | 1 | yes | measured (available) coefficient of friction |
| `measured_cof_sd` | 1 | no | standard deviation of the COF over the trials, > 0 |
| `n_trials` | 1 | no | number of trials averaged, integer >= 1 |
| `temperature_c` | C | no | rubber temperature, -100 to 200 (20 when not given; shifts broadband materials only) |

Blank lines and lines starting with `#` are skipped. A column name close to a known one
(`speed_ms`) is refused with a suggestion; other extra columns are ignored and listed.
"""

from __future__ import annotations

import csv
import difflib
import enum
import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.inputs.gait import ANGLE, MEASURED_SPEED_M_S, NORMAL_FORCE, SPEED, TEMPERATURE, GaitQuantity, ValueRange


class ColumnType(str, enum.Enum):
    TEXT = "text"
    NUMBER = "number"
    INTEGER = "integer"


@dataclass(frozen=True)
class Column:
    """One documented column. Bounds are in the column's unit; `lower_open` excludes the lower bound."""

    name: str
    unit: str
    type: ColumnType
    required: bool
    description: str
    bounds: tuple[float, float] = (-math.inf, math.inf)
    lower_open: bool = False
    upper_open: bool = False

    def valid_text(self) -> str:
        if self.type is ColumnType.TEXT:
            return "a non-empty name"
        lo, hi = self.bounds
        left = f"> {lo:g}" if self.lower_open else f">= {lo:g}"
        right = f"< {hi:g}" if self.upper_open else f"<= {hi:g}"
        what = "an integer" if self.type is ColumnType.INTEGER else "a number"
        unit = f" {self.unit}" if self.unit not in ("", "1") else ""
        return f"{what} {left} and {right}{unit}"


def gait_column(quantity: GaitQuantity, required: bool, description: str | None = None,
                within: ValueRange | None = None) -> Column:
    """The column of a gait quantity: its key, unit and range (or a named narrower one) from shoetrib.inputs.gait."""
    values = quantity.range_in(within)
    return Column(quantity.key, quantity.unit, ColumnType.NUMBER, required, description or quantity.description,
                  bounds=(values.low, values.high), lower_open=values.lower_open, upper_open=values.upper_open)


COLUMNS: tuple[Column, ...] = (
    Column("shoe", "", ColumnType.TEXT, True, "shoe name, as the model file names it"),
    Column("floor", "", ColumnType.TEXT, True, "floor name, as the model file names it"),
    Column("contaminant", "", ColumnType.TEXT, True, "contaminant name (dry for none)"),
    Column("viscosity_pa_s", "Pa s", ColumnType.NUMBER, True, "contaminant dynamic viscosity, 0 when dry",
           bounds=(0.0, 1e3)),
    gait_column(SPEED, True, within=MEASURED_SPEED_M_S),
    gait_column(NORMAL_FORCE, True),
    gait_column(ANGLE, True),
    Column("measured_cof", "1", ColumnType.NUMBER, True, "measured coefficient of friction", bounds=(0.0, 10.0)),
    Column("measured_cof_sd", "1", ColumnType.NUMBER, False, "standard deviation of the COF over the trials",
           bounds=(0.0, 10.0), lower_open=True),
    Column("n_trials", "1", ColumnType.INTEGER, False, "number of trials averaged", bounds=(1, 1e9)),
    gait_column(TEMPERATURE, False, "rubber temperature (20 C when not given)"),
)
COLUMN_BY_NAME = {column.name: column for column in COLUMNS}
REQUIRED_COLUMNS = tuple(column.name for column in COLUMNS if column.required)
MAX_LISTED_PROBLEMS = 10


@dataclass(frozen=True)
class MeasuredCondition:
    """One measured condition, in SI: viscosity (Pa s), sliding_speed (m/s), normal_force (N), angle (rad).

    `line` is the line of the data file it came from (1-based, the header being a line too).
    """

    shoe: str
    floor: str
    contaminant: str
    viscosity: float
    sliding_speed: float
    normal_force: float
    angle: float
    line: int = 0
    temperature_c: float = 20.0


@dataclass(frozen=True)
class Measurements:
    """The rows of a data file: conditions, measured COF (1) and, when given, its sd (1) and trial counts."""

    file: str
    conditions: tuple[MeasuredCondition, ...]
    measured_cof: np.ndarray
    measured_cof_sd: np.ndarray | None
    n_trials: np.ndarray | None
    sha256: str
    ignored_columns: tuple[str, ...] = ()

    @property
    def row_count(self) -> int:
        return len(self.conditions)

    def weights(self) -> np.ndarray:
        """Least-squares weights 1/se^2 of each row's mean, normalised to mean 1 (all 1 without sd).

        se = sd / sqrt(n_trials) (n_trials = 1 when not given). Only the relative sizes matter: the
        noise level itself is estimated from the residuals, so an sd column that is too small or too
        large by a common factor does not change any test.
        """
        if self.measured_cof_sd is None:
            return np.ones(self.row_count)
        trials = self.n_trials if self.n_trials is not None else np.ones(self.row_count)
        inverse_variance = trials / self.measured_cof_sd**2
        return inverse_variance / inverse_variance.mean()

    def located(self, error: InputError, index: int) -> InputError:
        """An error raised while evaluating row `index`, placed at that row's file and line."""
        located = error.located(file=self.file)
        located.line = self.conditions[index].line
        return located


@dataclass(frozen=True)
class _Problem:
    line: int
    column: str
    message: str
    value: object
    valid: str | None


def _raise(problems: list[_Problem], file: str) -> None:
    first = problems[0]
    message = first.message
    if len(problems) > 1:
        others = "; ".join(f"line {p.line} {p.column}: {p.message}" for p in problems[1:MAX_LISTED_PROBLEMS + 1])
        more = len(problems) - 1 - min(len(problems) - 1, MAX_LISTED_PROBLEMS)
        message += f" (and {len(problems) - 1} more problem(s): {others}{f'; {more} not listed' if more else ''})"
    error = InputError(message, file=file, key=first.column, value=first.value, valid=first.valid, line=first.line)
    error.problems = [(p.line, p.column, p.message) for p in problems]
    raise error


def _cell(column: Column, text: str, line: int) -> tuple[object, _Problem | None]:
    if text == "":
        return None, _Problem(line, column.name, "missing value", None, column.valid_text())
    if column.type is ColumnType.TEXT:
        return text, None
    try:
        value = float(text)
    except ValueError:
        return None, _Problem(line, column.name, "not a number", text, column.valid_text())
    if not math.isfinite(value):
        return None, _Problem(line, column.name, "not a finite number", text, column.valid_text())
    if column.type is ColumnType.INTEGER and value != int(value):
        return None, _Problem(line, column.name, "not an integer", text, column.valid_text())
    lo, hi = column.bounds
    below = value <= lo if column.lower_open else value < lo
    above = value >= hi if column.upper_open else value > hi
    if below or above:
        return None, _Problem(line, column.name, "impossible value", value, column.valid_text())
    return value, None


def _data_lines(handle):
    """(line number, cells) for every non-blank, non-comment CSV record; multi-line cells keep the first line."""
    reader = csv.reader(handle)
    start = 1
    for cells in reader:
        line = start
        start = reader.line_num + 1
        if not cells or all(cell.strip() == "" for cell in cells):
            continue
        if cells[0].lstrip().startswith("#"):
            continue
        yield line, [cell.strip() for cell in cells]


def write_measurements(path: str | Path, rows, *, comment: str = "") -> Path:
    """Write rows (values in the order of COLUMNS) as a measured-data CSV `read_measurements` reads:
    an optional `# comment` line, the header of documented column names, then the rows."""
    import csv

    path = Path(path)
    rows = [list(row) for row in rows]
    width = len(rows[0]) if rows else len(COLUMNS)  # the optional trailing columns only where the rows have them
    with open(path, "w", newline="", encoding="utf-8") as handle:
        if comment:
            handle.write(f"# {comment}\n")
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow([column.name for column in COLUMNS[:width]])
        writer.writerows(rows)
    return path


def read_measurements(path: str | Path) -> Measurements:
    """Read and check a measurement CSV; raise InputError (line, column, value, valid range) on bad rows.

    Every row is checked before the error is raised, and the message lists every problem found.
    """
    path = Path(path)
    file = str(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError("data file not found", file=file) from None
    except OSError as error:
        raise InputError(f"cannot read data file: {error}", file=file) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise InputError(f"data file is not UTF-8 text: {error}", file=file) from None

    lines = _data_lines(text.splitlines(keepends=True))
    try:
        header_line, header = next(lines)
    except StopIteration:
        raise InputError("data file has no header row", file=file,
                         valid="a header with " + ", ".join(REQUIRED_COLUMNS)) from None
    header_index = _check_header(header, header_line, file)
    ignored = tuple(name for name in header if name not in COLUMN_BY_NAME)

    problems: list[_Problem] = []
    rows: list[tuple[int, dict[str, object]]] = []
    for line, cells in lines:
        if len(cells) != len(header):
            problems.append(_Problem(line, header[min(len(cells), len(header) - 1)],
                                     f"row has {len(cells)} fields, the header has {len(header)}", None, None))
            continue
        row: dict[str, object] = {}
        for name, index in header_index.items():
            value, problem = _cell(COLUMN_BY_NAME[name], cells[index], line)
            if problem:
                problems.append(problem)
            row[name] = value
        rows.append((line, row))
    if problems:
        _raise(problems, file)
    if not rows:
        raise InputError("data file has no data rows", file=file, line=header_line)

    conditions = tuple(
        MeasuredCondition(shoe=row["shoe"], floor=row["floor"], contaminant=row["contaminant"],
                          viscosity=row["viscosity_pa_s"], sliding_speed=row["speed_m_s"],
                          normal_force=row["normal_force_n"], angle=math.radians(row["angle_deg"]), line=line,
                          temperature_c=20.0 if row.get("temperature_c") is None else float(row["temperature_c"]))
        for line, row in rows)

    def optional(name):
        return np.array([row[name] for _, row in rows], dtype=float) if name in header_index else None

    return Measurements(file=file, conditions=conditions,
                        measured_cof=np.array([row["measured_cof"] for _, row in rows], dtype=float),
                        measured_cof_sd=optional("measured_cof_sd"), n_trials=optional("n_trials"),
                        sha256=hashlib.sha256(raw).hexdigest(), ignored_columns=ignored)


def _check_header(header: list[str], line: int, file: str) -> dict[str, int]:
    seen: dict[str, int] = {}
    for index, name in enumerate(header):
        if name == "":
            raise InputError(f"empty column name in column {index + 1}", file=file, line=line,
                             valid=", ".join(COLUMN_BY_NAME))
        if name in seen:
            raise InputError("column appears twice", file=file, line=line, key=name)
        seen[name] = index
        if name not in COLUMN_BY_NAME:
            close = difflib.get_close_matches(name, list(COLUMN_BY_NAME), n=1, cutoff=0.75)
            if close and close[0] not in header:
                raise InputError(f"unknown column; did you mean {close[0]!r}?", file=file, line=line, key=name,
                                 valid=", ".join(COLUMN_BY_NAME))
    missing = [name for name in REQUIRED_COLUMNS if name not in seen]
    if missing:
        raise InputError(f"missing required column(s) {', '.join(missing)}", file=file, line=line,
                         key=missing[0], valid="required columns: " + ", ".join(REQUIRED_COLUMNS))
    if ("n_trials" in seen) and ("measured_cof_sd" not in seen):
        raise InputError("n_trials is given without measured_cof_sd", file=file, line=line, key="n_trials",
                         valid="measured_cof_sd, or neither")
    return {name: index for name, index in seen.items() if name in COLUMN_BY_NAME}
