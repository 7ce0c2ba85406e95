"""The surfaces a micro block slides on: their periods and profiles, a periodic block length that holds
whole periods of both, and the resolution check's reports at a run's element size and pressure.

Shared by the 2-D micro sweep (shoetrib.studies.micro_sweep) and the 3-D sliding and contact
studies (shoetrib.studies.micro_contact), which import them from here rather than from each other.
"""

from __future__ import annotations

import math

import numpy as np

from shoetrib.foundation.errors import InputError


def surface_period(surface, where: str) -> float:
    period = getattr(surface, "period_m", None)
    if not period or not math.isfinite(period):
        raise InputError("the surface has no period; the micro model repeats it along the sliding direction",
                         key=where, valid="a periodic surface (sawtooth, sinusoid, self-affine, measured)")
    return float(period)


def surface_reports(run_config: dict, material, shoe, floor_surface) -> list:
    """The resolution check (shoetrib.micro.resolution) of both surfaces at the run's contact element
    and pressure; each report's `surface` is what the mesh takes (low-pass filtered where needed). The
    shoe is a profile (extruded across in 3-D); the floor is a height map with [block].model = "3d"."""
    from shoetrib.micro.resolution import check_surface, hertz_load

    element = run_config["block"]["contact_element_um"] * 1e-6
    load = hertz_load(material, run_config["loading"]["pressure_kpa"] * 1e3)
    floor_dimension = 3 if run_config["block"].get("model") == "3d" else 2
    return [check_surface(shoe, element, where="shoe_surface", load=load),
            check_surface(floor_surface, element, where="floor_surface", load=load, dimension=floor_dimension)]


def profile_function(surface, period: float, spacing: float):
    """z(x) of a periodic surface as a function, from its samples over one period."""
    x, z = surface.profile(period, spacing)
    return lambda positions: np.interp(np.mod(positions, period), x, z)


def commensurate_length(length: float, shoe_period: float, floor_period: float) -> tuple[float, float]:
    """A periodic block length near `length` holding whole periods of both surfaces.

    A periodic block is an endless one, so shoe and floor must both repeat over its length. The
    length is a whole number of shoe periods (1x to 3x the requested length); the floor is
    stretched horizontally by the returned scale (its Rz kept, its slope changed by 1/scale) to
    fit a whole number of its periods. The candidate with the smallest stretch wins, shorter
    blocks first among stretches under 2 %.
    """
    best = None
    for shoe_count in range(1, 1 + max(1, int(3.0 * length / shoe_period))):
        candidate = shoe_count * shoe_period
        if candidate < 0.5 * length and shoe_count * shoe_period + shoe_period <= 3.0 * length:
            continue
        floor_count = max(1, round(candidate / floor_period))
        scale = candidate / (floor_count * floor_period)
        stretch = abs(scale - 1.0)
        key = (stretch >= 0.02, stretch if stretch >= 0.02 else candidate)
        if best is None or key < best[0]:
            best = (key, candidate, scale)
    return best[1], best[2]
