"""Outsole compound families with a broadband spectrum, their sources and assumptions, and the high-frequency
branch that gives a relaxation-test-only outsole (the dissertation's S1-S8, hardness-*) loss above ~1 Hz.

Every number here is either published (cited in the family's `source`) or an assumption (named in
its `assumed`); nothing is tuned to a friction result.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from shoetrib.api import MaterialLawRecord, MaterialProny, Parameter, ParameterError

from .elastic import gent_youngs_modulus_pa
from .master_curve import MaterialBroadband, make_glass_transition
from .parameters import DENSITY, POISSON_RATIO, check_each_within, check_poisson_ratio_and_density, check_within
from .prony import LONG_TERM_SHEAR_MODULUS, RELAXATION_TIMES, SHEAR_MODULI, TAU1

WLF_1955 = ("Williams, Landel and Ferry, J. Am. Chem. Soc. 77 (1955) 3701: universal WLF constants "
            "C1 = 17.44, C2 = 51.6 K referred to T_g")
FERRY_1980 = "Ferry, Viscoelastic Properties of Polymers, 3rd ed., Wiley (1980): glassy Young's modulus of order 1-3 GPa"
GENT_1958 = "Gent, Trans. Inst. Rubber Ind. 34 (1958) 46: Young's modulus from Shore A hardness"

# The tread-like master curve: the broadband series fitted by fit-material (master-curve fit, one arm per
# decade, data up to 1e10 Hz; the points above scatter) to the measured DMA master curve of the
# `perssonmodelling` repository (examples/data/measured_dma.txt), an undocumented filled tread-like
# rubber. Shear moduli from E by G = E / (2 (1 + 0.499)). Fit: E' 9.5 % rms, tan delta 14.8 % rms
# pointwise (the data's own tan delta scatters by about 8 % about a local smooth).
TREAD_LIKE_SHEAR_MODULI_MPA = [1.139, 0.124, 0.4056, 0.4023, 0.6386, 0.8894, 1.282, 2.168, 3.971, 8.246, 19.73,
                               53.25, 141.2, 270.7, 369.7]
TREAD_LIKE_TIMES_S = [380.8, 36.02, 3.408, 0.3224, 0.03051, 0.002886, 0.0002731, 2.583e-05, 2.444e-06, 2.312e-07,
                      2.188e-08, 2.07e-09, 1.958e-10, 1.853e-11, 1.753e-12]
TREAD_LIKE_LONG_TERM_MPA = 0.6617
TREAD_LIKE_ASSUMED_TG_C = -45.0
TREAD_LIKE_REFERENCE_C = 20.0


def _wlf_at(reference_c: float, tg_c: float, c1_g: float = 17.44, c2_g: float = 51.6) -> tuple[float, float]:
    """WLF constants referred to T_ref from those at T_g: C2 = C2g + T_ref - T_g, C1 = C1g C2g / C2."""
    c2 = c2_g + reference_c - tg_c
    return c1_g * c2_g / c2, c2


TREAD_LIKE_WLF = _wlf_at(TREAD_LIKE_REFERENCE_C, TREAD_LIKE_ASSUMED_TG_C)

FAMILIES: dict[str, dict[str, Any]] = {
    "tread-like": {
        "description": "filled tread-like rubber (broadband): E' 7 MPa at 1e-2 Hz to 178 MPa at 1e8 Hz, tan delta "
                       "0.11-0.7 at 20 C",
        "target": "master-curve",
        "values": {"shear_moduli_mpa": TREAD_LIKE_SHEAR_MODULI_MPA, "relaxation_times_s": TREAD_LIKE_TIMES_S,
                   "long_term_shear_modulus_mpa": TREAD_LIKE_LONG_TERM_MPA, "shift_law": "wlf",
                   "reference_temperature_c": TREAD_LIKE_REFERENCE_C, "wlf_c1": round(TREAD_LIKE_WLF[0], 4),
                   "wlf_c2_k": round(TREAD_LIKE_WLF[1], 4), "poisson_ratio": 0.499},
        "source": "measured DMA master curve, perssonmodelling repository (examples/data/measured_dma.txt), "
                  "material and temperature undocumented; Prony series fitted by shoetrib fit-material; " + WLF_1955,
        "assumed": f"reference temperature 20 C (the repository's examples use 20 C); T_g = {TREAD_LIKE_ASSUMED_TG_C:g} C "
                   "(typical of SBR/BR tread compounds), so the universal WLF constants referred to 20 C give "
                   f"C1 = {TREAD_LIKE_WLF[0]:.2f}, C2 = {TREAD_LIKE_WLF[1]:.1f} K; bulk modulus 2 GPa, constant "
                   "(a rubber's; not in the data)",
    },
    "nbr-outsole": {
        "description": "nitrile rubber (NBR) outsole, Shore A 65 (broadband model from its glass transition)",
        "target": "glass-transition",
        "values": {"glass_transition_c": -25.0, "rubbery_youngs_modulus_mpa": round(gent_youngs_modulus_pa(65) / 1e6, 3),
                   "glassy_youngs_modulus_mpa": 2000.0, "transition_breadth": 0.5,
                   "relaxation_time_at_tg_s": 100.0, "wlf_c1": 17.44, "wlf_c2_k": 51.6, "poisson_ratio": 0.499},
        "source": "NBR T_g between about -40 and -10 C, rising with acrylonitrile content (J.E. Mark (ed.), Physical "
                  f"Properties of Polymers Handbook, 2nd ed., Springer 2007); {WLF_1955}; {FERRY_1980}; {GENT_1958}",
        "assumed": "T_g = -25 C (medium acrylonitrile); hardness Shore A 65, rubbery E by Gent's relation; glassy E "
                   "2 GPa; relaxation time 100 s at T_g (the usual definition of the glass transition); a Cole-Cole "
                   "transition of breadth 0.5 (not measured; with glassy/rubbery ratio ~450 it puts the tan delta "
                   "peak near 0.9 at ~1e3 Hz and 20 C, likely above a filled compound's 0.3-0.6); bulk modulus 2 GPa, constant",
    },
    "tpu-outsole": {
        "description": "thermoplastic polyurethane (TPU) outsole, Shore A 85 (broadband model from its soft-segment "
                       "glass transition)",
        "target": "glass-transition",
        "values": {"glass_transition_c": -40.0, "rubbery_youngs_modulus_mpa": round(gent_youngs_modulus_pa(85) / 1e6, 3),
                   "glassy_youngs_modulus_mpa": 2000.0, "transition_breadth": 0.5,
                   "relaxation_time_at_tg_s": 100.0, "wlf_c1": 17.44, "wlf_c2_k": 51.6, "poisson_ratio": 0.49},
        "source": "TPU soft-segment T_g about -50 to -30 C (G. Holden, H.R. Kricheldorf, R.P. Quirk (eds.), "
                  f"Thermoplastic Elastomers, 3rd ed., Hanser 2004); {WLF_1955}; {FERRY_1980}; {GENT_1958}",
        "assumed": "T_g = -40 C; hardness Shore A 85, rubbery E by Gent's relation (it ignores the hard-segment "
                   "plateau's slope); glassy E 2 GPa; 100 s at T_g; Cole-Cole breadth 0.5 (not measured; tan delta peak ~0.7 "
                   "near 1e4-1e5 Hz at 20 C); "
                   "Poisson ratio 0.49 (converts E to G); bulk modulus 2 GPa, constant",
    },
}


def family_material(name: str) -> MaterialBroadband:
    """The family's broadband law at its reference temperature (20 C)."""
    from shoetrib.plugins.materials.master_curve import make_master_curve

    family = FAMILIES[name]
    values = family["values"]
    if family["target"] == "master-curve":
        return make_master_curve(shear_moduli=[g * 1e6 for g in values["shear_moduli_mpa"]],
                                 relaxation_times=values["relaxation_times_s"],
                                 long_term_shear_modulus=values["long_term_shear_modulus_mpa"] * 1e6,
                                 reference_temperature=values["reference_temperature_c"], wlf_c1=values["wlf_c1"],
                                 wlf_c2=values["wlf_c2_k"], poisson_ratio=values["poisson_ratio"])
    return make_glass_transition(glass_transition=values["glass_transition_c"],
                                 rubbery_youngs_modulus=values["rubbery_youngs_modulus_mpa"] * 1e6,
                                 glassy_youngs_modulus=values["glassy_youngs_modulus_mpa"] * 1e6,
                                 transition_breadth=values["transition_breadth"],
                                 relaxation_time_at_tg=values["relaxation_time_at_tg_s"], wlf_c1=values["wlf_c1"],
                                 wlf_c2=values["wlf_c2_k"], poisson_ratio=values["poisson_ratio"])


# -- the high-frequency branch ----------------------------------------------------------------------------

FAMILY = Parameter("family", "1", "compound family whose normalised high-frequency spectrum is added",
                   default="tread-like", choices=tuple(FAMILIES))
BRANCH_ABOVE = Parameter("branch_above", "Hz", "the family's arms faster than this join the seed's", default=1.0,
                         bounds=(1e-6, 1e6))
SEED_LONG_TERM = Parameter("long_term_shear_modulus", "MPa", "the seed's equilibrium shear modulus G_inf",
                           default=0.0, bounds=(0.0, 1e5))


def with_branch(seed_moduli_pa: Sequence[float], seed_times_s: Sequence[float], seed_long_term_pa: float, *,
                family: str = "tread-like", branch_above_hz: float = 1.0, poisson_ratio: float = 0.499,
                density_kg_m3: float = 1200.0) -> MaterialBroadband:
    """Seed arms kept as they are, plus the family's arms faster than `branch_above_hz`, scaled.

    The scale makes the seed stiffen above `branch_above_hz` by the family's own ratio: each added arm's
    modulus is the family's times G'_seed(f_b) / G'_family(f_b) at f_b = branch_above_hz (20 C). The seed's
    long-time moduli, and with them its relaxation test and hardness, are unchanged to within the added
    arms' relaxation over the test (they relax in < 0.16 s), and so is its bulk modulus (the seed's K, from
    nu at its instantaneous modulus: the added glassy arms stiffen the shear response, not the volume one).
    ASSUMED: the seed compound's high-frequency spectrum has the family's shape, and the whole series shifts
    with the family's WLF law.
    """
    base = family_material(family)
    seed_moduli = np.asarray(seed_moduli_pa, dtype=float)
    seed_times = np.asarray(seed_times_s, dtype=float)
    omega = 2 * math.pi * branch_above_hz
    iwt = 1j * omega * seed_times
    seed_storage = float((seed_long_term_pa + (seed_moduli * iwt / (1 + iwt)).sum()).real)
    family_storage = float(base.complex_modulus(omega).real)
    fast = 1.0 / (2 * math.pi * base.relaxation_times_s) > branch_above_hz
    scale = seed_storage / family_storage
    moduli = np.concatenate([seed_moduli, base.shear_moduli_pa[fast] * scale])
    times = np.concatenate([seed_times, base.relaxation_times_s[fast]])
    summary = {"branch_family": family, "branch_above_hz": branch_above_hz, "branch_scale": scale,
               "assumption": f"high-frequency branch: the {family} family's spectrum above {branch_above_hz:g} Hz, "
                             "scaled to the seed's storage modulus there; not measured for this outsole"}
    seed_bulk = MaterialProny(seed_moduli, seed_times, long_term_shear_modulus_pa=seed_long_term_pa,
                              poisson_ratio=poisson_ratio).bulk_modulus
    return MaterialBroadband(moduli, times, long_term_shear_modulus_pa=seed_long_term_pa, shift_law=base.shift_law,
                             poisson_ratio=poisson_ratio, density_kg_m3=density_kg_m3, fit_summary=summary,
                             bulk_modulus_pa=seed_bulk)


def make_outsole_branch(*, shear_moduli: Sequence[float], relaxation_times: Sequence[float] | None = None,
                        tau1: float | None = None, long_term_shear_modulus: float = 0.0, family: str = "tread-like",
                        branch_above: float = 1.0, poisson_ratio: float = 0.499,
                        density: float = 1200.0) -> MaterialBroadband:
    """The `prony-with-branch` factory: a seed Prony series (as the `prony` law takes it) and a family."""
    moduli = check_each_within(SHEAR_MODULI, shear_moduli)
    if (relaxation_times is None) == (tau1 is None):
        raise ParameterError(f"give exactly one of {RELAXATION_TIMES.key} and {TAU1.key}", key=RELAXATION_TIMES.key,
                             valid=f"{RELAXATION_TIMES.key} = [...] or {TAU1.key} = value")
    times = ([check_within(TAU1, tau1) * 10.0 ** -m for m in range(len(moduli))] if tau1 is not None
             else check_each_within(RELAXATION_TIMES, relaxation_times))
    if len(times) != len(moduli):
        raise ParameterError("one relaxation time per shear modulus", key=RELAXATION_TIMES.key, value=len(times),
                             valid=f"{len(moduli)} values")
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    branch_above = check_within(BRANCH_ABOVE, branch_above)
    return with_branch(moduli, times, check_within(LONG_TERM_SHEAR_MODULUS, long_term_shear_modulus), family=family,
                       branch_above_hz=branch_above, poisson_ratio=poisson_ratio, density_kg_m3=density)


BRANCH_RECORD = MaterialLawRecord(
    name="prony-with-branch",
    description="a relaxation-test Prony series (seed) with a compound family's normalised high-frequency spectrum "
                "added above branch_above_hz (an assumption, stated in the results)",
    parameters=(SHEAR_MODULI, RELAXATION_TIMES, TAU1, SEED_LONG_TERM, FAMILY, BRANCH_ABOVE, POISSON_RATIO, DENSITY),
    factory=make_outsole_branch,
)
