"""The tabulated baseline model, its model file, and how candidates are found and parametrised."""

from __future__ import annotations

import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.diagnosis import MeasuredCondition, TabulatedShoeModel, load_condition_model, write_model_document
from shoetrib.diagnosis.candidates import FreeParameter, Transform, discover_candidates
from shoetrib.diagnosis.fitting import information_criteria
from shoetrib.diagnosis.data import Measurements
from shoetrib.diagnosis.model_file import augmented_document, toml_text
from shoetrib.diagnosis.prediction import ConditionSet
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import Parameter

sys.path.insert(0, str(Path(__file__).parent))
import hidden_effects  # noqa: E402
import third_party  # noqa: E402

CONDITION = MeasuredCondition(shoe="S1", floor="vinyl", contaminant="canola-oil", viscosity=0.057,
                              sliding_speed=0.5, normal_force=250.0, angle=math.radians(7.0), line=2)


def measurements(*conditions: MeasuredCondition) -> Measurements:
    return Measurements(file="<test>", conditions=conditions, measured_cof=np.full(len(conditions), 0.2),
                        measured_cof_sd=None, n_trials=None, sha256="")


def test_contact_state_follows_the_tabulated_laws():
    model = TabulatedShoeModel(hidden_effects.model_document(), third_party.registry())
    point, internals = model.contact_state(CONDITION)
    a_cm2, b, fraction, untreaded_mm = hidden_effects.SHOE_CONTACT["S1"]
    nominal = a_cm2 * 1e-4 * 250.0**b  # Eq. 5-3, m^2
    assert point.nominal_contact_area == pytest.approx(nominal)
    assert point.real_contact_area == pytest.approx(fraction * nominal)
    assert point.untreaded_length == pytest.approx(untreaded_mm * 1e-3)
    assert internals["mean_pressure"] == pytest.approx(250.0 / nominal)
    h = math.sqrt(0.066 * 0.057 * (untreaded_mm * 1e-3) ** 3 * 0.5 / 250.0)
    assert internals["film_parameter"] == pytest.approx(h / point.composite_roughness)
    # Eq. 4-7 with Table 4-1 S1 on vinyl, at the mean pressure in kPa
    hysteresis = model.mechanisms(CONDITION)["hysteresis"]
    p_kpa = internals["mean_pressure"] / 1e3
    expected = 0.125 + (0.233 - 0.125) * math.exp(-0.00489 * p_kpa)
    assert hysteresis.friction_force_n(point) / 250.0 == pytest.approx(expected)
    assert set(internals) == set(model.internal_units)


def test_a_film_in_the_baseline_takes_load_from_the_hysteresis_term():
    dry = ConditionSet(TabulatedShoeModel(hidden_effects.model_document(), third_party.registry()),
                       measurements(CONDITION))
    wet = ConditionSet(TabulatedShoeModel(hidden_effects.model_document(film=hidden_effects.BASELINE_WEDGE),
                                          third_party.registry()), measurements(CONDITION))
    prediction = wet.predict()
    share = prediction.solid_load_fraction[0]
    assert 0.0 < share < 1.0
    assert prediction.forces["hysteresis"][0] < dry.predict().forces["hysteresis"][0]
    assert wet.model.mechanism_names == ("hysteresis", "hydrodynamic-wedge")


def test_unknown_shoe_and_floor_name_the_column():
    model = TabulatedShoeModel(hidden_effects.model_document(), third_party.registry())
    with pytest.raises(InputError) as caught:
        model.check_condition(MeasuredCondition("S2", "vinyl", "water", 0.001, 0.3, 200.0, 0.1))
    assert caught.value.key == "shoe" and caught.value.valid == "S1, S4, S6"
    with pytest.raises(InputError) as caught:
        model.check_condition(MeasuredCondition("S1", "terrazzo", "water", 0.001, 0.3, 200.0, 0.1))
    assert caught.value.key == "floor" and caught.value.valid == "ceramic, vinyl"


@pytest.mark.parametrize("edit,key,words", [
    (lambda d: d["pairs"][1].update(hysteresis_cof_inf=0.5), "pairs[1].hysteresis_cof_inf", "COF_inf above COF_0"),
    (lambda d: d["pairs"].append(dict(d["pairs"][0])), "pairs[6]", "listed twice"),
    (lambda d: d["pairs"][0].update(untreaded_length_m=0.01), "pairs[0].untreaded_length_m", "unit suffix"),
    (lambda d: d.update(mechanisms=[{"name": "hydrodynamic-wedge", "lambda_0": 50.0}]),
     "mechanisms[0].lambda_0", "out of range"),
    (lambda d: d["model"].update(kind="lookup-table"), "model.kind", "unknown model kind"),
    (lambda d: d.update(pair=[]), "pair", "unknown table"),
])
def test_bad_model_documents_name_the_key(edit, key, words):
    document = hidden_effects.model_document()
    edit(document)
    with pytest.raises(InputError) as caught:
        load_condition_model(document, third_party.registry())
    assert caught.value.key == key and words in str(caught.value)


def test_model_file_round_trip_and_augmentation(tmp_path):
    document = hidden_effects.model_document(film=hidden_effects.BASELINE_WEDGE)
    augmented = augmented_document(document, "adhesion", {"sigma_s_kpa": 312.5})
    assert document.get("mechanisms")[-1]["name"] == "hydrodynamic-wedge"  # the original is left alone
    path = write_model_document(tmp_path / "m.toml", augmented, header="line one\nline two")
    text = path.read_text()
    assert text.startswith("# line one\n# line two\n")
    assert tomllib.loads(text) == augmented
    model = load_condition_model(path, third_party.registry())
    assert model.mechanism_names == ("hysteresis", "hydrodynamic-wedge", "adhesion")
    assert model.plugins["adhesion"].shear_strength == pytest.approx(312.5e3)  # kPa in the file, Pa in SI
    with pytest.raises(ValueError):
        augmented_document(augmented, "adhesion", {})
    assert tomllib.loads(toml_text({"a": {"b-c": 1.0, "d": [1, 2], "e": "x\"y"}})) == \
        {"a": {"b-c": 1.0, "d": [1, 2], "e": "x\"y"}}


def test_candidates_are_every_registered_mechanism_the_baseline_lacks():
    dry = ConditionSet(TabulatedShoeModel(hidden_effects.model_document(), third_party.registry()),
                       measurements(CONDITION))
    candidates, skipped = discover_candidates(third_party.registry(), dry)
    assert [c.name for c in candidates] == ["adhesion", "boundary-friction", "hydrodynamic-wedge"]
    wedge = next(c for c in candidates if c.name == "hydrodynamic-wedge")
    assert [p.parameter.name for p in wedge.free] == ["lambda_0", "load_sharing_exponent", "film_coefficient_scale",
                                                      "roughness_exponent", "film_area_fraction"]
    assert wedge.fixed == {} and wedge.film
    adhesion = next(c for c in candidates if c.name == "adhesion")
    assert [p.parameter.name for p in adhesion.free] == ["sigma_s", "weakening_exponent", "transition_viscosity"]
    assert not adhesion.film
    # With a film in the baseline the wedge is in it, so it is no candidate.
    wet = ConditionSet(TabulatedShoeModel(hidden_effects.model_document(film=hidden_effects.BASELINE_WEDGE),
                                          third_party.registry()), measurements(CONDITION))
    assert "hydrodynamic-wedge" not in [c.name for c in discover_candidates(third_party.registry(), wet)[0]]
    # The installed registry finds the built-ins through their entry points.
    installed = [c.name for c in discover_candidates(PluginRegistry.default(), dry)[0]]
    assert {"adhesion", "hydrodynamic-wedge"} <= set(installed)
    # persson needs the study's material and floor surface, which a tabulated model does not have.
    assert [s.name for s in skipped] == ["persson"] and "material law and floor surface" in skipped[0].reason


def test_fitting_spaces_follow_the_declared_bounds():
    wide = FreeParameter.of(Parameter("lambda_0", "1", "", default=1.73, bounds=(0.1, 10.0), free=True))
    assert wide.transform is Transform.LOG and wide.value(wide.theta(2.5)) == pytest.approx(2.5)
    from_zero = FreeParameter.of(Parameter("sigma_s", "kPa", "", default=100.0, bounds=(0.0, 1e5), free=True))
    assert from_zero.transform is Transform.LINEAR and from_zero.theta_bounds == (0.0, 1000.0)
    assert from_zero.theta_start(0.25) == pytest.approx(250.0)


def test_information_criteria_charge_for_parameters():
    aicc_0, bic_0 = information_criteria(1.0, 100, 0)
    aicc_2, bic_2 = information_criteria(1.0, 100, 2)
    assert aicc_2 - aicc_0 == pytest.approx(4.0 + 2 * 3 * 4 / 96 - 2 * 1 * 2 / 98)
    assert bic_2 - bic_0 == pytest.approx(2 * math.log(100))
