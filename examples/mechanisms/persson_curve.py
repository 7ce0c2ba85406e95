"""Persson's hysteresis friction mu(v) at three nominal pressures on a self-affine floor.

    python examples/mechanisms/persson_curve.py [--speeds 9] [--form areal|line] [--gamma 0.5] [--temperature-c 20]

The floor: an isotropic self-affine spectrum, rms height 10 um, Hurst exponent 0.8, flat below
q_r = 2 pi / 1 mm and cut at 2 pi / 10 um. Two outsoles: the seed's nitrile rubber (preset
`rubber`, a relaxation-test Prony series with tau from 0.35 to 3546 s: nearly elastic at the
asperity frequencies q v of 1e2 to 1e7 rad/s) and a verification standard linear solid whose loss
peak sits at those frequencies (G_0 2.6 MPa, G_inf 0.65 MPa, gamma 5000 1/s; not a measured compound), and an
illustrative broadband `master-curve` compound (13 arms over 12 decades, WLF shift; see BROADBAND) taken at
--temperature-c (the first two have no temperature shift).
Prints mu and the contact area A/A0 at the short cutoff for each pressure and speed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from shoetrib.inputs.config import build_plugin, resolve_plugin_table
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.plugins.mechanisms.persson_surfaces import surface_spectrum
from shoetrib.plugins.mechanisms.persson_theory import contact_modulus, persson_hysteresis
from shoetrib.studies.heel_contact import MATERIAL
from shoetrib.plugins.surfaces.self_affine import SurfaceSelfAffine

PRESSURES_KPA = (50.0, 300.0, 1000.0)
# One Prony arm per decade, tau 1e-9 to 1e3 s, G_m on a log-normal bump at 1 us; WLF with the classic
# constants at T_ref = 20 C (C1 8.86, C2 101.6 K). Illustrative, not a measured compound.
_TIMES_S = [10.0 ** e for e in range(-9, 4)]
BROADBAND = {"law": "master-curve", "relaxation_times_s": _TIMES_S, "long_term_shear_modulus_mpa": 1.0,
             "shear_moduli_mpa": [round(3.0 * 10.0 ** (-((e + 6.0) / 2.5) ** 2), 6) for e in range(-9, 4)],
             "wlf_c1": 8.86, "wlf_c2_k": 101.6, "reference_temperature_c": 20.0}
MATERIALS = {"seed rubber (preset rubber)": {"preset": "rubber"},
             "verification SLS": {"law": "standard-linear-solid", "g0_mpa": 2.6, "ginf_mpa": 0.65,
                                  "gamma_per_s": 5000.0},
             "illustrative broadband compound": BROADBAND}


def _material(values: dict):
    registry = PluginRegistry.default()
    table = resolve_plugin_table(MATERIAL, values, "material", registry, base_dir=Path("."))
    return build_plugin(registry, MATERIAL.kind, MATERIAL.selector, table, where="material")


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--speeds", type=int, default=9, help="number of speeds, log-spaced 1e-3 to 10 m/s")
    parser.add_argument("--form", choices=("areal", "line"), default="areal")
    parser.add_argument("--gamma", type=float, default=0.5)
    parser.add_argument("--temperature-c", type=float, default=20.0)
    args = parser.parse_args(argv)
    floor = SurfaceSelfAffine(10e-6, 0.8, 1e-3, short_cutoff_m=10e-6, seed=0)
    spectrum = surface_spectrum(floor, form=args.form)
    height, slope = spectrum.rms_height_and_slope()
    speeds = np.geomspace(1e-3, 10.0, args.speeds)
    pressures = np.array(PRESSURES_KPA) * 1e3
    print(f"floor: self-affine, rms {height * 1e6:.3g} um, rms {'gradient' if args.form == 'areal' else 'slope'} "
          f"{slope:.3g}, q {spectrum.q_min_rad_m:.3g} to {spectrum.q_max_rad_m:.3g} rad/m; {args.form} form, "
          f"S = {args.gamma:g} + {1 - args.gamma:g} P^2")
    table = {"form": args.form, "gamma": args.gamma, "pressures_kpa": list(PRESSURES_KPA), "rows": []}
    for label, values in MATERIALS.items():
        modulus = contact_modulus(_material(values), temperature_c=args.temperature_c)
        result = persson_hysteresis(spectrum, modulus, pressures, speeds, gamma=args.gamma)
        print(f"\n{label}\n  v (m/s)   " + "   ".join(f"mu @{p:5.0f} kPa  A/A0" for p in PRESSURES_KPA))
        for j, speed in enumerate(speeds):
            cells = "   ".join(f"{result.friction_coefficient[i, j]:10.3e} {result.contact_area_ratio[i, j]:6.4f}"
                               for i in range(pressures.size))
            print(f"  {speed:8.3g}  {cells}")
            table["rows"].append({"material": label, "speed_m_s": float(speed),
                                  "mu": result.friction_coefficient[:, j].tolist(),
                                  "contact_area_ratio": result.contact_area_ratio[:, j].tolist()})
    return table


if __name__ == "__main__":
    main()
