"""The hook specifications every shoetrib plugin implements: one registration hook per plugin kind.

Every hook is called with no arguments and all results are collected (no hook is firstresult):
each implementation returns an iterable of records, and the plugin registry flattens them and
refuses two records of one kind with one name. Built-in plugins implement these hooks exactly
as a third-party package does, through the `shoetrib` entry-point group.
"""

from __future__ import annotations

from typing import Iterable

import pluggy

from shoetrib.foundation.records import (
    FrictionMechanismRecord,
    GeometrySourceRecord,
    MaterialLawRecord,
    PresetRecord,
    StudyKindRecord,
    SurfaceRecord,
    WearLawRecord,
)

PROJECT_NAME = "shoetrib"

hookspec = pluggy.HookspecMarker(PROJECT_NAME)
hookimpl = pluggy.HookimplMarker(PROJECT_NAME)


@hookspec
def shoetrib_material_laws() -> Iterable[MaterialLawRecord]:
    """Register constitutive laws (relaxation modulus, complex modulus, Warp stress update).

    All results are collected.
    """


@hookspec
def shoetrib_friction_mechanisms() -> Iterable[FrictionMechanismRecord]:
    """Register friction mechanisms (hysteresis, adhesion, fluid film ...) with their dependencies.

    All results are collected.
    """


@hookspec
def shoetrib_wear_laws() -> Iterable[WearLawRecord]:
    """Register wear laws that turn contact pressure and slip into nodal wear depth.

    All results are collected.
    """


@hookspec
def shoetrib_surfaces() -> Iterable[SurfaceRecord]:
    """Register rough-surface generators and measured-topography readers.

    All results are collected.
    """


@hookspec
def shoetrib_geometry_sources() -> Iterable[GeometrySourceRecord]:
    """Register sources of shoe geometry (mesh files, parametric outsoles).

    All results are collected.
    """


@hookspec
def shoetrib_study_kinds() -> Iterable[StudyKindRecord]:
    """Register study kinds: how a study file expands into runs and how a run executes.

    All results are collected.
    """


@hookspec
def shoetrib_presets() -> Iterable[PresetRecord]:
    """Register named parameter sets from published sources (materials, surfaces, contaminants).

    All results are collected.
    """
