"""Study tables generated from a solver's options dataclass, so each numerical setting and its default is
declared once: on the dataclass field, with the table's description, unit, bounds and choices as the
field's metadata (`option(...)`).

A table key is the field's name with its unit suffix (`mass_scaling_time_step` in s is the key
`mass_scaling_time_step_s`). A field whose dataclass default is None ("off", "the model's own") may name
the table value that stands for None (`off=0.0`), since a TOML file cannot write None.
"""

from __future__ import annotations

import dataclasses
import enum
import typing
from dataclasses import dataclass
from typing import Any

from shoetrib.inputs.config import BOOLEAN, INTEGER, NUMBER, STRING, Field

_METADATA_KEY = "shoetrib.option"
_SAME = "the dataclass default"  # table_default when the table takes the dataclass's default


@dataclass(frozen=True)
class OptionDeclaration:
    """What a study table says of one options field (see `option`)."""

    description: str
    unit: str = "1"
    bounds: tuple[float, float] | None = None
    choices: tuple[str, ...] = ()
    off: Any = None  # the table value that stands for the dataclass's None
    table_default: Any = _SAME  # the table's default where it differs from the dataclass's


def option(description: str, *, unit: str = "1", bounds: tuple[float, float] | None = None,
           choices: tuple[str, ...] = (), off: Any = None, table_default: Any = _SAME) -> dict:
    """The `metadata` of an options dataclass field that a study table offers.

    `table_default` is for the one case where a table serves two solvers with different defaults (the
    micro sweep's penalty scale: 1 in 2-D, the contact rule's in 3-D): the table's None then means "the
    solver's own", and the solver's field keeps its default."""
    return {_METADATA_KEY: OptionDeclaration(description, unit, bounds, tuple(choices), off, table_default)}


def declaration(options_type: type, name: str) -> OptionDeclaration:
    """The table declaration of field `name` of the options dataclass; TypeError when it has none."""
    for candidate in dataclasses.fields(options_type):
        if candidate.name == name:
            declared = candidate.metadata.get(_METADATA_KEY)
            if declared is None:
                raise TypeError(f"{options_type.__name__}.{name} is not offered to study tables (no option metadata)")
            return declared
    raise TypeError(f"{options_type.__name__} has no field {name!r}")


def table_key(options_type: type, name: str) -> str:
    """The study-table key of an options field: its name with the unit suffix."""
    unit = declaration(options_type, name).unit
    return name if unit == "1" else f"{name}_{unit}"


def offered(options_type: type) -> tuple[str, ...]:
    """The fields of the options dataclass that carry `option` metadata, in their order: the ones a study
    table offers."""
    return tuple(f.name for f in dataclasses.fields(options_type) if _METADATA_KEY in f.metadata)


def option_fields(options_type: type, names: tuple[str, ...] | None = None) -> tuple[Field, ...]:
    """The study-table Fields of these options fields (default: every offered one), in this order, with the
    dataclass's defaults."""
    names = offered(options_type) if names is None else names
    hints = typing.get_type_hints(options_type)
    defaults = {f.name: f.default for f in dataclasses.fields(options_type)}
    fields = []
    for name in names:
        declared = declaration(options_type, name)
        kind, choices = _field_type(hints[name], declared.choices)
        default = defaults[name]
        if declared.table_default is not _SAME:
            default = declared.table_default
        elif default is None:
            default = declared.off
        elif isinstance(default, enum.Enum):
            default = default.value
        extra = {} if declared.bounds is None else {"bounds": declared.bounds}
        fields.append(Field(table_key(options_type, name), kind, declared.description, default=default,
                            choices=choices, unit=declared.unit, **extra))
    return tuple(fields)


def options_from_table(options_type: type, table: dict, names: tuple[str, ...] | None = None) -> dict[str, Any]:
    """Keyword arguments of the options dataclass from a resolved study table (its offered fields by
    default): the `off` value becomes None, and a None (a key the table leaves to the solver) is not
    passed, so the dataclass default holds."""
    arguments = {}
    for name in offered(options_type) if names is None else names:
        declared = declaration(options_type, name)
        value = table.get(table_key(options_type, name))
        if declared.off is not None and value == declared.off:
            value = None  # such a field's dataclass default is None: leaving it out gives the same
        if value is not None:
            arguments[name] = value
    return arguments


def _field_type(hint: Any, choices: tuple[str, ...]) -> tuple[str, tuple[str, ...]]:
    """(table field type, choices) of a dataclass annotation: bool, int, float, str or a str Enum, or
    one of them or None."""
    arguments = [a for a in typing.get_args(hint) if a is not type(None)] or [hint]
    base = arguments[0]
    if isinstance(base, type) and issubclass(base, enum.Enum):
        return STRING, choices or tuple(member.value for member in base)
    if base is bool:
        return BOOLEAN, choices
    if base is int:
        return INTEGER, choices
    if base is float:
        return NUMBER, choices
    if base is str:
        return STRING, choices
    raise TypeError(f"no study-table type for the annotation {hint!r}")
