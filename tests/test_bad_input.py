"""Bad input is refused before any compute: a clear message naming file, key, value and range, exit 2,
and no results file written."""

from __future__ import annotations

from pathlib import Path

import pytest

from shoetrib.cli import main

VALID = """
[study]
kind = "operating-point"
name = "bad-input"

[conditions]
normal_force_n = 250.0
speed_m_s = 0.3
nominal_contact_area_cm2 = 6.0
real_contact_area_cm2 = 0.3

[[mechanisms]]
name = "adhesion"
sigma_s_kpa = 50.0
"""

MATERIAL_STUDY = """
[study]
kind = "material-point"
name = "bad-material"

[material]
{material}
"""

# (case id, study text, words the message must contain)
CASES = [
    ("unknown-key", VALID.replace("speed_m_s", "sped_m_s"), ["conditions.sped_m_s", "did you mean 'speed_m_s'"]),
    ("wrong-unit", VALID.replace("normal_force_n = 250.0", "normal_force_kn = 0.25"),
     ["conditions.normal_force_kn", "unit", "normal_force_n"]),
    ("nan", VALID.replace("speed_m_s = 0.3", "speed_m_s = nan"), ["conditions.speed_m_s", "finite", "0 to 10"]),
    ("out-of-range", VALID.replace("speed_m_s = 0.3", "speed_m_s = 0.3\nangle_deg = 95.0"),
     ["conditions.angle_deg", "out of range", "95", ">= 0 and < 90"]),
    ("string-for-number", VALID.replace("250.0", '"heavy"'), ["conditions.normal_force_n", "expected a number"]),
    ("missing-key", VALID.replace("nominal_contact_area_cm2 = 6.0", ""),
     ["conditions.nominal_contact_area_cm2", "missing"]),
    ("unknown-study-kind", VALID.replace('"operating-point"', '"operating-pont"'),
     ["study.kind", "did you mean 'operating-point'"]),
    ("unknown-mechanism", VALID.replace('name = "adhesion"', 'name = "adhesoin"'),
     ["mechanisms[0].name", "did you mean 'adhesion'"]),
    ("negative-parameter", VALID.replace("sigma_s_kpa = 50.0", "sigma_s_kpa = -5.0"),
     ["mechanisms[0].sigma_s_kpa", "out of range", "0 to 100000"]),
    ("area-inconsistent", VALID.replace("real_contact_area_cm2 = 0.3", "real_contact_area_cm2 = 9.0"),
     ["conditions.real_contact_area_cm2", "exceeds"]),
    ("empty-sweep-list", VALID + '\n[sweep]\n"conditions.speed_m_s" = []\n', ["sweep.conditions.speed_m_s", "non-empty"]),
    ("no-mechanisms", VALID.split("[[mechanisms]]")[0], ["mechanisms", "missing"]),
    ("unknown-table", VALID + "\n[floor]\nrz_um = 3.0\n", ["floor", "unknown key"]),
    ("bad-toml", VALID.replace("[conditions]", "[conditions"), ["not valid TOML"]),
    ("missing-preset", MATERIAL_STUDY.format(material='preset = "neolyte"'),
     ["material.preset", "neolyte", "did you mean 'neolite'"]),
    ("unknown-material-law", MATERIAL_STUDY.format(material='law = "maxwel"'), ["material.law", "maxwel"]),
    ("negative-modulus", MATERIAL_STUDY.format(material='law = "elastic"\nyoungs_modulus_mpa = -5.0'),
     ["material.youngs_modulus_mpa", "-5.0"]),
    ("poisson-out-of-range", MATERIAL_STUDY.format(material='preset = "rubber"\npoisson_ratio = 0.5'),
     ["material.poisson_ratio", "0.5"]),
    ("prony-two-time-definitions", MATERIAL_STUDY.format(
        material='law = "prony"\nshear_moduli_mpa = [1.0]\ntau1_s = 1.0\nrelaxation_times_s = [1.0]'),
     ["material", "tau1_s"]),
    ("sls-inconsistent", MATERIAL_STUDY.format(
        material='law = "standard-linear-solid"\ng0_mpa = 1.0\nginf_mpa = 2.0\ngamma_per_s = 0.1'),
     ["material.", "ginf_mpa"]),
    ("empty-modulus-list", MATERIAL_STUDY.format(material='law = "prony"\nshear_moduli_mpa = []\ntau1_s = 1.0'),
     ["material.shear_moduli_mpa", "empty"]),
    ("hardness-out-of-range", MATERIAL_STUDY.format(material='law = "shore-a"\nhardness_shore_a = 120.0'),
     ["material.hardness_shore_a", "120"]),
    ("missing-material-file", MATERIAL_STUDY.format(material='file = "absent.toml"'), ["material.file", "not found"]),
]


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "study.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("case,text,words", CASES, ids=[c[0] for c in CASES])
def test_bad_study_exits_2_with_clear_message_and_writes_nothing(tmp_path, capsys, case, text, words):
    study = _write(tmp_path, text)
    output = tmp_path / "out.h5"
    code = main(["run", str(study), "-o", str(output), "--quiet"])
    message = capsys.readouterr().err
    assert code == 2, message
    assert str(study) in message, message
    for word in words:
        assert word in message, f"{word!r} not in {message!r}"
    assert not output.exists()
    assert list(tmp_path.iterdir()) == [study]


def test_missing_study_file(tmp_path, capsys):
    assert main(["run", str(tmp_path / "absent.toml"), "-o", str(tmp_path / "o.h5")]) == 2
    assert "file not found" in capsys.readouterr().err
    assert not (tmp_path / "o.h5").exists()


def test_unknown_device(tmp_path, capsys):
    study = _write(tmp_path, VALID)
    assert main(["run", str(study), "-o", str(tmp_path / "o.h5"), "--device", "tpu"]) == 2
    assert "--device" in capsys.readouterr().err
    assert not (tmp_path / "o.h5").exists()


def test_existing_output_needs_resume_or_overwrite(tmp_path, capsys):
    study = _write(tmp_path, VALID)
    output = tmp_path / "o.h5"
    assert main(["run", str(study), "-o", str(output), "--quiet"]) == 0
    before = output.read_bytes()
    assert main(["run", str(study), "-o", str(output), "--quiet"]) == 2
    assert "--resume" in capsys.readouterr().err
    assert output.read_bytes() == before
    assert main(["run", str(study), "-o", str(output), "--quiet", "--overwrite"]) == 0
