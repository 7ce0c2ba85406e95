"""Candidate missing effects: every registered friction mechanism not in the baseline, and its free parameters.

A candidate's free parameters are those its record declares free, fitted within the declared
bounds, in log space for positive scale parameters spanning a decade or more and in linear space
otherwise (`shoetrib.diagnosis.fitting` fits them).
"""

from __future__ import annotations

import enum
import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.inputs.config import si_arguments
from shoetrib.diagnosis.prediction import ConditionSet
from shoetrib.foundation.errors import InputError
from shoetrib.multiscale.friction_composition import is_film_mechanism
from shoetrib.foundation.records import Parameter, PluginKind

LOG_SPAN = 10.0  # use log space when upper / lower >= this
MAX_RANDOM_STARTS = 5  # random starting points (besides the default) of a candidate with 3 or more parameters


class Transform(str, enum.Enum):
    LINEAR = "linear"
    LOG = "log"


@dataclass(frozen=True)
class FreeParameter:
    """A fitted parameter and the space it is fitted in: value = exp(theta) or theta * scale (config units)."""

    parameter: Parameter
    transform: Transform
    scale: float = 1.0

    @classmethod
    def of(cls, parameter: Parameter) -> "FreeParameter":
        lo, hi = parameter.bounds
        if lo > 0 and hi / lo >= LOG_SPAN:
            return cls(parameter, Transform.LOG)
        default = parameter.default if isinstance(parameter.default, (int, float)) else 0.0
        if default:
            scale = abs(float(default))
        elif math.isfinite(hi - lo):
            scale = hi - lo
        else:
            scale = 1.0
        return cls(parameter, Transform.LINEAR, scale)

    def value(self, theta: float) -> float:
        return math.exp(theta) if self.transform is Transform.LOG else theta * self.scale

    def theta(self, value: float) -> float:
        return math.log(value) if self.transform is Transform.LOG else value / self.scale

    @property
    def theta_bounds(self) -> tuple[float, float]:
        lo, hi = self.parameter.bounds
        if self.transform is Transform.LOG:
            return math.log(lo), (math.log(hi) if math.isfinite(hi) else math.inf)
        return lo / self.scale, hi / self.scale

    @property
    def theta_default(self) -> float:
        """The declared default in fitting space (the middle of the range when it has none usable)."""
        lo, hi = self.theta_bounds
        default = self.parameter.default
        usable = isinstance(default, (int, float)) and (self.transform is Transform.LINEAR or default > 0)
        if usable:
            return min(max(self.theta(default), lo), hi)
        if math.isfinite(hi - lo):
            return 0.5 * (lo + hi)
        return lo + 1.0 if math.isfinite(lo) else (hi - 1.0 if math.isfinite(hi) else 0.0)

    def theta_start(self, fraction: float) -> float:
        """A starting point at `fraction` of the fitting range (an infinite side cut at 3 units from the default)."""
        lo, hi = self.theta_bounds
        lo = lo if math.isfinite(lo) else self.theta_default - 3.0
        hi = hi if math.isfinite(hi) else self.theta_default + 3.0
        return lo + fraction * (hi - lo)


@dataclass(frozen=True)
class Candidate:
    """A registered mechanism to add to the baseline: its free parameters and fixed config values."""

    name: str
    registered: Any  # RegisteredPlugin
    free: tuple[FreeParameter, ...]
    fixed: dict[str, Any]
    film: bool = False  # a film mechanism (takes a load share); a model holds at most one

    @property
    def record(self):
        return self.registered.record

    def config_values(self, theta) -> dict[str, Any]:
        values = dict(self.fixed)
        for parameter, t in zip(self.free, theta):
            values[parameter.parameter.key] = parameter.value(float(t))
        return values

    def build(self, theta):
        return self.record.factory(**si_arguments(self.record, self.config_values(theta)))

    def theta_default(self) -> np.ndarray:
        return np.array([parameter.theta_default for parameter in self.free])

    def starts(self, seed: int) -> list[np.ndarray]:
        """The default, then the corners of the inner half of the range (random inner points past 2 parameters)."""
        count = len(self.free)
        if count == 0:
            return [np.zeros(0)]
        starts = [self.theta_default()]
        if count <= 2:
            for corner in itertools.product((0.25, 0.75), repeat=count):
                starts.append(np.array([p.theta_start(f) for p, f in zip(self.free, corner)]))
        else:
            rng = np.random.default_rng(seed)
            for _ in range(MAX_RANDOM_STARTS):
                starts.append(np.array([p.theta_start(f) for p, f in zip(self.free, rng.uniform(0.1, 0.9, count))]))
        return starts


@dataclass(frozen=True)
class SkippedCandidate:
    name: str
    reason: str


def discover_candidates(registry, conditions: ConditionSet) -> tuple[list[Candidate], list[SkippedCandidate]]:
    """Every friction mechanism in `registry` that the baseline lacks, with what keeps any of them out."""
    candidates, skipped = [], []
    baseline_has_film = any(is_film_mechanism(m) for m in conditions.baseline[0].values()) \
        if conditions.row_count else False
    for registered in registry.plugins(PluginKind.FRICTION_MECHANISM):
        record = registered.record
        if record.name in conditions.model.mechanism_names:
            continue
        free, fixed, missing = [], {}, []
        for parameter in record.parameters:
            numeric = isinstance(parameter.default, (int, float)) and not isinstance(parameter.default, bool)
            if parameter.free and parameter.length is None and (numeric or parameter.default is None):
                free.append(FreeParameter.of(parameter))
            elif parameter.default is not None:
                default = parameter.default
                fixed[parameter.key] = list(default) if isinstance(default, tuple) else default
            elif parameter.required:
                missing.append(parameter.name)
        if missing:
            skipped.append(SkippedCandidate(record.name, f"parameter(s) {', '.join(missing)} have no default "
                                                         "and are not free to fit"))
            continue
        candidate = Candidate(record.name, registered, tuple(free), fixed)
        try:
            mechanism = candidate.build(candidate.theta_default())
            if baseline_has_film and is_film_mechanism(mechanism):
                skipped.append(SkippedCandidate(record.name, "the baseline has a film mechanism already and "
                                                             "the composition allows one"))
                continue
            conditions.cof([(record.name, mechanism)])
        except (InputError, ValueError, TypeError, ArithmeticError) as error:
            skipped.append(SkippedCandidate(record.name, f"cannot be evaluated at the measured conditions: {error}"))
            continue
        candidates.append(Candidate(record.name, registered, tuple(free), fixed, is_film_mechanism(mechanism)))
    return candidates, skipped
