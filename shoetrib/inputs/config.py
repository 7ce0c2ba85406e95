"""Study files: TOML schema, validation before any compute, and the canonical hash of a run config.

A study file has a `[study]` table (kind, name), the tables its study kind declares, and an
optional `[sweep]` table mapping dotted keys to lists (their cartesian product gives the runs; keys
joined by "+" in one entry take its values together).
Every value is checked against its field: type, bounds, list length, closed choices; unknown keys
are refused with a did-you-mean suggestion, and a key with the wrong unit suffix is named as such.
Plugin tables (`[material]`, `[[mechanisms]]` ...) select a plugin by name or preset and are
checked against that plugin's parameter schema.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import itertools
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.inputs.mesh_sanity import check_meshes
from shoetrib.foundation.records import Parameter, PluginKind, PresetKind
from shoetrib.foundation.units import UNITS

NUMBER = "number"
INTEGER = "integer"
STRING = "string"
BOOLEAN = "boolean"


@dataclass(frozen=True)
class Field:
    """One key of a study table. `unit` is documentation; the key itself carries the unit suffix.

    `lower_open` / `upper_open` exclude that end of `bounds` (a force > 0, an angle < 90 deg)."""

    key: str
    type: str
    description: str
    default: Any = None
    required: bool = False
    bounds: tuple[float, float] = (-math.inf, math.inf)
    choices: tuple[str, ...] = ()
    is_list: bool = False
    min_length: int = 1
    unit: str = "1"
    lower_open: bool = False
    upper_open: bool = False


@dataclass(frozen=True)
class Table:
    """A table of a study file with a fixed set of fields."""

    fields: tuple[Field, ...]
    description: str = ""
    required: bool = True

    def field(self, key: str) -> Field | None:
        for candidate in self.fields:
            if candidate.key == key:
                return candidate
        return None


@dataclass(frozen=True)
class PluginTable:
    """A table that selects one plugin of `kind` (by `selector` key or `preset`) and its parameters.

    With `many`, the table is an array of tables (`[[mechanisms]]`), each selecting one plugin.
    `default_plugin` applies when neither the selector nor a preset is given.
    """

    kind: PluginKind
    selector: str
    preset_kind: PresetKind | None = None
    many: bool = False
    required: bool = True
    default_plugin: str | None = None
    description: str = ""


DEFAULT_MAX_RUNS = 10_000
"""Most runs a study may expand to unless its `[study] max_runs` says otherwise (checked before expansion)."""

STUDY_TABLE = Table((
    Field("kind", STRING, "study kind (see `shoetrib plugins`)", required=True),
    Field("name", STRING, "study name; the default output file is named after it", required=True),
    Field("description", STRING, "free text kept with the results", default=""),
    Field("device", STRING, "Warp device", default="cpu"),
    Field("max_runs", INTEGER, "most runs the study may expand to (a guard against a mistyped sweep)",
          default=DEFAULT_MAX_RUNS, bounds=(1, 10_000_000)),
))

STUDY_NAME_RULE = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9._-]{0,99}")
STUDY_NAME_VALID = ("1 to 100 letters, digits, '-', '_' or '.', not starting with '.' "
                    "(it names the results file, which stays inside the results folder)")


def check_study_name(name: str, *, key: str = "study.name") -> str:
    """The one rule for study names: they become file names inside the results folder."""
    if not STUDY_NAME_RULE.fullmatch(name):
        raise InputError("not a valid study name", key=key, value=name, valid=STUDY_NAME_VALID)
    return name


@dataclass
class StudyConfig:
    """A validated study: its file, its `[study]` table, and one resolved config per run."""

    path: str
    study: dict[str, Any]
    runs: list[dict[str, Any]]
    source: dict[str, Any] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        return self.study["kind"]

    @property
    def name(self) -> str:
        return self.study["name"]


def canonical_json(config: Any) -> str:
    """JSON with sorted keys and no whitespace: the same config always gives the same text."""
    return json.dumps(config, sort_keys=True, separators=(",", ":"), allow_nan=False)


def config_hash(config: Any) -> str:
    """The identity of a run: SHA-256 of its canonical resolved config (hex)."""
    return hashlib.sha256(canonical_json(config).encode()).hexdigest()


def _suggest(key: str, known: list[str]) -> str:
    base = key.rsplit("_", 1)[0] if "_" in key else key
    same_quantity = [k for k in known if k.rsplit("_", 1)[0] == base and k != key]
    if not same_quantity:
        same_quantity = [k for k in known if k.rsplit("_", 1)[0] == key]
    if same_quantity:
        return f"; wrong or missing unit suffix? this quantity is given as {same_quantity[0]!r}"
    close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _unknown_key(key: str, known: list[str], where: str) -> InputError:
    return InputError(f"unknown key{_suggest(key, known)}", key=f"{where}.{key}" if where else key,
                      valid="one of " + ", ".join(sorted(known)))


def _bounds_text(bounds: tuple[float, float], lower_open: bool = False, upper_open: bool = False) -> str:
    lo, hi = bounds
    if lower_open or upper_open:
        ends = ([] if math.isinf(lo) else [f"{'>' if lower_open else '>='} {lo:g}"]) \
            + ([] if math.isinf(hi) else [f"{'<' if upper_open else '<='} {hi:g}"])
        return " and ".join(ends)
    if math.isinf(lo) and math.isinf(hi):
        return "any finite number"
    if math.isinf(hi):
        return f">= {lo:g}"
    if math.isinf(lo):
        return f"<= {hi:g}"
    return f"{lo:g} to {hi:g}"


def check_value(value: Any, *, key: str, type_: str, bounds=(-math.inf, math.inf), choices=(),
                is_list: bool = False, min_length: int = 1, fixed_length: int | None = None,
                lower_open: bool = False, upper_open: bool = False) -> Any:
    """Check one value against its declared type, bounds (an open end excluded) and choices; return it
    normalised."""
    if is_list:
        if not isinstance(value, list):
            raise InputError("expected a list", key=key, value=value, valid=f"a list of {type_}s")
        if fixed_length is not None and len(value) != fixed_length:
            raise InputError(f"expected {fixed_length} values", key=key, value=value)
        if len(value) < min_length:
            raise InputError("list is empty" if not value else "list too short", key=key, value=value,
                             valid=f"at least {min_length} value(s)")
        return [check_value(v, key=f"{key}[{i}]", type_=type_, bounds=bounds, choices=choices,
                            lower_open=lower_open, upper_open=upper_open) for i, v in enumerate(value)]
    if type_ in (NUMBER, INTEGER):
        valid = _bounds_text(bounds, lower_open, upper_open)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"expected a {type_}", key=key, value=value, valid=valid)
        if type_ == INTEGER and not isinstance(value, int):
            raise InputError("expected an integer", key=key, value=value, valid=valid)
        if not math.isfinite(value):
            raise InputError("not a finite number", key=key, value=value, valid=valid)
        if not bounds[0] <= value <= bounds[1] or (lower_open and value == bounds[0]) \
                or (upper_open and value == bounds[1]):
            raise InputError("out of range", key=key, value=value, valid=valid)
        return float(value) if type_ == NUMBER else int(value)
    if type_ == STRING:
        if not isinstance(value, str):
            raise InputError("expected a string", key=key, value=value)
        if choices and value not in choices:
            close = difflib.get_close_matches(value, choices, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"not a valid choice{hint}", key=key, value=value, valid=", ".join(choices))
        return value
    if type_ == BOOLEAN:
        if not isinstance(value, bool):
            raise InputError("expected true or false", key=key, value=value)
        return value
    raise TypeError(f"unknown field type {type_!r}")


def resolve_table(table: Table, values: Any, where: str) -> dict[str, Any]:
    """Check a plain table and fill its defaults."""
    if not isinstance(values, dict):
        raise InputError("expected a table", key=where, value=values)
    known = [f.key for f in table.fields]
    for key in values:
        if key not in known:
            raise _unknown_key(key, known, where)
    resolved = {}
    for f in table.fields:
        key = f"{where}.{f.key}"
        if f.key in values:
            resolved[f.key] = check_value(values[f.key], key=key, type_=f.type, bounds=f.bounds,
                                          choices=f.choices, is_list=f.is_list, min_length=f.min_length,
                                          lower_open=f.lower_open, upper_open=f.upper_open)
        elif f.required:
            raise InputError("missing required key", key=key, valid=f.description)
        else:
            resolved[f.key] = copy.deepcopy(f.default)
    return resolved


def check_parameter(parameter: Parameter, value: Any, where: str) -> Any:
    """Check a plugin parameter value (in its config unit) against the plugin's declared schema."""
    key = f"{where}.{parameter.key}"
    if isinstance(parameter.default, bool):
        return check_value(value, key=key, type_=BOOLEAN)
    if isinstance(parameter.default, str) or parameter.choices:
        return check_value(value, key=key, type_=STRING, choices=parameter.choices)
    return check_value(value, key=key, type_=NUMBER, bounds=parameter.bounds,
                       is_list=parameter.length is not None, min_length=1,
                       fixed_length=parameter.length or None)


MAX_TOML_BYTES = 16 * 2**20
"""Largest study or material file read (16 MiB; a study is a few kB)."""


def _load_toml(path: Path, *, key: str | None = None) -> dict[str, Any]:
    valid = "a TOML text file"
    if "\x00" in str(path):
        raise InputError("the path contains a NUL character", file=repr(str(path)), key=key, valid=valid)
    try:
        if path.is_dir():
            raise InputError("is a folder, not a file", file=str(path), key=key, valid=valid)
        if path.exists() and not path.is_file():
            raise InputError("is not a regular file", file=str(path), key=key, valid=valid)
        with open(path, "rb") as handle:
            data = handle.read(MAX_TOML_BYTES + 1)
    except FileNotFoundError:
        raise InputError("file not found", file=str(path), key=key) from None
    except OSError as error:
        raise InputError(f"cannot read file: {error.strerror or error}", file=str(path), key=key) from None
    if len(data) > MAX_TOML_BYTES:
        raise InputError(f"file larger than {MAX_TOML_BYTES // 2**20} MiB", file=str(path), key=key, valid=valid)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(f"not a text file (not UTF-8 at byte {error.start})", file=str(path), key=key,
                         valid=valid) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"not valid TOML: {error}", file=str(path)) from None
    except RecursionError:
        raise InputError("not valid TOML: nested too deeply", file=str(path)) from None


def resolve_plugin_table(spec: PluginTable, values: Any, where: str, registry, *,
                         base_dir: Path) -> dict[str, Any]:
    """Resolve one plugin table: preset and file values first, then the table's own keys on top."""
    if not isinstance(values, dict):
        raise InputError("expected a table", key=where, value=values)
    values = dict(values)
    merged: dict[str, Any] = {}
    origin: dict[str, Any] = {}
    if "file" in values:
        file_path = base_dir / str(values.pop("file"))
        loaded = _load_toml(file_path, key=f"{where}.file")
        table_name = where.split("[")[0].split(".")[-1]
        if table_name not in loaded or not isinstance(loaded[table_name], dict):
            raise InputError(f"file has no [{table_name}] table", file=str(file_path), key=f"{where}.file")
        merged.update(loaded[table_name])
        origin["file"] = str(file_path)
    if "preset" in values:
        if spec.preset_kind is None:
            raise InputError("this table takes no preset", key=f"{where}.preset", value=values["preset"])
        preset_name = check_value(values.pop("preset"), key=f"{where}.preset", type_=STRING)
        try:
            preset = registry.get(PluginKind.PRESET, preset_name, preset_kind=spec.preset_kind)
        except InputError as error:
            raise error.located(prefix=f"{where}.preset") from None
        merged.setdefault(spec.selector, preset.target)
        merged.update({k: v for k, v in preset.values.items()})
        origin["preset"] = preset_name
        origin["source"] = preset.source
    merged.update(values)
    plugin_name = merged.pop(spec.selector, spec.default_plugin)
    if plugin_name is None:
        raise InputError(f"missing key {spec.selector!r} (or a preset)", key=where,
                         valid=", ".join(registry.names(spec.kind)))
    plugin_name = check_value(plugin_name, key=f"{where}.{spec.selector}", type_=STRING)
    try:
        record = registry.get(spec.kind, plugin_name)
    except InputError as error:
        raise error.located(prefix=f"{where}.{spec.selector}") from None
    known = [p.key for p in record.parameters]
    for key in merged:
        if key not in known:
            raise _unknown_key(key, known + [spec.selector, "preset", "file"], where)
    resolved: dict[str, Any] = {spec.selector: plugin_name}
    for parameter in record.parameters:
        if parameter.key in merged:
            resolved[parameter.key] = check_parameter(parameter, merged[parameter.key], where)
            if parameter.is_path and resolved[parameter.key]:
                resolved[parameter.key] = str((base_dir / resolved[parameter.key]).resolve())
        elif parameter.default is not None:
            default = parameter.default
            resolved[parameter.key] = list(default) if isinstance(default, tuple) else default
        elif parameter.required:
            raise InputError(f"missing required parameter of {plugin_name!r}: {parameter.description}",
                             key=f"{where}.{parameter.key}", valid=_bounds_text(parameter.bounds))
    if origin:
        resolved["_origin"] = origin
    return resolved


def si_arguments(record, resolved: dict[str, Any]) -> dict[str, Any]:
    """The factory keyword arguments of a resolved plugin table: parameter names, SI values."""
    arguments = {}
    for parameter in record.parameters:
        if parameter.key not in resolved:
            continue
        value = resolved[parameter.key]
        if isinstance(value, (str, bool)):
            arguments[parameter.name] = value
        elif isinstance(value, list):
            arguments[parameter.name] = [v * parameter.si_factor for v in value]
        else:
            arguments[parameter.name] = value * parameter.si_factor
    return arguments


def build_plugin(registry, kind: PluginKind, selector: str, resolved: dict[str, Any], *,
                 where: str, file: str | None = None) -> Any:
    """Build the plugin object of a resolved table; a ParameterError is placed in file and table."""
    record = registry.get(kind, resolved[selector])
    try:
        return record.factory(**si_arguments(record, resolved))
    except ParameterError as error:
        raise error.located(file=file, prefix=where) from None


def _set_dotted(config: dict[str, Any], dotted: str, value: Any) -> None:
    parts = dotted.split(".")
    target = config
    for part in parts[:-1]:
        target = target.setdefault(part, {})
        if not isinstance(target, dict):
            raise InputError("sweep key does not name a table entry", key=f"sweep.{dotted}")
    target[parts[-1]] = value


LINKED_KEYS = "+"
"""Joins dotted keys in one sweep entry that take the same values together ("material.preset+shoe_surface.preset")."""


def _too_many_runs(count: int, max_runs: int, what: str) -> InputError:
    return InputError(f"the study expands to {count} runs ({what}), more than its limit", key="study.max_runs",
                      value=max_runs, valid=f"at most {max_runs} runs: shorten the [sweep] lists, or raise "
                      "[study] max_runs if that many runs are meant")


def expand_sweep(raw: dict[str, Any], *, max_runs: int = DEFAULT_MAX_RUNS) -> list[tuple[dict[str, Any], dict[str, Any]]]:
    """The cartesian product of the `[sweep]` lists, as (raw config, swept values) pairs.

    The product of the list lengths is compared with `max_runs` first, so a mistyped sweep is
    refused before a single combination is built.
    """
    sweep = raw.get("sweep", {})
    if not isinstance(sweep, dict):
        raise InputError("expected a table of dotted keys to lists", key="sweep", value=sweep)
    for key, values in sweep.items():
        if not isinstance(values, list) or not values:
            raise InputError("a sweep entry needs a non-empty list", key=f"sweep.{key}", value=values)
        if any(not part.strip() for part in key.split(LINKED_KEYS)):
            raise InputError("a sweep key needs a dotted key on each side of '+'", key=f"sweep.{key}",
                             valid="table.key, or table.key+other.key")
    count = math.prod(len(values) for values in sweep.values())
    if count > max_runs:
        raise _too_many_runs(count, max_runs, " x ".join(str(len(v)) for v in sweep.values()) + " sweep values")
    base = {k: v for k, v in raw.items() if k != "sweep"}
    keys = list(sweep)
    expanded = []
    for combination in itertools.product(*(sweep[k] for k in keys)):
        config = copy.deepcopy(base)
        swept = {}
        for key, value in zip(keys, combination):
            for linked in key.split(LINKED_KEYS):  # "a+b": both take each value (zipped, not crossed)
                _set_dotted(config, linked.strip(), value)
                swept[linked.strip()] = value
        expanded.append((config, swept))
    return expanded


def resolve_sections(schema: dict[str, Any], raw: dict[str, Any], registry, *, base_dir: Path,
                     file: str) -> dict[str, Any]:
    """Resolve every table a study kind declares; plugins are built here to catch bad parameters."""
    known = ["study", "sweep", *schema]
    for key in raw:
        if key not in known:
            raise _unknown_key(key, known, "")
    resolved: dict[str, Any] = {}
    for name, spec in schema.items():
        present = name in raw
        if isinstance(spec, Table):
            if not present and spec.required and any(f.required for f in spec.fields):
                raise InputError("missing table", key=name, valid=spec.description or None)
            resolved[name] = resolve_table(spec, raw.get(name, {}), name)
        elif isinstance(spec, PluginTable):
            if not present:
                if spec.required and spec.default_plugin is None:
                    raise InputError("missing table", key=name, valid=spec.description or None)
                if spec.many:
                    resolved[name] = []
                elif spec.default_plugin is None:
                    resolved[name] = None  # an optional plugin table left out
                else:
                    resolved[name] = resolve_plugin_table(spec, {}, name, registry, base_dir=base_dir)
                continue
            if spec.many:
                entries = raw[name]
                if not isinstance(entries, list):
                    raise InputError(f"expected an array of tables ([[{name}]])", key=name)
                resolved[name] = [resolve_plugin_table(spec, entry, f"{name}[{i}]", registry,
                                                       base_dir=base_dir)
                                  for i, entry in enumerate(entries)]
            else:
                resolved[name] = resolve_plugin_table(spec, raw[name], name, registry, base_dir=base_dir)
        else:  # pragma: no cover - a study kind declaring an unknown spec is a developer error
            raise TypeError(f"unknown schema entry {name}: {spec!r}")
    for name, spec in schema.items():
        if isinstance(spec, PluginTable):
            entries = resolved[name] if spec.many else [resolved[name]] if resolved[name] else []
            for i, entry in enumerate(entries):
                where = f"{name}[{i}]" if spec.many else name
                build_plugin(registry, spec.kind, spec.selector, entry, where=where, file=file)
    return resolved


def load_study(path: str | Path, registry, *, overrides: dict[str, Any] | None = None) -> StudyConfig:
    """Read and validate a study file completely; raise InputError naming file, key, value, range."""
    path = Path(path)
    raw = _load_toml(path)
    return resolve_study(raw, registry, path=str(path), base_dir=path.parent, overrides=overrides)


def resolve_study(raw: dict[str, Any], registry, *, path: str = "<config>", base_dir: Path = Path("."),
                  overrides: dict[str, Any] | None = None) -> StudyConfig:
    """Validate a study given as a dict (as a Python script would build it)."""
    try:
        if "study" not in raw:
            raise InputError("missing table", key="study", valid="[study] with kind and name")
        study = resolve_table(STUDY_TABLE, raw["study"], "study")
        if overrides:
            study.update(overrides)
        check_study_name(study["name"])
    except InputError as error:
        raise error.located(file=path) from None
    try:
        record = registry.get(PluginKind.STUDY_KIND, study["kind"])
    except InputError as error:
        raise error.located(file=path, prefix="study.kind") from None
    try:
        runs = []
        built_materials = {}
        max_runs = study["max_runs"]
        for run_raw, swept in expand_sweep(raw, max_runs=max_runs):
            sections = resolve_sections(record.schema, run_raw, registry, base_dir=base_dir, file=path)
            check_meshes(sections, registry)
            sections = record.expand(sections, registry) if record.expand else [sections]
            for sections_run in sections:
                check_material_temperature(record.schema, sections_run, registry, built_materials)
                runs.append({"study_kind": study["kind"], "sweep": swept, **sections_run})
            if len(runs) > max_runs:
                raise _too_many_runs(len(runs), max_runs, "its sweep and the study kind's own expansion")
    except InputError as error:
        raise error.located(file=path) from None
    if not runs:
        raise InputError("the study expands to no runs", file=path, key="sweep")
    return StudyConfig(path=path, study=study, runs=runs, source=raw)


def check_material_temperature(schema: dict[str, Any], run: dict[str, Any], registry, built: dict[str, Any]) -> None:
    """Refuse, before any compute, a run temperature its material's shift law cannot take (a WLF law at or
    below its divergence, a measured shift table outside its range), naming the run's temperature key.

    A run's temperature is the `temperature_c` of any of its tables (the micro sweep's and heel's
    [loading], the whole shoe's [gait], the wear study's [schedule]); its material is the [material]
    table. A law without a temperature shift takes any temperature. `built` caches materials by table."""
    spec, table = schema.get("material"), run.get("material")
    located = [(name, values["temperature_c"]) for name, values in run.items()
               if isinstance(values, dict) and values.get("temperature_c") is not None]
    if not isinstance(spec, PluginTable) or not isinstance(table, dict) or not located:
        return
    identity = canonical_json(table)
    if identity not in built:
        built[identity] = build_plugin(registry, spec.kind, spec.selector, table, where="material")
    material = built[identity]
    if not callable(getattr(material, "at_temperature", None)):
        return
    for name, temperature in located:
        try:
            material.at_temperature(temperature)
        except InputError as error:
            raise InputError(f"the material cannot be taken to this temperature: {error.message}",
                             key=f"{name}.temperature_c", value=temperature, valid=error.valid) from None


def unit_suffixes() -> list[str]:
    """Every unit suffix a key may end with (for documentation and checks)."""
    return sorted({u.suffix for u in UNITS.values() if u.suffix})
