"""Every example runs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_quickstart_script_prints_the_breakdown_and_reuses_its_cache_the_second_time(tmp_path):
    """The README's whole-shoe quickstart, as the Python script runs it (the CLI runs the same study)."""
    output = tmp_path / "q.h5"
    printed = []
    for _ in range(2):
        result = subprocess.run([sys.executable, str(EXAMPLES / "quickstart.py"), str(output)],
                                capture_output=True, text=True, cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        printed.append(result.stdout)
    for name in ("hysteresis", "adhesion", "hydrodynamic-wedge"):
        assert name in printed[0]
    assert "micro sweep from the cache: False" in printed[0] and "micro sweep from the cache: True" in printed[1]
    cof = [line for line in printed[0].splitlines() if line.startswith("COF ")]
    assert cof and cof == [line for line in printed[1].splitlines() if line.startswith("COF ")]
    assert (tmp_path / "q-report" / "index.html").exists()


def test_dissertation_findings_script_quick(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location("findings", EXAMPLES / "micro" / "dissertation_findings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    findings = module.main(["--quick", "--output", str(tmp_path)])
    assert set(findings["floor_roughness"]) == {"floor-low", "floor-medium", "floor-high"}
    assert set(findings["speed"]) == {"0.1", "1.0"}
    assert len(findings["pressure_sweep"]["pressure_kpa"]) + len(findings.get("failed_runs", [])) >= 2


def _study_files():
    return sorted(p for p in EXAMPLES.rglob("*.toml") if p.name != "pyproject.toml"
                  and "[study]" in p.read_text())


def test_every_example_study_validates(shared_data, plugin_template):
    """Each example study resolves completely (plugins built, every value checked); the heavy ones are
    run, smaller, by the study-kind tests."""
    import pytest

    from shoetrib.inputs.config import load_study
    from shoetrib.foundation.plugin_registry import PluginRegistry

    registry = PluginRegistry.default()
    files = _study_files()
    assert len(files) >= 5
    for path in files:
        if "shared/data" in path.read_text():
            try:
                shared_data("shoe_geometry/odedstein_boot.obj")
            except pytest.skip.Exception:
                continue
        study = load_study(path, registry)
        assert study.runs, path


def test_heel_mesh_convergence_script_coarse():
    import importlib.util

    spec = importlib.util.spec_from_file_location("convergence", EXAMPLES / "macro" / "heel_mesh_convergence.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.main(["--sizes-mm", "8,6"])
    assert len(rows) == 3 and all(row["force_balance_error"] < 0.01 for row in rows[:2])


def _example_module(path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_hysteresis_convergence_cases_start_at_the_resolution_checks_element():
    """The convergence table's level 0 is the largest element the resolution check accepts (vinyl's 2.5 um tips
    give 0.485 um, 5 elements per 2.43 um arc), and its case config is a study that resolves."""
    from shoetrib.inputs.config import resolve_study
    from shoetrib.foundation.plugin_registry import PluginRegistry

    module = _example_module(EXAMPLES / "micro" / "hysteresis_convergence.py")
    element = module.largest_resolving_element_um("vinyl", [300.0])
    assert 0.4 < element < 0.5
    period = module.sawtooth_period_um("vinyl")
    config = module.case_config("vinyl", 0.1, [300.0], 0.98 * element, period)
    assert len(resolve_study(config, PluginRegistry.default()).runs) == 1


def test_persson_against_fe_runs_one_point(tmp_path):
    """One point of the Persson-against-FE table on a coarse mesh: both sides positive, the FE run physical."""
    module = _example_module(EXAMPLES / "mechanisms" / "persson_against_fe.py")
    row, = module.main(["--quick", "--element-um", "4", "--output", str(tmp_path)])
    assert row["fe_cof"] > 0.0 and row["persson_mu"] > 0.0
    assert row["fe_non_material_share"] < 0.05 and not row["fe_floor_filtered"]
