"""Compose friction mechanisms into one COF, with a fluid film taking its share of the load (Eq. 7-2).

F_friction = sum_solid F_i(point_s) + F_fluid(point),  COF = F_friction / F_N,

where point_s is the operating point with normal force and real contact area scaled by the solid
load fraction phi_s of the film mechanism (phi_s = 1 without one). A film mechanism is any mechanism
object that also has `solid_load_fraction(point)`; it may have `film_thickness_m(point)`. Its own
force is evaluated at the full, unscaled point: the film law already accounts for its load.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Iterable, Mapping, Protocol

from shoetrib.foundation.errors import InputError
from shoetrib.contracts.mechanism import FrictionMechanism, OperatingPoint


class FilmMechanism(Protocol):
    """A friction mechanism that carries part of the load on a fluid film."""

    def friction_force_n(self, point: OperatingPoint) -> float:
        """Fluid (viscous shear) force (N) at the operating point."""

    def solid_load_fraction(self, point: OperatingPoint) -> float:
        """Share in [0, 1] of normal force and real contact area left to the solid mechanisms."""


def is_film_mechanism(mechanism: Any) -> bool:
    """Whether `mechanism` follows `FilmMechanism` (it has `solid_load_fraction`)."""
    return callable(getattr(mechanism, "solid_load_fraction", None))


def solid_point(point: OperatingPoint, solid_load_fraction: float) -> OperatingPoint:
    """The operating point the solid mechanisms see: normal force and real contact area times phi_s."""
    return dataclasses.replace(point, normal_force=point.normal_force * solid_load_fraction,
                               real_contact_area=point.real_contact_area * solid_load_fraction)


def compose_friction(point: OperatingPoint,
                     mechanisms: Mapping[str, FrictionMechanism] | Iterable[tuple[str, FrictionMechanism]],
                     ) -> dict[str, Any]:
    """Per-mechanism forces and the total COF at `point`, solid terms reduced by the film's load share.

    `mechanisms` maps a name (as written to results) to a mechanism object, or is a sequence of
    (name, mechanism) pairs. At most one may be a film mechanism. Returns a dict with
    `forces_n` ({name: N}), `solid_load_fraction` (1), `film_thickness_m` (m), `solid_force_n`,
    `fluid_force_n`, `friction_force_n` (N) and `cof` (1).
    """
    if not (math.isfinite(point.normal_force) and point.normal_force > 0.0):
        raise InputError("the normal force must be positive to form a COF", key="normal_force",
                         value=point.normal_force, valid="> 0 N")
    named = _named(mechanisms)
    films = [name for name, mechanism in named if is_film_mechanism(mechanism)]
    if len(films) > 1:
        raise InputError("more than one fluid-film mechanism; their load shares would be counted twice",
                         key="mechanisms", value=films, valid="at most one film mechanism")

    fraction, thickness = 1.0, 0.0
    if films:
        film = dict(named)[films[0]]
        fraction = float(film.solid_load_fraction(point))
        if not (math.isfinite(fraction) and 0.0 <= fraction <= 1.0):
            raise InputError("film mechanism returned a solid load fraction outside [0, 1]",
                             key=f"mechanisms.{films[0]}", value=fraction, valid="0 to 1")
        film_thickness = getattr(film, "film_thickness_m", None)
        thickness = float(film_thickness(point)) if callable(film_thickness) else 0.0

    reduced = solid_point(point, fraction)
    forces: dict[str, float] = {}
    solid_total = fluid_total = 0.0
    for name, mechanism in named:
        is_film = name in films
        force = float(mechanism.friction_force_n(point if is_film else reduced))
        if not math.isfinite(force):
            raise InputError("mechanism returned a non-finite force", key=f"mechanisms.{name}", value=force)
        forces[name] = force
        if is_film:
            fluid_total += force
        else:
            solid_total += force

    total = solid_total + fluid_total
    return {
        "forces_n": forces,
        "solid_load_fraction": fraction,
        "film_thickness_m": thickness,
        "solid_force_n": solid_total,
        "fluid_force_n": fluid_total,
        "friction_force_n": total,
        "cof": total / point.normal_force,
    }


def _named(mechanisms) -> list[tuple[str, Any]]:
    pairs = list(mechanisms.items()) if isinstance(mechanisms, Mapping) else [tuple(p) for p in mechanisms]
    names = [name for name, _ in pairs]
    duplicates = sorted({name for name in names if names.count(name) > 1})
    if duplicates:
        raise InputError("two mechanisms share one name", key="mechanisms", value=duplicates,
                         valid="distinct names")
    return pairs
