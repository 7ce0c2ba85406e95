"""Named materials and surfaces from the dissertation's tables, addressable from configs and Python."""

from __future__ import annotations

from shoetrib.api import PresetKind, PresetRecord, hookimpl
from shoetrib.plugins.surfaces.sawtooth import STYLUS_TIP_RADIUS_M

SOURCE = "Mirhassani Moghaddam (2018), Computational models for predicting shoe friction and wear"

# Table 3-2: shear relaxation G_m (MPa), tau_m = 10^-(m-1) tau_1 (s).
PRONY_TABLE_3_2 = {
    "neolite": ("Neolite, Shore A 95", [16.36, 3.47, 5.028, 2.638, 3.093], 4703.7),
    "rubber": ("nitrile rubber, Shore A 50", [0.5044, 0.007879, 0.06938, 0.05364, 0.01377], 3546.1),
}

# Table 4-2: shoes S1-S8, G_m in kPa, tau_1 in s; roughness Rz (um) and Delta_q (deg).
SHOES_TABLE_4_2 = {
    "S1": (4.03, 10.56, [1891, 40.65, 177.6, 355.7, 0.01772], 2041.65),
    "S2": (4.81, 10.59, [2617, 46.31, 75.77, 396, 0.2361], 1431.02),
    "S3": (4.67, 11.5, [2595, 45.15, 240, 241.7, 0.04211], 1999.6),
    "S4": (7.04, 11.87, [3764, 53.99, 17.72, 160.5, 0.00489], 1330.85),
    "S5": (6.63, 12.61, [2989, 0.02327, 400.3, 0, 288.5], 4450.38),
    "S6": (9.35, 13.85, [2809, 95.78, 459.4, 0.9468, 595.9], 1663.89),
    "S7": (7.99, 13.31, [5046, 583.7, 366.9, 1.648, 235.6], 895.26),
    "S8": (7.01, 13.58, [8744, 172.5, 152.3, 0.2857, 885.9], 1033.38),
}

# Table 5-1: standard linear solid G(t) = G_inf + (G_0 - G_inf) exp(-gamma t).
HARDNESS_TABLE_5_1 = {
    "hardness-high": (85, 26.6, 33.6, 4.39, 1.84, 0.022),
    "hardness-medium": (76, 25.2, 32.5, 2.48, 0.99, 0.017),
    "hardness-low": (64, 24.6, 33.3, 1.41, 0.92, 0.2),
}

# Table 3-1 and ch. 4.3.2: sawtooth roughness Rz (um) and rms slope Delta_q (deg).
SURFACES = {
    "shoe-neolite": ("Neolite shoe surface (low roughness)", 6.7, 28.0, "Table 3-1"),
    "shoe-rubber": ("rubber shoe surface (high roughness)", 51.2, 36.7, "Table 3-1"),
    "floor-low": ("floor, low roughness", 16.6, 15.9, "Table 3-1"),
    "floor-medium": ("floor, medium roughness", 24.3, 22.6, "Table 3-1"),
    "floor-high": ("floor, high roughness", 35.1, 26.3, "Table 3-1"),
    "vinyl": ("vinyl composite tile floor", 9.1, 27.8, "ch. 4.3.2"),
    "ceramic": ("ceramic tile floor", 35.6, 35.4, "ch. 4.3.2"),
}

POISSON_RATIO = 0.499  # the dissertation's value for every outsole material


SEED_ONLY = "relaxation test only: no loss above ~1 Hz"


def _prony(name: str, description: str, moduli_mpa: list[float], tau1_s: float, source: str) -> PresetRecord:
    return PresetRecord(
        name=name, description=f"{description} ({SEED_ONLY})", preset_kind=PresetKind.MATERIAL, target="prony",
        values={"shear_moduli_mpa": moduli_mpa, "tau1_s": tau1_s, "poisson_ratio": POISSON_RATIO},
        source=f"{source}; {SOURCE}")


def material_presets() -> list[PresetRecord]:
    records = [_prony(name, description, moduli, tau1, "Table 3-2")
               for name, (description, moduli, tau1) in PRONY_TABLE_3_2.items()]
    records += [_prony(name, f"outsole material of shoe {name}", [round(g / 1000.0, 12) for g in moduli_kpa], tau1,
                       "Table 4-2") for name, (_, _, moduli_kpa, tau1) in SHOES_TABLE_4_2.items()]
    records += [PresetRecord(
        name=name, description=f"outsole of hardness Shore A {shore} ({SEED_ONLY})", preset_kind=PresetKind.MATERIAL,
        target="standard-linear-solid",
        values={"g0_mpa": g0, "ginf_mpa": ginf, "gamma_per_s": gamma, "poisson_ratio": POISSON_RATIO},
        source=f"Table 5-1; {SOURCE}") for name, (shore, _, _, g0, ginf, gamma) in HARDNESS_TABLE_5_1.items()]
    return records + broadband_material_presets()


def broadband_material_presets() -> list[PresetRecord]:
    """Outsole compound families with a broadband spectrum, and a seed outsole given a high-frequency branch."""
    from shoetrib.plugins.materials.families import FAMILIES

    records = [PresetRecord(name=name, description=f"{family['description']}; assumed: {family['assumed']}",
                            preset_kind=PresetKind.MATERIAL, target=family["target"], values=dict(family["values"]),
                            source=family["source"]) for name, family in FAMILIES.items()]
    _, _, s3_moduli_kpa, s3_tau1 = SHOES_TABLE_4_2["S3"]
    records.append(PresetRecord(
        name="S3-tread-branch", preset_kind=PresetKind.MATERIAL, target="prony-with-branch",
        description="outsole of shoe S3 with the tread-like family's high-frequency spectrum above 1 Hz "
                    "(ASSUMPTION: the branch is not measured for this outsole; long-time moduli kept)",
        values={"shear_moduli_mpa": [round(g / 1000.0, 12) for g in s3_moduli_kpa], "tau1_s": s3_tau1,
                "family": "tread-like", "branch_above_hz": 1.0, "poisson_ratio": POISSON_RATIO},
        source=f"Table 4-2; {SOURCE}; branch: the tread-like family's source"))
    return records


# Every sawtooth preset rounds its peaks and valleys with arcs of this radius (um): the resolution of the
# stylus profiles the tables come from (a 2.5 um stylus tip; at their 0.8 mm cut-off ISO 3274's lambda_s
# is 2.5 um; see plugins/surfaces/sawtooth.py). The dissertation's sharp tips: add tip_radius_um = 0 to the table.
SAWTOOTH_TIP_RADIUS_UM = round(STYLUS_TIP_RADIUS_M * 1e6, 9)


def _sawtooth(name: str, description: str, rz_um: float, delta_q_deg: float, source: str) -> PresetRecord:
    return PresetRecord(name=name, description=f"{description}; peaks and valleys rounded to {SAWTOOTH_TIP_RADIUS_UM:g} "
                        "um, the stylus tip's radius (tip_radius_um = 0: sharp, as the dissertation)",
                        preset_kind=PresetKind.SURFACE, target="sawtooth",
                        values={"rz_um": rz_um, "delta_q_deg": delta_q_deg, "tip_radius_um": SAWTOOTH_TIP_RADIUS_UM},
                        source=f"{source}; {SOURCE}; tip radius: the {SAWTOOTH_TIP_RADIUS_UM:g} um stylus tip that "
                               "measures such profiles (lambda_s 2.5 um at their 0.8 mm cut-off)")


def surface_presets() -> list[PresetRecord]:
    records = [_sawtooth(name, description, rz, dq, source) for name, (description, rz, dq, source) in SURFACES.items()]
    records += [_sawtooth(name, f"outsole surface of shoe {name}", rz, dq, "Table 4-2")
                for name, (rz, dq, _, _) in SHOES_TABLE_4_2.items()]
    records += [_sawtooth(name, f"outsole surface, hardness study, Shore A {shore}", rz, dq, "Table 5-1")
                for name, (shore, rz, dq, _, _, _) in HARDNESS_TABLE_5_1.items()]
    return records


@hookimpl
def shoetrib_presets():
    return material_presets() + surface_presets()
