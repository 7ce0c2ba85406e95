"""Make `multiscale_measurements.csv`: friction 'measured' on the heels of `multiscale_model.toml`, with a
fluid wedge the hysteresis-only baseline lacks.

The baseline part is the multiscale model's own contact at each condition (the heel's face pressures
and areas, the micro sweeps' sigma_f(p)), so running this script runs (or reuses) the same micro
sweeps and heel contacts the diagnosis needs, in the cache folder given (default
`shoetrib-results/cache`, the one `shoetrib diagnose` uses for its default output). The hidden wedge
is written out here with its own formulas: Proctor & Coleman film h = sqrt(0.066 mu l^3 v / F_N)
under the largest untreaded patch (side l), Couette shear mu v l^2 / h, and the asperities' load
share phi_s = 1 / (1 + (h / (sigma lambda_0))^n) with lambda_0 = 3 and n = 3; under the film the
hysteresis is summed over the faces at the reduced pressures, sum_i sigma_f(phi_s p_i) A_i. Gaussian
noise of sd 0.003 is added to the mean COF of 5 trials.

    python examples/diagnosis/generate_multiscale_data.py [output.csv] [cache folder]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from shoetrib.diagnosis import MeasuredCondition, load_condition_model, write_measurements
from shoetrib.foundation.plugin_registry import PluginRegistry

HERE = Path(__file__).resolve().parent
HIDDEN_LAMBDA_0 = 3.0
HIDDEN_EXPONENT = 3.0
NOISE_SD = 0.003  # COF, of the mean of TRIALS trials
TRIALS = 5
SEED = 2018
CONTAMINANTS = {"water": 0.00089, "glycerol-50": 0.005004, "canola-oil": 0.057}  # Pa s at 25 C
SPEEDS_M_S = (0.15, 0.3, 0.6, 1.0)
LOADS_N = (250.0, 500.0)
ANGLES_DEG = (5.5, 7.0, 8.5)  # the range of measured heel angles, Table 4-3


def design(model) -> list[MeasuredCondition]:
    """Every shoe, floor, contaminant, speed and load; the angle in a Latin square over them."""
    rows = []
    for i, shoe in enumerate(model.shoes):
        for f, floor in enumerate(model.floors):
            for j, (contaminant, viscosity) in enumerate(CONTAMINANTS.items()):
                for k, speed in enumerate(SPEEDS_M_S):
                    for m, force in enumerate(LOADS_N):
                        angle = ANGLES_DEG[(i + f + j + k + m) % len(ANGLES_DEG)]
                        rows.append(MeasuredCondition(shoe, floor, contaminant, viscosity, speed, force,
                                                      math.radians(angle)))
    return rows


def true_cof(point, viscosity: float, speed: float, force: float) -> float:
    """The baseline's contact with the hidden wedge: hysteresis at the reduced face pressures plus the film's shear."""
    field = point.contact
    length_m, sigma_m = point.untreaded_length, point.composite_roughness
    film_m = math.sqrt(0.066 * viscosity * length_m**3 * speed / force)
    share = 1.0 / (1.0 + (film_m / sigma_m / HIDDEN_LAMBDA_0) ** HIDDEN_EXPONENT)
    fluid_n = viscosity * speed * length_m**2 / film_m
    loaded = field.face_pressure > 0.0
    sigma_f = field.response.evaluate("shear_stress", share * field.face_pressure[loaded], speed)
    hysteresis_n = float(np.sum(sigma_f * field.face_area[loaded]))
    return (hysteresis_n + fluid_n) / force


def noise(count: int) -> np.ndarray:
    """The measurement noise of the design's rows, in design order."""
    return np.random.default_rng(SEED).normal(0.0, NOISE_SD, count)


def load_model(cache_dir: Path):
    return load_condition_model(HERE / "multiscale_model.toml", PluginRegistry.default(), cache_dir=cache_dir)


def main(output: Path, cache_dir: Path) -> None:
    model = load_model(cache_dir)
    conditions = design(model)
    rows = []
    for row, error in zip(conditions, noise(len(conditions))):
        point = model.contact_state(row).point
        cof = true_cof(point, row.viscosity, row.sliding_speed, row.normal_force) + error
        rows.append([row.shoe, row.floor, row.contaminant, row.viscosity, row.sliding_speed, row.normal_force,
                     f"{math.degrees(row.angle):.1f}", f"{cof:.4f}", f"{NOISE_SD * math.sqrt(TRIALS):.4f}", TRIALS])
    write_measurements(output, rows, comment=f"synthetic, on the multiscale baseline: hidden hydrodynamic wedge, "
                                             f"lambda_0 = {HIDDEN_LAMBDA_0}, n = {HIDDEN_EXPONENT}")
    print(f"wrote {len(rows)} conditions to {output}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "multiscale_measurements.csv",
         Path(sys.argv[2]) if len(sys.argv) > 2 else Path("shoetrib-results") / "cache")
