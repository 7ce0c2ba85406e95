"""Outputs several kinds share: the band a broadband material was cut to (`material_*`), the resolution
check of the micro surfaces (`<surface>_*`), and the micro runs' dissipation audit and averaging window.

Written by shoetrib.materials.material_band.store_material_band, shoetrib.micro.resolution.store_resolution,
shoetrib.micro.audit.store_run_checks (2-D) and shoetrib.studies.micro_contact.store_audit_3d (3-D).
"""

from __future__ import annotations

from shoetrib.results.declared import fit_parameter, run_field, run_fit, run_scalar

# -- the material band (a broadband law cut to the frequencies a run excites) ----------------------------
_BAND = (
    ("temperature", "C", "temperature the broadband material was shifted to"),
    ("log10_shift_factor", "1", "log10 of the temperature shift factor a_T"),
    ("band_low", "Hz", "lowest frequency of the band the run excites"),
    ("band_high", "Hz", "highest frequency of the band the run excites"),
    ("reduced_band_low", "Hz", "the band's low end on the reference-temperature master curve (f a_T)"),
    ("reduced_band_high", "Hz", "the band's high end on the reference-temperature master curve (f a_T)"),
    ("full_arms", "1", "Maxwell arms of the full series"),
    ("kept_arms", "1", "Maxwell arms kept for the run (at most 8)"),
    ("elastic_arms", "1", "arms too slow for the band, joined to G_inf"),
    ("dropped_arms", "1", "arms relaxed over the band, dropped"),
    ("dropped_loss_fraction_at_high", "1", "G'' of the dropped arms over the full G'' at the band's high end"),
    ("refitted", "1", "1 when the kept arms were refitted to the full law over the band"),
    ("storage_max_error", "1", "largest relative error of the cut series' G' against the full one over the band"),
    ("loss_max_error", "1", "largest relative error of the cut series' G'' against the full one over the band"),
    ("harmonic_storage_max_error", "1", "material-point harmonic test of the cut series: largest G' error"),
    ("harmonic_loss_max_error", "1", "material-point harmonic test of the cut series: largest G'' error"),
    ("storage_shear_modulus_centre", "Pa", "full series' storage shear modulus at the band's log centre"),
    ("loss_tangent_centre", "1", "loss tangent at the band's log centre"),
    ("loss_tangent_low", "1", "loss tangent at the band's low end"),
    ("loss_tangent_high", "1", "loss tangent at the band's high end"),
)
MATERIAL_BAND = tuple(run_scalar(f"material_{name}", unit, f"broadband material only: {meaning}")
                      for name, unit, meaning in _BAND)
MATERIAL_BAND_LOW, MATERIAL_BAND_HIGH = MATERIAL_BAND[2], MATERIAL_BAND[3]

# -- the resolution check of the surfaces a micro mesh takes ---------------------------------------------
SURFACE_RESOLVED = run_scalar("surface_resolved", "1", "1 when the mesh resolves every surface of the run, 0 "
                              "when allowed unresolved (allow_unresolved)")


SURFACE_RESOLUTION_FIT = "surface_resolution"
"""Name of the fit group whose @model is the resolution check's verdict (its parameters depend on the surfaces)."""


def surface_resolution(surfaces: tuple[str, ...], *, psd_units: tuple[str, ...]) -> tuple:
    """The resolution outputs of the surfaces a run checks (its table names, `shoe_surface`, `floor_surface`);
    `psd_units` are the removed spectrum's units (m^3 for a profile's 1-D PSD, m^4 for a map's 2-D one)."""
    outputs = [SURFACE_RESOLVED]
    parameters = []
    for name in surfaces:
        outputs += [
            run_scalar(f"{name}_resolved", "1", f"1 when the mesh resolves [{name}]"),
            run_scalar(f"{name}_required_element_size", "m", f"largest contact element that resolves [{name}]"),
            run_scalar(f"{name}_cutoff_wavelength", "m", f"[{name}] filtered: the low-pass cutoff wavelength"),
            run_scalar(f"{name}_cutoff_wavenumber", "rad/m", f"[{name}] filtered: the low-pass cutoff wavenumber"),
            run_scalar(f"{name}_removed_rms_height", "m", f"[{name}] filtered: rms height of what was removed"),
            run_scalar(f"{name}_removed_rms_slope", "1", f"[{name}] filtered: rms slope of what was removed"),
            run_scalar(f"{name}_kept_rms_height", "m", f"[{name}] filtered: rms height the mesh keeps"),
            run_scalar(f"{name}_kept_rms_slope", "1", f"[{name}] filtered: rms slope the mesh keeps"),
            run_field(f"{name}_removed_psd_wavenumber", "rad/m", f"[{name}] filtered: wavenumbers of the removed "
                      "spectrum"),
            run_field(f"{name}_removed_psd", psd_units[0], f"[{name}] filtered: the removed power spectral density "
                      "(m^3: a profile's 1-D PSD, m^4: a map's 2-D one)", other_units=psd_units[1:]),
        ]
        parameters += [fit_parameter(f"{name}_element_size", "m", f"contact element the check of [{name}] used"),
                       fit_parameter(f"{name}_required_element_size", "m", f"largest element resolving [{name}]")]
    outputs.append(run_fit(SURFACE_RESOLUTION_FIT, "@model: 'resolved', or 'resolved = false: <reasons>', and what "
                           "was low-pass filtered", parameters))
    return tuple(outputs)


# -- the micro runs' dissipation audit and averaging window -----------------------------------------------
AUDIT_SHARES = ("material", "bulk_viscosity", "hourglass", "contact", "kinetic", "stored", "closure")
"""shoetrib.explicit.audit.DissipationAudit.SHARES: the shares of the window's friction work."""

PHYSICAL = run_scalar("physical", "1", "1 when the window's numerical share of the friction work is within 5 %, "
                      "the window stationary and the load held within 1 %, else 0 (reasons in "
                      "fits/dissipation_audit/@model)")
AUDIT_NON_MATERIAL = run_scalar("audit_non_material", "1", "share of the window's friction work not dissipated "
                                "by the material (the numerical share)")


DISSIPATION_AUDIT = run_fit("dissipation_audit", "@model: 'physical' or 'not physical: <reasons>'; the shares of the "
                            "friction work", (fit_parameter(name, "1", f"share: {name.replace('_', ' ')}")
                                              for name in AUDIT_SHARES))


def run_checks(*, work_units: tuple[str, ...], facet_areas: bool) -> tuple:
    """The audit and window outputs of a micro run: friction work in `work_units` (J/m for a 2-D block, per
    depth; J for a 3-D one), and with `facet_areas` the 2-D facets' overlap and touching areas."""
    outputs = [
        PHYSICAL,
        run_scalar("audit_friction_work", work_units[0], "friction work F_T V T of the averaging window (J/m: "
                   "a 2-D block, per depth; J: a 3-D block)", other_units=work_units[1:]),
        *(run_scalar(f"audit_{name}", "1", f"share of the window's friction work: {name.replace('_', ' ')}")
          for name in AUDIT_SHARES),
        AUDIT_NON_MATERIAL,
        run_scalar("window_stationarity", "1", "largest relative change of the means of F_N, F_T, A_c from the "
                   "window before to the window"),
        run_scalar("window_load_error", "1", "F_N window mean / target - 1"),
        run_scalar("creep_time", "s", "the material's creep time (mean relaxation time x G_0 / G_inf)"),
        DISSIPATION_AUDIT,
        run_fit("averaging_window", "@model: the rule that placed the averaging window", (
            fit_parameter("skip_distance", "m", "sliding distance skipped before the window"),
            fit_parameter("stationarity", "1", "as window_stationarity"),
            fit_parameter("load_error", "1", "as window_load_error"),
            fit_parameter("creep_time", "s", "as creep_time"))),
    ]
    if facet_areas:
        outputs += [
            run_scalar("overlap_area_per_depth", "m^2/m", "2-D: the bottom facets' overlap with the floor, per depth"),
            run_scalar("touching_area_per_depth", "m^2/m", "2-D: full length of the facets the floor pushes, per "
                       "depth"),
        ]
    return tuple(outputs)
