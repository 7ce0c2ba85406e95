"""Make `measurements.csv`: friction 'measured' on contaminated floors, with an effect the baseline lacks.

The baseline model (`baseline_model.toml`) has only hysteresis. The synthetic measurements add a
hydrodynamic wedge under the untreaded heel patch (Proctor & Coleman film h = sqrt(0.066 mu l^3 v / F),
Couette shear mu v l^2 / h, and the asperities' load share 1 / (1 + (h / (sigma lambda_0))^n) with
lambda_0 = 2.2 and n = 2.5), written out here with its own formulas, plus Gaussian noise of sd 0.012
in the mean COF of 5 trials. `shoetrib diagnose` should find the wedge and recover lambda_0 and n.

    python examples/diagnosis/generate_data.py [output.csv]
"""

from __future__ import annotations

import math
import sys
import tomllib
from pathlib import Path

import numpy as np

from shoetrib.diagnosis import write_measurements

HERE = Path(__file__).resolve().parent
HIDDEN_LAMBDA_0 = 2.2
HIDDEN_EXPONENT = 2.5
NOISE_SD = 0.012  # COF, of the mean of TRIALS trials
TRIALS = 5
SEED = 2018
CONTAMINANTS = {"water": 0.00089, "glycerol-50": 0.005004, "canola-oil": 0.057}  # Pa s at 25 C
SPEEDS_M_S = (0.15, 0.3, 0.6, 1.0)
LOADS_N = (250.0, 500.0)
ANGLES_DEG = (5.5, 7.0, 8.5)  # the range of measured heel angles, Table 4-3


def true_cof(pair: dict, viscosity: float, speed: float, force: float) -> float:
    nominal_m2 = pair["area_coefficient_cm2"] * 1e-4 * force ** pair["area_exponent"]
    length_m = pair["untreaded_length_mm"] * 1e-3
    sigma_m = pair["composite_roughness_um"] * 1e-6
    film_m = math.sqrt(0.066 * viscosity * length_m**3 * speed / force)
    share = 1.0 / (1.0 + (film_m / sigma_m / HIDDEN_LAMBDA_0) ** HIDDEN_EXPONENT)
    fluid_n = viscosity * speed * length_m**2 / film_m
    solid_n = share * force
    pressure_kpa = solid_n / nominal_m2 / 1e3
    cof_0, cof_inf, beta = pair["hysteresis_cof_0"], pair["hysteresis_cof_inf"], pair["hysteresis_beta_per_kpa"]
    hysteresis_n = (cof_inf + (cof_0 - cof_inf) * math.exp(-beta * pressure_kpa)) * solid_n
    return (hysteresis_n + fluid_n) / force


def main(output: Path) -> None:
    model = tomllib.loads((HERE / "baseline_model.toml").read_text())
    rng = np.random.default_rng(SEED)
    rows = []
    for i, pair in enumerate(model["pairs"]):
        for j, (contaminant, viscosity) in enumerate(CONTAMINANTS.items()):
            for k, speed in enumerate(SPEEDS_M_S):
                for m, force in enumerate(LOADS_N):
                    angle = ANGLES_DEG[(i + j + k + m) % len(ANGLES_DEG)]
                    cof = true_cof(pair, viscosity, speed, force) + rng.normal(0.0, NOISE_SD)
                    rows.append([pair["shoe"], pair["floor"], contaminant, viscosity, speed, force, angle,
                                 f"{cof:.4f}", f"{NOISE_SD * math.sqrt(TRIALS):.4f}", TRIALS])
    write_measurements(output, rows,
                       comment=f"synthetic: hidden hydrodynamic wedge, lambda_0 = {HIDDEN_LAMBDA_0}, n = {HIDDEN_EXPONENT}")
    print(f"wrote {len(rows)} conditions to {output}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "measurements.csv")
