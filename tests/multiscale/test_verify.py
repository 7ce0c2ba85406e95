"""`shoetrib run STUDY --verify`: refused before any compute for a study that is not a whole-shoe one."""

from __future__ import annotations

from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_verify_refuses_a_study_that_is_not_whole_shoe_before_any_compute(tmp_path, capsys):
    from shoetrib.cli import main

    output = tmp_path / "material.h5"
    code = main(["run", str(EXAMPLES / "materials" / "relaxation_and_modulus.toml"), "-o", str(output), "--verify",
                 "--quiet"])
    assert code == 2
    error = capsys.readouterr().err
    assert "--verify" in error and "study.kind" in error and "shoe-cof" in error
    assert not output.exists()


def test_verify_results_refuses_a_results_file_of_another_kind(tmp_path):
    import pytest

    from shoetrib.foundation.errors import InputError
    from shoetrib.studies.verify import verify_results
    from shoetrib.runner.study import run_study

    path = run_study(EXAMPLES / "materials" / "relaxation_and_modulus.toml", output=tmp_path / "m.h5").path
    with pytest.raises(InputError, match="whole-shoe"):
        verify_results(path)
