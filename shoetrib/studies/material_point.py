"""Material-point study: a material law's relaxation and complex modulus, driven through its Warp function."""

from __future__ import annotations

import numpy as np

from shoetrib.inputs.config import INTEGER, NUMBER, Field, PluginTable, Table
from shoetrib.foundation.records import PluginKind, PresetKind, StudyKindRecord
from shoetrib.report.figures import material_point_figures
from shoetrib.results.output import Quantity, RunOutput, Series
from shoetrib.results.kind_outputs import material_point as declared_outputs

MATERIAL = PluginTable(PluginKind.MATERIAL_LAW, selector="law", preset_kind=PresetKind.MATERIAL,
                       description="[material] with preset = <name> or law = <material law> and its parameters")

RELAXATION = Table((
    Field("compression_strain", NUMBER, "isochoric uniaxial compression step", default=0.1, bounds=(1e-6, 0.5)),
    Field("hold_s", NUMBER, "hold time after the step", default=240.0, bounds=(1e-9, 1e9), unit="s"),
    Field("step_count", INTEGER, "time steps of the hold", default=2400, bounds=(10, 10_000_000)),
), required=False, description="stress-relaxation test of the material point")

FREQUENCY = Table((
    Field("frequency_min_hz", NUMBER, "lowest frequency of the complex-modulus curve", default=1e-4, bounds=(1e-15, 1e15), unit="Hz"),
    Field("frequency_max_hz", NUMBER, "highest frequency", default=1e6, bounds=(1e-15, 1e15), unit="Hz"),
    Field("point_count", INTEGER, "log-spaced frequencies", default=61, bounds=(2, 100_000)),
), required=False, description="complex-modulus curve")


def expand(sections: dict, registry) -> list[dict]:
    from shoetrib.foundation.errors import InputError

    frequency = sections["frequency"]
    if frequency["frequency_min_hz"] >= frequency["frequency_max_hz"]:
        raise InputError("must be below frequency_max_hz", key="frequency.frequency_min_hz",
                         value=frequency["frequency_min_hz"], valid=f"< {frequency['frequency_max_hz']}")
    return [sections]


def execute(run_config: dict, context) -> RunOutput:
    from shoetrib.contracts.material import relaxation_test

    from shoetrib.materials.material_band import material_for_run, store_material_band

    full_law = context.plugin("material", run_config)
    relaxation = run_config["relaxation"]
    # A broadband law runs in the Warp update cut to the relaxation test's band (1/hold to 1/step, Hz);
    # the complex-modulus curve below is the full law's closed form.
    hold, steps = relaxation["hold_s"], relaxation["step_count"]
    law = material_for_run(full_law, temperature_c=20.0, band_low_hz=1.0 / (2 * np.pi * hold),
                           band_high_hz=steps / (2 * np.pi * hold), device=context.device)
    test = relaxation_test(law, compression_strain=relaxation["compression_strain"],
                           hold_s=relaxation["hold_s"], step_count=relaxation["step_count"],
                           device=context.device)
    closed_form = law.relaxation_modulus(test.time_s)
    output = RunOutput()
    output.series["apparent_shear_modulus"] = Series(time=test.time_s, value=test.shear_modulus_pa, unit="Pa")
    output.series["axial_stress"] = Series(time=test.time_s, value=test.axial_stress_pa, unit="Pa")
    output.fields["relaxation_modulus_closed_form"] = Quantity(closed_form, "Pa")
    relative_error = np.abs(test.shear_modulus_pa - closed_form) / closed_form
    output.scalar("relaxation_max_relative_error", float(relative_error.max()), "1")

    frequency = run_config["frequency"]
    frequency_hz = np.geomspace(frequency["frequency_min_hz"], frequency["frequency_max_hz"],
                                frequency["point_count"])
    modulus = full_law.complex_modulus(2 * np.pi * frequency_hz)
    output.field("frequency", frequency_hz, "Hz")
    output.field("storage_shear_modulus", modulus.real, "Pa")
    output.field("loss_shear_modulus", modulus.imag, "Pa")
    output.field("loss_tangent", modulus.imag / modulus.real, "1")
    output.scalar("instantaneous_shear_modulus", full_law.instantaneous_shear_modulus, "Pa")
    output.scalar("long_term_shear_modulus", full_law.long_term_shear_modulus, "Pa")
    output.scalar("bulk_modulus", full_law.bulk_modulus, "Pa")
    store_material_band(output, law)
    peak = int(np.argmax(modulus.imag))  # on the sampled frequencies
    output.scalar("loss_peak_frequency", frequency_hz[peak], "Hz")
    output.scalar("loss_peak_shear_modulus", modulus.imag[peak], "Pa")
    return output


MATERIAL_POINT_STUDY = StudyKindRecord(
    name="material-point",
    description="relaxation and complex modulus of a material law, through the Warp stress update the "
                "contact kernels call",
    schema={"material": MATERIAL, "relaxation": RELAXATION, "frequency": FREQUENCY},
    expand=expand,
    execute=execute,
    figures=material_point_figures,
    outputs=declared_outputs.OUTPUTS,
)
