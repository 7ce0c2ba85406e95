"""Synthetic measurements on the multiscale baseline of `multiscale_small.toml`, with a hidden fluid wedge.

The baseline part is the model's own contact state at each condition: the heel's face pressures
and areas and the micro sweeps' sigma_f(p). The hidden wedge is written out here, not taken from
the hydrodynamic-wedge plugin: Proctor & Coleman film h = sqrt(0.066 mu l^3 v / F_N) over the
untreaded patch of side l, Couette force mu v l^2 / h, and the asperities' load share
phi_s = 1 / (1 + (h / (sigma lambda_0))^n). Under the film the hysteresis is summed over the faces
at the reduced pressures, F_h = sum_i sigma_f(phi_s p_i) A_i (Eq. 4-8).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

import shoetrib.plugins.contaminants
import shoetrib.plugins.geometry
import shoetrib.plugins.materials
import shoetrib.plugins.mechanisms
import shoetrib.plugins.presets
import shoetrib.studies
import shoetrib.plugins.surfaces
import shoetrib.plugins.wear
from shoetrib.diagnosis.data import MeasuredCondition
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager

MODEL_FILE = Path(__file__).parent / "multiscale_small.toml"
BUILT_IN = (shoetrib.plugins.materials, shoetrib.plugins.presets, shoetrib.plugins.mechanisms,
            shoetrib.studies, shoetrib.plugins.surfaces, shoetrib.plugins.geometry,
            shoetrib.plugins.contaminants, shoetrib.plugins.wear)
SHOES = ("small-heel", "large-heel")
FLOORS = ("tile", "rough-tile")
CONTAMINANTS = {"water": 0.00089, "glycerol-50": 0.005004, "canola-oil": 0.057}  # Pa s at 25 C
SPEEDS_M_S = (0.1, 0.3, 1.0)
LOADS_N = (200.0, 400.0)
ANGLE_DEG = 7.0
HIDDEN_WEDGE = {"lambda_0": 1.2, "load_sharing_exponent": 2.5}
NOISE_SD = 0.003


def registry(*extra) -> PluginRegistry:
    """The built-in plugins (entry points off, so an installed third-party plugin cannot collide) and `extra`."""
    return PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[*BUILT_IN, *extra]))


def condition(shoe: str, floor: str, contaminant: str, speed: float, load: float, angle_deg: float = ANGLE_DEG,
              *, line: int = 0) -> MeasuredCondition:
    return MeasuredCondition(shoe=shoe, floor=floor, contaminant=contaminant, viscosity=CONTAMINANTS[contaminant],
                             sliding_speed=speed, normal_force=load, angle=math.radians(angle_deg), line=line)


def design() -> list[MeasuredCondition]:
    return [condition(shoe, floor, contaminant, speed, load)
            for shoe in SHOES for floor in FLOORS for contaminant in CONTAMINANTS
            for speed in SPEEDS_M_S for load in LOADS_N]


def true_cof(model, row: MeasuredCondition) -> float:
    """Baseline hysteresis of the model's contact state, reduced under the hidden film, plus the film's shear."""
    point = model.contact_state(row).point
    field = point.contact
    force, speed, viscosity = row.normal_force, row.sliding_speed, row.viscosity
    length, sigma = point.untreaded_length, point.composite_roughness
    h = math.sqrt(0.066 * viscosity * length**3 * speed / force)
    share = 1.0 / (1.0 + (h / sigma / HIDDEN_WEDGE["lambda_0"]) ** HIDDEN_WEDGE["load_sharing_exponent"])
    fluid_n = viscosity * speed * length**2 / h
    loaded = field.face_pressure > 0.0
    sigma_f = field.response.evaluate("shear_stress", share * field.face_pressure[loaded], speed)
    hysteresis_n = float(np.sum(sigma_f * field.face_area[loaded]))
    return (hysteresis_n + fluid_n) / force


def write_data(model, path: Path, *, seed: int = 0) -> np.ndarray:
    """Write the CSV of the design with the hidden wedge and Gaussian noise; returns the noise-free COF."""
    rows = design()
    truth = np.array([true_cof(model, row) for row in rows])
    measured = truth + np.random.default_rng(seed).normal(0.0, NOISE_SD, len(rows))
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(["shoe", "floor", "contaminant", "viscosity_pa_s", "speed_m_s", "normal_force_n",
                         "angle_deg", "measured_cof"])
        for row, value in zip(rows, measured):
            writer.writerow([row.shoe, row.floor, row.contaminant, row.viscosity, row.sliding_speed,
                             row.normal_force, ANGLE_DEG, f"{value:.5f}"])
    return truth
