"""The outputs of the material-point study kind (shoetrib.studies.material_point): a relaxation test
through the Warp stress update against the closed form, and the complex modulus curve."""

from __future__ import annotations

from shoetrib.results.declared import run_field, run_scalar, run_series
from shoetrib.results.kind_outputs import checks

APPARENT_SHEAR_MODULUS = run_series("apparent_shear_modulus", "Pa", "relaxation test: the shear modulus G(t) "
                                    "the Warp stress update gives, against time")
RELAXATION_MODULUS_CLOSED_FORM = run_field("relaxation_modulus_closed_form", "Pa", "the law's closed-form G(t) at "
                                           "the series' times")
FREQUENCY = run_field("frequency", "Hz", "log-spaced frequencies of the complex modulus curve")
STORAGE_SHEAR_MODULUS = run_field("storage_shear_modulus", "Pa", "G' at each frequency")
LOSS_SHEAR_MODULUS = run_field("loss_shear_modulus", "Pa", "G'' at each frequency")
LOSS_TANGENT = run_field("loss_tangent", "1", "G'' / G' at each frequency")

RUN = (
    APPARENT_SHEAR_MODULUS,
    run_series("axial_stress", "Pa", "relaxation test: axial stress against time"),
    RELAXATION_MODULUS_CLOSED_FORM,
    run_scalar("relaxation_max_relative_error", "1", "largest |G_warp - G_closed| / G_closed over the test"),
    FREQUENCY, STORAGE_SHEAR_MODULUS, LOSS_SHEAR_MODULUS, LOSS_TANGENT,
    run_scalar("instantaneous_shear_modulus", "Pa", "G(0)"),
    run_scalar("long_term_shear_modulus", "Pa", "G(infinity)"),
    run_scalar("bulk_modulus", "Pa", "bulk modulus K"),
    *checks.MATERIAL_BAND,
    run_scalar("loss_peak_frequency", "Hz", "sampled frequency of the largest G''"),
    run_scalar("loss_peak_shear_modulus", "Pa", "the largest sampled G''"),
)

OUTPUTS = RUN
