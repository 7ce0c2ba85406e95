"""What the selected model leaves unexplained: the coordinates that carry it, and a hint of what could.

Every significant trend of the final residuals (Holm-corrected, as in the selection) is reported
with its direction and size in data units (per degree of angle, per m/s, per Pa s ...) and its
Spearman rho. The hint maps the coordinate back to the operating conditions it stands for and lists
the registered mechanisms that declare a dependence on them, and where each stands in this
diagnosis (in the baseline, named, tried and not named, skipped); when none declares it, the effect
is one no plugin models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shoetrib.diagnosis.coordinates import CONDITION_COORDINATES
from shoetrib.diagnosis.residuals import CoordinateKind, Trend, TrendTable
from shoetrib.foundation.records import PluginKind

# Display units of the SI coordinates (the data's own columns).
DISPLAY_UNITS = {"rad": ("deg", math.pi / 180.0), "m": ("mm", 1e-3), "Pa": ("kPa", 1e3)}


def conditions_of(coordinate: str) -> list:
    """The operating conditions a coordinate stands for (the inverse of CONDITION_COORDINATES)."""
    return [condition for condition, names in CONDITION_COORDINATES.items() if coordinate in names]


@dataclass(frozen=True)
class RemainingTrend:
    trend: Trend
    hint: str

    def size_text(self) -> str:
        """'+0.0055 per deg of angle, rho +0.65' and the like."""
        t = self.trend
        if t.kind is CoordinateKind.OFFSET:
            return f"an offset of {t.effect:+.4f}"
        if t.kind is CoordinateKind.CATEGORICAL:
            means = ", ".join(f"{k} {v:+.4f}" for k, v in t.group_means.items())
            return f"differences between {t.name}s ({means})"
        unit, factor = DISPLAY_UNITS.get(t.unit, (t.unit, 1.0))
        per = "per unit" if unit in ("", "1") else f"per {unit}"
        return (f"{t.slope * factor:+.3g} {per} of {t.name} (rho {t.statistic:+.2f}, "
                f"{t.effect:+.4f} over its range)")

    def describe(self) -> dict:
        described = self.trend.describe()
        unit, factor = DISPLAY_UNITS.get(self.trend.unit, (self.trend.unit, 1.0))
        if self.trend.kind is CoordinateKind.CONTINUOUS:
            direction = "rises" if self.trend.statistic > 0 else "falls"
            described.update(direction=f"residual {direction} with {self.trend.name}",
                             slope_display=self.trend.slope * factor, display_unit=unit,
                             rho=self.trend.statistic)
        described.update(text=self.size_text(), hint=self.hint)
        return described


@dataclass(frozen=True)
class RemainingStructure:
    trends: tuple[RemainingTrend, ...]
    explained_something: bool

    @property
    def any(self) -> bool:
        return bool(self.trends)

    def text(self) -> str:
        if not self.trends:
            return "no significant structure remains in the residuals"
        what = "; ".join(r.size_text() for r in self.trends)
        lead = "partly explained; what remains: " if self.explained_something else "unexplained: "
        return lead + what

    def describe(self) -> dict:
        return {"text": self.text(), "significant": [r.describe() for r in self.trends]}


def remaining_structure(final: TrendTable, *, registry, status: dict[str, str], explained_something: bool
                        ) -> RemainingStructure:
    """The significant trends of `final`, strongest first, each with a hint.

    `status` gives each mechanism's place in this diagnosis ('in the baseline', 'named', 'not named:
    ...', 'skipped: ...'); mechanisms not in it are listed as registered.
    """
    ordered = sorted(final.significant(), key=lambda t: t.p_value)
    return RemainingStructure(tuple(RemainingTrend(t, _hint(t.name, registry, status)) for t in ordered),
                              explained_something)


def _hint(coordinate: str, registry, status: dict[str, str]) -> str:
    conditions = conditions_of(coordinate)
    if not conditions:
        return (f"{coordinate} is no single operating condition: a term missing from every condition alike "
                "(an offset, or one that scales with the predicted friction)")
    wanted = {c.value for c in conditions}
    declaring = []
    for registered in registry.plugins(PluginKind.FRICTION_MECHANISM):
        record = registered.record
        if wanted & {c.value for c in record.depends_on}:
            declaring.append(f"{record.name} ({status.get(record.name, 'registered')})")
    names = " or ".join(c.value.replace("_", " ") for c in conditions)
    if not declaring:
        return (f"a mechanism that depends on the {names}; no registered mechanism declares that dependence, "
                "so the missing effect is one no plugin models")
    return f"a mechanism that depends on the {names}; registered ones that do: {', '.join(declaring)}"
