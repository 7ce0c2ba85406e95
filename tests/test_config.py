"""Config resolution: hashing, sweeps, presets with overrides, units of plugin parameters."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, strategies as st

from shoetrib.inputs.config import NUMBER, check_value, config_hash, resolve_study, si_arguments
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import PluginKind, PresetKind

REGISTRY = PluginRegistry.default()

scalars = st.one_of(st.integers(-5, 5), st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=5))
configs = st.dictionaries(st.text(min_size=1, max_size=6), st.one_of(scalars, st.lists(scalars, max_size=3)),
                          max_size=6)


@given(configs)
def test_hash_ignores_key_order(config):
    reordered = dict(reversed(list(config.items())))
    assert config_hash(config) == config_hash(reordered)


@given(st.floats(allow_nan=False, allow_infinity=False), st.floats(0, 10), st.floats(0, 10))
def test_bounds_are_inclusive_and_enforced(value, lo, width):
    hi = lo + width
    if lo <= value <= hi:
        assert check_value(value, key="k", type_=NUMBER, bounds=(lo, hi)) == value
    else:
        with pytest.raises(InputError, match="out of range"):
            check_value(value, key="k", type_=NUMBER, bounds=(lo, hi))


def _material_study(material: dict, **extra) -> dict:
    return {"study": {"kind": "material-point", "name": "t"}, "material": material, **extra}


def test_preset_values_can_be_overridden_and_are_traced():
    study = resolve_study(_material_study({"preset": "rubber", "poisson_ratio": 0.49}), REGISTRY)
    material = study.runs[0]["material"]
    assert material["law"] == "prony" and material["poisson_ratio"] == 0.49
    assert material["tau1_s"] == 3546.1
    source = REGISTRY.get(PluginKind.PRESET, "rubber", preset_kind=PresetKind.MATERIAL).source
    assert material["_origin"] == {"preset": "rubber", "source": source} and source.startswith("Table 3-2")


def test_parameters_reach_the_factory_in_si():
    study = resolve_study(_material_study({"law": "elastic", "youngs_modulus_mpa": 5.0}), REGISTRY)
    record = REGISTRY.get(PluginKind.MATERIAL_LAW, "elastic")
    arguments = si_arguments(record, study.runs[0]["material"])
    assert math.isclose(arguments["youngs_modulus"], 5e6)


def test_sweep_is_a_cartesian_product_with_distinct_hashes():
    study = resolve_study(_material_study({"preset": "neolite"}, sweep={
        "material.preset": ["neolite", "rubber"], "relaxation.hold_s": [10.0, 20.0, 30.0]}), REGISTRY)
    assert len(study.runs) == 6
    assert len({config_hash(run) for run in study.runs}) == 6
    assert study.runs[-1]["sweep"] == {"material.preset": "rubber", "relaxation.hold_s": 30.0}
    assert study.runs[-1]["relaxation"]["hold_s"] == 30.0


def test_linked_sweep_keys_take_their_values_together():
    study = resolve_study(_material_study({"preset": "neolite"}, sweep={
        "relaxation.hold_s+frequency.frequency_max_hz": [10.0, 20.0], "material.preset": ["neolite", "rubber"]}),
        REGISTRY)
    assert len(study.runs) == 4
    for run in study.runs:
        assert run["relaxation"]["hold_s"] == run["frequency"]["frequency_max_hz"]
        assert run["sweep"]["relaxation.hold_s"] == run["relaxation"]["hold_s"]


def test_a_bad_value_anywhere_in_a_sweep_is_found_before_any_run():
    with pytest.raises(InputError, match="relaxation.hold_s"):
        resolve_study(_material_study({"preset": "neolite"}, sweep={"relaxation.hold_s": [10.0, -1.0]}), REGISTRY)
