"""The numerical (non-material) share of a whole-shoe hysteresis term, from its micro runs' audits.

Each micro run audits its averaging window (shoetrib.explicit.audit): `audit_non_material` is the share
of the window's friction work taken by bulk viscosity, hourglass control, contact discretisation,
kinetic energy and the closure error, and `physical` says whether it stays within 5 %. A heel face at
pressure p_i gets the share of the micro runs at p_i (linear in pressure between the swept pressures,
held at the end ones outside them, linear in log(speed) between two swept speeds, as the response
itself is), and the whole-shoe share is the load-weighted mean over the loaded faces:

    s = sum_i s(p_i) p_i A_i / sum_i p_i A_i.

It is the share of the resolved (FE) hysteresis term; the sub-mesh term is Persson's integral and
has none, so the share of the summed hysteresis is s F_resolved / (F_resolved + F_sub-mesh).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shoetrib.results.kind_outputs import checks, micro_sweep as micro_outputs


@dataclass(frozen=True)
class AuditedSweep:
    """One micro sweep's audit: speed (m/s), pressures (Pa, increasing), non-material shares (1),
    physical flags (bool)."""

    speed: float
    pressure: np.ndarray
    non_material: np.ndarray
    physical: np.ndarray

    @classmethod
    def from_results(cls, results, speed: float) -> "AuditedSweep":
        runs = [run for run in results.runs if checks.AUDIT_NON_MATERIAL.name in run.scalars]
        pressure = np.array([run.scalar(micro_outputs.MEAN_PRESSURE.name) for run in runs])
        order = np.argsort(pressure)
        share = np.array([run.scalar(checks.AUDIT_NON_MATERIAL.name) for run in runs])[order]
        physical = np.array([run.scalar(checks.PHYSICAL.name) == 1.0 for run in runs], dtype=bool)[order]
        return cls(speed=speed, pressure=pressure[order], non_material=share, physical=physical)

    def share_at(self, pressure: np.ndarray) -> np.ndarray:
        return np.interp(pressure, self.pressure, self.non_material)


@dataclass(frozen=True)
class NumericalShare:
    """share: load-weighted non-material share of the resolved hysteresis (1; nan without audits);
    runs: micro runs audited; not_physical: how many of them are flagged not physical."""

    share: float
    runs: int
    not_physical: int

    @property
    def all_physical(self) -> bool:
        return self.runs > 0 and self.not_physical == 0


def numerical_share(sweeps: list[AuditedSweep], face_pressure: np.ndarray, face_area: np.ndarray,
                    speed: float) -> NumericalShare:
    """The load-weighted share over the faces (pressures in Pa, times the solid share where a film carries
    load: the pressures the response is read at), at `speed` (m/s)."""
    sweeps = sorted((s for s in sweeps if s.pressure.size), key=lambda s: s.speed)
    runs = sum(s.pressure.size for s in sweeps)
    not_physical = sum(int(np.sum(~s.physical)) for s in sweeps)
    loaded = face_pressure > 0.0
    load = face_pressure[loaded] * face_area[loaded]
    if not sweeps or load.sum() <= 0.0:
        return NumericalShare(share=math.nan, runs=runs, not_physical=not_physical)
    speeds = [s.speed for s in sweeps]
    upper = int(np.clip(np.searchsorted(speeds, speed), 1, max(len(speeds) - 1, 1)))
    if len(sweeps) == 1:
        per_face = sweeps[0].share_at(face_pressure[loaded])
    else:
        low, high = sweeps[upper - 1], sweeps[upper]
        weight = float(np.clip((math.log(speed) - math.log(low.speed)) / (math.log(high.speed) - math.log(low.speed)),
                               0.0, 1.0))
        per_face = (1 - weight) * low.share_at(face_pressure[loaded]) + weight * high.share_at(face_pressure[loaded])
    return NumericalShare(share=float(np.sum(per_face * load) / load.sum()), runs=runs, not_physical=not_physical)
