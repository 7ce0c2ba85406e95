"""bench --micro's resolved case is the quickstart's own micro sweep, and its reference drops only the
mass scaling (so the speed-up and the COF change it reports compare like with like)."""

from __future__ import annotations

from shoetrib.bench.micro import RESOLVED_SWEEP_PRESSURES_KPA, resolved_run_config
from shoetrib.inputs.config import resolve_study
from shoetrib.foundation.plugin_registry import PluginRegistry


def test_resolved_bench_run_is_the_quickstarts_micro_sweep():
    scaled = resolved_run_config([300.0])
    physical = resolved_run_config([300.0], physical_masses=True)
    assert scaled["solver"]["mass_scaling_mach"] > 0.0
    assert "mass_scaling_mach" not in physical.get("solver", {})
    assert {k: v for k, v in scaled.items() if k != "solver"} == {k: v for k, v in physical.items() if k != "solver"}
    assert scaled["loading"]["pressures_kpa"] == [300.0]
    assert scaled["material"]["law"] == "prony-with-branch"  # the quickstart's broadband S3 preset, resolved
    sweep = resolve_study(resolved_run_config(RESOLVED_SWEEP_PRESSURES_KPA), PluginRegistry.default())
    assert len(sweep.runs) == 10
