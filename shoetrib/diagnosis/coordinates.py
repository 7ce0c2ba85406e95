"""The coordinates residuals are tested against, and which of them each operating condition stands for.

Operating conditions come from the data (speed, viscosity, load, angle), model-internal quantities
from the model's contact states (mean pressure, contact areas, film parameter ...), model outputs
from the baseline prediction (predicted COF, and the film's load share when the baseline has a film),
and the categorical factors shoe, floor and contaminant.
"""

from __future__ import annotations

import numpy as np

from shoetrib.diagnosis.prediction import ConditionSet, Prediction
from shoetrib.diagnosis.residuals import OFFSET, Coordinate
from shoetrib.foundation.records import OperatingCondition

# Which coordinates a mechanism declaring `depends_on` can bend the residual along. The film
# parameter h/sigma follows speed and viscosity (and load, untreaded length and roughness).
CONDITION_COORDINATES: dict[OperatingCondition, tuple[str, ...]] = {
    OperatingCondition.SLIDING_SPEED: ("speed", "film_parameter"),
    OperatingCondition.CONTAMINANT_VISCOSITY: ("viscosity", "contaminant", "film_parameter"),
    OperatingCondition.NORMAL_FORCE: ("normal_force",),
    OperatingCondition.SHOE_FLOOR_ANGLE: ("angle",),
    OperatingCondition.CONTACT_PRESSURE: ("mean_pressure",),
    OperatingCondition.ROUGHNESS: ("composite_roughness", "floor"),
    OperatingCondition.UNTREADED_LENGTH: ("untreaded_length", "shoe"),
    OperatingCondition.REAL_CONTACT_AREA: ("real_contact_area", "real_area_per_load"),
    OperatingCondition.NOMINAL_CONTACT_AREA: ("nominal_contact_area",),
    OperatingCondition.MATERIAL: ("shoe", "floor"),
}
ALWAYS_TARGETED = (OFFSET, "predicted_cof")


def targeted_coordinates(depends_on) -> list[str]:
    """The coordinates along which a mechanism that depends on `depends_on` can change the residual."""
    names = list(ALWAYS_TARGETED)
    for condition in depends_on:
        for name in CONDITION_COORDINATES.get(condition, ()):
            if name not in names:
                names.append(name)
    return names


def build_coordinates(conditions: ConditionSet, baseline: Prediction) -> list[Coordinate]:
    """Every coordinate of the diagnosis, SI units, in reporting order."""
    rows = conditions.measurements.conditions
    coordinates = [
        Coordinate("speed", "m/s", np.array([c.sliding_speed for c in rows])),
        Coordinate("viscosity", "Pa s", np.array([c.viscosity for c in rows])),
        Coordinate("normal_force", "N", np.array([c.normal_force for c in rows])),
        Coordinate("angle", "rad", np.array([c.angle for c in rows])),
    ]
    for name, unit in conditions.model.internal_units.items():
        coordinates.append(Coordinate(name, unit, np.array([s.internals[name] for s in conditions.states])))
    coordinates.append(Coordinate("predicted_cof", "1", baseline.cof))
    if np.any(baseline.solid_load_fraction < 1.0):
        coordinates.append(Coordinate("solid_load_fraction", "1", baseline.solid_load_fraction))
    coordinates += [Coordinate.categorical("shoe", [c.shoe for c in rows]),
                    Coordinate.categorical("floor", [c.floor for c in rows]),
                    Coordinate.categorical("contaminant", [c.contaminant for c in rows])]
    return coordinates
