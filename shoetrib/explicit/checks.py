"""What the 2-D and 3-D explicit solvers share: the bulk-viscosity switch of their options, the
translation of a kernel's status flag into a SimulationError that names the cause and a remedy, the
exact window mean of a recorded time integral, and a run's energy account."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shoetrib.foundation.errors import SimulationError
from shoetrib.kernels.status import STATUS_ELEMENT_INVERTED, STATUS_ENERGY_BLOWUP, STATUS_NOT_FINITE


class BulkViscositySwitch:
    """Mixin for options with `bulk_viscosity` (on/off) and its linear and quadratic coefficients."""

    @property
    def linear_viscosity(self) -> float:
        return self.bulk_viscosity_linear if self.bulk_viscosity else 0.0

    @property
    def quadratic_viscosity(self) -> float:
        return self.bulk_viscosity_quadratic if self.bulk_viscosity else 0.0


def raise_for_status(status: int, *, where: str, options, inverted_remedy: str) -> None:
    """Nothing for status 0; otherwise the SimulationError for the flag the kernels raised."""
    if status == 0:
        return
    if status == STATUS_ELEMENT_INVERTED:
        raise SimulationError(f"an element inverted (J <= 0) {where}; remedy: {inverted_remedy}")
    if status == STATUS_NOT_FINITE:
        raise SimulationError(
            f"the solution became NaN or infinite {where}; remedy: lower time_step_safety "
            f"(now {options.time_step_safety}) or contact_penalty_scale (now "
            f"{options.contact_penalty_scale}), and keep bulk viscosity on")
    if status == STATUS_ENERGY_BLOWUP:
        raise SimulationError(
            f"energy blow-up {where}: the mechanical energy exceeded {options.blowup_factor} times the work "
            "put in, so the explicit scheme is unstable; remedy: lower time_step_safety or "
            "contact_penalty_scale, or keep bulk viscosity on")
    raise SimulationError(f"unknown solver status {status} {where}")


def window_mean(series: dict, channel: str, start: float, end: float) -> float:
    """Exact time mean of a quantity over [start, end] (s) from its recorded running time integral."""
    t = series["time"]
    i0 = int(np.searchsorted(t, start))
    i1 = int(np.searchsorted(t, end)) if end < t[-1] else len(t) - 1
    i0 = min(i0, i1 - 1)
    return float((series[channel][i1] - series[channel][i0]) / (t[i1] - t[i0]))


@dataclass(frozen=True)
class EnergyAccount:
    """Energies at the end of a micro run: J per metre of depth in 2-D, J in 3-D.

    external_work = viscous_dissipation + bulk_viscous_dissipation + damping_dissipation
    + hourglass_energy + free_energy + contact_energy + contact_discretisation_loss + kinetic_energy,
    up to `closure_error` (relative to external_work).
    damping_dissipation: the mass-proportional damping of the 3-D pressing (dynamic relaxation),
    switched off before sliding; zero in 2-D.
    contact_discretisation_loss: the work the block did on the frictionless floor less the penalty
    energy stored at the end. In continuous time it is zero; in the explicit scheme a node that enters,
    leaves or crosses a floor kink within a step loses (or gains) a little of it, so this is the
    numerical loss of the contact, shown on its own so it cannot pass for hysteresis. It shrinks with
    the time step (see shoetrib.micro.options.SolverOptions.time_step_safety).
    kinetic_to_internal_ratio: largest kinetic energy relative to the top plate or last (the motion
    that is not the imposed sliding) over the free + hourglass + contact energy while sliding: small
    means quasi-static, which is what mass scaling must keep.
    """

    external_work: float
    viscous_dissipation: float
    bulk_viscous_dissipation: float
    hourglass_energy: float
    free_energy: float
    contact_energy: float
    contact_discretisation_loss: float
    kinetic_energy: float
    closure_error: float
    kinetic_to_internal_ratio: float
    damping_dissipation: float = 0.0


def energy_account(series: dict, sliding_from: float) -> EnergyAccount:
    """The account of a run from its recorded series (the 2-D or 3-D ledger's channel names); the
    kinetic-to-internal ratio is taken over the rows from `sliding_from` (s) on."""
    last = {name: float(values[-1]) for name, values in series.items()}
    damping = last.get("damping_dissipation", 0.0)
    stored = last["free_energy"] + last["hourglass_energy"] + last["contact_energy"]
    contact_loss = -last["contact_work"] - last["contact_energy"]
    total = (stored + contact_loss + last["kinetic_energy"] + last["viscous_dissipation"]
             + last["bulk_viscous_dissipation"] + damping)
    work = last["external_work"]
    sliding = series["time"] >= sliding_from
    internal = series["free_energy"] + series["hourglass_energy"] + series["contact_energy"]
    ratio = float(np.max(series["relative_kinetic_energy"][sliding] / np.maximum(internal[sliding], 1e-300))) \
        if np.any(sliding) else 0.0
    return EnergyAccount(
        external_work=work,
        viscous_dissipation=last["viscous_dissipation"],
        bulk_viscous_dissipation=last["bulk_viscous_dissipation"],
        hourglass_energy=last["hourglass_energy"],
        free_energy=last["free_energy"],
        contact_energy=last["contact_energy"],
        contact_discretisation_loss=contact_loss,
        kinetic_energy=last["kinetic_energy"],
        closure_error=abs(work - total) / max(abs(work), 1e-300),
        kinetic_to_internal_ratio=ratio,
        damping_dissipation=damping,
    )
