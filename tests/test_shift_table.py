"""The tabulated shift law: measured log10 a_T, linear between its points, refused outside them; the
`master-curve` law's `shift_law = "table"`; and `fit-material --raw-sweeps`, which writes it by default."""

from __future__ import annotations

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.materials.shift_laws import TabulatedShift

TEMPERATURES_C = (-20.0, 0.0, 10.0, 40.0)
LOG10_FACTORS = (6.0, 2.0, 0.0, -3.0)


def test_table_reproduces_its_points_exactly_and_is_linear_between():
    law = TabulatedShift(TEMPERATURES_C, LOG10_FACTORS, 10.0)
    for t, s in zip(TEMPERATURES_C, LOG10_FACTORS):
        assert law.log10_shift(t) == s  # exact: the points are the law
    # between points, linear: the value at a quarter of a segment is a quarter of the way along it
    for (t0, s0), (t1, s1) in zip(zip(TEMPERATURES_C, LOG10_FACTORS), zip(TEMPERATURES_C[1:], LOG10_FACTORS[1:])):
        for fraction in (0.25, 0.5, 0.9):
            assert law.log10_shift(t0 + fraction * (t1 - t0)) == pytest.approx(s0 + fraction * (s1 - s0), abs=1e-12)
    assert law.describe() == {"shift_law": "table", "shift_temperatures_c": list(TEMPERATURES_C),
                              "shift_log10_factors": list(LOG10_FACTORS), "reference_temperature_c": 10.0}


def test_table_is_zeroed_at_its_reference():
    """The values are relative: a reference between the points makes the law 0 there, differences kept."""
    law = TabulatedShift(TEMPERATURES_C, LOG10_FACTORS, 5.0)
    assert law.log10_shift(5.0) == 0.0
    assert law.log10_shift(-20.0) - law.log10_shift(40.0) == pytest.approx(9.0, abs=1e-12)
    assert law.log10_shift(0.0) == pytest.approx(1.0, abs=1e-12)  # 2 - interp(5 C) = 2 - 1


def test_table_refuses_temperatures_outside_its_range():
    law = TabulatedShift(TEMPERATURES_C, LOG10_FACTORS, 10.0)
    for outside in (-20.001, 40.5, -100.0):
        with pytest.raises(InputError) as caught:
            law.log10_shift(outside)
        assert caught.value.key == "temperature_c" and caught.value.valid == "-20 to 40 C for this material"


@pytest.mark.parametrize("temperatures, factors, reference, key, words", [
    ((0.0, 10.0, 20.0), (1.0, 1.0, -1.0), 10.0, "shift_log10_factors", "not strictly decreasing"),
    ((0.0, 10.0, 20.0), (1.0, 0.0, 0.5), 10.0, "shift_log10_factors", "not strictly decreasing"),
    ((0.0, 20.0, 10.0), (1.0, 0.0, -1.0), 10.0, "shift_temperatures_c", "not strictly increasing"),
    ((0.0, 10.0), (1.0, 0.0, -1.0), 10.0, "shift_log10_factors", "one log10 shift factor per temperature"),
    ((10.0,), (0.0,), 10.0, "shift_temperatures_c", "two points or more"),
    ((0.0, 10.0, 20.0), (1.0, 0.0, -1.0), 25.0, "reference_temperature_c", "outside the shift table"),
])
def test_table_refuses_bad_tables(temperatures, factors, reference, key, words):
    with pytest.raises(InputError) as caught:
        TabulatedShift(temperatures, factors, reference)
    assert caught.value.key == key and words in caught.value.message


def test_master_curve_law_shifts_its_times_by_the_table():
    """Every relaxation time moves by the table's a_T; the Persson contact modulus takes the same shift."""
    from shoetrib.plugins.materials.master_curve import make_master_curve
    from shoetrib.plugins.mechanisms.persson_theory import contact_modulus

    law = make_master_curve(shear_moduli=[1e6, 2e6, 3e6], relaxation_times=[1.0, 1e-3, 1e-6],
                            long_term_shear_modulus=1e6, shift_law="table", reference_temperature=10.0,
                            shift_temperatures=list(TEMPERATURES_C), shift_log10_factors=list(LOG10_FACTORS))
    assert law.temperature_c == 10.0 and law.log10_shift == 0.0
    cold = law.at_temperature(-10.0)  # halfway from 0 C (2) to -20 C (6): log10 a_T = 4
    np.testing.assert_allclose(cold.relaxation_times_s, law.relaxation_times_s * 1e4, rtol=1e-12)
    np.testing.assert_allclose(cold.reference_relaxation_times_s, law.relaxation_times_s, rtol=1e-12)
    omega = np.geomspace(1e-2, 1e6, 9)
    # G*(w, T) = G*(a_T w, T_ref): E* at -10 C is E* at 10 C at 1e4 times the frequency
    np.testing.assert_allclose(contact_modulus(law, temperature_c=-10.0)(omega), contact_modulus(law)(1e4 * omega),
                               rtol=1e-10)
    with pytest.raises(InputError):
        law.at_temperature(45.0)


def _measured_shifts(shared_data):
    from shoetrib.materials.temperature_shift_fit import read_raw_sweeps, shift_sweeps

    result = shift_sweeps(read_raw_sweeps(shared_data("viscoelastic/pyvisco_freq_user_raw.csv")), 3.0)
    return result


def _read_material(path):
    """The material file as a study reads it ([material] file = ...)."""
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table

    registry = PluginRegistry.default()
    spec = registry.get(PluginKind.STUDY_KIND, "material-point").schema["material"]
    resolved = resolve_plugin_table(spec, {"file": path.name}, "material", registry, base_dir=path.parent)
    return build_plugin(registry, spec.kind, spec.selector, resolved, where="material")


def test_raw_sweep_material_shifts_by_exactly_the_measured_shifts(tmp_path, capsys, shared_data):
    """pyvisco sweeps (reference 3 C): the material `fit-material --raw-sweeps` writes moves its relaxation
    times by exactly the measured shift at each sweep temperature (tolerance 1e-9 decades: rounding only),
    where the WLF fit through the same shifts misses them by up to 1.55 decades (measured; 1.3 from -5 C up)."""
    from shoetrib.cli import main

    data = shared_data("viscoelastic/pyvisco_freq_user_raw.csv")
    table_file, wlf_file = tmp_path / "table.toml", tmp_path / "wlf.toml"
    assert main(["fit-material", str(data), "--raw-sweeps", "--reference-temperature-c", "3",
                 "-o", str(table_file)]) == 0
    printed = capsys.readouterr().out
    assert "shift law written: the measured table" in printed and "misses the measured shifts by up to" in printed
    assert main(["fit-material", str(data), "--raw-sweeps", "--reference-temperature-c", "3", "--shift-law", "wlf",
                 "-o", str(wlf_file)]) == 0
    capsys.readouterr()
    result = _measured_shifts(shared_data)
    table, wlf = _read_material(table_file), _read_material(wlf_file)
    assert table.shift_law.name == "table" and wlf.shift_law.name == "wlf"
    assert wlf.shift_law.reference_temperature_c == 3.0  # the WLF file as before
    # the table's reference: the sweep placed unshifted (measured 2.51 C, nominally 3 C)
    assert table.temperature_c == pytest.approx(2.509449, abs=1e-6)
    # the same fitted series in both files: only the shift law differs
    np.testing.assert_allclose(table.relaxation_times_s, wlf.relaxation_times_s, rtol=1e-8)
    table_errors, wlf_errors = [], []
    for t, measured in zip(result.temperatures_c, result.log10_shifts):
        table_errors.append(np.log10(table.at_temperature(t).relaxation_times_s / table.relaxation_times_s)
                            - measured)
        wlf_errors.append(np.log10(wlf.at_temperature(t).relaxation_times_s / wlf.relaxation_times_s) - measured)
    table_worst, wlf_worst = float(np.abs(table_errors).max()), float(np.abs(wlf_errors).max())
    print(f"shift error at the measured sweep temperatures: table {table_worst:.2e} decades, "
          f"WLF {wlf_worst:.2f} decades")
    assert table_worst < 1e-9
    assert wlf_worst > 1.0  # the set's log a_T(T) is not WLF-shaped: why the table is the default
    with pytest.raises(InputError) as caught:
        table.at_temperature(-60.0)
    assert "-49.9094 to 99.9852 C" in caught.value.valid


BAD_TABLES = [
    ("shift_temperatures_c = [0.0, 10.0]\nshift_log10_factors = [1.0, 0.0, -1.0]\n", "shift_log10_factors",
     "one log10 shift factor per temperature"),
    ("shift_temperatures_c = [10.0]\nshift_log10_factors = [0.0]\n", "shift_temperatures_c", "two points or more"),
    ("shift_temperatures_c = [0.0, 10.0, 30.0]\nshift_log10_factors = [1.0, 0.0, 0.2]\n", "shift_log10_factors",
     "not strictly decreasing"),
    ("shift_temperatures_c = [0.0, 10.0, 15.0]\nshift_log10_factors = [1.0, 0.0, -1.0]\n", "reference_temperature_c",
     "outside the shift table"),
    ("shift_temperatures_c = [0.0, 900.0]\nshift_log10_factors = [1.0, -1.0]\n", "shift_temperatures_c",
     "out of range"),
    ("", "shift_temperatures_c", "needs shift_temperatures_c and shift_log10_factors"),
]


@pytest.mark.parametrize("table, key, words", BAD_TABLES)
def test_bad_shift_table_exits_2_before_any_compute(tmp_path, capsys, table, key, words):
    from shoetrib.cli import main

    material = ('[material]\nlaw = "master-curve"\nshear_moduli_mpa = [1.0, 1.0]\nrelaxation_times_s = [1.0, 0.01]\n'
                'shift_law = "table"\nreference_temperature_c = 20.0\n' + table)
    (tmp_path / "m.toml").write_text(material)
    study = tmp_path / "study.toml"
    study.write_text('[study]\nkind = "material-point"\nname = "t"\n\n[material]\nfile = "m.toml"\n'
                     '[relaxation]\nhold_s = 1.0\nstep_count = 200\n')
    assert main(["run", str(study), "-o", str(tmp_path / "t.h5"), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert f"material.{key}" in error and words in error and "valid:" in error
    assert not (tmp_path / "t.h5").exists()


def test_table_given_without_shift_law_table_exits_2(tmp_path, capsys):
    from shoetrib.cli import main

    (tmp_path / "m.toml").write_text('[material]\nlaw = "master-curve"\nshear_moduli_mpa = [1.0]\n'
                                     'relaxation_times_s = [1.0]\nwlf_c1 = 8.86\nwlf_c2_k = 101.6\n'
                                     'shift_temperatures_c = [0.0, 30.0]\nshift_log10_factors = [1.0, -1.0]\n')
    study = tmp_path / "study.toml"
    study.write_text('[study]\nkind = "material-point"\nname = "t"\n\n[material]\nfile = "m.toml"\n'
                     '[relaxation]\nhold_s = 1.0\nstep_count = 200\n')
    assert main(["run", str(study), "-o", str(tmp_path / "t.h5"), "--quiet"]) == 2
    assert "material.shift_law" in capsys.readouterr().err


def test_fit_material_table_needs_raw_sweeps(tmp_path, capsys, shared_data):
    from shoetrib.cli import main

    data = shared_data("viscoelastic/tread_like_dma_master.txt")
    assert main(["fit-material", str(data), "--broadband", "--wlf", "7.72", "116.6", "--shift-law", "table",
                 "-o", str(tmp_path / "m.toml")]) == 2
    error = capsys.readouterr().err
    assert "--shift-law" in error and "no measured shifts" in error
    assert not (tmp_path / "m.toml").exists()


def test_fit_material_refuses_a_table_of_non_monotone_measured_shifts(tmp_path, capsys):
    """Sweeps whose measured shifts rise with temperature (10 C -> 20 C) make no shift law: exit 2, nothing
    written, the error naming the entry and pointing to --shift-law wlf."""
    from shoetrib.cli import main

    frequency_hz = np.geomspace(0.1, 100.0, 10)

    def storage_mpa(f):
        x = np.sqrt(f / 1e3)
        return 10.0 + 1000.0 * x / (1.0 + x)

    rows = ["f,E_stor,E_loss,T,Set", "Hz, MPa, MPa, C, -"]
    for sweep, (temperature, log10_shift) in enumerate([(0.0, 1.0), (10.0, 0.0), (20.0, 1.0)]):
        rows += [f"{f:g},{storage_mpa(f * 10 ** log10_shift):.6g},{0.2 * storage_mpa(f * 10 ** log10_shift):.6g},"
                 f"{temperature},{sweep}" for f in frequency_hz]
    data = tmp_path / "rising.csv"
    data.write_text("\n".join(rows) + "\n")
    assert main(["fit-material", str(data), "--raw-sweeps", "--reference-temperature-c", "10",
                 "-o", str(tmp_path / "m.toml")]) == 2
    error = capsys.readouterr().err
    assert "rising.csv" in error and "not strictly decreasing" in error and "--shift-law wlf" in error
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rising.csv"]


@pytest.mark.parametrize("kind_tables, key", [
    ('[study]\nkind = "heel-contact"\nname = "t"\n\n[geometry]\nsource = "parametric-heel"\n\n[material]\nfile = "m.toml"\n\n[loading]\ntemperature_c = 60.0\n',
     "loading.temperature_c"),
    ('[study]\nkind = "heel-contact"\nname = "t"\n\n[geometry]\nsource = "parametric-heel"\n\n[material]\nfile = "m.toml"\n\n[loading]\n\n[sweep]\n'
     '"loading.temperature_c" = [0.0, 45.0]\n', "loading.temperature_c"),
])
def test_a_study_temperature_outside_the_materials_shift_table_is_refused_before_any_compute(
        tmp_path, capsys, kind_tables, key):
    """Validation builds each run's material and takes it to the run's temperature, so a temperature the
    shift law cannot take exits 2 before any run computes (here the table covers -20 to 40 C; a swept
    temperature that leaves it is caught too), naming the run's key and the table's range."""
    from shoetrib.cli import main

    (tmp_path / "m.toml").write_text(
        '[material]\nlaw = "master-curve"\nshear_moduli_mpa = [1.0, 1.0]\nrelaxation_times_s = [1.0, 0.01]\n'
        'long_term_shear_modulus_mpa = 1.0\nshift_law = "table"\nreference_temperature_c = 10.0\n'
        'shift_temperatures_c = [-20.0, 10.0, 40.0]\nshift_log10_factors = [3.0, 0.0, -2.0]\n')
    study = tmp_path / "study.toml"
    study.write_text(kind_tables)
    assert main(["run", str(study), "-o", str(tmp_path / "t.h5"), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert key in error and "-20 to 40 C" in error
    assert not (tmp_path / "t.h5").exists()
