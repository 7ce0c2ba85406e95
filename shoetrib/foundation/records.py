"""Frozen records that plugins yield from the registration hooks: what a plugin is and what it takes."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any, Callable

from shoetrib.foundation.units import config_key, unit


class PluginKind(str, enum.Enum):
    """The kinds of plugin shoetrib knows; each has one registration hook."""

    MATERIAL_LAW = "material-law"
    FRICTION_MECHANISM = "friction-mechanism"
    WEAR_LAW = "wear-law"
    SURFACE = "surface"
    GEOMETRY_SOURCE = "geometry-source"
    STUDY_KIND = "study-kind"
    PRESET = "preset"


class OperatingCondition(str, enum.Enum):
    """Conditions a friction mechanism may depend on; the diagnosis workflow reads these."""

    CONTACT_PRESSURE = "contact_pressure"
    SLIDING_SPEED = "sliding_speed"
    CONTAMINANT_VISCOSITY = "contaminant_viscosity"
    NORMAL_FORCE = "normal_force"
    SHOE_FLOOR_ANGLE = "shoe_floor_angle"
    ROUGHNESS = "roughness"
    UNTREADED_LENGTH = "untreaded_length"
    REAL_CONTACT_AREA = "real_contact_area"
    NOMINAL_CONTACT_AREA = "nominal_contact_area"
    MATERIAL = "material"


@dataclass(frozen=True)
class Parameter:
    """One input of a plugin: its name, unit, default, bounds and meaning.

    The config key is `name` plus the unit suffix (`sigma_s` + kPa -> `sigma_s_kpa`). Values are
    given in `unit` in configs and converted to SI before they reach a plugin's factory. Bounds are
    inclusive and in `unit`. `length` is None for a scalar, 0 for a list of any non-zero length, or
    a fixed list length. `free` marks a parameter the diagnosis workflow may fit. A string
    parameter has a string default (and `choices`, when the set is closed); with `is_path` it names
    a file, which the config layer resolves relative to the study file. A boolean parameter has a
    boolean default.
    """

    name: str
    unit: str
    description: str
    default: Any = None
    bounds: tuple[float, float] = (-math.inf, math.inf)
    length: int | None = None
    free: bool = False
    required: bool = True
    is_path: bool = False
    choices: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        unit(self.unit)  # fail at registration, not at run time, on an unknown unit
        if self.bounds[0] > self.bounds[1]:
            raise ValueError(f"parameter {self.name}: lower bound above upper bound")

    @property
    def key(self) -> str:
        return config_key(self.name, self.unit)

    @property
    def si_factor(self) -> float:
        return unit(self.unit).si_factor

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description, as `shoetrib plugins --json` prints it."""
        lo, hi = self.bounds
        return {
            "name": self.name,
            "key": self.key,
            "unit": self.unit,
            "default": list(self.default) if isinstance(self.default, tuple) else self.default,
            "bounds": [None if math.isinf(lo) else lo, None if math.isinf(hi) else hi],
            "length": self.length,
            "free": self.free,
            "required": self.required and self.default is None,
            **({"choices": list(self.choices)} if self.choices else {}),
            "description": self.description,
        }


@dataclass(frozen=True)
class PluginRecord:
    """What every plugin declares. `factory(**si_values)` builds the plugin's Python object."""

    name: str
    description: str
    parameters: tuple[Parameter, ...] = ()
    factory: Callable[..., Any] | None = None
    kind: PluginKind = field(init=False, default=PluginKind.PRESET)

    def parameter(self, name: str) -> Parameter:
        for parameter in self.parameters:
            if parameter.name == name:
                return parameter
        raise KeyError(f"{self.kind.value} {self.name!r} has no parameter {name!r}")


@dataclass(frozen=True)
class MaterialLawRecord(PluginRecord):
    """A constitutive law. Its factory returns an object following `shoetrib.contracts.material.MaterialLaw`."""

    kind: PluginKind = field(init=False, default=PluginKind.MATERIAL_LAW)


@dataclass(frozen=True)
class FrictionMechanismRecord(PluginRecord):
    """A friction mechanism. Its factory returns an object with `friction_force_n(point)`.

    `depends_on` names the operating conditions the force responds to; the diagnosis workflow uses
    it, with the parameters marked `free`, to decide which residual trends a mechanism can explain.
    """

    depends_on: frozenset[OperatingCondition] = frozenset()
    kind: PluginKind = field(init=False, default=PluginKind.FRICTION_MECHANISM)

    @property
    def free_parameters(self) -> tuple[Parameter, ...]:
        return tuple(p for p in self.parameters if p.free)


@dataclass(frozen=True)
class WearLawRecord(PluginRecord):
    """A wear law giving nodal wear depth from contact pressure, slip and frictional work."""

    kind: PluginKind = field(init=False, default=PluginKind.WEAR_LAW)


@dataclass(frozen=True)
class SurfaceRecord(PluginRecord):
    """A rough-surface generator or reader. Its factory returns an object with height samples."""

    kind: PluginKind = field(init=False, default=PluginKind.SURFACE)


@dataclass(frozen=True)
class GeometrySourceRecord(PluginRecord):
    """A source of shoe geometry: a mesh file reader or a parametric outsole design."""

    kind: PluginKind = field(init=False, default=PluginKind.GEOMETRY_SOURCE)


@dataclass(frozen=True)
class StudyKindRecord(PluginRecord):
    """A kind of study: how a resolved config expands into runs, and how one run executes.

    `schema` maps each top-level table of the study file to its `shoetrib.inputs.config.Table`.
    `expand(config, registry) -> list[dict]` turns the resolved study config into one config per run (the
    registry the study is validated against, for checks that build its plugins before any compute);
    `execute(run_config, context) -> shoetrib.results.RunOutput` computes one run.
    `summarize(results, study) -> RunOutput`, when given, runs once every run is stored and
    writes study-level fits (across runs) to the file's `/summary` group.
    `headline(run) -> str`, when given, is the one line per stored run that `shoetrib run` prints.
    `figures(results, folder) -> list`, when given, draws the kind's figures for `shoetrib report` from
    the opened results file into the report folder and returns what it wrote, in page order: each a
    path (an image, captioned by its file stem) or a `shoetrib.api.ReportFigure` (its own caption, or a
    file written beside the page and not shown). The report calls it for any kind, built-in or not.
    `sub_study(**inputs) -> dict`, when given, is the kind's own config (every table laid out by the kind
    itself) for another kind that runs it as a sub-study: the asking kind names quantities (plugin tables,
    gait values, mesh settings) and never writes this kind's keys by hand.
    `outputs` declares every dataset the kind writes, in its runs and in its summary: a tuple of
    `shoetrib.api.DeclaredOutput` (name, unit, meaning, section, scope). When given, the results file
    refuses a run or summary that writes anything else, or another unit, and stores each declared
    dataset's meaning beside its unit; `shoetrib plugins --json` lists them.
    """

    schema: Any = None
    expand: Callable[..., list[dict]] | None = None
    execute: Callable[..., Any] | None = None
    summarize: Callable[..., Any] | None = None
    headline: Callable[..., str] | None = None
    figures: Callable[..., list] | None = None
    sub_study: Callable[..., dict] | None = None
    outputs: tuple[Any, ...] = ()
    kind: PluginKind = field(init=False, default=PluginKind.STUDY_KIND)


class PresetKind(str, enum.Enum):
    MATERIAL = "material"
    SURFACE = "surface"
    CONTAMINANT = "contaminant"


@dataclass(frozen=True)
class PresetRecord(PluginRecord):
    """Named parameter values from a published source (`source`, e.g. "Table 3-2").

    `target` is the plugin the values are for (a material law or surface generator name) and
    `values` maps that plugin's config keys to values in their config units.
    """

    preset_kind: PresetKind = PresetKind.MATERIAL
    target: str = ""
    values: dict[str, Any] = field(default_factory=dict)
    source: str = ""
    kind: PluginKind = field(init=False, default=PluginKind.PRESET)


RECORD_TYPES: dict[PluginKind, type[PluginRecord]] = {
    PluginKind.MATERIAL_LAW: MaterialLawRecord,
    PluginKind.FRICTION_MECHANISM: FrictionMechanismRecord,
    PluginKind.WEAR_LAW: WearLawRecord,
    PluginKind.SURFACE: SurfaceRecord,
    PluginKind.GEOMETRY_SOURCE: GeometrySourceRecord,
    PluginKind.STUDY_KIND: StudyKindRecord,
    PluginKind.PRESET: PresetRecord,
}
