"""The multiscale baseline: its model file, its contact states against a shoe-cof study, reuse, limits, diagnosis.

Everything runs on `multiscale_small.toml` (two small heels on a 5 mm mesh, micro sweeps at four
pressures with 60 um contact elements), so the sub-studies of the whole module take seconds. They
are computed once, in one module-wide cache folder, by the first model that needs them.
"""

from __future__ import annotations

import copy
import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from shoetrib.diagnosis import diagnose, load_condition_model
from shoetrib.diagnosis.data import Measurements
from shoetrib.diagnosis.prediction import ConditionSet
from shoetrib.foundation.errors import InputError
from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study

sys.path.insert(0, str(Path(__file__).parent))
import multiscale_hidden  # noqa: E402
import third_party  # noqa: E402

DOCUMENT = tomllib.loads(multiscale_hidden.MODEL_FILE.read_text())
CONDITIONS = (
    multiscale_hidden.condition("small-heel", "tile", "canola-oil", 0.3, 200.0, line=2),
    multiscale_hidden.condition("large-heel", "rough-tile", "water", 1.0, 400.0, line=3),
)
WEDGE = {"name": "hydrodynamic-wedge", "lambda_0": 1.5, "load_sharing_exponent": 3.0}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """One results folder for the module: its `cache/` holds every sub-study once computed."""
    return tmp_path_factory.mktemp("multiscale")


@pytest.fixture(scope="module")
def first_model(folder):
    """The first model to evaluate CONDITIONS, with the reuse flags of that first evaluation."""
    document = copy.deepcopy(DOCUMENT)
    document["mechanisms"].append(WEDGE)
    model = load_condition_model(document, multiscale_hidden.registry(), cache_dir=folder / "cache")
    flags = [(model.contact(c).micro_reused, model.contact(c).macro_reused) for c in CONDITIONS]
    return model, flags


def measurements(*conditions) -> Measurements:
    return Measurements(file="<test>", conditions=conditions, measured_cof=np.full(len(conditions), 0.2),
                        measured_cof_sd=None, n_trials=None, sha256="")


def shoe_cof_study(condition, mechanisms, document=DOCUMENT) -> dict:
    """The shoe-cof study of one condition, written by hand from the model file's tables."""
    shoe = next(s for s in document["shoes"] if s["name"] == condition.shoe)
    floor = next(f for f in document["floors"] if f["name"] == condition.floor)
    return {"study": {"kind": "shoe-cof", "name": "same-condition"},
            **{table: shoe[table] for table in ("geometry", "material", "shoe_surface", "mesh", "micro")},
            "floor_surface": floor["floor_surface"],
            "gait": {"normal_force_n": condition.normal_force, "angle_deg": 7.0, "speed_m_s": condition.sliding_speed},
            "contaminant": {"preset": "dry", "viscosity_pa_s": condition.viscosity},
            "mechanisms": mechanisms}


def test_contact_state_is_the_shoe_cof_study_exactly(first_model, folder):
    model, _ = first_model
    composed = ConditionSet(model, measurements(*CONDITIONS)).predict()
    for row, condition in enumerate(CONDITIONS):
        study = shoe_cof_study(condition, [*DOCUMENT["mechanisms"], WEDGE])
        # Written beside the model's cache, so the study finds the model's sub-studies by their hashes.
        run = open_results(run_study(study, output=folder / f"shoe-cof-{row}.h5").path).runs[0]
        assert run.scalar("micro_reused_from_cache") == 1.0 and run.scalar("macro_reused_from_cache") == 1.0
        # One implementation computes both, from the same stored runs: equal to the last bit.
        assert composed.cof[row] == run.scalar("cof")
        for name in ("hysteresis", "hydrodynamic-wedge"):
            assert composed.forces[name][row] == run.scalar(f"friction_force_{name}")
        assert composed.solid_load_fraction[row] == run.scalar("solid_load_fraction")
        internals = model.contact_state(condition).internals
        for name in ("mean_pressure", "nominal_contact_area", "real_contact_area", "untreaded_length",
                     "composite_roughness", "load_share_outside_micro_pressures"):
            assert internals[name] == run.scalar(name), name
    # By hand: canola under the small heel gives Lambda = h / sigma of about 0.9 (phi_s about 0.8 with
    # lambda_0 = 1.5, n = 3); water under the large heel about 0.4 (phi_s about 0.98).
    assert composed.solid_load_fraction[0] < 0.97
    assert composed.solid_load_fraction[1] > 0.97


def test_a_filtered_floor_gets_the_sub_mesh_term_as_in_the_shoe_cof_study(folder):
    """On a self-affine floor the micro runs filter out the wavelengths below 10 elements; the baseline then
    carries their Persson hysteresis as its own term, exactly as the shoe-cof study of the condition does."""
    document = copy.deepcopy(DOCUMENT)
    document["floors"] = [{"name": "self-affine-tile", "floor_surface": {
        "surface": "self-affine", "rms_height_um": 5.0, "hurst": 0.8, "long_cutoff_um": 1200.0,
        "short_cutoff_um": 30.0, "seed": 1}}]
    for shoe in document["shoes"]:
        shoe["micro"]["speeds_m_s"] = [0.3]  # one micro sweep: the condition's speed
    model = load_condition_model(document, multiscale_hidden.registry(), cache_dir=folder / "cache")
    condition = multiscale_hidden.condition("small-heel", "self-affine-tile", "canola-oil", 0.3, 200.0, line=2)
    composed = ConditionSet(model, measurements(condition)).predict()
    study = shoe_cof_study(condition, DOCUMENT["mechanisms"], document)
    run = open_results(run_study(study, output=folder / "shoe-cof-self-affine.h5").path).runs[0]
    assert run.scalar("friction_force_hysteresis_sub_mesh") > 0.0
    assert composed.forces["hysteresis_sub_mesh"][0] == run.scalar("friction_force_hysteresis_sub_mesh")
    assert composed.cof[0] == run.scalar("cof")


def test_internals_follow_the_contact_state(first_model):
    model, _ = first_model
    point, internals = model.contact_state(CONDITIONS[0])
    assert set(internals) == set(model.internal_units)
    assert internals["real_area_per_load"] == pytest.approx(point.real_contact_area / 200.0, rel=1e-12)
    h = math.sqrt(0.066 * 0.057 * point.untreaded_length**3 * 0.3 / 200.0)  # Proctor & Coleman, m
    assert internals["film_parameter"] == pytest.approx(h / point.composite_roughness, rel=1e-12)
    heel = model.contact(CONDITIONS[0]).heel
    # The film's square patch has the area of the heel's largest untreaded patch.
    assert point.untreaded_length == math.sqrt(heel.scalar("largest_patch_area"))
    assert point.nominal_contact_area == heel.scalar("contact_area")
    assert 0.0 < point.nominal_contact_area <= 12e-4  # a 40 x 30 mm heel
    assert 0.0 < point.real_contact_area < point.nominal_contact_area


def test_second_model_reuses_every_cached_run(first_model, folder):
    model, flags = first_model
    assert flags[0] == (False, False)  # the first condition computed its micro sweeps and heel
    again = load_condition_model(multiscale_hidden.MODEL_FILE, multiscale_hidden.registry(),
                                 cache_dir=folder / "cache")
    for condition in CONDITIONS:
        contact = again.contact(condition)
        assert contact.micro_reused and contact.macro_reused
        assert contact.point.real_contact_area == model.contact(condition).point.real_contact_area
    # Within one model a condition's state is computed once: the same object comes back.
    assert again.contact_state(CONDITIONS[0]) is again.contact_state(CONDITIONS[0])


def test_speed_outside_the_micro_speeds_is_refused(first_model):
    model, _ = first_model
    for speed in (0.05, 1.5):
        with pytest.raises(InputError) as caught:
            model.contact_state(multiscale_hidden.condition("small-heel", "tile", "water", speed, 200.0))
        assert caught.value.key == "speed_m_s" and caught.value.valid == "0.1 to 1 m/s"
        assert "not extrapolated" in caught.value.message


def test_gait_outside_the_heel_bounds_names_the_column(first_model):
    model, _ = first_model
    with pytest.raises(InputError) as caught:
        model.check_condition(multiscale_hidden.condition("small-heel", "tile", "water", 0.3, 200.0, 50.0))
    assert caught.value.key == "angle_deg" and caught.value.value == pytest.approx(50.0)
    with pytest.raises(InputError) as caught:
        model.check_condition(multiscale_hidden.condition("small-heel", "tile", "water", 0.3, 6000.0))
    assert caught.value.key == "normal_force_n"


def _edited(edit) -> dict:
    document = copy.deepcopy(DOCUMENT)
    edit(document)
    return document


@pytest.mark.parametrize("edit,key,words", [
    (lambda d: d["shoes"][1].update(name="small-heel"), "shoes[1].name", "named twice"),
    (lambda d: d["shoes"][0]["micro"].pop("speeds_m_s"), "shoes[0].micro.speeds_m_s", "micro speeds are needed"),
    (lambda d: d["shoes"][0]["micro"].update(speeds_m_s=[0.1, 20.0]), "shoes[0].micro.speeds_m_s[1]",
     "out of range"),
    (lambda d: d["shoes"][0]["mesh"].update(element_size_m=0.005), "shoes[0].mesh.element_size_m", "unit"),
    (lambda d: d["shoes"][0]["geometry"].update(heel_length_mm=5.0), "shoes[0].geometry.heel_length_mm",
     "out of range"),
    (lambda d: d["shoes"][0]["micro"].update(contact_element_um=100.0), "shoes[0].micro", "contact element"),
    (lambda d: d["shoes"][0].update(gait={}), "shoes[0].gait", "unknown key"),
    (lambda d: d["floors"][0]["floor_surface"].update(preset="marble"), "floors[0].floor_surface.preset",
     "marble"),
    (lambda d: d.pop("floors"), "floors", "at least one"),
    (lambda d: d.pop("mechanisms"), "mechanisms", "baseline mechanisms are needed"),
    (lambda d: d["mechanisms"].append({"name": "hysteresis"}), "mechanisms[1].name", "listed twice"),
    (lambda d: d["mechanisms"].append({"name": "hydrodynamic-wedge", "lambda_0": 50.0}),
     "mechanisms[1].lambda_0", "out of range"),
    (lambda d: d.update(pairs=[]), "pairs", "unknown table"),
])
def test_bad_model_files_name_the_key_before_any_compute(tmp_path, edit, key, words):
    with pytest.raises(InputError) as caught:
        load_condition_model(_edited(edit), multiscale_hidden.registry(), cache_dir=tmp_path / "cache")
    assert caught.value.key == key and words in str(caught.value), str(caught.value)
    assert caught.value.file == "<model>"
    assert not (tmp_path / "cache").exists()


def test_relative_files_still_resolve_from_the_augmented_model_folder(tmp_path):
    """The augmented model is written beside the results, so the model's relative paths are made absolute."""
    from shoetrib.diagnosis import write_model_document

    models, results = tmp_path / "models", tmp_path / "results"
    models.mkdir()
    (models / "outsole.toml").write_text('[material]\nlaw = "standard-linear-solid"\ng0_mpa = 2.48\n'
                                         'ginf_mpa = 0.99\ngamma_per_s = 0.017\npoisson_ratio = 0.499\n')
    document = copy.deepcopy(DOCUMENT)
    document["shoes"][0]["material"] = {"file": "outsole.toml"}
    registry = multiscale_hidden.registry()
    model = load_condition_model(write_model_document(models / "model.toml", document), registry)
    assert Path(model.document["shoes"][0]["material"]["file"]) == (models / "outsole.toml").resolve()
    moved = load_condition_model(write_model_document(results / "augmented.toml", model.document), registry)

    def plain(table):
        return {k: v for k, v in table.items() if k != "_origin"}

    assert plain(moved.shoes["small-heel"].tables["material"]) == plain(model.shoes["small-heel"].tables["material"])
    assert document["shoes"][0]["material"] == {"file": "outsole.toml"}  # the caller's document is left alone


def test_unknown_shoe_or_speed_in_the_data_names_the_line(tmp_path):
    lines = ["shoe,floor,contaminant,viscosity_pa_s,speed_m_s,normal_force_n,angle_deg,measured_cof"]
    lines += [f"small-heel,tile,water,0.00089,{0.1 + 0.1 * i:.1f},200,7,0.2" for i in range(8)]
    bad_shoe = lines + ["tall-heel,tile,water,0.00089,0.3,200,7,0.2"]
    (tmp_path / "shoe.csv").write_text("\n".join(bad_shoe) + "\n")
    registry = multiscale_hidden.registry()
    with pytest.raises(InputError) as caught:
        diagnose(multiscale_hidden.MODEL_FILE, tmp_path / "shoe.csv", output=tmp_path / "d.h5", registry=registry)
    assert (caught.value.line, caught.value.key, caught.value.value) == (10, "shoe", "tall-heel")
    assert caught.value.valid == "small-heel, large-heel"
    fast = lines + ["large-heel,rough-tile,water,0.00089,2.0,200,7,0.2"]
    (tmp_path / "speed.csv").write_text("\n".join(fast) + "\n")
    with pytest.raises(InputError) as caught:
        diagnose(multiscale_hidden.MODEL_FILE, tmp_path / "speed.csv", output=tmp_path / "d.h5", registry=registry)
    assert (caught.value.line, caught.value.key) == (10, "speed_m_s")
    assert not (tmp_path / "cache").exists() and not (tmp_path / "d.h5").exists()


@pytest.mark.slow
def test_diagnosis_names_a_wedge_hidden_in_multiscale_data(folder):
    """72 conditions: the baseline's own contact states, a wedge by this test's formula, noise sd 0.003."""
    registry = multiscale_hidden.registry(third_party.PluginBoundaryFriction())
    model = load_condition_model(multiscale_hidden.MODEL_FILE, registry, cache_dir=folder / "cache")
    data = folder / "wedge.csv"
    truth = multiscale_hidden.write_data(model, data, seed=3)
    assert truth.min() > 5 * multiscale_hidden.NOISE_SD  # no measured COF near zero
    result = diagnose(multiscale_hidden.MODEL_FILE, data, output=folder / "wedge.h5", registry=registry,
                      figures=False)
    summary = result.summary()
    assert [e["name"] for e in summary["named_effects"]] == ["hydrodynamic-wedge"]
    assert summary["verdict"] in ("named", "partly-explained")
    fitted = summary["named_effects"][0]["parameters"]
    # With the film constant free the load share sees lambda_0 / sqrt(film_coefficient_scale) only.
    ratio = fitted["lambda_0"]["value"] / fitted["film_coefficient_scale"]["value"] ** 0.5
    hidden_ratio = multiscale_hidden.HIDDEN_WEDGE["lambda_0"]
    assert abs(ratio - hidden_ratio) <= 0.3 * hidden_ratio, (ratio, fitted)
    for name, hidden in {"load_sharing_exponent": multiscale_hidden.HIDDEN_WEDGE["load_sharing_exponent"]}.items():
        estimate = fitted[name]
        # Within 30 % of the hidden value, or two of its standard errors (as in test_hidden_effects).
        error = abs(estimate["value"] - hidden)
        assert error <= 0.3 * hidden or error <= 2.0 * estimate["standard_error"], (name, estimate)
    assert summary["rmse_after"] <= 0.5 * summary["rmse_before"]
    assert summary["rmse_after"] < 1.5 * multiscale_hidden.NOISE_SD
    # The augmented model file is a multiscale model with the wedge, and reruns to the fitted prediction
    # (the workflow checks that to 1e-9); its shoes still find the cached runs.
    augmented = tomllib.loads(result.augmented_model_path.read_text())
    assert augmented["model"]["kind"] == "multiscale"
    assert [m["name"] for m in augmented["mechanisms"]] == ["hysteresis", "hydrodynamic-wedge"]
    rerun = load_condition_model(result.augmented_model_path, registry, cache_dir=folder / "cache")
    assert rerun.contact(multiscale_hidden.design()[0]).micro_reused


def test_a_measured_temperature_outside_the_shoe_materials_shift_table_names_the_column(tmp_path):
    """A row's temperature_c that the shoe's material cannot take (its measured shift table covers -20 to
    40 C) is refused when the condition is checked, before any sub-study runs, naming the data column; a
    temperature inside the table passes."""
    import dataclasses

    document = copy.deepcopy(DOCUMENT)
    document["shoes"][0]["material"] = {
        "law": "master-curve", "shear_moduli_mpa": [2.0, 1.0], "relaxation_times_s": [1e-3, 1e-6],
        "long_term_shear_modulus_mpa": 0.65, "shift_law": "table", "reference_temperature_c": 10.0,
        "shift_temperatures_c": [-20.0, 10.0, 40.0], "shift_log10_factors": [3.0, 0.0, -2.0]}
    model = load_condition_model(document, multiscale_hidden.registry(), cache_dir=tmp_path / "cache")
    row = multiscale_hidden.condition("small-heel", "tile", "water", 0.3, 200.0)
    model.check_condition(dataclasses.replace(row, temperature_c=30.0))
    with pytest.raises(InputError) as caught:
        model.check_condition(dataclasses.replace(row, temperature_c=60.0))
    assert caught.value.key == "temperature_c" and caught.value.value == 60.0
    assert caught.value.valid == "-20 to 40 C for this material" and "small-heel" in caught.value.message
