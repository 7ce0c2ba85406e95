"""The CLI as a user meets it: listings, inspect, determinism, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from shoetrib.cli import main
from shoetrib.results.reader import open_results

REPO_ROOT = Path(__file__).resolve().parents[1]
TEMPLATE_STUDY = REPO_ROOT / "examples" / "plugin_template" / "study.toml"


def _json_of(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_plugins_json_lists_kinds_versions_parameters(capsys):
    listed = _json_of(capsys, ["plugins", "--json"])
    by_name = {(p["kind"], p["name"]): p for p in listed}
    adhesion = by_name[("friction-mechanism", "adhesion")]
    assert {"name", "kind", "version", "distribution", "parameters"} <= set(adhesion)
    assert adhesion["distribution"] == "shoetrib"
    assert adhesion["parameters"][0]["key"] == "sigma_s_kpa" and adhesion["parameters"][0]["unit"] == "kPa"
    assert "real_contact_area" in adhesion["depends_on"]


def test_presets_json_have_their_source(capsys):
    listed = _json_of(capsys, ["presets", "--json"])
    names = {(p["kind"], p["name"]) for p in listed}
    expected_materials = {"neolite", "rubber", *(f"S{i}" for i in range(1, 9)),
                          "hardness-high", "hardness-medium", "hardness-low"}
    expected_surfaces = {"shoe-neolite", "shoe-rubber", "floor-low", "floor-medium", "floor-high",
                         "vinyl", "ceramic", *(f"S{i}" for i in range(1, 9))}
    assert {("material", n) for n in expected_materials} <= names
    assert {("surface", n) for n in expected_surfaces} <= names
    dissertation = {("material", n) for n in expected_materials} | {("surface", n) for n in expected_surfaces}
    for preset in listed:
        assert preset["source"], preset  # every preset cites where its values come from
        if (preset["kind"], preset["name"]) in dissertation:
            assert preset["source"].startswith(("Table", "ch.")), preset
    assert {p["name"] for p in listed if p["kind"] == "contaminant"} >= {"dry", "water", "canola-oil"}


def test_preset_values_match_the_tables(capsys):
    listed = {(p["kind"], p["name"]): p for p in _json_of(capsys, ["presets", "--json"])}
    s5 = listed[("material", "S5")]["values"]
    assert s5["shear_moduli_mpa"] == [2.989, 2.327e-05, 0.4003, 0.0, 0.2885] and s5["tau1_s"] == 4450.38
    assert listed[("surface", "floor-medium")]["values"] == {"rz_um": 24.3, "delta_q_deg": 22.6, "tip_radius_um": 2.5}
    assert listed[("material", "hardness-low")]["values"]["gamma_per_s"] == 0.2


def test_operating_point_study_sums_mechanisms_and_inspects(tmp_path, capsys):
    study = tmp_path / "op.toml"
    study.write_text(TEMPLATE_STUDY.read_text().replace('name = "boundary-friction"\nmu_b = 0.08\n\n[[mechanisms]]\n', ""))
    output = tmp_path / "op.h5"
    assert main(["run", str(study), "-o", str(output), "--quiet"]) == 0
    assert str(output) in capsys.readouterr().out
    run = open_results(output).runs[0]
    # 200 kPa over 0.3 cm^2 = 6 N of adhesion on 250 N.
    assert np.isclose(run.scalar("friction_force_adhesion"), 200e3 * 0.3e-4)
    assert np.isclose(run.scalar("cof"), 6.0 / 250.0)
    summary = _json_of(capsys, ["inspect", str(output), "--json"])
    assert summary["problems"] == [] and summary["runs"][0]["scalars"]["cof"][1] == "1"


def test_same_config_twice_gives_identical_numbers(tmp_path):
    outputs = []
    for name in ("a.h5", "b.h5"):
        output = tmp_path / name
        assert main(["run", str(REPO_ROOT / "examples" / "materials" / "relaxation_and_modulus.toml"), "-o", str(output), "--quiet"]) == 0
        outputs.append(open_results(output))
    first, second = outputs
    assert [r.config_hash for r in first.runs] == [r.config_hash for r in second.runs]
    for a, b in zip(first.runs, second.runs):
        for name in a.series_data:
            np.testing.assert_array_equal(a.series(name)["value"], b.series(name)["value"])
        for name in a.fields:
            np.testing.assert_array_equal(a.field(name), b.field(name))
        assert a.scalars == b.scalars


def test_help_is_fast_and_needs_no_heavy_import():
    code = ("import sys, shoetrib.cli as c\n"
            "try:\n    c.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in ('h5py', 'warp', 'scipy', 'trimesh', 'meshio') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_every_subcommand_has_help():
    for command in ("run", "plugins", "presets", "inspect", "fit-material", "diagnose", "report", "bench"):
        result = subprocess.run([sys.executable, "-m", "shoetrib.cli", command, "--help"],
                                capture_output=True, text=True)
        assert result.returncode == 0 and "usage:" in result.stdout, command


def test_two_dask_workers_give_the_serial_numbers(tmp_path):
    from shoetrib.runner.study import run_study

    quickstart = REPO_ROOT / "examples" / "materials" / "relaxation_and_modulus.toml"
    serial = open_results(run_study(quickstart, output=tmp_path / "serial.h5").path)
    parallel = open_results(run_study(quickstart, output=tmp_path / "dask.h5", workers=2).path)
    assert [r.config_hash for r in serial.runs] == [r.config_hash for r in parallel.runs]
    for a, b in zip(serial.runs, parallel.runs):
        np.testing.assert_array_equal(a.series("apparent_shear_modulus")["value"],
                                      b.series("apparent_shear_modulus")["value"])
        assert a.scalars == b.scalars


def test_fit_material_writes_a_file_a_study_uses(tmp_path, capsys, shared_data):
    data = shared_data("viscoelastic/pyvisco_time_user_master.csv")
    material = tmp_path / "fitted.toml"
    report = _json_of(capsys, ["fit-material", str(data), "-o", str(material), "--json"])
    # Bound from the measured fit (6.1 % rms with the automatic term count): catches regressions.
    assert report["rms_log_error"] < 0.08 and 1 <= report["terms"] <= 8
    study = tmp_path / "study.toml"
    study.write_text('[study]\nkind = "material-point"\nname = "fitted"\n\n[material]\nfile = "fitted.toml"\n')
    assert main(["run", str(study), "-o", str(tmp_path / "fitted.h5"), "--quiet"]) == 0
    run = open_results(tmp_path / "fitted.h5").runs[0]
    assert run.config["material"]["_origin"]["file"].endswith("fitted.toml")
    g0 = sum(report["shear_moduli_mpa"]) + report["long_term_shear_modulus_mpa"]
    assert np.isclose(run.scalar("instantaneous_shear_modulus"), g0 * 1e6, rtol=1e-6)


def test_fit_material_bad_data_exits_2(tmp_path, capsys):
    data = tmp_path / "bad.csv"
    data.write_text("t [s], E_relax [MPa]\ns, MPa\n1.0, 5.0\n2.0, oops\n")
    assert main(["fit-material", str(data), "-o", str(tmp_path / "m.toml")]) == 2
    message = capsys.readouterr().err
    assert "bad.csv" in message and ":4" in message
    assert not (tmp_path / "m.toml").exists()


def test_inspect_refuses_a_file_that_is_not_a_shoetrib_result(tmp_path, capsys):
    import h5py

    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as handle:
        handle.attrs["format_version"] = "7.0.0"
    assert main(["inspect", str(foreign)]) == 2
    assert "format version" in capsys.readouterr().err
    (tmp_path / "text.h5").write_text("not hdf5")
    assert main(["inspect", str(tmp_path / "text.h5")]) == 2
