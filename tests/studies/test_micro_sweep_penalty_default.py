"""The micro sweep's penalty scale: left out, each model takes its own default (1 in 2-D, the contact
rule's in 3-D), so a 3-D sweep from TOML runs at the scale its comparison with boundary elements chose."""

from __future__ import annotations

from shoetrib.micro import SolverOptions
from shoetrib.solid3d.options import Solid3DOptions


def _resolved_solver(solver: dict):
    from shoetrib.inputs.config import resolve_study
    from shoetrib.foundation.plugin_registry import PluginRegistry

    study = {"study": {"kind": "micro-sweep", "name": "penalty"}, "material": {"preset": "rubber"},
             "shoe_surface": {"preset": "shoe-rubber", "allow_unresolved": True},
             "floor_surface": {"preset": "floor-medium", "allow_unresolved": True},
             "loading": {"pressures_kpa": [160.0]}, "solver": solver}
    run, = resolve_study(study, PluginRegistry.default()).runs
    return run


def test_an_unset_penalty_scale_leaves_each_model_its_default():
    from shoetrib.studies.micro_sweep import solver_options

    run = _resolved_solver({})
    assert run["solver"]["contact_penalty_scale"] is None
    assert solver_options(run).contact_penalty_scale == SolverOptions().contact_penalty_scale == 1.0
    facet_3d = Solid3DOptions(contact_penalty_scale=run["solver"]["contact_penalty_scale"], contact_rule="facet")
    nodes_3d = Solid3DOptions(contact_penalty_scale=run["solver"]["contact_penalty_scale"], contact_rule="nodes")
    assert facet_3d.penalty_scale(True) == 5.0 and nodes_3d.penalty_scale(False) == 1.0


def test_a_given_penalty_scale_reaches_the_2d_options():
    from shoetrib.studies.micro_sweep import solver_options

    assert solver_options(_resolved_solver({"contact_penalty_scale": 2.5})).contact_penalty_scale == 2.5
