"""The whole-shoe contact state of one shoe-floor-contaminant-gait condition, from cached sub-studies.

`shoe_contact` runs (or reuses, by config hash) the micro sweeps at every simulated speed and the
heel contact a condition needs, and turns them into the `OperatingPoint` the friction mechanisms
see, with the per-face `ContactField`. The shoe-cof study kind and the diagnosis's multiscale model
both call it, so a whole-shoe COF means one thing wherever it is computed.

The run config is the shoe-cof study's resolved run: tables `geometry`, `material`, `shoe_surface`,
`floor_surface`, `gait`, `contaminant`, `micro`, `mesh` and `mechanisms`, keys with unit suffixes.
"""

from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.inputs.config import build_plugin
from shoetrib.foundation.errors import InputError
from shoetrib.contracts.mechanism import FrictionMechanism, OperatingPoint
from shoetrib.multiscale.response import MicroResponse, held_ratio, response_interpolant
from shoetrib.results.kind_outputs import heel_contact as heel_outputs
from shoetrib.foundation.records import PluginKind, PresetKind

SHOE_COF_KIND = "shoe-cof"  # the study kind whose schema defines the run config's plugin tables
MICRO_SWEEP_KIND, HEEL_CONTACT_KIND = "micro-sweep", "heel-contact"  # the sub-study kinds, asked for their configs


@dataclass(frozen=True)
class ShoeContact:
    """One condition's contact state: the point (with its ContactField), the heel run it came from, and
    whether the micro sweeps and the heel contact were all read from the cache (no compute)."""

    point: OperatingPoint
    heel: Any  # results.reader run of the heel-contact sub-study
    micro_reused: bool
    macro_reused: bool
    composite_roughness: float  # m, rms of shoe and floor surfaces together
    micro_sweeps: tuple = ()  # ((speed m/s, results.reader Results), ...) of the micro sweeps feeding it
    resolved_real_contact_area: float | None = None  # m^2, the FE's area of the floor cut at the micro
    # mesh's cutoff, where point.real_contact_area carries the sub-mesh area factor (else None: the same)

    @property
    def field(self):
        return self.point.contact

    @property
    def mean_pressure(self) -> float:
        """Mean pressure of the heel contact (Pa), as the heel-contact study reports it."""
        return self.heel.scalar(heel_outputs.MEAN_PRESSURE.name)


@dataclass(frozen=True)
class MicroResponseMemoised(MicroResponse):
    """A MicroResponse that builds its PCHIP interpolants once instead of at every evaluation.

    The same interpolants through the same points, so the same numbers; it matters where the
    mechanisms are composed many times at one contact state (the diagnosis's candidate fits).
    """

    @cached_property
    def _shear_stress_interpolant(self):
        return response_interpolant(self.pressure, self.shear_stress)

    @cached_property
    def _area_interpolant(self):
        return response_interpolant(self.pressure, self.contact_area_per_normal_force)

    def shear_stress_at(self, pressure: np.ndarray) -> np.ndarray:
        return held_ratio(self._shear_stress_interpolant, self.clamp(pressure), pressure)

    def contact_area_per_normal_force_at(self, pressure: np.ndarray) -> np.ndarray:
        return self._area_interpolant(self.clamp(pressure))


def _plain(table: dict) -> dict:
    """A resolved plugin table as a sub-study takes it (without the provenance note)."""
    return {k: v for k, v in table.items() if k != "_origin"}


def run_temperature_c(run_config: dict) -> float:
    """The rubber temperature (C) a whole-shoe run passes to its sub-studies: gait.temperature_c, else 20."""
    return float(run_config.get("gait", {}).get("temperature_c", 20.0))


def micro_speeds(run_config: dict) -> list[float]:
    """Speeds (m/s) the micro sweeps are run at: the listed ones, or the gait speed alone."""
    return list(run_config["micro"]["speeds_m_s"] or [run_config["gait"]["speed_m_s"]])


def _sub_kind(registry, name: str):
    """The study-kind record `name`, which lays out its own config as a sub-study."""
    from shoetrib.foundation.plugin_registry import PluginRegistry

    return (registry or PluginRegistry.default()).get(PluginKind.STUDY_KIND, name)


def micro_config(run_config: dict, speed: float, registry=None) -> dict:
    """The micro-sweep sub-study at one speed (m/s), laid out by the micro-sweep kind's record.

    Of [micro_solver], only the settings the study gives are passed on (the rest are None): a study
    that leaves them alone names the same cached micro sweep as one written before the table existed.
    `registry` defaults to the installed plugins'.
    """
    micro = run_config["micro"]
    return _sub_kind(registry, MICRO_SWEEP_KIND).sub_study(
        material=_plain(run_config["material"]), shoe_surface=_plain(run_config["shoe_surface"]),
        floor_surface=_plain(run_config["floor_surface"]), pressures_kpa=micro["pressures_kpa"], speed_m_s=speed,
        temperature_c=run_temperature_c(run_config), contact_element_um=micro["contact_element_um"],
        height_um=micro.get("block_height_um"), length_um=micro.get("block_length_um"),
        steady_skip_creep_times=micro.get("steady_skip_creep_times"),
        solver={key: value for key, value in run_config.get("micro_solver", {}).items() if value is not None})


def heel_config(run_config: dict, registry=None) -> dict:
    """The heel-contact sub-study at the gait's load and angles, laid out by the heel-contact kind's record."""
    gait = run_config["gait"]
    return _sub_kind(registry, HEEL_CONTACT_KIND).sub_study(
        geometry=_plain(run_config["geometry"]), material=_plain(run_config["material"]),
        normal_force_n=gait["normal_force_n"], angle_deg=gait["angle_deg"],
        lateral_angle_deg=gait["lateral_angle_deg"], mesh=run_config["mesh"],
        temperature_c=run_temperature_c(run_config))


def viscosity(run_config: dict, registry) -> float:
    """Contaminant viscosity (Pa s): the given value, else the preset's."""
    contaminant = run_config["contaminant"]
    if contaminant["viscosity_pa_s"] is not None:
        return contaminant["viscosity_pa_s"]
    preset = registry.get(PluginKind.PRESET, contaminant["preset"], preset_kind=PresetKind.CONTAMINANT)
    return float(preset.values["viscosity_pa_s"])


def build_table_plugin(registry, run_config: dict, table: str, *, entry: int | None = None,
                       file: str | None = None) -> Any:
    """The plugin object a resolved plugin table of the run selects (kind and selector from shoe-cof's schema)."""
    spec = registry.get(PluginKind.STUDY_KIND, SHOE_COF_KIND).schema[table]
    resolved = run_config[table] if entry is None else run_config[table][entry]
    where = table if entry is None else f"{table}[{entry}]"
    return build_plugin(registry, spec.kind, spec.selector, resolved, where=where, file=file)


def shoe_mechanisms(run_config: dict, registry, *, file: str | None = None) -> list[tuple[str, FrictionMechanism]]:
    """The run's `[[mechanisms]]` as (name, mechanism) pairs, in the listed order. A mechanism with
    `bind_study(material, floor_surface)` (persson) is given the run's material law and floor surface."""
    mechanisms = [(entry["name"], build_table_plugin(registry, run_config, "mechanisms", entry=i, file=file))
                  for i, entry in enumerate(run_config["mechanisms"])]
    if any(callable(getattr(mechanism, "bind_study", None)) for _, mechanism in mechanisms):
        material = build_table_plugin(registry, run_config, "material", file=file)
        floor = build_table_plugin(registry, run_config, "floor_surface", file=file)
        for i, (name, mechanism) in enumerate(mechanisms):
            if callable(getattr(mechanism, "bind_study", None)):
                try:
                    mechanisms[i] = (name, mechanism.bind_study(material, floor))
                except InputError as error:
                    raise error.located(file=file, prefix=f"mechanisms[{i}]") from None
    return mechanisms


def composite_roughness(run_config: dict, registry, *, file: str | None = None) -> float:
    """rms height (m) of shoe and floor surfaces together, sqrt(Rq_shoe^2 + Rq_floor^2)."""
    heights = [_rms_height(build_table_plugin(registry, run_config, table, file=file))
               for table in ("shoe_surface", "floor_surface")]
    return math.hypot(*heights)


def _rms_height(surface) -> float:
    height = getattr(surface, "rms_height_m", None)
    return float(height if height is not None else surface.describe()["rms_height_m"])


def _sub_study(config: dict, prefix: str, *, cache_dir: Path, registry, device: str, memo: dict | None):
    """(Results, reused) of one sub-study, from `memo` when it holds it (no compute, no file read)."""
    from shoetrib.inputs.config import config_hash
    from shoetrib.multiscale.cache import cached_study

    key = (prefix, config_hash(config), str(cache_dir))
    if memo is not None and key in memo:
        return memo[key], True
    results, reused = cached_study(config, cache_dir=cache_dir, prefix=prefix, registry=registry, device=device)
    if memo is not None:
        memo[key] = results
    return results, reused


def micro_sweeps(run_config: dict, *, registry, cache_dir: Path, device: str = "cpu",
                 memo: dict | None = None) -> tuple[tuple[tuple[float, Any], ...], bool]:
    """(((speed m/s, Results), ...), reused): the micro sweeps at the run's micro speeds, run or read from
    `cache_dir`; reused is True when none was computed."""
    sweeps, reused_all = [], True
    for speed in micro_speeds(run_config):
        results, reused = _sub_study(micro_config(run_config, speed, registry), "micro", cache_dir=cache_dir,
                                     registry=registry, device=device, memo=memo)
        sweeps.append((speed, results))
        reused_all &= reused
    return tuple(sweeps), reused_all


def speed_response(sweeps):
    """The SpeedResponse of micro sweeps ((speed m/s, Results), ...)."""
    from shoetrib.multiscale.response import SpeedResponse

    return SpeedResponse(tuple(MicroResponseMemoised.from_summary(results.summary, speed) for speed, results in sweeps))


def operating_point(run_config: dict, *, registry, face_pressure, face_area, contact_area: float,
                    largest_patch_area: float, response, file: str | None = None) -> tuple[OperatingPoint, float]:
    """(OperatingPoint with its ContactField, composite roughness in m) of a heel contact under the run's gait."""
    from shoetrib.multiscale.response import ContactField

    gait = run_config["gait"]
    field = ContactField(face_pressure=face_pressure, face_area=face_area, response=response,
                         speed=gait["speed_m_s"])
    roughness = composite_roughness(run_config, registry, file=file)
    point = OperatingPoint(
        normal_force=gait["normal_force_n"], sliding_speed=gait["speed_m_s"],
        viscosity=viscosity(run_config, registry), angle=math.radians(gait["angle_deg"]),
        nominal_contact_area=contact_area, real_contact_area=field.real_contact_area(),
        # Proctor & Coleman's film forms over a square untreaded patch: its side is the root of the area.
        untreaded_length=math.sqrt(largest_patch_area), composite_roughness=roughness, contact=field)
    return point, roughness


def shoe_contact(run_config: dict, *, registry, cache_dir: Path, device: str = "cpu",
                 file: str | None = None, memo: dict | None = None) -> ShoeContact:
    """Run or reuse the micro sweeps and the heel contact of `run_config`; return the contact state.

    Sub-study results go to `cache_dir`, one file per config hash. A caller evaluating many
    conditions passes one `memo` dict to every call, so each sub-study is read from disk once (many
    conditions share a micro sweep or a heel contact). The micro response is interpolated in
    log(speed) between the simulated speeds and never extrapolated (ContactField raises).
    """
    options = dict(cache_dir=cache_dir, registry=registry, device=device, memo=memo)
    sweeps, micro_reused = micro_sweeps(run_config, **options)
    response = speed_response(sweeps)
    heel_results, macro_reused = _sub_study(heel_config(run_config, registry), "heel", **options)
    heel = heel_results.runs[0]
    point, roughness = operating_point(
        run_config, registry=registry, face_pressure=heel.field(heel_outputs.FACE_PRESSURE.name),
        face_area=heel.field(heel_outputs.FACE_AREA.name), contact_area=heel.scalar(heel_outputs.CONTACT_AREA.name),
        largest_patch_area=heel.scalar(heel_outputs.LARGEST_PATCH_AREA.name), response=response, file=file)
    resolved_area = None
    area = sub_mesh_area_term(run_config, registry, sweeps, file=file)
    if area is not None:
        resolved_area = point.real_contact_area
        point = dataclasses.replace(point, real_contact_area=point.contact.real_contact_area(area.factor))
    return ShoeContact(point=point, heel=heel, micro_reused=micro_reused, macro_reused=macro_reused,
                       composite_roughness=roughness, micro_sweeps=sweeps, resolved_real_contact_area=resolved_area)


def sub_mesh_area_term(run_config: dict, registry, sweeps, *, file=None):
    """The sub-mesh area factor (shoetrib.multiscale.sub_mesh.SubMeshArea) of a run's micro sweeps, or None:
    off in [micro] (`sub_mesh_area`), or a floor the micro runs did not filter (no cut-off spectrum)."""
    from shoetrib.multiscale.sub_mesh import sub_mesh_area

    if not run_config["micro"].get("sub_mesh_area", True):
        return None
    return _on_cut_off_floor(sub_mesh_area, run_config, registry, sweeps, file)


def sub_mesh_term(run_config: dict, registry, sweeps, *, file=None):
    """The sub-mesh hysteresis (shoetrib.multiscale.sub_mesh) of a run's micro sweeps ((speed, Results), ...), or
    None: off in [micro], no `hysteresis` mechanism, or a floor the micro runs did not filter (no cut-off spectrum)."""
    from shoetrib.multiscale.sub_mesh import sub_mesh_hysteresis

    if not run_config["micro"].get("sub_mesh_hysteresis", True):
        return None
    if "hysteresis" not in [entry["name"] for entry in run_config["mechanisms"]]:
        return None
    return _on_cut_off_floor(sub_mesh_hysteresis, run_config, registry, sweeps, file)


def _on_cut_off_floor(build, run_config: dict, registry, sweeps, file):
    """build(material, floor, q_c, temperature_c=...) for the floor cut at the micro runs' cutoff q_c, or None
    where they did not filter it. At the temperature the micro sweeps ran at (micro_config passes the
    study's on to them)."""
    from shoetrib.multiscale.sub_mesh import floor_cutoff_wavenumber

    cutoff = floor_cutoff_wavenumber([results for _, results in sweeps])
    if cutoff is None:
        return None
    material = build_table_plugin(registry, run_config, "material", file=file)
    floor = build_table_plugin(registry, run_config, "floor_surface", file=file)
    return build(material, floor, cutoff, registry=registry, temperature_c=run_temperature_c(run_config))
