"""The baseline model evaluated at every measured condition, with or without extra mechanisms.

Contact states are computed once; each prediction composes the baseline mechanisms (and the extra
ones, when given) through `compose_friction`, so a film mechanism takes its share of the load from
the solid terms.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from shoetrib.diagnosis.data import Measurements
from shoetrib.diagnosis.model import ConditionModel, ContactState
from shoetrib.foundation.errors import InputError
from shoetrib.multiscale.friction_composition import compose_friction
from shoetrib.contracts.mechanism import FrictionMechanism


Extras = Sequence[tuple[str, FrictionMechanism]]


@dataclass
class Prediction:
    """Model output at every row: COF (1), film thickness (m), solid load fraction (1), forces (N)."""

    cof: np.ndarray
    film_thickness: np.ndarray
    solid_load_fraction: np.ndarray
    forces: dict[str, np.ndarray]


class ConditionSet:
    """Measured conditions with their contact states and baseline mechanisms, ready to predict."""

    def __init__(self, model: ConditionModel, measurements: Measurements):
        self.model = model
        self.measurements = measurements
        self.states: list[ContactState] = []
        self.baseline: list[dict[str, FrictionMechanism]] = []
        for index, condition in enumerate(measurements.conditions):
            try:
                self.states.append(model.contact_state(condition))
                self.baseline.append(model.mechanisms(condition))
            except InputError as error:
                raise measurements.located(error, index) from None

    @property
    def row_count(self) -> int:
        return len(self.states)

    def cof(self, extra: Extras = (), rows: np.ndarray | None = None) -> np.ndarray:
        """Predicted COF (1) at `rows` (all when None), the baseline plus `extra` ((name, mechanism) pairs)."""
        indices = range(self.row_count) if rows is None else rows
        values = np.empty(len(indices))
        for out, index in enumerate(indices):
            values[out] = self._compose(index, extra)["cof"]
        return values

    def predict(self, extra: Extras = ()) -> Prediction:
        """Every output of the composition at every row."""
        results = [self._compose(index, extra) for index in range(self.row_count)]
        # A term some rows lack (the sub-mesh hysteresis exists only on floors the micro runs filtered) is 0 there.
        names = list(dict.fromkeys(name for r in results for name in r["forces_n"]))
        return Prediction(
            cof=np.array([r["cof"] for r in results]),
            film_thickness=np.array([r["film_thickness_m"] for r in results]),
            solid_load_fraction=np.array([r["solid_load_fraction"] for r in results]),
            forces={name: np.array([r["forces_n"].get(name, 0.0) for r in results]) for name in names},
        )

    def _compose(self, index: int, extra):
        mechanisms = self.baseline[index]
        if extra:
            mechanisms = {**mechanisms, **dict(extra)}
        try:
            return compose_friction(self.states[index].point, mechanisms)
        except InputError as error:
            raise self.measurements.located(error, index) from None
