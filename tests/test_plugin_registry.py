"""Plugin discovery, name collisions, and the meta-test that every hookspec is documented and used."""

from __future__ import annotations

import inspect

import pytest

from shoetrib.foundation import hookspecs
from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.foundation.plugin_registry import HOOK_OF_KIND, PluginCollisionError, PluginRegistry, make_plugin_manager
from shoetrib.foundation.records import FrictionMechanismRecord, OperatingCondition, Parameter, PluginKind


class InTestMechanisms:
    """A plugin defined in the test, registered with entry points off."""

    @hookimpl
    def shoetrib_friction_mechanisms(self):
        return [FrictionMechanismRecord(
            name="in-test", description="constant force",
            parameters=(Parameter("force", "N", "the force", default=1.0, free=True),),
            factory=lambda force: force, depends_on=frozenset({OperatingCondition.SLIDING_SPEED}))]


class Duplicate(InTestMechanisms):
    pass


def test_builtins_register_through_entry_points():
    registry = PluginRegistry.default()
    names = {kind: registry.names(kind) for kind in PluginKind}
    assert "adhesion" in names[PluginKind.FRICTION_MECHANISM]
    assert {"material-point", "operating-point"} <= set(names[PluginKind.STUDY_KIND])
    adhesion = registry.registered(PluginKind.FRICTION_MECHANISM, "adhesion")
    assert adhesion.distribution == "shoetrib"
    assert adhesion.module == "shoetrib.plugins.mechanisms"


def test_entry_points_off_gives_only_in_test_plugins():
    registry = PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[InTestMechanisms()]))
    assert registry.names(PluginKind.FRICTION_MECHANISM) == ["in-test"]
    assert registry.names(PluginKind.MATERIAL_LAW) == []
    described = registry.registered(PluginKind.FRICTION_MECHANISM, "in-test").describe()
    assert described["depends_on"] == ["sliding_speed"]
    assert described["free_parameters"] == ["force"]
    assert described["parameters"][0]["key"] == "force_n"


def test_two_plugins_with_one_name_are_refused_naming_both():
    manager = make_plugin_manager(load_entry_points=False, plugins=[InTestMechanisms(), Duplicate()])
    with pytest.raises(PluginCollisionError) as error:
        PluginRegistry(manager)
    message = str(error.value)
    assert "'in-test'" in message and message.count("distribution") == 2
    assert "InTestMechanisms" in message and "Duplicate" in message


def test_collision_with_a_builtin_names_the_shoetrib_distribution():
    class Adhesion:
        @hookimpl
        def shoetrib_friction_mechanisms(self):
            return [FrictionMechanismRecord(name="adhesion", description="clash", factory=lambda: None)]

    with pytest.raises(PluginCollisionError, match="distribution 'shoetrib'"):
        PluginRegistry(make_plugin_manager(plugins=[Adhesion()]))


def test_wrong_record_type_is_a_developer_error():
    class Wrong:
        @hookimpl
        def shoetrib_material_laws(self):
            return [FrictionMechanismRecord(name="x", description="", factory=lambda: None)]

    with pytest.raises(TypeError, match="MaterialLawRecord"):
        PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[Wrong()]))


def test_every_hookspec_is_documented_prefixed_and_has_a_kind():
    specs = {name: fn for name, fn in inspect.getmembers(hookspecs, inspect.isfunction)
             if name.startswith("shoetrib_")}
    assert set(specs) == set(HOOK_OF_KIND.values())
    for name, function in specs.items():
        assert function.__doc__ and "collected" in function.__doc__, name


def test_every_hook_is_collected_from_an_in_test_plugin():
    from shoetrib.foundation.records import RECORD_TYPES

    class EveryKind:
        pass

    for kind, hook_name in HOOK_OF_KIND.items():
        record = RECORD_TYPES[kind](name=f"in-test-{kind.value}", description="", factory=lambda: None)
        setattr(EveryKind, hook_name, hookimpl(lambda self, record=record: [record]))
    registry = PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[EveryKind()]))
    for kind in PluginKind:
        assert [p.record.kind for p in registry.plugins(kind)] == [kind]
