"""What a study kind declares it writes: each output's name, unit, meaning and place in the results file.

`shoetrib.results.schema` declares the container (`/runs/<run>/scalars/<name>`, ...); a study kind
declares the `<name>`s it fills, with `StudyKindRecord.outputs`. The results file checks every run and
summary against that declaration before writing it (`check_output`), so the declaration cannot drift
from what the kind computes: a dataset the kind did not declare, or a unit other than the declared one,
is refused with `UndeclaredOutputError`. Each declared dataset carries its meaning as the HDF5 attribute
`meaning` beside its `unit`.

A name part in angle brackets is filled at run time: `cof_<mechanism>` declares `cof_hysteresis`,
`cof_adhesion`, ... A literal declaration is preferred over such a pattern when both match.
"""

from __future__ import annotations

import enum
import re
from dataclasses import dataclass
from typing import Any, Iterable


class OutputSection(str, enum.Enum):
    """The group of a run (or of the summary) an output is written to."""

    SCALAR = "scalars"  # one number
    INPUT = "inputs"  # an input array
    FIELD = "fields"  # an output array (per node, face, run of a sweep, ...)
    SERIES = "series"  # a sampled time series: step, time, value
    FIT = "fits"  # a fitted model: the formula (@model) and its parameters


class OutputScope(str, enum.Enum):
    """Where an output lives: in each run, or in the study-level `/summary` (across runs)."""

    RUN = "run"
    SUMMARY = "summary"


_PLACEHOLDER = re.compile(r"<[^<>/]+>")


@dataclass(frozen=True)
class DeclaredOutput:
    """One output of a study kind.

    `unit` is the dataset's `unit` attribute (a series: its values' unit; a fit group: ""); a variant
    of the kind that writes another unit (a 3-D block's J where the 2-D block's is J/m) lists it in
    `other_units`, and `meaning` says which variant writes which. A series also declares the unit of
    its times, a fit the parameters it holds (each a `DeclaredOutput` of section FIT).
    """

    name: str
    unit: str
    meaning: str
    section: OutputSection = OutputSection.SCALAR
    scope: OutputScope = OutputScope.RUN
    other_units: tuple[str, ...] = ()
    time_unit: str = "s"
    parameters: tuple["DeclaredOutput", ...] = ()

    def __post_init__(self) -> None:
        # Output units are the results file's free-text unit attributes ("m^2/N", "J/m"), not the
        # config units of shoetrib.foundation.units, so only their presence is checked here.
        if not self.name or "/" in self.name:
            raise ValueError(f"output name {self.name!r}: a dataset name without '/'")
        if not self.meaning.strip():
            raise ValueError(f"output {self.name!r}: say what it means")
        if not isinstance(self.unit, str) or not all(isinstance(u, str) and u for u in self.other_units):
            raise ValueError(f"output {self.name!r}: units are strings")

    @property
    def units(self) -> tuple[str, ...]:
        return (self.unit, *self.other_units)

    @property
    def is_pattern(self) -> bool:
        return bool(_PLACEHOLDER.search(self.name))

    def matches(self, name: str) -> bool:
        if not self.is_pattern:
            return name == self.name
        parts = _PLACEHOLDER.split(self.name)
        return re.fullmatch("[^/]+".join(re.escape(part) for part in parts), name) is not None

    def part(self, name: str) -> str | None:
        """The text a dataset name puts in this pattern's one placeholder (`cof_<mechanism>`, `cof_adhesion` ->
        `adhesion`), or None where the name does not match."""
        pieces = _PLACEHOLDER.split(self.name)
        if len(pieces) != 2:
            raise ValueError(f"output {self.name!r} has not exactly one placeholder")
        found = re.fullmatch(f"{re.escape(pieces[0])}([^/]+){re.escape(pieces[1])}", name)
        return found.group(1) if found else None

    def filled(self, **parts: str) -> str:
        """The dataset name with its placeholders filled: `cof_<mechanism>` -> `cof_adhesion`."""
        name = self.name
        for key, value in parts.items():
            name = name.replace(f"<{key}>", value)
        if _PLACEHOLDER.search(name):
            raise KeyError(f"output {self.name!r}: a placeholder is not filled by {sorted(parts)}")
        return name

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description, as `shoetrib plugins --json` prints it."""
        described = {"name": self.name, "scope": self.scope.value, "section": self.section.value,
                     "unit": self.unit, "meaning": self.meaning}
        if self.other_units:
            described["other_units"] = list(self.other_units)
        if self.section is OutputSection.SERIES:
            described["time_unit"] = self.time_unit
        if self.parameters:
            described["parameters"] = [p.describe() for p in self.parameters]
        return described


def run_scalar(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.SCALAR, OutputScope.RUN, **extra)


def run_field(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.FIELD, OutputScope.RUN, **extra)


def run_series(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.SERIES, OutputScope.RUN, **extra)


def run_fit(name: str, meaning: str, parameters: Iterable[DeclaredOutput]) -> DeclaredOutput:
    return DeclaredOutput(name, "", meaning, OutputSection.FIT, OutputScope.RUN, parameters=tuple(parameters))


def summary_scalar(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.SCALAR, OutputScope.SUMMARY, **extra)


def summary_field(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.FIELD, OutputScope.SUMMARY, **extra)


def summary_series(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    return DeclaredOutput(name, unit, meaning, OutputSection.SERIES, OutputScope.SUMMARY, **extra)


def summary_fit(name: str, meaning: str, parameters: Iterable[DeclaredOutput]) -> DeclaredOutput:
    return DeclaredOutput(name, "", meaning, OutputSection.FIT, OutputScope.SUMMARY, parameters=tuple(parameters))


def fit_parameter(name: str, unit: str, meaning: str, **extra) -> DeclaredOutput:
    """One parameter of a declared fit (its scope is the fit's)."""
    return DeclaredOutput(name, unit, meaning, OutputSection.FIT, **extra)


class UndeclaredOutputError(RuntimeError):
    """A run or summary wrote a dataset its study kind did not declare, or with another unit: the kind's
    `outputs` and its code disagree (a programming error of the kind, not bad input)."""


def find_declared(declared: Iterable[DeclaredOutput], name: str) -> DeclaredOutput | None:
    """The declaration of the dataset `name` among `declared` (one scope and section): the literal one if
    any, else the first pattern that matches."""
    declared = tuple(declared)
    for output in declared:
        if not output.is_pattern and output.name == name:
            return output
    return next((output for output in declared if output.is_pattern and output.matches(name)), None)


def _in(declared: Iterable[DeclaredOutput], scope: OutputScope, section: OutputSection) -> tuple[DeclaredOutput, ...]:
    return tuple(output for output in declared if output.scope is scope and output.section is section)


def written_datasets(output) -> Iterable[tuple[OutputSection, str, tuple[str, ...], Any]]:
    """(section, name, units written, the entry) of every dataset group a RunOutput holds; a series
    gives (value unit, time unit), a fit ()."""
    for section, entries in ((OutputSection.SCALAR, output.scalars), (OutputSection.INPUT, output.inputs),
                             (OutputSection.FIELD, output.fields)):
        for name, quantity in entries.items():
            yield section, name, (quantity.unit,), quantity
    for name, series in output.series.items():
        yield OutputSection.SERIES, name, (series.unit, series.time_unit), series
    for name, fit in output.fits.items():
        yield OutputSection.FIT, name, (), fit


def problems(output, declared: Iterable[DeclaredOutput], scope: OutputScope) -> list[str]:
    """Every way the RunOutput `output` of one run (or the summary) departs from `declared`."""
    declared = tuple(declared)
    found = []
    where = "summary" if scope is OutputScope.SUMMARY else "run"
    for section, name, units, entry in written_datasets(output):
        match = find_declared(_in(declared, scope, section), name)
        if match is None:
            found.append(f"{where} {section.value}/{name} is not declared")
            continue
        if section is OutputSection.FIT:
            for parameter, quantity in entry.parameters.items():
                known = find_declared(match.parameters, parameter)
                if known is None:
                    found.append(f"{where} fits/{name}/{parameter} is not a declared parameter of {match.name!r}")
                elif quantity.unit not in known.units:
                    found.append(f"{where} fits/{name}/{parameter} has unit {quantity.unit!r}, declared "
                                 f"{' or '.join(map(repr, known.units))}")
            continue
        if units[0] not in match.units:
            found.append(f"{where} {section.value}/{name} has unit {units[0]!r}, declared "
                         f"{' or '.join(map(repr, match.units))}")
        if section is OutputSection.SERIES and units[1] != match.time_unit:
            found.append(f"{where} series/{name} has time unit {units[1]!r}, declared {match.time_unit!r}")
    return found


def check_output(output, declared: Iterable[DeclaredOutput], scope: OutputScope, *, kind: str = "") -> None:
    """Refuse (UndeclaredOutputError) a RunOutput that writes anything `declared` does not declare."""
    found = problems(output, declared, scope)
    if found:
        raise UndeclaredOutputError(f"study kind {kind!r} writes outputs it does not declare in its record's "
                                    "`outputs`:\n  " + "\n  ".join(found))


def meanings(output, declared: Iterable[DeclaredOutput], scope: OutputScope) -> dict[tuple[str, str], str]:
    """{(section, name): meaning} of every dataset group of `output` that `declared` declares (a fit's
    parameters as (fits, name/parameter))."""
    declared = tuple(declared)
    found = {}
    for section, name, _, entry in written_datasets(output):
        match = find_declared(_in(declared, scope, section), name)
        if match is None:
            continue
        found[(section.value, name)] = match.meaning
        if section is OutputSection.FIT:
            for parameter in entry.parameters:
                known = find_declared(match.parameters, parameter)
                if known is not None:
                    found[(section.value, f"{name}/{parameter}")] = known.meaning
    return found


def duplicates(declared: Iterable[DeclaredOutput]) -> list[str]:
    """Names declared twice in one scope and section (a declaration's own consistency check)."""
    seen, twice = set(), []
    for output in declared:
        key = (output.scope, output.section, output.name)
        if key in seen:
            twice.append(f"{output.scope.value} {output.section.value}/{output.name}")
        seen.add(key)
    return twice
