"""Reading viscoelastic measurement tables: the two-header-line CSV layout (column names, then units),
the unit tables it accepts, and relaxation or dynamic-modulus data read from it.

The fitters (shoetrib.materials.material_fit for Prony series, shoetrib.materials.master_curve for broadband curves,
shoetrib.materials.temperature_shift_fit for raw multi-temperature sweeps) all read their files through here,
so none of them needs another's module for its input.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shoetrib.foundation.errors import InputError

MODULUS_UNITS_PA = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9}
TIME_UNITS_S = {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}
FREQUENCY_UNITS_HZ = {"Hz": 1.0, "kHz": 1e3}


class DataKind(str, enum.Enum):
    RELAXATION = "relaxation"  # modulus vs time
    FREQUENCY = "frequency"  # storage and loss modulus vs frequency


@dataclass(frozen=True)
class ViscoelasticData:
    """A master curve read from a CSV file. Moduli in Pa; `modulus` is "E" (Young's) or "G" (shear).

    RELAXATION: abscissa is t (s), values = (E(t) or G(t),). FREQUENCY: abscissa is f (Hz),
    values = (storage, loss).
    """

    source: str
    kind: DataKind
    modulus: str
    abscissa: np.ndarray
    values: tuple[np.ndarray, ...]


_COLUMNS = {
    DataKind.RELAXATION: ("t", ("relax",), TIME_UNITS_S),
    DataKind.FREQUENCY: ("f", ("stor", "loss"), FREQUENCY_UNITS_HZ),
}
_VALID_HEADER = "columns t, E_relax (or G_relax); or f, E_stor, E_loss (or G_...); units on line 2"


def read_headed_csv(path: str | Path) -> tuple[list[str], list[tuple[str, str]]]:
    """(lines, [(name, unit)] per column) of a CSV whose first two lines are column names and units."""
    file = str(path)
    try:
        lines = Path(path).read_text(encoding="utf-8-sig").splitlines()
    except OSError as error:
        raise InputError(f"cannot read data file: {error.strerror}", file=file) from None
    if len(lines) < 3:
        raise InputError("too short", file=file, valid="two header lines (names, units) and data rows")
    return lines, _split_header(lines[0], lines[1])


def _split_header(names_line: str, units_line: str) -> list[tuple[str, str]]:
    """(name, unit) per column: units from line 2, or from `name [unit]` on line 1."""
    names = [n.strip() for n in names_line.split(",")]  # a BOM is already gone (utf-8-sig)
    units = [u.strip() for u in units_line.split(",")]
    columns = []
    for index, name in enumerate(names):
        unit = units[index] if index < len(units) else ""
        if "[" in name and name.endswith("]"):
            name, bracket = name[:-1].split("[", 1)
            name, unit = name.strip(), unit or bracket.strip()
        columns.append((name, unit))
    return columns


def _find_columns(columns: list[tuple[str, str]], file: str):
    names = [name for name, _ in columns]
    for kind, (abscissa, suffixes, _) in _COLUMNS.items():
        if abscissa not in names:
            continue
        for modulus in ("E", "G"):
            wanted = [f"{modulus}_{suffix}" for suffix in suffixes]
            if all(w in names for w in wanted):
                return kind, modulus, [names.index(abscissa)] + [names.index(w) for w in wanted]
    raise InputError("no recognised data columns", file=file, line=1, value=",".join(names), valid=_VALID_HEADER)


def _unit_factor(table: dict[str, float], unit: str, column: str, file: str) -> float:
    if unit not in table:
        raise InputError("unknown unit", file=file, line=2, key=column, value=unit, valid=", ".join(table))
    return table[unit]


def read_viscoelastic_csv(path: str | Path) -> ViscoelasticData:
    """Read a two-header-line CSV master curve (names, then units); bad rows raise InputError.

    Extra columns (temperature, set number ...) are ignored. Every value used must be a finite
    number > 0, since the fit works on logarithms.
    """
    file = str(path)
    lines, columns = read_headed_csv(path)
    kind, modulus, indices = _find_columns(columns, file)
    abscissa_table = _COLUMNS[kind][2]
    factors = [_unit_factor(abscissa_table, columns[indices[0]][1], columns[indices[0]][0], file)]
    factors += [_unit_factor(MODULUS_UNITS_PA, columns[i][1], columns[i][0], file) for i in indices[1:]]
    rows = []
    for line_number, line in enumerate(lines[2:], start=3):
        if not line.strip():
            continue
        cells = line.split(",")
        row = []
        for index in indices:
            column = columns[index][0]
            text = cells[index].strip() if index < len(cells) else ""
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not (math.isfinite(value) and value > 0.0):
                raise InputError("not a positive number", file=file, line=line_number, key=column,
                                 value=text, valid="a finite number > 0")
            row.append(value)
        rows.append(row)
    if len(rows) < 2:
        raise InputError("fewer than two data rows", file=file, valid="at least two rows")
    data = np.array(rows) * np.array(factors)
    order = np.argsort(data[:, 0])
    data = data[order]
    return ViscoelasticData(file, kind, modulus, data[:, 0], tuple(data[:, k] for k in range(1, data.shape[1])))
