"""Hysteresis of the floor wavelengths the micro mesh does not resolve (issue 16, point 2).

The micro mesh resolves the floor down to its cutoff wavelength lambda_c = 10 elements (the micro run
low-pass filters a self-affine or measured floor there and stores the cutoff wavenumber q_c with the
removed spectrum: shoetrib.micro.resolution). The FE micro model gives the hysteresis of the kept
band, q <= q_c; Persson's theory (the `persson` mechanism) gives that of the removed band, q > q_c.

How the two are combined: additively in mu, face by face,

    F_hyst = sum_i [sigma_f,FE(p_i) + mu_P(q_c < q; p_i, v) p_i] A_i    (p_i times the solid share phi_s),

because Persson's friction is an integral over wavenumber whose adjacent bands add up (the friction of
each band is weighted by the contact area factor P(q) that the longer wavelengths leave). The sub-mesh
band's P(q) therefore builds up from the floor's longest wavelength, not from q_c: the Persson integral
runs over the whole floor spectrum for G(q) and counts friction from q_c up only.

The real contact area gets the same treatment (`SubMeshArea`). The FE area is that of the floor cut at
q_c: the shorter wavelengths would split its spots further. Persson's contact factor P(q) (the area
ratio at magnification q) falls across the removed band, so the area at the floor's whole spectrum is

    A_c(p_i) = A_c,FE(p_i) P(q_max; p_i, v) / P(q_c; p_i, v),

face by face, with P built up from the floor's longest wavelength. The adhesion acts on it. Measured on
the quickstart's floor (300 kPa, 0.3 m/s): the FE A_c/F_N falls 30 % from 2 to 1 um elements (cut at
20 and 10 um), Persson's P(10 um) / P(20 um) is 0.75; across 100-1500 kPa the FE ratio is 0.70-0.88
and Persson's 0.75-0.79.

The Persson term uses the form of what the 2-D plane-strain micro model slides on: the line form of the
floor realisation's own profile (`spectrum_source = "samples"`), so the resolved and sub-mesh terms are
the two halves of one spectrum. Only the floor's cut-off spectrum is counted: the shoe surface is rubber
(Persson's theory is a rigid floor on a viscoelastic half-space); a filtered shoe surface's removed part is
stored by the micro runs but gives no sub-mesh term. A floor the micro mesh does not filter (a sawtooth,
a sinusoid: resolved or allowed unresolved) has no cut-off spectrum and no sub-mesh term.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.contracts.mechanism import OperatingPoint
from shoetrib.results.kind_outputs import micro_sweep as micro_outputs

SUB_MESH_NAME = "hysteresis_sub_mesh"  # results key suffix: cof_hysteresis_sub_mesh, friction_force_...
CUTOFF_KEY = micro_outputs.FLOOR_CUTOFF_WAVENUMBER.name  # rad/m, stored by a micro run that filtered its floor
BAND_START_ABOVE_CUTOFF = 1e-9  # relative: above the filter's 1e-12 tolerance, below any mode spacing


def floor_cutoff_wavenumber(micro_sweeps) -> float | None:
    """q_c (rad/m) the micro runs filtered the floor at, or None where none was filtered.

    `micro_sweeps`: the micro-sweep Results feeding a whole-shoe run. Every run of them has the same
    element size, so the same cutoff; a disagreement would mean the sweeps are not one model (raised)."""
    cutoffs = {run.scalars[CUTOFF_KEY][0] for results in micro_sweeps for run in results.runs
               if CUTOFF_KEY in run.scalars}
    if not cutoffs:
        return None
    if max(cutoffs) > min(cutoffs) * (1 + 1e-9):
        raise ValueError(f"the micro runs filtered the floor at different cutoffs {sorted(cutoffs)} rad/m")
    return float(min(cutoffs))


@dataclass(frozen=True)
class SubMeshHysteresis:
    """The Persson hysteresis of the floor's band q > q_c, over the macro contact faces.

    persson: a `MechanismPersson` bound to the run's material and floor, band (q_c, None)."""

    persson: Any
    cutoff_wavenumber_rad_m: float

    def friction_force_n(self, point: OperatingPoint) -> float:
        return self.persson.friction_force_n(point)


def sub_mesh_hysteresis(material, floor_surface, cutoff_wavenumber_rad_m: float, *, registry=None,
                        temperature_c: float | None = None, gamma: float = 0.5) -> SubMeshHysteresis:
    """The sub-mesh term for a floor cut at q_c (rad/m), on `material` at `temperature_c` (C); Persson's
    mechanism from `registry` (default: the installed plugins')."""
    persson = _bound_persson(registry, material, floor_surface, cutoff_wavenumber_rad_m, temperature_c, gamma)
    return SubMeshHysteresis(persson=persson, cutoff_wavenumber_rad_m=cutoff_wavenumber_rad_m)


def _bound_persson(registry, material, floor_surface, cutoff_wavenumber_rad_m: float, temperature_c, gamma: float):
    """Persson's mechanism on the run's material and floor (line form, the realisation's own profile), its
    friction band the sub-mesh one, from just above q_c. It is the registry's `persson` mechanism, built by
    its own factory, as a study's [[mechanisms]] entry would be."""
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    if not (math.isfinite(cutoff_wavenumber_rad_m) and cutoff_wavenumber_rad_m > 0.0):
        raise ValueError(f"cutoff wavenumber {cutoff_wavenumber_rad_m} rad/m is not positive")
    # The micro run's low-pass filter keeps a mode exactly at q_c (within 1e-12); Persson's band includes its
    # lower end. Start the band just above q_c so such a mode counts once, in the resolved term.
    low = cutoff_wavenumber_rad_m * (1.0 + BAND_START_ABOVE_CUTOFF)
    record = (registry or PluginRegistry.default()).get(PluginKind.FRICTION_MECHANISM, "persson")
    return record.factory(gamma=gamma, form="line", spectrum_source="samples").bind_study(
        material, floor_surface, temperature_c=temperature_c, q_band_rad_m=(low, None))


@dataclass(frozen=True)
class SubMeshArea:
    """Persson's factor P(q_max) / P(q_c) that takes the FE real contact area of the floor cut at q_c to
    the area at the floor's whole spectrum.

    persson: a `MechanismPersson` bound to the run's material and floor, band (q_c, None), as the
    sub-mesh hysteresis's."""

    persson: Any
    cutoff_wavenumber_rad_m: float

    def factor(self, pressure_pa: np.ndarray, speed_m_s: float) -> np.ndarray:
        """P(q_max) / P(q_c) at each pressure (Pa), at one speed (m/s): computed on a log grid of
        the mechanism's pressure grid and interpolated linearly in ln p where there is one."""
        import dataclasses

        pressure = np.asarray(pressure_pa, dtype=float)
        grid = self.persson.pressure_grid(pressure)
        grid = pressure if grid is None else grid
        # The area a band's friction integral returns is P at the band's top: q_c for the resolved band,
        # the spectrum's end for the sub-mesh one (the bound band).
        at_cutoff = dataclasses.replace(self.persson, q_band_rad_m=(None, self.cutoff_wavenumber_rad_m)
                                        ).friction(grid, speed_m_s)
        at_end = self.persson.friction(grid, speed_m_s)
        ratio = np.ravel(at_end.contact_area_ratio) / np.ravel(at_cutoff.contact_area_ratio)
        if grid is pressure:
            return ratio
        return np.interp(np.log(pressure), np.log(grid), ratio)


def sub_mesh_area(material, floor_surface, cutoff_wavenumber_rad_m: float, *, registry=None,
                  temperature_c: float | None = None, gamma: float = 0.5) -> SubMeshArea:
    """The area factor for a floor cut at q_c (rad/m), on `material` at `temperature_c` (C); Persson's
    mechanism from `registry` (default: the installed plugins')."""
    persson = _bound_persson(registry, material, floor_surface, cutoff_wavenumber_rad_m, temperature_c, gamma)
    return SubMeshArea(persson=persson, cutoff_wavenumber_rad_m=cutoff_wavenumber_rad_m)


def with_sub_mesh_term(mechanisms: list[tuple[str, Any]], sub_mesh: SubMeshHysteresis | None) -> list[tuple[str, Any]]:
    """The run's mechanisms with the sub-mesh term placed right after `hysteresis` (the resolved term);
    unchanged without a `hysteresis` mechanism or without a cut-off spectrum."""
    names = [name for name, _ in mechanisms]
    if sub_mesh is None or "hysteresis" not in names:
        return list(mechanisms)
    at = names.index("hysteresis") + 1
    return list(mechanisms[:at]) + [(SUB_MESH_NAME, sub_mesh)] + list(mechanisms[at:])
