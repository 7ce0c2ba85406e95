"""Build a plugin manager and collect every plugin's records, refusing two with one name.

There is no module-level manager: `make_plugin_manager()` builds a fresh one, the study owns the
resulting `PluginRegistry` and passes it down, and tests build their own with entry points off.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Any, Iterable

import pluggy

from shoetrib.foundation import hookspecs
from shoetrib.foundation.errors import InputError, ShoetribError
from shoetrib.foundation.records import RECORD_TYPES, PluginKind, PluginRecord, PresetRecord

# One registration hook per plugin kind.
HOOK_OF_KIND: dict[PluginKind, str] = {
    PluginKind.MATERIAL_LAW: "shoetrib_material_laws",
    PluginKind.FRICTION_MECHANISM: "shoetrib_friction_mechanisms",
    PluginKind.WEAR_LAW: "shoetrib_wear_laws",
    PluginKind.SURFACE: "shoetrib_surfaces",
    PluginKind.GEOMETRY_SOURCE: "shoetrib_geometry_sources",
    PluginKind.STUDY_KIND: "shoetrib_study_kinds",
    PluginKind.PRESET: "shoetrib_presets",
}


class PluginCollisionError(ShoetribError):
    """Two plugins registered one name for one kind; the message names both distributions."""


@dataclass(frozen=True)
class RegisteredPlugin:
    """A record together with where it came from."""

    record: PluginRecord
    distribution: str
    version: str
    module: str

    def describe(self) -> dict[str, Any]:
        described = {
            "name": self.record.name,
            "kind": self.record.kind.value,
            "version": self.version,
            "distribution": self.distribution,
            "module": self.module,
            "description": self.record.description,
            "parameters": [p.describe() for p in self.record.parameters],
        }
        depends_on = getattr(self.record, "depends_on", None)
        if depends_on is not None:
            described["depends_on"] = sorted(c.value for c in depends_on)
            described["free_parameters"] = [p.name for p in self.record.parameters if p.free]
        outputs = getattr(self.record, "outputs", None)
        if outputs:  # a study kind's declared outputs (shoetrib.results.declared.DeclaredOutput)
            described["outputs"] = [output.describe() for output in outputs]
        if isinstance(self.record, PresetRecord):
            described.update(preset_kind=self.record.preset_kind.value, target=self.record.target,
                             source=self.record.source, values=self.record.values)
        return described


def make_plugin_manager(*, load_entry_points: bool = True,
                        plugins: Iterable[object] = ()) -> pluggy.PluginManager:
    """A fresh manager with the hookspecs, entry-point plugins (unless off) and `plugins` given."""
    manager = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    manager.add_hookspecs(hookspecs)
    if load_entry_points:
        manager.load_setuptools_entrypoints(hookspecs.PROJECT_NAME)
    for plugin in plugins:
        manager.register(plugin)
    return manager


def _origin(manager: pluggy.PluginManager, plugin: object) -> tuple[str, str]:
    for registered, dist in manager.list_plugin_distinfo():
        if registered is plugin:
            return dist.project_name, dist.version
    name = getattr(plugin, "__name__", type(plugin).__name__)
    return f"<registered in process: {name}>", str(getattr(plugin, "__version__", "0+unknown"))


class PluginRegistry:
    """Every record of every registered plugin, keyed by kind and name."""

    def __init__(self, manager: pluggy.PluginManager):
        self.manager = manager
        self._plugins: dict[tuple[PluginKind, str], RegisteredPlugin] = {}
        for kind, hook_name in HOOK_OF_KIND.items():
            caller = getattr(manager.hook, hook_name)
            for impl in caller.get_hookimpls():
                distribution, version = _origin(manager, impl.plugin)
                module = getattr(impl.plugin, "__name__", type(impl.plugin).__name__)
                for record in impl.function() or ():
                    self._add(kind, RegisteredPlugin(record, distribution, version, module))

    @classmethod
    def default(cls) -> "PluginRegistry":
        """The registry of every installed plugin, built-in ones included."""
        return cls(make_plugin_manager())

    @staticmethod
    def _key(kind: PluginKind, record: PluginRecord) -> tuple[PluginKind, str]:
        # Presets share one hook but are looked up per preset kind: `S1` is a material and a surface.
        if isinstance(record, PresetRecord):
            return kind, f"{record.preset_kind.value}:{record.name}"
        return kind, record.name

    def _add(self, kind: PluginKind, plugin: RegisteredPlugin) -> None:
        record = plugin.record
        if not isinstance(record, RECORD_TYPES[kind]):
            raise TypeError(f"{plugin.module}: hook for {kind.value} returned {type(record).__name__}, "
                            f"expected {RECORD_TYPES[kind].__name__}")
        key = self._key(kind, record)
        if key in self._plugins:
            first = self._plugins[key]
            raise PluginCollisionError(
                f"two {kind.value} plugins are named {record.name!r}: one from distribution "
                f"{first.distribution!r} (module {first.module}), one from distribution "
                f"{plugin.distribution!r} (module {plugin.module}); uninstall or rename one of them")
        self._plugins[key] = plugin

    def plugins(self, kind: PluginKind | None = None) -> list[RegisteredPlugin]:
        return [p for (k, _), p in sorted(self._plugins.items(), key=lambda item: (item[0][0].value, item[0][1]))
                if kind is None or k == kind]

    def names(self, kind: PluginKind) -> list[str]:
        return [p.record.name for p in self.plugins(kind)]

    def registered(self, kind: PluginKind, name: str, *, preset_kind: Any = None) -> RegisteredPlugin:
        key_name = f"{preset_kind.value}:{name}" if preset_kind is not None else name
        try:
            return self._plugins[(kind, key_name)]
        except KeyError:
            if preset_kind is not None:
                known = [p.record.name for p in self.plugins(kind) if p.record.preset_kind == preset_kind]
                what = f"{preset_kind.value} preset"
            else:
                known = self.names(kind)
                what = f"{kind.value} plugin"
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"no {what} named {name!r}{hint}", value=name,
                             valid=", ".join(known) or "none installed") from None

    def get(self, kind: PluginKind, name: str, *, preset_kind: Any = None) -> PluginRecord:
        return self.registered(kind, name, preset_kind=preset_kind).record
