"""The baseline model the diagnosis compares with data: a protocol, and a tabulated shoe-floor model.

A `ConditionModel` turns one measured condition (shoe, floor, contaminant, viscosity, speed, load,
angle) into the contact state the friction mechanisms see, plus model-internal quantities (mean
pressure, contact areas, film parameter ...) the residuals are tested against, and names the
baseline mechanisms at that condition. `TabulatedShoeModel` supplies, per shoe and floor, what the
macro and micro models would: nominal contact area A(F) = a F^b (dissertation Eq. 5-3), a real-contact
fraction, the untreaded length, the composite roughness, and its own hysteresis term
COF_micro(p) = COF_inf + (COF_0 - COF_inf) exp(-beta p) (Eq. 4-7) at the mean pressure.
`MultiscaleShoeModel` (`shoetrib.diagnosis.multiscale_model`) follows the same protocol with the
micro sweeps and heel contact of the multiscale orchestrator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, NamedTuple, Protocol

from shoetrib.inputs.config import NUMBER, STRING, Field, PluginTable, Table, build_plugin, resolve_plugin_table, resolve_table
from shoetrib.diagnosis.data import MeasuredCondition
from shoetrib.foundation.errors import InputError
from shoetrib.contracts.mechanism import FrictionMechanism, OperatingPoint
from shoetrib.foundation.records import PluginKind
from shoetrib.foundation.units import unit

HYSTERESIS = "hysteresis"
# Proctor & Coleman load coefficient of h = sqrt(C mu l^3 v / F_N); used here only to report the film
# parameter as a model-internal coordinate, whatever film mechanism (if any) the baseline has.
FILM_COEFFICIENT = 0.066
REFERENCE_PRESSURE_PA = 1e5  # p_ref of the real-contact fraction's pressure power law


CONTACT_INTERNAL_UNITS = {
    "mean_pressure": "Pa",
    "nominal_contact_area": "m^2",
    "real_contact_area": "m^2",
    "real_area_per_load": "m^2/N",
    "untreaded_length": "m",
    "composite_roughness": "m",
    "film_parameter": "1",
}
"""SI units of the model-internal quantities every model kind reports (a kind may add its own)."""


class ContactState(NamedTuple):
    """What a model supplies for one condition: the operating point and named internal quantities (SI)."""

    point: OperatingPoint
    internals: dict[str, float]


class ConditionModel(Protocol):
    """The baseline model, as the diagnosis workflow uses it.

    `document` is the model file as read (JSON-ready, config units); the workflow writes it back with
    a `[[mechanisms]]` entry added. `mechanism_names` are the baseline's mechanism names (the model's
    own terms, like `hysteresis`, and the registered plugins it lists); candidates are the other
    registered mechanisms. `internal_units` gives the SI unit of every key of `ContactState.internals`.
    """

    name: str
    document: dict[str, Any]
    mechanism_names: tuple[str, ...]
    internal_units: Mapping[str, str]

    def check_condition(self, condition: MeasuredCondition) -> None:
        """Raise InputError (key = the data column) for a condition the model cannot evaluate."""

    def contact_state(self, condition: MeasuredCondition) -> ContactState:
        """Operating point and model-internal quantities at one measured condition."""

    def mechanisms(self, condition: MeasuredCondition) -> dict[str, FrictionMechanism]:
        """The baseline mechanisms (name -> object) at one condition, hysteresis term included."""


@dataclass(frozen=True)
class MechanismTabulatedHysteresis:
    """Hysteresis friction F = COF_micro(p) F_N at the mean pressure p the point carries (Eq. 4-7).

    Evaluated on the solid part of the load when a film mechanism takes a share (p = phi_s F_N / A).
    Using the mean pressure instead of summing over contact elements (Eq. 4-8) is the tabulated
    stand-in for the macro model's pressure distribution.
    """

    cof_0: float  # COF_micro at zero pressure, dimensionless
    cof_inf: float  # COF_micro at high pressure, dimensionless
    beta: float  # 1/Pa, decay rate with pressure

    def cof(self, pressure_pa: float) -> float:
        return self.cof_inf + (self.cof_0 - self.cof_inf) * math.exp(-self.beta * pressure_pa)

    def friction_force_n(self, point: OperatingPoint) -> float:
        return self.cof(point.mean_pressure) * point.normal_force


MODEL_TABLE = Table((
    Field("kind", STRING, "model implementation (a key of MODEL_KINDS)", required=True),
    Field("name", STRING, "model name; results are named after it", required=True),
    Field("description", STRING, "free text", default=""),
))

PAIR_TABLE = Table((
    Field("shoe", STRING, "shoe name (as in the data's shoe column)", required=True),
    Field("floor", STRING, "floor name (as in the data's floor column)", required=True),
    Field("area_coefficient_cm2", NUMBER, "a of the nominal contact area A = a (F / 1 N)^b (Eq. 5-3)",
          required=True, bounds=(1e-9, 1e4), unit="cm^2"),
    Field("area_exponent", NUMBER, "b of A = a F^b (Table 5-3: 0.48 to 0.59)", required=True, bounds=(0.0, 1.0)),
    Field("real_contact_fraction", NUMBER, "real over nominal contact area at the reference pressure 100 kPa",
          required=True, bounds=(0.0, 1.0)),
    Field("real_contact_pressure_exponent", NUMBER, "m of fraction = f (p / 100 kPa)^m (capped at 1)",
          default=0.0, bounds=(-2.0, 2.0)),
    Field("untreaded_length_mm", NUMBER, "side of the largest untreaded patch", required=True,
          bounds=(0.0, 500.0), unit="mm"),
    Field("composite_roughness_um", NUMBER, "rms roughness of shoe and floor together", required=True,
          bounds=(0.0, 1e4), unit="um"),
    Field("hysteresis_cof_0", NUMBER, "COF_0 of COF_micro(p) (Eq. 4-7, Table 4-1)", required=True,
          bounds=(0.0, 5.0)),
    Field("hysteresis_cof_inf", NUMBER, "COF_inf of COF_micro(p)", required=True, bounds=(0.0, 5.0)),
    Field("hysteresis_beta_per_kpa", NUMBER, "beta of COF_micro(p)", required=True, bounds=(0.0, 10.0),
          unit="1/kPa"),
), description="one [[pairs]] table per shoe and floor")

MECHANISM_SELECTOR = "name"


@dataclass(frozen=True)
class TabulatedPair:
    """The contact properties of one shoe on one floor, in SI (areas m^2 at F in N, lengths m)."""

    area_coefficient: float  # m^2, A at F = 1 N
    area_exponent: float
    real_contact_fraction: float
    real_contact_pressure_exponent: float
    untreaded_length: float  # m
    composite_roughness: float  # m
    hysteresis: MechanismTabulatedHysteresis


class TabulatedShoeModel:
    """A `ConditionModel` from a model document with `[model]`, `[[pairs]]` and `[[mechanisms]]` tables.

    `[[mechanisms]]` lists registered friction-mechanism plugins (by `name`, with their parameters in
    config units) that belong to the baseline besides the tabulated hysteresis term.
    """

    internal_units = CONTACT_INTERNAL_UNITS

    def __init__(self, document: dict[str, Any], registry, *, file: str | None = None,
                 base_dir: Path = Path("."), cache_dir: Path | None = None, device: str = "cpu"):
        # cache_dir and device are part of every model kind's constructor; a tabulated model runs nothing.
        self.file = file
        try:
            header = resolve_table(MODEL_TABLE, document.get("model", {}), "model")
            known = {"model", "pairs", "mechanisms"}
            for key in document:
                if key not in known:
                    raise InputError("unknown table", key=key, valid=", ".join(sorted(known)))
            pairs = document.get("pairs")
            if not isinstance(pairs, list) or not pairs:
                raise InputError("at least one [[pairs]] table is needed", key="pairs",
                                 valid=PAIR_TABLE.description)
            self.pairs: dict[tuple[str, str], TabulatedPair] = {}
            for index, entry in enumerate(pairs):
                resolved = resolve_table(PAIR_TABLE, entry, f"pairs[{index}]")
                key = (resolved["shoe"], resolved["floor"])
                if key in self.pairs:
                    raise InputError("shoe and floor listed twice", key=f"pairs[{index}]", value=list(key))
                if resolved["hysteresis_cof_inf"] > resolved["hysteresis_cof_0"]:
                    raise InputError("COF_inf above COF_0: COF_micro(p) should fall with pressure",
                                     key=f"pairs[{index}].hysteresis_cof_inf", value=resolved["hysteresis_cof_inf"],
                                     valid=f"<= hysteresis_cof_0 = {resolved['hysteresis_cof_0']}")
                self.pairs[key] = _pair(resolved)
            spec = PluginTable(PluginKind.FRICTION_MECHANISM, selector=MECHANISM_SELECTOR, many=True)
            entries = document.get("mechanisms", [])
            if not isinstance(entries, list):
                raise InputError("expected an array of tables ([[mechanisms]])", key="mechanisms")
            self.plugin_tables = [resolve_plugin_table(spec, entry, f"mechanisms[{i}]", registry, base_dir=base_dir)
                                  for i, entry in enumerate(entries)]
            self.plugins: dict[str, FrictionMechanism] = {}
            for i, table in enumerate(self.plugin_tables):
                name = table[MECHANISM_SELECTOR]
                if name == HYSTERESIS or name in self.plugins:
                    raise InputError("mechanism listed twice (hysteresis is the model's own term)",
                                     key=f"mechanisms[{i}].{MECHANISM_SELECTOR}", value=name)
                self.plugins[name] = build_plugin(registry, PluginKind.FRICTION_MECHANISM, MECHANISM_SELECTOR,
                                                  table, where=f"mechanisms[{i}]", file=file)
        except InputError as error:
            raise error.located(file=file) from None
        self.name = header["name"]
        self.document = document
        self.mechanism_names = (HYSTERESIS, *self.plugins)
        self.shoes = sorted({shoe for shoe, _ in self.pairs})

    def check_condition(self, condition: MeasuredCondition) -> None:
        if (condition.shoe, condition.floor) in self.pairs:
            return
        if condition.shoe not in self.shoes:
            raise InputError("unknown shoe (not in the model's [[pairs]])", key="shoe", value=condition.shoe,
                             valid=", ".join(self.shoes))
        floors = sorted(floor for shoe, floor in self.pairs if shoe == condition.shoe)
        raise InputError(f"the model has no pair for shoe {condition.shoe!r} on this floor", key="floor",
                         value=condition.floor, valid=", ".join(floors))

    def contact_state(self, condition: MeasuredCondition) -> ContactState:
        self.check_condition(condition)
        pair = self.pairs[(condition.shoe, condition.floor)]
        force = condition.normal_force
        nominal = pair.area_coefficient * force**pair.area_exponent
        pressure = force / nominal
        fraction = min(1.0, pair.real_contact_fraction
                       * (pressure / REFERENCE_PRESSURE_PA) ** pair.real_contact_pressure_exponent)
        real = fraction * nominal
        film = math.sqrt(FILM_COEFFICIENT * condition.viscosity * pair.untreaded_length**3
                         * condition.sliding_speed / force)
        film_parameter = film / pair.composite_roughness if pair.composite_roughness > 0 else 0.0
        point = OperatingPoint(normal_force=force, sliding_speed=condition.sliding_speed,
                               viscosity=condition.viscosity, angle=condition.angle,
                               nominal_contact_area=nominal, real_contact_area=real,
                               untreaded_length=pair.untreaded_length,
                               composite_roughness=pair.composite_roughness)
        return ContactState(point, {
            "mean_pressure": pressure,
            "nominal_contact_area": nominal,
            "real_contact_area": real,
            "real_area_per_load": real / force,
            "untreaded_length": pair.untreaded_length,
            "composite_roughness": pair.composite_roughness,
            "film_parameter": film_parameter,
        })

    def mechanisms(self, condition: MeasuredCondition) -> dict[str, FrictionMechanism]:
        pair = self.pairs[(condition.shoe, condition.floor)]
        return {HYSTERESIS: pair.hysteresis, **self.plugins}


def _pair(resolved: dict[str, Any]) -> TabulatedPair:
    si = {field.key: resolved[field.key] * unit(field.unit).si_factor
          for field in PAIR_TABLE.fields if field.type == NUMBER}
    return TabulatedPair(
        area_coefficient=si["area_coefficient_cm2"],
        area_exponent=si["area_exponent"],
        real_contact_fraction=si["real_contact_fraction"],
        real_contact_pressure_exponent=si["real_contact_pressure_exponent"],
        untreaded_length=si["untreaded_length_mm"],
        composite_roughness=si["composite_roughness_um"],
        hysteresis=MechanismTabulatedHysteresis(cof_0=si["hysteresis_cof_0"], cof_inf=si["hysteresis_cof_inf"],
                                                beta=si["hysteresis_beta_per_kpa"]),
    )
