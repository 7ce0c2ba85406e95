"""The public plugin API: everything a shoetrib plugin may import from shoetrib, and nothing else.

A plugin (built-in under `shoetrib.plugins`, or a third-party package registered through the
`shoetrib` entry-point group) imports shoetrib only through this module. What is listed in
`__all__` is public and kept stable; every other module of shoetrib is internal and may change
without notice. tests/test_architecture.py fails when a plugin imports any other core module.

What is here, by what a plugin does with it:

- register: the `hookimpl` marker for the hooks of `shoetrib.foundation.hookspecs`, and the record each
  hook returns (`MaterialLawRecord`, `FrictionMechanismRecord`, `WearLawRecord`, `SurfaceRecord`,
  `GeometrySourceRecord`, `StudyKindRecord`, `PresetRecord`), with `PluginKind` and `PresetKind`;
- declare parameters: `Parameter` (key, unit, bounds, default) and `OperatingCondition`; study
  kinds declare their tables with `Field`, `Table`, `PluginTable` and the value types `NUMBER`,
  `INTEGER`, `STRING`, `BOOLEAN`;
- refuse bad input: `InputError`, and `ParameterError` for a parameter's value (exit code 2);
- implement a contract (what a record's factory returns): `MaterialLaw`; `FrictionMechanism` and
  the `OperatingPoint` it is evaluated at; `WearLaw`; `Geometry` (with its default
  `DEFAULT_CONTACT_REFINEMENT`); `Surface`, with the sampling grid every surface uses
  (`sample_axis_m`, `extrude_along_y`), `RidgeProfile` to subclass for ridges across the sliding
  direction, and the `HertzLoad` a single asperity sizes its contact with;
- build a material law: the temperature shift laws (`WLFShift`, `ArrheniusShift`, `TabulatedShift`), broadband
  master curves (`MasterCurve`, `read_master_curve`, `check_master_curve`, `fit_broadband`), the
  Prony-series law to subclass or build (`MaterialProny`), and the Warp building blocks of a
  generalized Maxwell law (`MaxwellMaterial`, `vec8`,
  `HISTORY_SLOTS`, `MAX_MAXWELL_TERMS`, `maxwell_cauchy_stress`, `maxwell_free_energy_density`,
  `maxwell_dissipation_rate`);
- build a geometry: `VolumeMesh` and `boundary_faces`, the structured hex mesher
  (`extrude_columns`, `graded_levels`, `subdivided_lines`), surface and volume mesh readers
  (`read_surface`, `SURFACE_SUFFIXES`, `read_volume`), `cropped_volume_mesh`,
  `snapped_slab_mesh`, and the shoe frame (`Axis`, `AnteriorAxis`, `LengthUnit`,
  `PLAUSIBLE_LENGTH_M`, `find_heel`, `longer_horizontal_axis`, `rotation_to_shoe_frame`);
- report results (study kinds): `RunOutput` with its `Quantity`, `Series` and `Fit` entries, and
  `ReportFigure`, what a study kind's `figures` hook may return for `shoetrib report` (a caption
  of its own, or a file written beside the page) where a plain path will not do;
- declare outputs (study kinds): `DeclaredOutput` (name, unit, meaning, `OutputSection`, `OutputScope`),
  made with `run_scalar`, `run_field`, `run_series`, `run_fit`, `summary_scalar`, `summary_field`,
  `summary_series`, `summary_fit` and `fit_parameter`, for `StudyKindRecord.outputs`; the results file
  refuses what a kind writes beyond them with `UndeclaredOutputError`.

Import cost: importing this module loads numpy and shoetrib's pure-Python modules, never Warp,
h5py, matplotlib or dask. The Warp building blocks and `MaterialProny` (which holds them) are the one
exception to a flat list: they are looked up on first use (PEP 562 module `__getattr__`), because
importing the kernels starts Warp, and a mechanism, surface or wear plugin must not pay for that.

Imports between modules of one built-in plugin package (`shoetrib.plugins.surfaces.base`, the
parameter checks the built-in surfaces share, from `shoetrib.plugins.surfaces.sawtooth`) are that
package's own and allowed; the few imports from one built-in plugin package into another are listed,
each with its reason, in tests/test_architecture.py. A third-party plugin cannot rely on any
`shoetrib.plugins` module: what a plugin of any kind needs to build on is here.
"""

from __future__ import annotations

import importlib
from typing import Any

from shoetrib.inputs.config import BOOLEAN, INTEGER, NUMBER, STRING, Field, PluginTable, Table
from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.contracts.geometry import DEFAULT_CONTACT_REFINEMENT, Geometry
from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.materials.master_curve import MasterCurve, check_master_curve, fit_broadband, read_master_curve
from shoetrib.contracts.material import MaterialLaw
from shoetrib.contracts.mechanism import FrictionMechanism, OperatingPoint
from shoetrib.meshing.hex_structured import extrude_columns, graded_levels, subdivided_lines
from shoetrib.meshing.shoe_frame import (PLAUSIBLE_LENGTH_M, AnteriorAxis, Axis, LengthUnit, find_heel,
                                         longer_horizontal_axis, rotation_to_shoe_frame)
from shoetrib.meshing.surface_file import SURFACE_SUFFIXES, read_surface
from shoetrib.meshing.surface_snapped import snapped_slab_mesh
from shoetrib.meshing.volume_crop import cropped_volume_mesh
from shoetrib.meshing.volume_file import read_volume
from shoetrib.meshing.volume_mesh import VolumeMesh, boundary_faces
from shoetrib.foundation.records import (FrictionMechanismRecord, GeometrySourceRecord, MaterialLawRecord, OperatingCondition,
                              Parameter, PluginKind, PresetKind, PresetRecord, StudyKindRecord, SurfaceRecord,
                              WearLawRecord)
from shoetrib.report.figure import ReportFigure
from shoetrib.results.declared import (DeclaredOutput, OutputScope, OutputSection, UndeclaredOutputError, fit_parameter,
                                       run_field, run_fit, run_scalar, run_series, summary_field, summary_fit,
                                       summary_scalar, summary_series)
from shoetrib.results.output import Fit, Quantity, RunOutput, Series
from shoetrib.materials.shift_laws import ArrheniusShift, TabulatedShift, WLFShift
from shoetrib.contracts.surface import HertzLoad, RidgeProfile, Surface, extrude_along_y, sample_axis_m
from shoetrib.contracts.wear_law import WearLaw

_WARP_MODULE = "shoetrib.kernels.viscoelastic"
_WARP_NAMES = ("HISTORY_SLOTS", "MAX_MAXWELL_TERMS", "MaxwellMaterial", "maxwell_cauchy_stress",
               "maxwell_dissipation_rate", "maxwell_free_energy_density", "vec8")
# Looked up on first use, so that importing the API starts no Warp: name -> the module that defines it.
_LAZY = {**{name: _WARP_MODULE for name in _WARP_NAMES}, "MaterialProny": "shoetrib.materials.prony"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    # register
    "hookimpl", "PluginKind", "PresetKind", "MaterialLawRecord", "FrictionMechanismRecord", "WearLawRecord",
    "SurfaceRecord", "GeometrySourceRecord", "StudyKindRecord", "PresetRecord",
    # declare parameters and tables
    "Parameter", "OperatingCondition", "Field", "Table", "PluginTable", "NUMBER", "INTEGER", "STRING", "BOOLEAN",
    # refuse bad input
    "InputError", "ParameterError",
    # contracts
    "MaterialLaw", "FrictionMechanism", "OperatingPoint", "WearLaw", "Geometry", "DEFAULT_CONTACT_REFINEMENT",
    "Surface", "sample_axis_m", "extrude_along_y", "RidgeProfile", "HertzLoad",
    # material laws
    "WLFShift", "ArrheniusShift", "TabulatedShift", "MasterCurve", "read_master_curve", "check_master_curve",
    "fit_broadband",
    *_WARP_NAMES, "MaterialProny",
    # geometry
    "VolumeMesh", "boundary_faces", "extrude_columns", "graded_levels", "subdivided_lines", "read_surface",
    "SURFACE_SUFFIXES", "read_volume", "cropped_volume_mesh", "snapped_slab_mesh", "Axis", "AnteriorAxis",
    "LengthUnit", "PLAUSIBLE_LENGTH_M", "find_heel", "longer_horizontal_axis", "rotation_to_shoe_frame",
    # results
    "RunOutput", "Quantity", "Series", "Fit", "ReportFigure",
    # declare outputs
    "DeclaredOutput", "OutputSection", "OutputScope", "UndeclaredOutputError", "run_scalar", "run_field", "run_series",
    "run_fit", "summary_scalar", "summary_field", "summary_series", "summary_fit", "fit_parameter",
]
