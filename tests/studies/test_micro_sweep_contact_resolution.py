"""The micro sweep stores how well each run's mesh resolved its contact and says so in its printed line
when it did not (shoetrib.studies.micro_sweep.headline); a resolved run, and a run stored before the
check existed, print no note."""

from __future__ import annotations

import copy
import dataclasses

import pytest

from shoetrib.results.reader import open_results
from shoetrib.results.validate import validate
from shoetrib.runner.study import run_study
from shoetrib.studies.micro_sweep import MICRO_SWEEP_STUDY
from test_study_kinds import MICRO

CONTACT_OUTPUTS = ("contact_elements_per_half_width_min", "contact_elements_per_half_width_mean",
                   "contact_patches_mean", "contact_resolved")


@pytest.fixture(scope="module")
def coarse_run(tmp_path_factory):
    """The sharp-tip sweep of test_study_kinds at one pressure: 60 um elements, about 3 per contact half-width."""
    config = copy.deepcopy(MICRO)
    config["loading"]["pressures_kpa"] = [100.0]
    path = run_study(config, output=tmp_path_factory.mktemp("contact") / "micro.h5").path
    assert validate(path) == []
    return open_results(path).runs[0]


def test_an_under_resolved_contact_is_stored_and_printed_with_its_number(coarse_run):
    run = coarse_run
    print(MICRO_SWEEP_STUDY.headline(run))
    assert all(run.scalars[name][1] == "1" for name in CONTACT_OUTPUTS)
    mean = run.scalar("contact_elements_per_half_width_mean")
    assert 0.0 < run.scalar("contact_elements_per_half_width_min") <= mean < 5.0
    assert run.scalar("contact_patches_mean") >= 1.0
    assert run.scalar("contact_resolved") == 0.0
    assert f"contact {mean:.1f} elements per half-width (< 5: A_c not converged)" in MICRO_SWEEP_STUDY.headline(run)


def test_a_resolved_contact_and_a_run_stored_before_the_check_print_no_note(coarse_run):
    resolved = dict(coarse_run.scalars, contact_resolved=(1.0, "1"), contact_elements_per_half_width_mean=(7.0, "1"))
    older = {name: value for name, value in coarse_run.scalars.items() if name not in CONTACT_OUTPUTS}
    for scalars in (resolved, older):
        line = MICRO_SWEEP_STUDY.headline(dataclasses.replace(coarse_run, scalars=scalars))
        assert "elements per half-width" not in line
        assert line.startswith("100 kPa: COF_hyst")
