"""The material a study ran with: E'(f) and tan delta(f) at the study's temperature, the excited band marked."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shoetrib.results.kind_outputs import checks

FREQUENCY_RANGE_HZ = (1e-4, 1e10)
MACRO_FREQUENCY_HZ = 10.0  # the heel contact's modulus frequency (shoetrib.materials.material_band.macro_shear_modulus)


def _temperature_c(config: dict) -> float:
    for table in ("loading", "gait"):
        value = (config.get(table) or {}).get("temperature_c")
        if value is not None:
            return float(value)
    return 20.0


def _material(config: dict):
    from shoetrib.inputs.config import build_plugin
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    table = config.get("material")
    if not isinstance(table, dict) or "law" not in table:
        return None
    return build_plugin(PluginRegistry.default(), PluginKind.MATERIAL_LAW, "law",
                        {k: v for k, v in table.items() if k != "_origin"}, where="material")


def _band_hz(run) -> tuple[float, float] | None:
    low, high = run.scalars.get(checks.MATERIAL_BAND_LOW.name), run.scalars.get(checks.MATERIAL_BAND_HIGH.name)
    if low is None or high is None:
        return None
    return float(low[0]), float(high[0])


def material_spectra(results, folder: Path) -> list[Path]:
    """One figure per distinct (material, temperature) of the runs: E'(f) and tan delta(f), band marked.

    The band is the run's stored material band (micro runs); a heel contact marks the 10 Hz at which a
    broadband outsole's macro modulus is taken. Runs without a [material] table draw nothing.
    """
    from shoetrib.report.figures import pyplot

    drawn: dict[tuple, Path] = {}
    for run in results.runs:
        config = run.config
        temperature = _temperature_c(config)
        key = (repr(sorted((k, repr(v)) for k, v in (config.get("material") or {}).items() if k != "_origin")),
               temperature)
        if key in drawn:
            continue
        try:
            material = _material(config)
        except Exception:  # a figure must never fail a report: the material is in the page's tables anyway
            material = None
        if material is None:
            continue
        if hasattr(material, "at_temperature"):
            material = material.at_temperature(temperature)
        f = np.geomspace(*FREQUENCY_RANGE_HZ, 400)
        modulus = material.complex_modulus(2 * math.pi * f)
        youngs = 2.0 * (1.0 + material.poisson_ratio) * modulus
        plt = pyplot()
        figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
        top.loglog(f, youngs.real / 1e6)
        top.set_ylabel("E' (MPa)")
        with np.errstate(divide="ignore", invalid="ignore"):
            tangent = np.where(modulus.real > 0, modulus.imag / modulus.real, np.nan)
        bottom.loglog(f, np.maximum(tangent, 1e-8))
        bottom.set_ylabel("tan delta")
        bottom.set_xlabel("frequency (Hz)")
        band = _band_hz(run)
        for axes in (top, bottom):
            if band:
                axes.axvspan(*band, color="tab:orange", alpha=0.25, label="band this run excites")
            elif config.get("geometry") is not None:
                axes.axvline(MACRO_FREQUENCY_HZ, color="tab:orange", label="macro modulus frequency")
        top.legend(loc="upper left", fontsize=8) if band or config.get("geometry") is not None else None
        origin = (config.get("material") or {}).get("_origin", {})
        name = origin.get("preset") or config["material"].get("law")
        shift = " (no temperature shift: relaxation-test law)" if not hasattr(material, "at_temperature") else ""
        top.set_title(f"{name} at {temperature:g} C{shift}")
        figure.tight_layout()
        path = folder / f"material-{len(drawn)}.png"
        figure.savefig(path, dpi=110)
        plt.close(figure)
        drawn[key] = path
    return list(drawn.values())
