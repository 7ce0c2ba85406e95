"""A diagnosis baseline computed by the multiscale orchestrator: micro sweeps and heel contact per condition.

The model file names shoes and floors in the tables and keys of the shoe-cof study:

    [model]                      kind = "multiscale", name = "..."
    [[shoes]]                    name = "S1" (as in the data's shoe column), with the sub-tables
      [shoes.geometry] [shoes.material] [shoes.shoe_surface] [shoes.mesh] [shoes.micro]
    [[floors]]                   name = "vinyl", with [floors.floor_surface]
    [[mechanisms]]               the baseline: hysteresis (with its composition) and any registered plugin

At a measured condition the shoe, floor, contaminant viscosity and gait (speed, load, angle) make one
shoe-cof run config, and `shoetrib.multiscale.orchestrator.shoe_contact` runs or reuses (by config
hash, in `cache_dir`) the micro sweeps at the shoe's micro speeds and the heel contact at that load
and angle. The micro response is interpolated in log speed between the micro speeds and never
extrapolated, so a measured speed outside them is refused before anything runs. Each condition's
contact state is computed once and kept in memory, since the candidate fits compose the mechanisms
at the same states many times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shoetrib.inputs.config import (PluginTable, check_material_temperature, resolve_plugin_table, resolve_sections,
                                    resolve_table)
from shoetrib.diagnosis.data import MeasuredCondition
from shoetrib.diagnosis.model import CONTACT_INTERNAL_UNITS, FILM_COEFFICIENT, MODEL_TABLE, ContactState
from shoetrib.foundation.errors import InputError
from shoetrib.multiscale.friction_composition import is_film_mechanism
from shoetrib.contracts.mechanism import FrictionMechanism
from shoetrib.multiscale.orchestrator import (
    SHOE_COF_KIND,
    ShoeContact,
    build_table_plugin,
    heel_config,
    micro_config,
    shoe_contact,
    shoe_mechanisms,
)
from shoetrib.foundation.records import PluginKind
from shoetrib.results.folders import DEFAULT_CACHE_DIR

SHOE_TABLES = ("geometry", "material", "shoe_surface", "mesh", "micro")
FLOOR_TABLES = ("floor_surface",)
# The angle reaches the model in radians; the heel sub-study's config (and so its cache hash) takes the
# degrees the data file gave. 12 significant digits undo the round trip through radians exactly for
# any angle written with fewer digits.
ANGLE_DIGITS = 12
# Only to check the sub-studies' own rules (element size against block height ...) at load time:
# a gait inside the shoe-cof study's bounds; each condition's gait is checked again on its own.
CHECK_GAIT = {"normal_force_n": 250.0, "angle_deg": 7.0}


@dataclass(frozen=True)
class NamedTables:
    """A shoe or a floor: its name and its resolved shoe-cof tables."""

    name: str
    tables: dict[str, Any]


class MultiscaleShoeModel:
    """A `ConditionModel` whose contact states come from cached micro sweeps and heel contacts."""

    internal_units = {**CONTACT_INTERNAL_UNITS, "load_share_outside_micro_pressures": "1"}

    def __init__(self, document: dict[str, Any], registry, *, file: str | None = None,
                 base_dir: Path = Path("."), cache_dir: Path | None = None, device: str = "cpu"):
        self.file = file
        self.registry = registry
        self.cache_dir = Path(cache_dir) if cache_dir is not None else DEFAULT_CACHE_DIR
        self.device = device
        self._materials = {}  # built once per material table, to check each row's temperature against it
        try:
            self.schema = registry.get(PluginKind.STUDY_KIND, SHOE_COF_KIND).schema
            header = resolve_table(MODEL_TABLE, document.get("model", {}), "model")
            known = ("model", "shoes", "floors", "mechanisms")
            for key in document:
                if key not in known:
                    raise InputError("unknown table", key=key, valid=", ".join(known))
            self.shoes = self._named_entries(document, "shoes", SHOE_TABLES, base_dir)
            self.floors = self._named_entries(document, "floors", FLOOR_TABLES, base_dir)
            self.mechanism_tables = self._mechanism_tables(document, base_dir)
            self._check_sub_studies()
        except InputError as error:
            raise error.located(file=file) from None
        self.name = header["name"]
        self.document = self._anchored(document, base_dir)
        self.plugins = dict(shoe_mechanisms({"mechanisms": self.mechanism_tables}, registry, file=file))
        self.mechanism_names = tuple(self.plugins)
        self._contacts: dict[tuple, ShoeContact] = {}
        self._states: dict[tuple, ContactState] = {}
        self._mechanisms: dict[tuple, dict[str, FrictionMechanism]] = {}
        self._sub_studies: dict = {}

    # -- the model file ------------------------------------------------------------------------

    def _named_entries(self, document: dict, key: str, tables: tuple[str, ...], base_dir: Path) -> dict:
        entries = document.get(key)
        if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
            raise InputError(f"at least one [[{key}]] table is needed", key=key,
                             valid=f"[[{key}]] with name and the tables {', '.join(tables)}")
        named: dict[str, NamedTables] = {}
        for index, entry in enumerate(entries):
            where = f"{key}[{index}]"
            allowed = ("name", *tables)
            for table in entry:
                if table not in allowed:
                    raise InputError("unknown key", key=f"{where}.{table}", valid=", ".join(allowed))
            name = entry.get("name")
            if not isinstance(name, str) or not name:
                raise InputError("missing name (as in the data file)", key=f"{where}.name", value=name,
                                 valid="a non-empty string")
            if name in named:
                raise InputError(f"{key[:-1]} named twice", key=f"{where}.name", value=name)
            schema = {table: self.schema[table] for table in tables}
            raw = {table: entry[table] for table in tables if table in entry}
            try:
                resolved = resolve_sections(schema, raw, self.registry, base_dir=base_dir, file=self.file)
            except InputError as error:
                raise error.located(prefix=where) from None
            named[name] = NamedTables(name, resolved)
        if key == "shoes":
            for index, shoe in enumerate(named.values()):
                speeds = shoe.tables["micro"]["speeds_m_s"]
                if not speeds:
                    raise InputError("the micro speeds are needed: measured speeds must lie between them",
                                     key=f"shoes[{index}].micro.speeds_m_s",
                                     valid="a list of speeds in m/s spanning the measured ones")
        return named

    def _mechanism_tables(self, document: dict, base_dir: Path) -> list[dict]:
        spec: PluginTable = self.schema["mechanisms"]
        entries = document.get("mechanisms")
        if not isinstance(entries, list) or not entries:
            # No silent default: the augmented model file adds to this list, so it must say what it holds.
            raise InputError("the baseline mechanisms are needed", key="mechanisms",
                             valid='[[mechanisms]] tables, e.g. name = "hysteresis"')
        tables = [resolve_plugin_table(spec, entry, f"mechanisms[{i}]", self.registry, base_dir=base_dir)
                  for i, entry in enumerate(entries)]
        names = [table[spec.selector] for table in tables]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise InputError("mechanism listed twice", key=f"mechanisms[{i}].{spec.selector}", value=name)
        built = shoe_mechanisms({"mechanisms": tables}, self.registry, file=self.file)
        films = [name for name, mechanism in built if is_film_mechanism(mechanism)]
        if len(films) > 1:
            raise InputError("more than one fluid-film mechanism; their load shares would be counted twice",
                             key="mechanisms", value=films, valid="at most one film mechanism")
        return tables

    def _check_sub_studies(self) -> None:
        """Resolve every micro sweep and heel contact the model can need, so their own rules fail now."""
        floors = list(self.floors.values())
        for f, floor in enumerate(floors):
            self._check_periodic(floor.tables, "floor_surface", f"floors[{f}].floor_surface")
        for s, shoe in enumerate(self.shoes.values()):
            self._check_periodic(shoe.tables, "shoe_surface", f"shoes[{s}].shoe_surface")
            speeds = shoe.tables["micro"]["speeds_m_s"]
            for floor in floors:
                config = self._run_config(shoe, floor, speed=speeds[0], viscosity=0.0, **CHECK_GAIT)
                for speed in speeds:
                    self._check_sub_study(micro_config(config, speed, self.registry), f"shoes[{s}].micro")
            self._check_sub_study(heel_config(config, self.registry), f"shoes[{s}]")

    def _check_sub_study(self, config: dict, where: str) -> None:
        from shoetrib.inputs.config import resolve_study

        try:
            resolve_study(config, self.registry)
        except InputError as error:
            raise InputError(f"the {config['study']['kind']} sub-study refuses it: {error.key}: {error.message}",
                             key=where, value=error.value, valid=error.valid) from None

    def _check_periodic(self, tables: dict, table: str, where: str) -> None:
        # The micro model repeats both surfaces along the sliding direction; without a period it
        # would fail only once a sweep starts.
        surface = build_table_plugin(self.registry, tables, table, file=self.file)
        period = getattr(surface, "period_m", None)
        if not period or not math.isfinite(period):
            raise InputError("the surface has no period; the micro model repeats it along the sliding direction",
                             key=where, valid="a periodic surface (sawtooth, sinusoid, self-affine, measured)")

    def _anchored(self, document: dict, base_dir: Path) -> dict:
        """The document with every file path absolute.

        The augmented model file is written beside the results, not beside this one, so a relative
        heel scan or measured surface would not be found from there.
        """
        import copy

        anchored = copy.deepcopy(document)
        spec = self.schema["mechanisms"]
        tables = [(raw, resolved, spec) for raw, resolved in zip(anchored["mechanisms"], self.mechanism_tables)]
        for key, named in (("shoes", self.shoes), ("floors", self.floors)):
            for entry, resolved in zip(anchored[key], named.values()):
                tables += [(entry[table], resolved.tables[table], self.schema[table]) for table in entry
                           if isinstance(self.schema.get(table), PluginTable)]
        for raw, resolved, spec in tables:
            if "file" in raw:
                raw["file"] = str((base_dir / str(raw["file"])).resolve())
            record = self.registry.get(spec.kind, resolved[spec.selector])
            for parameter in record.parameters:
                if parameter.is_path and raw.get(parameter.key):
                    raw[parameter.key] = resolved[parameter.key]  # resolve_plugin_table made it absolute
        return anchored

    # -- one condition -------------------------------------------------------------------------

    def _run_config(self, shoe: NamedTables, floor: NamedTables, *, speed: float, viscosity: float,
                    normal_force_n: float, angle_deg: float, temperature_c: float = 20.0) -> dict:
        # temperature_c only where it is not the default 20 C: the same cached sub-studies as before
        temperature = {} if temperature_c == 20.0 else {"temperature_c": temperature_c}
        gait = resolve_table(self.schema["gait"], {"normal_force_n": normal_force_n, "angle_deg": angle_deg,
                                                   "speed_m_s": speed, **temperature}, "gait")
        contaminant = resolve_table(self.schema["contaminant"], {"viscosity_pa_s": viscosity}, "contaminant")
        return {**shoe.tables, **floor.tables, "gait": gait, "contaminant": contaminant,
                "mechanisms": self.mechanism_tables}

    def run_config(self, condition: MeasuredCondition) -> dict:
        """The shoe-cof run config of a measured condition (checked; raises InputError keyed by data column)."""
        self.check_condition(condition)
        return self._condition_config(condition)

    def _condition_config(self, condition: MeasuredCondition) -> dict:
        try:
            return self._run_config(self.shoes[condition.shoe], self.floors[condition.floor],
                                    speed=condition.sliding_speed, viscosity=condition.viscosity,
                                    normal_force_n=condition.normal_force, angle_deg=angle_degrees(condition),
                                    temperature_c=condition.temperature_c)
        except InputError as error:
            # The gait and contaminant keys are the data's column names.
            column = (error.key or "").split(".")[-1]
            raise InputError(f"{error.message} for the multiscale model", key=column,
                             value=error.value, valid=error.valid) from None

    def check_condition(self, condition: MeasuredCondition) -> None:
        if condition.shoe not in self.shoes:
            raise InputError("unknown shoe (not in the model's [[shoes]])", key="shoe", value=condition.shoe,
                             valid=", ".join(self.shoes))
        if condition.floor not in self.floors:
            raise InputError("unknown floor (not in the model's [[floors]])", key="floor", value=condition.floor,
                             valid=", ".join(self.floors))
        config = self._condition_config(condition)
        try:  # a row's temperature the shoe's material cannot take (its shift law's range) is refused now
            check_material_temperature(self.schema, config, self.registry, self._materials)
        except InputError as error:
            raise InputError(f"{error.message} for shoe {condition.shoe!r}", key="temperature_c", value=error.value,
                             valid=error.valid) from None
        speeds = self.shoes[condition.shoe].tables["micro"]["speeds_m_s"]
        if not min(speeds) * (1 - 1e-9) <= condition.sliding_speed <= max(speeds) * (1 + 1e-9):
            raise InputError(f"speed outside the micro speeds of shoe {condition.shoe!r}; the micro response is "
                             "not extrapolated", key="speed_m_s", value=condition.sliding_speed,
                             valid=f"{min(speeds):g} to {max(speeds):g} m/s")

    def contact(self, condition: MeasuredCondition) -> ShoeContact:
        """The orchestrator's contact state at a condition, computed (or read from the cache) once."""
        key = condition_key(condition)
        if key not in self._contacts:
            self._contacts[key] = shoe_contact(self.run_config(condition), registry=self.registry,
                                               cache_dir=self.cache_dir, device=self.device, file=self.file,
                                               memo=self._sub_studies)
        return self._contacts[key]

    def contact_state(self, condition: MeasuredCondition) -> ContactState:
        key = condition_key(condition)
        if key not in self._states:
            contact = self.contact(condition)
            point = contact.point
            film = math.sqrt(FILM_COEFFICIENT * point.viscosity * point.untreaded_length**3
                             * point.sliding_speed / point.normal_force)
            self._states[key] = ContactState(point, {
                "mean_pressure": contact.mean_pressure,
                "nominal_contact_area": point.nominal_contact_area,
                "real_contact_area": point.real_contact_area,
                "real_area_per_load": point.real_contact_area / point.normal_force,
                "untreaded_length": point.untreaded_length,
                "composite_roughness": point.composite_roughness,
                "film_parameter": film / point.composite_roughness if point.composite_roughness > 0 else 0.0,
                "load_share_outside_micro_pressures": contact.field.share_outside_micro_range(),
            })
        return self._states[key]

    def mechanisms(self, condition: MeasuredCondition) -> dict[str, FrictionMechanism]:
        """The baseline at a condition as the shoe-cof study composes it: the model's mechanisms, with the
        sub-mesh hysteresis of the floor wavelengths its micro runs filtered out after `hysteresis`
        (none on a floor they did not filter)."""
        from shoetrib.multiscale.orchestrator import sub_mesh_term
        from shoetrib.multiscale.sub_mesh import with_sub_mesh_term

        key = condition_key(condition)
        if key not in self._mechanisms:
            sub_mesh = sub_mesh_term(self.run_config(condition), self.registry,
                                     self.contact(condition).micro_sweeps, file=self.file)
            self._mechanisms[key] = dict(with_sub_mesh_term(list(self.plugins.items()), sub_mesh))
        return dict(self._mechanisms[key])


def angle_degrees(condition: MeasuredCondition) -> float:
    """The condition's angle in degrees, as the data file wrote it."""
    return float(f"{math.degrees(condition.angle):.{ANGLE_DIGITS}g}")


def condition_key(condition: MeasuredCondition) -> tuple:
    """What the contact state depends on: the contaminant's name does not enter, its viscosity does."""
    return (condition.shoe, condition.floor, condition.viscosity, condition.sliding_speed, condition.normal_force,
            angle_degrees(condition), condition.temperature_c)
