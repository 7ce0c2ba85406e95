"""Broadband material laws: a master curve (or a broadband Prony series) at a reference temperature with a shift law.

`master-curve` takes E'(f), E''(f) (or G', G'') at the reference temperature, or a Prony series
of any length, and a shift law (WLF, Arrhenius, or a measured table of log10 a_T). Internally it is a
non-negative Prony series over the whole band, about one arm per decade
(shoetrib.materials.master_curve.fit_broadband). A run sets the temperature with `at_temperature`
(every relaxation time times a_T) and cuts the series to the frequencies it excites with
`shoetrib.materials.material_band.material_for_run`, since the kernels hold at most 8 arms.

`glass-transition` builds such a law for a compound family from documented numbers: a glass
transition, WLF constants referred to it, rubbery and glassy Young's moduli, and a transition
shape (a Cole-Cole / fractional Zener modulus, whose breadth is an assumption, stated per preset).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from shoetrib.api import (MAX_MAXWELL_TERMS, ArrheniusShift, MasterCurve, MaterialLawRecord, MaterialProny, Parameter,
                          ParameterError, TabulatedShift, WLFShift, check_master_curve, fit_broadband,
                          read_master_curve)

from .parameters import DENSITY, POISSON_RATIO, check_each_within, check_poisson_ratio_and_density


# A broadband series' instantaneous modulus is glassy, hundreds of times the rubbery one: nu = 0.499 there
# (the dissertation's form for a relaxation test's few-MPa modulus) would give a bulk modulus of tens to
# hundreds of GPa (a steel's is 160 GPa), and a bulk wave speed and time step to match. A rubber's bulk
# modulus is about 1-3 GPa, and it changes by a factor of about two through the glass transition while the
# shear modulus changes by three decades (Gent, Engineering with Rubber, 3rd ed., 2012, ch. 3; Ferry,
# Viscoelastic Properties of Polymers, 3rd ed., 1980, ch. 18). So a broadband law holds K constant over
# frequency: 2 GPa unless given (ASSUMED: the data sets give no bulk modulus), so that Poisson's ratio is
# about 0.4995 on the rubbery plateau and falls to about 0.35-0.45 in the glass.
DEFAULT_BULK_MODULUS_PA = 2.0e9


class MaterialBroadband(MaterialProny):
    """A Prony series of any length (shear moduli, Pa; times, s) at `temperature_c`, with its shift law.

    The closed forms (relaxation_modulus, complex_modulus) use every arm; `warp_material` needs
    the series cut to a run's band first (at most MAX_MAXWELL_TERMS arms). The bulk modulus is a
    constant of the material (given, else DEFAULT_BULK_MODULUS_PA), the same in every band cut.
    """

    name = "master-curve"

    def __init__(self, shear_moduli_pa, relaxation_times_s, *, long_term_shear_modulus_pa: float, shift_law,
                 temperature_c: float | None = None, poisson_ratio: float = 0.499, density_kg_m3: float = 1200.0,
                 fit_summary: dict[str, Any] | None = None, bulk_modulus_pa: float | None = None):
        if bulk_modulus_pa is None:
            bulk_modulus_pa = DEFAULT_BULK_MODULUS_PA
        super().__init__(shear_moduli_pa, relaxation_times_s, long_term_shear_modulus_pa=long_term_shear_modulus_pa,
                         poisson_ratio=poisson_ratio, density_kg_m3=density_kg_m3, bulk_modulus_pa=bulk_modulus_pa)
        self.shift_law = shift_law
        self.temperature_c = shift_law.reference_temperature_c if temperature_c is None else float(temperature_c)
        self.fit_summary = fit_summary or {}

    @property
    def reference_relaxation_times_s(self) -> np.ndarray:
        """The times at the shift law's reference temperature, s."""
        return self.relaxation_times_s / 10.0 ** self.log10_shift

    @property
    def log10_shift(self) -> float:
        return self.shift_law.log10_shift(self.temperature_c)

    def at_temperature(self, temperature_c: float) -> "MaterialBroadband":
        """The same material at `temperature_c` (C): every relaxation time times a_T(T) / a_T(current)."""
        factor = 10.0 ** (self.shift_law.log10_shift(temperature_c) - self.log10_shift)
        return type(self)(self.shear_moduli_pa, self.relaxation_times_s * factor,
                          long_term_shear_modulus_pa=self.long_term_shear_modulus, shift_law=self.shift_law,
                          temperature_c=temperature_c, poisson_ratio=self.poisson_ratio,
                          density_kg_m3=self.density, fit_summary=self.fit_summary, bulk_modulus_pa=self.bulk_modulus)

    def warp_material(self):
        active = int((self.shear_moduli_pa > 0.0).sum())
        if active > MAX_MAXWELL_TERMS:
            raise ParameterError(f"a broadband series of {active} arms runs in the kernels only cut to a run's band "
                                 "(shoetrib.materials.material_band.material_for_run)", key="material",
                                 valid=f"at most {MAX_MAXWELL_TERMS} arms")
        return super().warp_material()

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "law": self.name, "temperature_c": self.temperature_c,
                "log10_shift_factor": self.log10_shift, **self.shift_law.describe(), **self.fit_summary}


def make_shift_law(*, shift_law: str, reference_temperature: float, wlf_c1: float | None, wlf_c2: float | None,
                   activation_energy: float | None, shift_temperatures: Sequence[float] | None = None,
                   shift_log10_factors: Sequence[float] | None = None):
    """WLFShift, ArrheniusShift or TabulatedShift; the missing constants of the chosen law are a ParameterError."""
    if shift_law == "table":
        if shift_temperatures is None or shift_log10_factors is None:
            raise ParameterError("the table shift law needs shift_temperatures_c and shift_log10_factors",
                                 key=SHIFT_TEMPERATURES.key, valid="two lists of equal length, 2 points or more")
        temperatures = check_each_within(SHIFT_TEMPERATURES, shift_temperatures)
        factors = check_each_within(SHIFT_FACTORS, shift_log10_factors)
        return TabulatedShift(tuple(temperatures), tuple(factors), reference_temperature)
    if shift_temperatures is not None or shift_log10_factors is not None:  # a table given but not asked for
        raise ParameterError("a shift table is used only with shift_law = \"table\"", key=SHIFT_LAW.key,
                             value=shift_law, valid="\"table\" with shift_temperatures_c and shift_log10_factors")
    if shift_law == "wlf":
        if wlf_c1 is None or wlf_c2 is None:
            raise ParameterError("the WLF shift law needs wlf_c1 and wlf_c2_k", key="wlf_c1",
                                 valid="wlf_c1 > 0 and wlf_c2_k > 0 (e.g. the universal 17.44, 51.6 K at T_g)")
        return WLFShift(wlf_c1, wlf_c2, reference_temperature)
    if activation_energy is None:
        raise ParameterError("the Arrhenius shift law needs activation_energy_kj_mol", key="activation_energy_kj_mol",
                             valid="> 0")
    return ArrheniusShift(activation_energy, reference_temperature)


def broadband_from_curve(curve: MasterCurve, *, shift, poisson_ratio: float, density: float,
                         arms_per_decade: float = 1.0, bulk_modulus: float | None = None) -> MaterialBroadband:
    """Fit the broadband series to a checked master curve; Young's moduli become shear by G = E / (2 (1 + nu))."""
    fit = fit_broadband(curve.frequency_hz, curve.storage_pa, curve.loss_pa, arms_per_decade=arms_per_decade)
    to_shear = 1.0 / (2.0 * (1.0 + poisson_ratio)) if curve.modulus == "E" else 1.0
    summary = {"master_curve_source": curve.source, "master_curve_points": int(curve.frequency_hz.size),
               "master_curve_band_hz": [float(curve.frequency_hz.min()), float(curve.frequency_hz.max())],
               "fit_storage_rms": fit.storage_rms, "fit_loss_tangent_rms": fit.loss_tangent_rms,
               "fit_arms": fit.term_count}
    return MaterialBroadband(fit.moduli_pa * to_shear, fit.relaxation_times_s,
                             long_term_shear_modulus_pa=fit.long_term_modulus_pa * to_shear, shift_law=shift,
                             poisson_ratio=poisson_ratio, density_kg_m3=density, fit_summary=summary,
                             bulk_modulus_pa=bulk_modulus)


FREQUENCIES = Parameter("frequencies", "Hz", "master-curve frequencies at the reference temperature",
                        bounds=(1e-20, 1e20), length=0, required=False)
STORAGE = Parameter("storage_moduli", "MPa", "storage moduli E' (or G', see modulus), one per frequency",
                    bounds=(0.0, 1e6), length=0, required=False)
LOSS = Parameter("loss_moduli", "MPa", "loss moduli E'' (or G''), one per frequency", bounds=(-1e6, 1e6), length=0,
                 required=False)
MODULUS = Parameter("modulus", "1", "which modulus the curve gives: E (Young's) or G (shear)", default="E",
                    choices=("E", "G"))
DATA_FILE = Parameter("data_file", "1", "master-curve file (CSV f, E_stor, E_loss with units; or f E' E'' columns)",
                      default="", is_path=True)
BROAD_SHEAR_MODULI = Parameter("shear_moduli", "MPa", "Prony shear moduli G_m at the reference temperature "
                               "(any count)", bounds=(0.0, 1e5), length=0, required=False)
BROAD_TIMES = Parameter("relaxation_times", "s", "relaxation times tau_m at the reference temperature",
                        bounds=(1e-30, 1e30), length=0, required=False)
LONG_TERM = Parameter("long_term_shear_modulus", "MPa", "equilibrium shear modulus G_inf (with shear_moduli)",
                      default=0.0, bounds=(0.0, 1e5))
SHIFT_LAW = Parameter("shift_law", "1", "time-temperature shift: wlf, arrhenius, or table (measured log10 a_T, "
                      "linear between its temperatures)", default="wlf", choices=("wlf", "arrhenius", "table"))
REFERENCE_TEMPERATURE = Parameter("reference_temperature", "C", "temperature of the master curve", default=20.0,
                                  bounds=(-150.0, 300.0))
WLF_C1 = Parameter("wlf_c1", "1", "WLF C1 at the reference temperature", bounds=(1e-3, 1e3), required=False)
WLF_C2 = Parameter("wlf_c2", "K", "WLF C2 at the reference temperature", bounds=(1e-3, 1e4), required=False)
ACTIVATION_ENERGY = Parameter("activation_energy", "kJ/mol", "Arrhenius activation energy", bounds=(1e-3, 1e4),
                              required=False)
BULK_MODULUS = Parameter("bulk_modulus", "MPa", "bulk modulus K, constant over frequency (default 2000: a "
                         "rubber's, assumed)", bounds=(1.0, 1e5), required=False)
ARMS_PER_DECADE = Parameter("arms_per_decade", "1", "Prony arms per decade of the curve", default=1.0,
                            bounds=(0.5, 4.0))

SHIFT_TEMPERATURES = Parameter("shift_temperatures", "C", "table shift law: temperatures, strictly increasing, "
                               "the reference among or between them (no extrapolation beyond them)",
                               bounds=(-150.0, 300.0), length=0, required=False)
SHIFT_FACTORS = Parameter("shift_log10_factors", "1", "table shift law: log10 a_T at each temperature, strictly "
                          "decreasing (relative: the law is zeroed at the reference temperature)",
                          bounds=(-50.0, 50.0), length=0, required=False)

SHIFT_PARAMETERS = (SHIFT_LAW, REFERENCE_TEMPERATURE, WLF_C1, WLF_C2, ACTIVATION_ENERGY, SHIFT_TEMPERATURES,
                    SHIFT_FACTORS)


def make_master_curve(*, frequencies: Sequence[float] | None = None, storage_moduli: Sequence[float] | None = None,
                      loss_moduli: Sequence[float] | None = None, modulus: str = "E", data_file: str = "",
                      shear_moduli: Sequence[float] | None = None, relaxation_times: Sequence[float] | None = None,
                      long_term_shear_modulus: float = 0.0, shift_law: str = "wlf",
                      reference_temperature: float = 20.0, wlf_c1: float | None = None, wlf_c2: float | None = None,
                      activation_energy: float | None = None, shift_temperatures: Sequence[float] | None = None,
                      shift_log10_factors: Sequence[float] | None = None, arms_per_decade: float = 1.0,
                      poisson_ratio: float = 0.499, density: float = 1200.0,
                      bulk_modulus: float | None = None) -> MaterialBroadband:
    """The `master-curve` factory: exactly one of (frequencies + moduli), data_file, (shear_moduli + times)."""
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    shift = make_shift_law(shift_law=shift_law, reference_temperature=reference_temperature, wlf_c1=wlf_c1,
                           wlf_c2=wlf_c2, activation_energy=activation_energy,
                           shift_temperatures=shift_temperatures, shift_log10_factors=shift_log10_factors)
    given = [frequencies is not None, bool(data_file), shear_moduli is not None]
    if sum(given) != 1:
        raise ParameterError("give exactly one of frequencies_hz (with storage_moduli_mpa, loss_moduli_mpa), "
                             "data_file, or shear_moduli_mpa (with relaxation_times_s)", key=FREQUENCIES.key,
                             valid="one input form")
    if shear_moduli is not None:
        moduli = check_each_within(BROAD_SHEAR_MODULI, shear_moduli)
        if relaxation_times is None or len(relaxation_times) != len(moduli):
            raise ParameterError("one relaxation time per shear modulus", key=BROAD_TIMES.key,
                                 value=None if relaxation_times is None else len(relaxation_times),
                                 valid=f"{len(moduli)} values")
        times = check_each_within(BROAD_TIMES, relaxation_times)
        return MaterialBroadband(moduli, times, long_term_shear_modulus_pa=long_term_shear_modulus, shift_law=shift,
                                 poisson_ratio=poisson_ratio, density_kg_m3=density, bulk_modulus_pa=bulk_modulus)
    if data_file:
        curve = check_master_curve(read_master_curve(data_file), file=data_file)
    else:
        if storage_moduli is None or loss_moduli is None:
            raise ParameterError("frequencies_hz needs storage_moduli_mpa and loss_moduli_mpa", key=STORAGE.key,
                                 valid="one storage and one loss value per frequency")
        curve = check_master_curve(MasterCurve(np.asarray(frequencies, float), np.asarray(storage_moduli, float),
                                               np.asarray(loss_moduli, float), modulus, "config"),
                                   where="loss_moduli_mpa / storage_moduli_mpa")
    return broadband_from_curve(curve, shift=shift, poisson_ratio=poisson_ratio, density=density,
                                arms_per_decade=arms_per_decade, bulk_modulus=bulk_modulus)


MASTER_CURVE_RECORD = MaterialLawRecord(
    name="master-curve",
    description="broadband viscoelastic solid from a master curve E'(f), E''(f) (or a Prony series of any length) "
                "at a reference temperature with a WLF, Arrhenius or measured-table shift; cut to each run's band for "
                "the kernels",
    parameters=(FREQUENCIES, STORAGE, LOSS, MODULUS, DATA_FILE, BROAD_SHEAR_MODULI, BROAD_TIMES, LONG_TERM,
                *SHIFT_PARAMETERS, ARMS_PER_DECADE, POISSON_RATIO, BULK_MODULUS, DENSITY),
    factory=make_master_curve,
)


# -- glass-transition family model ---------------------------------------------------------------------

GLASS_TRANSITION = Parameter("glass_transition", "C", "glass transition T_g (the WLF reference)",
                             bounds=(-150.0, 200.0))
RUBBERY_MODULUS = Parameter("rubbery_youngs_modulus", "MPa", "Young's modulus on the rubbery plateau",
                            bounds=(0.01, 1e4))
GLASSY_MODULUS = Parameter("glassy_youngs_modulus", "MPa", "Young's modulus in the glass", default=2000.0,
                           bounds=(1.0, 1e5))
BREADTH = Parameter("transition_breadth", "1", "Cole-Cole exponent alpha: 1 is one Maxwell arm, smaller is broader",
                    default=0.5, bounds=(0.05, 1.0))
TG_TIME = Parameter("relaxation_time_at_tg", "s", "characteristic relaxation time at T_g (100 s by the usual "
                    "definition of the glass transition)", default=100.0, bounds=(1e-6, 1e9))
GT_WLF_C1 = Parameter("wlf_c1", "1", "WLF C1 referred to T_g", default=17.44, bounds=(1e-3, 1e3))
GT_WLF_C2 = Parameter("wlf_c2", "K", "WLF C2 referred to T_g", default=51.6, bounds=(1e-3, 1e4))


def glass_transition_curve(*, rubbery_pa: float, glassy_pa: float, breadth: float, time_s: float,
                           decades_each_side: float = 9.0, points_per_decade: int = 8) -> MasterCurve:
    """E*(w) = E_r + (E_g - E_r) (i w tau)^a / (1 + (i w tau)^a) at T_g, sampled around 1/(2 pi tau)."""
    centre = 1.0 / (2.0 * math.pi * time_s)
    f = centre * 10.0 ** np.linspace(-decades_each_side, decades_each_side,
                                     int(2 * decades_each_side * points_per_decade) + 1)
    iwt = (1j * 2.0 * math.pi * f * time_s) ** breadth
    modulus = rubbery_pa + (glassy_pa - rubbery_pa) * iwt / (1.0 + iwt)
    return MasterCurve(f, modulus.real, modulus.imag, "E", "Cole-Cole transition model")


def make_glass_transition(*, glass_transition: float, rubbery_youngs_modulus: float,
                          glassy_youngs_modulus: float = 2e9, transition_breadth: float = 0.5,
                          relaxation_time_at_tg: float = 100.0, wlf_c1: float = 17.44, wlf_c2: float = 51.6,
                          arms_per_decade: float = 1.0, poisson_ratio: float = 0.499,
                          density: float = 1200.0, bulk_modulus: float | None = None) -> MaterialBroadband:
    """The `glass-transition` factory: SI values (Pa, s; temperatures in C, C2 in K)."""
    poisson_ratio, density = check_poisson_ratio_and_density(poisson_ratio, density)
    if not rubbery_youngs_modulus < glassy_youngs_modulus:
        raise ParameterError("must be below glassy_youngs_modulus_mpa", key=RUBBERY_MODULUS.key,
                             value=rubbery_youngs_modulus / 1e6, valid=f"< {glassy_youngs_modulus / 1e6:g}")
    curve = glass_transition_curve(rubbery_pa=rubbery_youngs_modulus, glassy_pa=glassy_youngs_modulus,
                                   breadth=transition_breadth, time_s=relaxation_time_at_tg)
    material = broadband_from_curve(curve, shift=WLFShift(wlf_c1, wlf_c2, glass_transition),
                                    poisson_ratio=poisson_ratio, density=density, arms_per_decade=arms_per_decade,
                                    bulk_modulus=bulk_modulus)
    material.fit_summary.update({"glass_transition_c": glass_transition, "transition_breadth": transition_breadth,
                                 "relaxation_time_at_tg_s": relaxation_time_at_tg})
    return material.at_temperature(20.0)


GLASS_TRANSITION_RECORD = MaterialLawRecord(
    name="glass-transition",
    description="broadband solid of a compound family from its glass transition, WLF constants (referred to T_g) "
                "and rubbery/glassy moduli; Cole-Cole transition shape (its breadth is an assumption)",
    parameters=(GLASS_TRANSITION, RUBBERY_MODULUS, GLASSY_MODULUS, BREADTH, TG_TIME, GT_WLF_C1, GT_WLF_C2,
                ARMS_PER_DECADE, POISSON_RATIO, BULK_MODULUS, DENSITY),
    factory=make_glass_transition,
)
