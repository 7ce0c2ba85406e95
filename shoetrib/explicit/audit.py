"""Where the friction work of a micro run's averaging window goes: material, numerics, kinetic energy (the
audit of the 2-D and the 3-D micro runs alike).

The friction work of the window is W_f = F_T V T (the mean tangential force the COF is made of, times
the distance slid in the window). Over the same window, the run's ledger books the material's
dissipation, the bulk viscosity's, the change of the hourglass springs' energy (a stiffness form:
it stores, never dissipates, but it is not the material), the contact discretisation's loss (the
work the block did on the floor less the change of the penalty energy: zero for an exact
conservative contact), the change of kinetic energy and the change of stored elastic energy
(material free energy plus penalty energy). Their shares of W_f add up to the external work of the
window over W_f, up to the closure error.

A run is physical only if the numerical shares together (bulk viscosity, hourglass, contact, kinetic
energy left over, and the unaccounted closure error; each counted by its magnitude) stay within
NUMERICAL_SHARE_LIMIT of W_f: then at least 95 % of its hysteresis friction is the material's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NUMERICAL_SHARE_LIMIT = 0.05


@dataclass(frozen=True)
class DissipationAudit:
    """Shares (1) of the window's friction work `friction_work` (J/m in 2-D, J in 3-D): see the module docstring.

    external_work: the window's work through the top plate over W_f. non_material: the sum of the
    magnitudes of bulk_viscosity, hourglass, contact, kinetic and closure. physical: non_material
    within NUMERICAL_SHARE_LIMIT. reason: '' when physical, else which shares broke the limit.
    """

    friction_work: float
    external_work: float
    material: float
    bulk_viscosity: float
    hourglass: float
    contact: float
    kinetic: float
    stored: float
    closure: float
    non_material: float
    physical: bool
    reason: str

    SHARES = ("material", "bulk_viscosity", "hourglass", "contact", "kinetic", "stored", "closure")

    def line(self) -> str:
        """One printable line: the shares in %, and the verdict."""
        shares = ", ".join(f"{name} {100.0 * getattr(self, name):.1f} %" for name in self.SHARES)
        verdict = "physical" if self.physical else f"NOT physical ({self.reason})"
        return f"friction work {self.friction_work:.3e} J/m: {shares}; {verdict}"


def _window_rows(time: np.ndarray, start: float, end: float) -> tuple[int, int]:
    """The recorded rows bounding [start, end] (s): the same rows window_mean uses."""
    i0 = int(np.searchsorted(time, start))
    i1 = int(np.searchsorted(time, end)) if end < time[-1] else len(time) - 1
    return min(i0, i1 - 1), i1


def audit_window(series: dict, start: float, end: float, sliding_speed: float, *,
                 limit: float = NUMERICAL_SHARE_LIMIT) -> DissipationAudit:
    """The audit of [start, end] (s) from a run's recorded series (the channel names kernels.reductions2d and
    kernels.reductions3d share), sliding at `sliding_speed` (m/s)."""
    i0, i1 = _window_rows(series["time"], start, end)

    def change(name: str) -> float:
        return float(series[name][i1] - series[name][i0])

    duration = change("time")
    friction_work = -change("contact_x_impulse") * sliding_speed
    contact_loss = -change("contact_work") - change("contact_energy")
    booked = {
        "material": change("viscous_dissipation"),
        "bulk_viscosity": change("bulk_viscous_dissipation"),
        "hourglass": change("hourglass_energy"),
        "contact": contact_loss,
        "kinetic": change("kinetic_energy"),
        "stored": change("free_energy") + change("contact_energy"),
    }
    external = change("external_work")
    scale = friction_work if abs(friction_work) > 0.0 else 1e-300
    shares = {name: value / scale for name, value in booked.items()}
    closure = (external - sum(booked.values())) / scale
    numerical = {name: shares[name] for name in ("bulk_viscosity", "hourglass", "contact", "kinetic")}
    numerical["closure"] = closure
    non_material = float(sum(abs(v) for v in numerical.values()))
    if friction_work <= 0.0 or not np.isfinite(non_material):
        physical = False
        reason = f"no positive friction work in the window ({friction_work:.3e} J/m over {duration:.3e} s)"
    else:
        physical = non_material <= limit
        reason = "" if physical else (
            f"numerical share {100.0 * non_material:.1f} % > {100.0 * limit:.0f} %: "
            + ", ".join(f"{name} {100.0 * value:+.1f} %" for name, value in
                        sorted(numerical.items(), key=lambda item: -abs(item[1])) if abs(value) >= 0.005))
    return DissipationAudit(friction_work=friction_work, external_work=external / scale, closure=closure,
                            non_material=non_material, physical=physical, reason=reason, **shares)
