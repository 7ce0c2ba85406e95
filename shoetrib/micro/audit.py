"""A 2-D micro run's audit and window checks written into its RunOutput (the audit itself:
shoetrib.explicit.audit)."""

from __future__ import annotations

from shoetrib.explicit.audit import DissipationAudit


def store_run_checks(output, result) -> None:
    """Put a 2-D run's audit and window checks (shoetrib.micro.driver.MicroResult2D) into a RunOutput:
    scalars `physical` (1 or 0), `audit_<share>` (1), `audit_friction_work` (J/m),
    `window_stationarity` (1), `window_load_error` (1), `creep_time` (s), `overlap_area_per_depth` and
    `touching_area_per_depth` (m^2/m: the facets' overlap with the floor and the full length of the
    facets it pushes, reported beside the edge-fitted contact area); fits `dissipation_audit`
    (@model: 'physical' or the reasons) and `averaging_window`
    (@model: the window's rule)."""
    from shoetrib.results.output import Fit, Quantity

    audit, window = result.audit, result.window_check
    output.scalar("physical", 1.0 if result.physical else 0.0, "1")
    output.scalar("audit_friction_work", audit.friction_work, "J/m")
    for name in DissipationAudit.SHARES + ("non_material",):
        output.scalar(f"audit_{name}", getattr(audit, name), "1")
    output.scalar("window_stationarity", window.stationarity, "1")
    output.scalar("window_load_error", window.load_error, "1")
    output.scalar("creep_time", window.creep_time, "s")
    output.scalar("overlap_area_per_depth", result.overlap_area, "m^2/m")
    output.scalar("touching_area_per_depth", result.touching_area, "m^2/m")
    output.fits["dissipation_audit"] = Fit(
        model="physical" if result.physical else f"not physical: {result.flags}",
        parameters={name: Quantity(getattr(audit, name), "1") for name in DissipationAudit.SHARES})
    output.fits["averaging_window"] = Fit(model=window.rule, parameters={
        "skip_distance": Quantity(window.skip_distance, "m"), "stationarity": Quantity(window.stationarity, "1"),
        "load_error": Quantity(window.load_error, "1"), "creep_time": Quantity(window.creep_time, "s")})
