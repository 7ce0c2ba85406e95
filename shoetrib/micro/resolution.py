"""Does a micro mesh resolve its surfaces? A check made before any compute, for 2-D and 3-D alike.

Rules (element size h at the contact, the same along every direction the surface varies in):

- every rounded tip (a sawtooth's peak and valley arcs, a single asperity's cap) gets at least
  ELEMENTS_PER_TIP_ARC = 5 elements along its arc length; a sharp tip (arc length 0) is never
  resolved;
- every wavelength of a deterministic surface (a sinusoid's wavelength, a sawtooth's period) gets at
  least ELEMENTS_PER_WAVELENGTH = 10 elements;
- a single asperity's contact half-width (Hertz, at the block's instantaneous modulus: the narrowest
  contact of any speed) gets at least ELEMENTS_PER_CONTACT_HALF_WIDTH = 5 elements, and its period
  must hold 100 relaxed contact widths so that the wake recovers (the plugin's posedness_issues);
- a self-affine or measured surface holds wavelengths down to its short cutoff or twice its sample
  spacing. Where that is below 10 h, the mesh runs on the surface low-pass filtered at
  lambda_c = 10 h (shoetrib.micro.spectrum_filter), and the removed part (its rms height and
  slope, the cutoff, the removed spectrum) is reported, for a sub-mesh (Persson) term to use.

A surface that fails a rule is refused (InputError, exit 2) naming the element size it needs,
unless its table sets `allow_unresolved = true`; such a run goes ahead on the surface as given (a
spectral surface is then not filtered either) and its results carry `surface_resolved = 0` with the
reason. The check is a pure function of the surface object, the
element size and (for single asperities) the load: `check_surface`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shoetrib.foundation.errors import InputError
from shoetrib.contracts.surface import HertzLoad
from shoetrib.micro.spectrum_filter import RemovedSpectrum, low_pass_map, low_pass_profile

ELEMENTS_PER_TIP_ARC = 5
ELEMENTS_PER_WAVELENGTH = 10
ELEMENTS_PER_CONTACT_HALF_WIDTH = 5
# Measured after the run, on the contact it had (shoetrib.micro.contact_edges: the edge-fitted length /
# 2 / patches over the element size, the window's mean): the 2-D real contact area converges to 2 % per
# penalty doubling and per mesh halving only from about 5 elements per half-width (Hertz < 0.8 %; rounded
# sawtooth tips +1.4 % at 5.1, +2.7 % at 2.6, +4.2 % at 1.3). A run below it is flagged
# (contact_resolved = 0), not refused: on tips the contact is narrower than the arcs the check above sizes.
RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH = 5.0
ELEMENTS_REQUIRED = {"tip": ELEMENTS_PER_TIP_ARC, "wavelength": ELEMENTS_PER_WAVELENGTH,
                     "contact": ELEMENTS_PER_CONTACT_HALF_WIDTH}
_ROUNDING_RTOL = 1e-9  # an element that matches the required size to rounding passes


@dataclass(frozen=True)
class LengthScale:
    """One length of a surface that the mesh must resolve with `elements_required` elements."""

    what: str
    length_m: float
    kind: str  # "tip", "wavelength" or "contact"

    @property
    def elements_required(self) -> int:
        return ELEMENTS_REQUIRED[self.kind]

    @property
    def largest_element_m(self) -> float:
        """The coarsest element size (m) that resolves this length."""
        return self.length_m / self.elements_required

    def elements(self, element_size_m: float) -> float:
        return self.length_m / element_size_m

    def resolved_by(self, element_size_m: float) -> bool:
        return element_size_m <= self.largest_element_m * (1.0 + _ROUNDING_RTOL)

    def describe(self) -> dict[str, Any]:
        return {"what": self.what, "length_m": self.length_m, "kind": self.kind,
                "elements_required": self.elements_required, "largest_element_m": self.largest_element_m}


@dataclass(frozen=True)
class SurfaceResolution:
    """The check's verdict on one surface at one element size.

    `surface` is what the mesh should use: the surface itself, or its low-pass filtered version
    (then `removed` says what the filter took out). `issues` lists every failed rule in words;
    the surface is resolved when it is empty.
    """

    where: str
    element_size_m: float
    scales: tuple[LengthScale, ...]
    issues: tuple[str, ...]
    allow_unresolved: bool
    surface: Any
    removed: RemovedSpectrum | None = None
    element_issue: bool = False  # an issue a finer mesh would cure (so the refusal names the element size)

    @property
    def resolved(self) -> bool:
        return not self.issues

    @property
    def refused(self) -> bool:
        return not self.resolved and not self.allow_unresolved

    @property
    def filtered(self) -> bool:
        return self.removed is not None

    @property
    def required_element_m(self) -> float:
        """The coarsest element size (m) that resolves every length scale (inf if there is none)."""
        return min((scale.largest_element_m for scale in self.scales), default=math.inf)

    @property
    def reason(self) -> str:
        return "; ".join(self.issues)

    def describe(self) -> dict[str, Any]:
        return {"where": self.where, "element_size_m": self.element_size_m, "resolved": self.resolved,
                "allow_unresolved": self.allow_unresolved, "reason": self.reason,
                "required_element_m": self.required_element_m, "scales": [s.describe() for s in self.scales],
                "filtered": self.filtered, "removed": self.removed.describe() if self.removed else None}


def _spectral(surface) -> bool:
    return hasattr(surface, "shortest_wavelength_m") and (hasattr(surface, "periodic_profile_samples")
                                                         or hasattr(surface, "periodic_map_samples"))


def _filtered(surface, element_size_m: float, dimension: int) -> tuple[Any, RemovedSpectrum | None, list[str]]:
    """The surface low-pass filtered at 10 elements per wavelength where it holds shorter ones."""
    cutoff = ELEMENTS_PER_WAVELENGTH * element_size_m
    if surface.shortest_wavelength_m >= cutoff * (1.0 - _ROUNDING_RTOL):
        return surface, None, []
    source = surface.describe()
    allow = bool(getattr(surface, "allow_unresolved", False))
    if allow:  # run it as given, flagged: the user asked for the unresolved surface, not a filtered one
        return surface, None, [_unfiltered_issue(surface.shortest_wavelength_m, element_size_m)]
    if dimension == 3:
        if not hasattr(surface, "periodic_map_samples"):
            raise InputError("this surface gives no periodic height map to filter for a 3-D mesh",
                             key=None, valid="a self-affine surface or a measured height map")
        period_x, period_y, heights = surface.periodic_map_samples()
        filtered, removed = low_pass_map(heights, period_x, period_y, cutoff, source=source, allow_unresolved=allow)
        longest = max(period_x, period_y)
    else:
        period, heights = surface.periodic_profile_samples()
        filtered, removed = low_pass_profile(heights, period, cutoff, source=source, allow_unresolved=allow)
        longest = period
    issues = []
    # The filter keeps a mode at the cutoff itself, so only a cutoff beyond the longest wavelength leaves nothing.
    if cutoff > longest * (1.0 + _ROUNDING_RTOL):
        issues.append(f"10 elements of {element_size_m * 1e6:.4g} um span {cutoff * 1e6:.4g} um, more than the "
                      f"surface's longest wavelength {longest * 1e6:.4g} um: the filter would leave nothing of it")
        filtered = _NothingLeft(longest)
    return filtered, removed, issues


class _NothingLeft:
    """What a filter that removes every mode leaves to judge: only the longest wavelength, which needs
    10 elements before anything of the surface reaches the mesh."""

    def __init__(self, longest_m: float):
        self.longest_m = longest_m

    def resolution_scales(self, load=None):
        return [("longest wavelength", self.longest_m, "wavelength")]


def _unfiltered_issue(shortest_m: float, element_size_m: float) -> str:
    return (f"wavelengths down to {shortest_m * 1e6:.4g} um get {shortest_m / element_size_m:.3g} elements, fewer "
            f"than {ELEMENTS_PER_WAVELENGTH}; left unfiltered on request (allow_unresolved)")


def check_surface(surface, element_size_m: float, *, where: str, load: HertzLoad | None = None,
                  dimension: int = 2) -> SurfaceResolution:
    """Check one surface against a mesh of `element_size_m` (m) at the contact.

    `where` names the surface's table (`floor_surface`), `load` sizes a single asperity's contact
    (without it a single asperity is reported unresolved: its contact width is unknown), and
    `dimension` is 2 (the plane-strain micro model, which sees the profile) or 3 (the height map).
    """
    if not (isinstance(element_size_m, (int, float)) and math.isfinite(element_size_m) and element_size_m > 0.0):
        raise InputError("the element size must be positive", key=where, value=element_size_m, valid="> 0 m")
    if dimension == 2 and getattr(surface, "areal_only", False):
        raise InputError("this surface is a 3-D floor; the plane-strain micro model would turn it into a ridge",
                         key=where, value=surface.describe().get("name"), valid="a cylinder for the 2-D model")
    allow = bool(getattr(surface, "allow_unresolved", False))
    issues: list[str] = []
    removed = None
    element_issue = False
    if _spectral(surface):
        surface, removed, issues = _filtered(surface, element_size_m, dimension)
        element_issue = bool(issues)
    if not hasattr(surface, "resolution_scales"):
        scales: tuple[LengthScale, ...] = ()
        issues.append("the surface declares no length scales (resolution_scales), so no mesh can be shown to "
                      "resolve it")
    else:
        scales = tuple(LengthScale(what, float(length), kind) for what, length, kind in surface.resolution_scales(load))
    needs_load = hasattr(surface, "posedness_issues")
    if needs_load and load is None:
        issues.append("a single asperity needs the load and the block's modulus to size its contact")
    for scale in scales:
        if scale.length_m <= 0.0:
            issues.append(f"the {scale.what} is sharp (length 0): no mesh resolves it; give it a radius")
            element_issue = True
        elif not scale.resolved_by(element_size_m):
            issues.append(f"the {scale.what} ({scale.length_m * 1e6:.4g} um) gets {scale.elements(element_size_m):.3g} "
                          f"elements, fewer than {scale.elements_required}: elements of at most "
                          f"{scale.largest_element_m * 1e6:.4g} um resolve it")
            element_issue = True
    if needs_load and load is not None:
        issues.extend(surface.posedness_issues(load))
    return SurfaceResolution(where=where, element_size_m=float(element_size_m), scales=scales, issues=tuple(issues),
                             allow_unresolved=allow, surface=surface, removed=removed, element_issue=element_issue)


def check_height_map(surface, heights_xy, spacing_x_m: float, spacing_y_m: float, element_size_m: float, *,
                     where: str, load: HertzLoad | None = None):
    """The 3-D check of a floor already sampled as a periodic map, heights (nx, ny) at the given
    spacings (as shoetrib.solid3d.floor builds it, edges made periodic): (heights the mesh takes,
    report). A spectral surface (self-affine, measured) is judged and filtered on these samples, so
    the floor's own edge rule and grid are kept; any other surface is judged by `check_surface`."""
    if not _spectral(surface):
        return heights_xy, check_surface(surface, element_size_m, where=where, load=load, dimension=3)
    heights = np.asarray(heights_xy, dtype=np.float64)
    count_x, count_y = heights.shape
    period_x, period_y = count_x * spacing_x_m, count_y * spacing_y_m
    shortest = max(float(surface.shortest_wavelength_m), 2.0 * min(spacing_x_m, spacing_y_m))
    cutoff = ELEMENTS_PER_WAVELENGTH * element_size_m
    scale = LengthScale("shortest wavelength of the floor map", shortest, "wavelength")
    allow = bool(getattr(surface, "allow_unresolved", False))
    if shortest >= cutoff * (1.0 - _ROUNDING_RTOL) or allow:
        issues = () if shortest >= cutoff * (1.0 - _ROUNDING_RTOL) else (_unfiltered_issue(shortest, element_size_m),)
        return heights_xy, SurfaceResolution(where=where, element_size_m=float(element_size_m), scales=(scale,),
                                             issues=issues, allow_unresolved=allow, surface=surface,
                                             element_issue=bool(issues))
    filtered, removed = low_pass_map(heights.T, period_x, period_y, cutoff, source=surface.describe())
    issues: tuple[str, ...] = ()
    kept_scale = LengthScale("shortest wavelength kept by the low-pass filter", cutoff, "wavelength")
    if cutoff > max(period_x, period_y) * (1.0 + _ROUNDING_RTOL):
        issues = (f"10 elements of {element_size_m * 1e6:.4g} um span {cutoff * 1e6:.4g} um, more than the map's "
                  f"period {max(period_x, period_y) * 1e6:.4g} um: the filter would leave nothing of it",)
        kept_scale = LengthScale("longest wavelength", max(period_x, period_y), "wavelength")
    sampled = filtered.heights_m(np.arange(count_x) * spacing_x_m, np.arange(count_y) * spacing_y_m).T
    return sampled, SurfaceResolution(where=where, element_size_m=float(element_size_m), scales=(kept_scale,),
                                      issues=issues, allow_unresolved=allow, surface=filtered, removed=removed,
                                      element_issue=bool(issues))


def hertz_load(material, mean_pressure_pa: float, *, sliding: bool = True) -> HertzLoad:
    """The load a single asperity's contact is sized with: the pressure and the block's plane-strain
    moduli E* = 2 G / (1 - nu) at t = 0 and t -> infinity (from the material law's shear moduli)."""
    nu = float(material.poisson_ratio)
    return HertzLoad(mean_pressure_pa=float(mean_pressure_pa),
                     plane_strain_modulus_instantaneous_pa=2.0 * float(material.instantaneous_shear_modulus) / (1 - nu),
                     plane_strain_modulus_relaxed_pa=2.0 * float(material.long_term_shear_modulus) / (1 - nu),
                     sliding=sliding)


def require_resolved(reports: list[SurfaceResolution], *, element_key: str, element_value_um: float,
                     file: str | None = None) -> None:
    """Refuse (InputError, exit 2) when a report is neither resolved nor allowed unresolved.

    Where a finer mesh cures every refused surface, the error names `element_key` and the element
    size that resolves them all; otherwise (a sharp tip, a short single-asperity period) it names
    the surface table. Either way it says which `allow_unresolved` key would let the run go ahead.
    """
    refused = [report for report in reports if report.refused]
    if not refused:
        return
    message = "; ".join(f"{report.where}: {report.reason}" for report in refused)
    override = " and ".join(f"{report.where}.allow_unresolved = true" for report in refused)
    override = f"or set {override} to run flagged resolved = false"
    needed = min(report.required_element_m for report in refused)
    sharp = any(scale.length_m <= 0.0 for report in refused for scale in report.scales)
    if all(report.element_issue for report in refused) and not sharp and 0.0 < needed < math.inf:
        raise InputError(f"the mesh does not resolve its surfaces: {message}", file=file, key=element_key,
                         value=element_value_um, valid=f"{element_key} <= {needed * 1e6:.4g} um ({override})")
    raise InputError(f"not a well-posed micro surface: {message}", file=file, key=refused[0].where,
                     valid=f"rounded tips (tip_radius_um > 0) and, for a single asperity, a long enough period "
                           f"and cap ({override})")


def store_resolution(output, reports: list[SurfaceResolution]) -> None:
    """Write the check into a run's output: `surface_resolved` (1 or 0), per surface its required
    element size and, where it was filtered, the cutoff, the removed rms height and slope and the
    removed spectrum; the reason text is the model string of the `surface_resolution` fit group."""
    from shoetrib.results.output import Fit, Quantity

    resolved = all(report.resolved for report in reports)
    output.scalar("surface_resolved", 1.0 if resolved else 0.0, "1")
    parameters = {}
    for report in reports:
        name = report.where
        output.scalar(f"{name}_resolved", 1.0 if report.resolved else 0.0, "1")
        parameters[f"{name}_element_size"] = Quantity(report.element_size_m, "m")
        if math.isfinite(report.required_element_m):
            output.scalar(f"{name}_required_element_size", report.required_element_m, "m")
            parameters[f"{name}_required_element_size"] = Quantity(report.required_element_m, "m")
        removed = report.removed
        if removed is not None:
            output.scalar(f"{name}_cutoff_wavelength", removed.cutoff_wavelength_m, "m")
            output.scalar(f"{name}_cutoff_wavenumber", removed.cutoff_wavenumber_rad_m, "rad/m")
            output.scalar(f"{name}_removed_rms_height", removed.removed_rms_height_m, "m")
            output.scalar(f"{name}_removed_rms_slope", removed.removed_rms_slope, "1")
            output.scalar(f"{name}_kept_rms_height", removed.kept_rms_height_m, "m")
            output.scalar(f"{name}_kept_rms_slope", removed.kept_rms_slope, "1")
            output.field(f"{name}_removed_psd_wavenumber", removed.wavenumber_rad_m, "rad/m")
            output.field(f"{name}_removed_psd", removed.psd, removed.psd_unit)
    text = "resolved" if resolved else "resolved = false: " + " | ".join(
        f"{report.where}: {report.reason}" for report in reports if not report.resolved)
    filtered = [report for report in reports if report.filtered]
    if filtered:
        text += "; low-pass filtered: " + ", ".join(
            f"{report.where} at {report.removed.cutoff_wavelength_m * 1e6:.4g} um ({report.removed.psd_convention})"
            for report in filtered)
    output.fits["surface_resolution"] = Fit(model=text, parameters=parameters)


def resolution_line(reports: list[SurfaceResolution]) -> str:
    """A few words for a printed line: 'resolved', or 'UNRESOLVED (where: reason)'."""
    if all(report.resolved for report in reports):
        return "resolved"
    return "UNRESOLVED (" + "; ".join(f"{report.where}: {report.reason}" for report in reports
                                      if not report.resolved) + ")"


__all__ = ["ELEMENTS_PER_CONTACT_HALF_WIDTH", "ELEMENTS_PER_TIP_ARC", "ELEMENTS_PER_WAVELENGTH", "LengthScale",
           "RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH", "SurfaceResolution", "check_height_map", "check_surface",
           "hertz_load", "require_resolved", "resolution_line", "store_resolution"]
