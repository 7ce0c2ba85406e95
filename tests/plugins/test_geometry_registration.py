"""The geometry plugin registers both sources, and a study table reaches their factories."""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh

import shoetrib.plugins.geometry as geometry_plugin
from shoetrib.inputs.config import PluginTable, build_plugin, resolve_plugin_table
from shoetrib.foundation.errors import InputError
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.plugins.geometry.base import Geometry
from shoetrib.foundation.records import GeometrySourceRecord, PluginKind

TABLE = PluginTable(kind=PluginKind.GEOMETRY_SOURCE, selector="source")


@pytest.fixture
def registry():
    return PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[geometry_plugin]))


def test_both_sources_register_with_documented_parameters(registry):
    assert registry.names(PluginKind.GEOMETRY_SOURCE) == ["mesh-file", "parametric-heel"]
    for record in geometry_plugin.shoetrib_geometry_sources():
        assert isinstance(record, GeometrySourceRecord) and record.description and record.factory
        for parameter in record.parameters:
            assert parameter.description and parameter.describe()["key"] == parameter.key


def test_a_study_table_builds_a_parametric_heel(registry):
    resolved = resolve_plugin_table(TABLE, {"source": "parametric-heel", "heel_length_mm": 60.0,
                                            "bevel_angle_deg": 10.0, "groove_depth_mm": 2.0}, "geometry",
                                    registry, base_dir=Path("."))
    geometry = build_plugin(registry, PluginKind.GEOMETRY_SOURCE, "source", resolved, where="geometry")
    assert isinstance(geometry, Geometry)
    assert geometry.length_m == pytest.approx(0.06) and geometry.bevel.angle_rad == pytest.approx(0.17453, rel=1e-4)
    with pytest.raises(InputError, match="geometry.heel_length_mm"):
        resolve_plugin_table(TABLE, {"source": "parametric-heel", "heel_length_mm": 5000.0}, "geometry",
                             registry, base_dir=Path("."))


def test_a_study_table_builds_a_mesh_file_source_with_string_parameters(registry, tmp_path):
    path = tmp_path / "block.stl"
    box = trimesh.creation.box(extents=(80, 60, 30))
    box.export(str(path))
    values = {"source": "mesh-file", "path": str(path), "units": "mm", "anterior": "+x",
              "posterior_length_mm": 50.0}
    resolved = resolve_plugin_table(TABLE, values, "geometry", registry, base_dir=Path("."))
    geometry = build_plugin(registry, PluginKind.GEOMETRY_SOURCE, "source", resolved, where="geometry")
    assert geometry.posterior_length_m == pytest.approx(0.05) and geometry.slab_height_m == pytest.approx(0.02)
    # The closed set of units is declared on the parameter, so the config layer refuses it first.
    with pytest.raises(InputError, match="geometry.units: not a valid choice") as raised:
        resolve_plugin_table(TABLE, dict(values, units="yards"), "geometry", registry, base_dir=Path("."))
    assert "mm, cm, m, in" in raised.value.valid
