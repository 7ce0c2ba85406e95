"""The diagnosis names effects whose form differs from the plugins', names two when there are two, and
says what remains; on noise it names nothing, at a rate at or below alpha.

Data: `nature` (its own formulas, another film constant and load-sharing law, another viscosity and
speed dependence of the adhesion), the tabulated baseline of the diagnosis example, 240 conditions,
two seeds. Candidates: the adhesion and wedge plugins and a Coulomb term that can soak up an offset
(registered here by record, so a mechanism another plugin adds does not change these cases).

Acceptance (the issue's): where an effect is named, RMSE after / noise sd <= 1.3, and
RMSE before / RMSE after >= 2 where the largest effect is above 3 noise sd.
"""

from __future__ import annotations

import json
import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.diagnosis import diagnose, load_condition_model
from shoetrib.diagnosis.data import MeasuredCondition, Measurements
from shoetrib.diagnosis.prediction import ConditionSet
from shoetrib.diagnosis.workflow import run_selection
from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.plugins.mechanisms.adhesion import ADHESION
from shoetrib.plugins.mechanisms.hydrodynamic_wedge import HYDRODYNAMIC_WEDGE

sys.path.insert(0, str(Path(__file__).parent))
import nature  # noqa: E402
import third_party  # noqa: E402

SEEDS = (1, 2)
EXPECTED = {"film": {"hydrodynamic-wedge"}, "adhesion": {"adhesion"}, "both": {"hydrodynamic-wedge", "adhesion"},
            "noise": set(), "angle": set()}
ALPHA = 0.05


class PluginBuiltinFrictionMechanisms:
    @hookimpl
    def shoetrib_friction_mechanisms(self):
        return [ADHESION, HYDRODYNAMIC_WEDGE]


def registry() -> PluginRegistry:
    return PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[
        PluginBuiltinFrictionMechanisms(), third_party.PluginBoundaryFriction()]))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    done = {}

    def diagnosed(case: str, seed: int):
        if (case, seed) not in done:
            folder = tmp_path_factory.mktemp(f"{case}-{seed}")
            generated = nature.generate(case, folder, seed=seed)
            result = diagnose(nature.BASELINE_FILE, generated.data_path, output=folder / "d.h5", registry=registry(),
                              seed=0, figures=False)
            done[(case, seed)] = (generated, result)
        return done[(case, seed)]

    return diagnosed


def check_gap(generated, result) -> None:
    assert result.rmse_after / generated.noise_sd <= 1.3, (result.rmse_before, result.rmse_after)
    if generated.effect_size > 3.0 * generated.noise_sd:
        assert result.rmse_before / result.rmse_after >= 2.0, (result.rmse_before, result.rmse_after)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("case", ["film", "adhesion", "both"])
def test_effect_of_another_form_is_named(run, case, seed):
    generated, result = run(case, seed)
    summary = result.summary()
    assert set(result.named_effects) == EXPECTED[case], result.message
    check_gap(generated, result)
    assert summary["rmse_before"] == pytest.approx(result.rmse_before)
    assert summary["rmse_after"] == pytest.approx(result.rmse_after)
    # Each named effect comes with parameters, uncertainties and its own share of the reduction.
    shares = [e["share_of_rmse_reduction"] for e in summary["named_effects"]]
    assert all(0.0 < share <= 1.0 + 1e-12 for share in shares) and sum(shares) == pytest.approx(1.0)
    for effect in summary["named_effects"]:
        assert effect["parameters"] and all("standard_error" in p for p in effect["parameters"].values())
    # The added candidate passed every check at its step; the candidates list says so.
    for effect in summary["named_effects"]:
        row = next(c for c in summary["candidates"] if c["name"] == effect["name"] and c["step"] == effect["step"])
        assert row["added"] and all(row["checks"].values())
    # The augmented model file holds every named effect, in order, with its fitted values.
    document = tomllib.loads(result.augmented_model_path.read_text())
    assert [m["name"] for m in document["mechanisms"]] == result.named_effects
    assert summary["verdict"] in ("named", "partly-explained")
    if summary["verdict"] == "partly-explained":
        assert summary["remaining_structure"]["text"].startswith("partly explained; what remains: ")
        assert summary["remaining_structure"]["significant"]


@pytest.mark.parametrize("seed", SEEDS)
def test_two_effects_are_both_named_in_order_of_their_share(run, seed):
    _, result = run("both", seed)
    named = result.summary()["named_effects"]
    assert [e["step"] for e in named] == [1, 2]
    # The film takes the larger part of the reduction here (its effect is the larger one).
    assert named[0]["name"] == "hydrodynamic-wedge" and named[0]["share_of_rmse_reduction"] > 0.5
    # The adhesion's weakening left its nesting value: the data's adhesion falls with the liquid.
    adhesion = next(e for e in named if e["name"] == "adhesion")
    assert adhesion["parameters"]["weakening_exponent"]["value"] > 0.5


@pytest.mark.parametrize("seed", SEEDS)
def test_noise_only_names_nothing(run, seed):
    generated, result = run("noise", seed)
    summary = result.summary()
    assert summary["named_effects"] == [] and summary["verdict"] == "no-structure"
    assert summary["rmse_after"] == summary["rmse_before"]
    assert result.augmented_model_path is None


@pytest.mark.parametrize("seed", SEEDS)
def test_angle_only_effect_names_no_mechanism_and_reports_the_angle(run, seed):
    generated, result = run("angle", seed)
    summary = result.summary()
    assert summary["named_effects"] == [] and summary["verdict"] == "unexplained-trend"
    remaining = {t["name"]: t for t in summary["remaining_structure"]["significant"]}
    angle = remaining["angle"]
    # Slope per degree within 30 % of the hidden 0.005 (the design balances angle against the rest).
    assert angle["display_unit"] == "deg" and angle["direction"] == "residual rises with angle"
    assert abs(angle["slope_display"] - nature.ANGLE_SLOPE_PER_DEG) < 0.3 * nature.ANGLE_SLOPE_PER_DEG
    assert "no plugin models" in angle["hint"]
    assert "per deg of angle" in summary["remaining_structure"]["text"] and "angle" in summary["message"]
    # The candidates were fitted and failed a check; the report says which.
    assert summary["candidates"] and all(not all(c["checks"].values()) for c in summary["candidates"])


def test_printed_report_says_what_the_json_says(run):
    _, result = run("both", 1)
    text = result.report_text()
    for effect in result.summary()["named_effects"]:
        assert effect["name"] in text and f"{100 * effect['share_of_rmse_reduction']:.0f} %" in text
    assert f"{result.rmse_before:.4f} -> {result.rmse_after:.4f}" in text
    assert result.remaining.text() in text


def false_naming_rate(count: int, *, first_seed: int, permutations: int) -> tuple[float, int]:
    """Named rate over `count` noise-only sets (the example baseline right up to noise sd 0.015), and how
    many sets passed the structure check. The selection is `diagnose`'s, without the files."""
    model = load_condition_model(nature.BASELINE_FILE, registry())
    rows = nature.design(nature.baseline_document())
    truth = np.array([nature.true_cof(row, "noise") for row in rows])
    conditions = tuple(MeasuredCondition(shoe=r["pair"]["shoe"], floor=r["pair"]["floor"], contaminant=r["contaminant"],
                                         viscosity=r["viscosity"], sliding_speed=r["speed"], normal_force=r["load"],
                                         angle=math.radians(r["angle"]), line=i + 2) for i, r in enumerate(rows))
    named = structured = 0
    for seed in range(first_seed, first_seed + count):
        measured = truth + np.random.default_rng(seed).normal(0.0, nature.NOISE_SD["noise"], len(rows))
        measurements = Measurements(file=f"<noise {seed}>", conditions=conditions, measured_cof=measured,
                                    measured_cof_sd=None, n_trials=None, sha256="")
        selection, *_ = run_selection(ConditionSet(model, measurements), measurements, registry(),
                                      seed=seed, alpha=ALPHA, permutations=permutations)
        named += bool(selection.named)
        structured += bool(selection.baseline.trends.significant())
    return named / count, structured


def test_false_naming_rate_on_noise_is_at_most_alpha_coarse():
    """40 noise-only sets, 999 permutations: the named rate is at or below alpha (measured: see the note).

    The coarse twin of the 200-set simulation below; each set is a fresh noise draw and seed for
    the folds and permutations.
    """
    rate, _ = false_naming_rate(40, first_seed=1000, permutations=999)
    assert rate <= ALPHA


@pytest.mark.long
def test_false_naming_rate_on_noise_is_at_most_alpha():
    """200 noise-only sets at the default 2000 permutations: the named rate is at or below alpha."""
    rate, structured = false_naming_rate(200, first_seed=2000, permutations=2000)
    print(f"false-naming rate {rate:.3f} over 200 sets; {structured} passed the structure check")
    assert rate <= ALPHA


def test_cli_json_carries_the_named_effects_and_what_remains(tmp_path, capsys):
    from shoetrib.cli import main

    generated = nature.generate("noise", tmp_path, seed=1)
    argv = ["diagnose", "--model", str(nature.BASELINE_FILE), "--data", str(generated.data_path),
            "-o", str(tmp_path / "d.h5"), "--no-figures"]
    assert main([*argv, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert {"named_effects", "remaining_structure", "candidates", "rmse_before", "rmse_after"} <= set(summary)
    assert summary["named_effects"] == [] and summary["remaining_structure"]["significant"] == []
    assert main([*argv, "--overwrite"]) == 0
    assert capsys.readouterr().out.startswith(summary["message"])
