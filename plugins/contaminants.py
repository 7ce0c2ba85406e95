"""Floor contaminants as named presets: dynamic viscosity (Pa s) at a stated temperature, with sources.

Every preset is given at 25 C. Glycerol-water solutions come from Cheng's correlation (below), the
oils from published data; `glycerol_water_viscosity_pa_s` and `walther_kinematic_viscosity_mm2_s`
are public so a study can make a contaminant at another temperature the same way.
"""

from __future__ import annotations

import math

from shoetrib.api import PresetKind, PresetRecord, hookimpl

TEMPERATURE_C = 25.0

CHENG_2008 = ("Cheng (2008), Formula for viscosity of glycerol-water mixture, Ind. Eng. Chem. Res. 47, "
              "3285-3288, fitted to Segur & Oberstar (1951), Ind. Eng. Chem. 43, 2117")


def glycerol_water_viscosity_pa_s(glycerol_mass_fraction: float, temperature_c: float) -> float:
    """Dynamic viscosity (Pa s) of a glycerol-water solution, Cheng (2008).

    mu = mu_w^alpha mu_g^(1 - alpha), with pure-component viscosities and the weighting alpha
    fitted by Cheng for mass fractions 0-1 and 0-100 C (within a few percent of Segur & Oberstar's
    measurements; pure glycerol at 25 C comes out about 4 % low).
    """
    if not 0.0 <= glycerol_mass_fraction <= 1.0:
        raise ValueError(f"glycerol mass fraction {glycerol_mass_fraction} outside 0 to 1")
    if not 0.0 <= temperature_c <= 100.0:
        raise ValueError(f"temperature {temperature_c} C outside Cheng's range 0 to 100 C")
    t, c = temperature_c, glycerol_mass_fraction
    water_mpa_s = 1.790 * math.exp((-1230.0 - t) * t / (36100.0 + 360.0 * t))
    glycerol_mpa_s = 12100.0 * math.exp((-1233.0 + t) * t / (9900.0 + 70.0 * t))
    a = 0.705 - 0.0017 * t
    b = (4.9 + 0.036 * t) * a**2.5
    alpha = 1.0 - c + a * b * c * (1.0 - c) / (a * c + b * (1.0 - c))
    return 1e-3 * water_mpa_s**alpha * glycerol_mpa_s ** (1.0 - alpha)


def walther_kinematic_viscosity_mm2_s(nu_40_mm2_s: float, nu_100_mm2_s: float, temperature_c: float) -> float:
    """Kinematic viscosity (mm^2/s) of a mineral or synthetic oil from its 40 C and 100 C values.

    The Walther relation of ASTM D341, log10 log10(nu + 0.7) = A - B log10(T / K), through the two
    datasheet points; the standard usage for interpolating and modest extrapolation of oil data.
    """
    def z(nu: float) -> float:
        return math.log10(math.log10(nu + 0.7))

    t40, t100 = math.log10(313.15), math.log10(373.15)
    slope = (z(nu_40_mm2_s) - z(nu_100_mm2_s)) / (t100 - t40)
    intercept = z(nu_40_mm2_s) + slope * t40
    return 10.0 ** (10.0 ** (intercept - slope * math.log10(temperature_c + 273.15))) - 0.7


# SAE 75W-140 synthetic gear oil: typical product-datasheet values (ASTM D445 kinematic viscosity,
# ASTM D4052 density), e.g. Mobil 1 Synthetic Gear Lube LS 75W-140. SAE J306 requires 24.0 to
# < 32.5 mm^2/s at 100 C for the 140 grade.
GEAR_OIL_NU_40_MM2_S = 175.0
GEAR_OIL_NU_100_MM2_S = 24.7
GEAR_OIL_DENSITY_15C_KG_M3 = 870.0
OIL_THERMAL_EXPANSION_PER_K = 6.5e-4  # volumetric, typical of hydrocarbon lubricants


def gear_oil_viscosity_pa_s(temperature_c: float) -> float:
    """Dynamic viscosity (Pa s) of the 75W-140 gear oil: Walther kinematic viscosity times density."""
    density = GEAR_OIL_DENSITY_15C_KG_M3 / (1.0 + OIL_THERMAL_EXPANSION_PER_K * (temperature_c - 15.0))
    return walther_kinematic_viscosity_mm2_s(GEAR_OIL_NU_40_MM2_S, GEAR_OIL_NU_100_MM2_S, temperature_c) \
        * 1e-6 * density


def _contaminant(name: str, description: str, viscosity_pa_s: float, source: str) -> PresetRecord:
    return PresetRecord(name=name, description=description, preset_kind=PresetKind.CONTAMINANT,
                        target="contaminant",
                        values={"viscosity_pa_s": round(viscosity_pa_s, 6), "temperature_c": TEMPERATURE_C},
                        source=source)


def contaminant_presets() -> list[PresetRecord]:
    records = [
        _contaminant("dry", "dry floor, no fluid film", 0.0, "no contaminant"),
        # IAPWS (2008) reference correlation: 0.8900 mPa s at 25 C and 0.1 MPa.
        _contaminant("water", "water", 0.890e-3,
                     "Huber et al. (2009), New international formulation for the viscosity of H2O, "
                     "J. Phys. Chem. Ref. Data 38, 101 (IAPWS 2008)"),
    ]
    for percent in (25, 50, 90):
        records.append(_contaminant(
            f"glycerol-{percent}", f"glycerol-water solution, {percent} % glycerol by mass",
            glycerol_water_viscosity_pa_s(percent / 100.0, TEMPERATURE_C), CHENG_2008))
    records += [
        # Vegetable oils are near-Newtonian at floor-test shear rates. 0.057 Pa s is the centre of
        # published canola values at 25-26 C; as a cross-check, nu(40 C) = 35 mm^2/s and nu(100 C) =
        # 8 mm^2/s carried to 25 C by the Walther relation, times 914 kg/m^3, give 0.056 Pa s.
        _contaminant("canola-oil", "canola (rapeseed) oil, the dissertation's friction-test contaminant",
                     0.057, "published canola-oil viscosity near 25 C, e.g. Diamante & Lan (2014), "
                     "Absolute viscosities of vegetable oils at different temperatures, J. Food Process. "
                     "2014, 234583; cross-checked with ASTM D445 kinematic data and ASTM D341"),
        _contaminant("gear-oil-75w140", "SAE 75W-140 synthetic gear oil",
                     gear_oil_viscosity_pa_s(TEMPERATURE_C),
                     f"product datasheet (ASTM D445) nu = {GEAR_OIL_NU_40_MM2_S:g} mm^2/s at 40 C and "
                     f"{GEAR_OIL_NU_100_MM2_S:g} mm^2/s at 100 C, density {GEAR_OIL_DENSITY_15C_KG_M3:g} kg/m^3 "
                     "at 15 C; Walther relation (ASTM D341) to 25 C"),
    ]
    return records


@hookimpl
def shoetrib_presets():
    return contaminant_presets()
