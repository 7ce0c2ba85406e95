"""Mesh convergence of the heel contact at 250 N and 7 degrees, for a rounded and a straight bevel.

    python examples/macro/heel_mesh_convergence.py [--sizes-mm 4,2.5,1.6] [--bevel rounded|straight]

Prints contact area and mean pressure per element size and the change at the last refinement.
The straight bevel carries the load on the kink where the bevel meets the flat, whose contact
width converges slowly; the rounded bevel has no such corner.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from shoetrib.inputs.config import build_plugin, resolve_plugin_table
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.studies.heel_contact import GEOMETRY, MATERIAL, elastic_outsole
from shoetrib.solid3d.heel import run_heel_contact

TREAD = {"source": "parametric-heel", "heel_length_mm": 80.0, "heel_width_mm": 70.0, "heel_thickness_mm": 20.0,
         "block_length_mm": 10.0, "block_width_mm": 10.0, "groove_width_mm": 3.0, "groove_depth_mm": 3.0}
BEVELS = {"rounded": {"bevel_radius_mm": 15.0}, "straight": {"bevel_angle_deg": 10.0, "bevel_length_mm": 15.0}}


def main(argv=None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes-mm", default="4,2.5,1.6")
    parser.add_argument("--bevel", choices=sorted(BEVELS), default="rounded")
    args = parser.parse_args(argv)
    registry = PluginRegistry.default()
    geometry_table = resolve_plugin_table(GEOMETRY, {**TREAD, **BEVELS[args.bevel]}, "geometry", registry,
                                          base_dir=Path("."))
    heel = build_plugin(registry, GEOMETRY.kind, GEOMETRY.selector, geometry_table, where="geometry")
    material_table = resolve_plugin_table(MATERIAL, {"preset": "S6"}, "material", registry, base_dir=Path("."))
    material = elastic_outsole(build_plugin(registry, MATERIAL.kind, MATERIAL.selector, material_table,
                                            where="material"), registry)
    rows = []
    for size in (float(v) for v in args.sizes_mm.split(",")):
        mesh = heel.volume_mesh(element_size_m=size * 1e-3)
        result = run_heel_contact(mesh, material, normal_force_n=250.0, angle_rad=math.radians(7.0))
        rows.append({"element_size_mm": size, "elements": len(mesh.elements),
                     "contact_area_cm2": result.contact_area_m2 * 1e4, "mean_pressure_kpa": result.mean_pressure_pa / 1e3,
                     "force_balance_error": result.force_balance_error})
    if len(rows) > 1:
        rows.append({"last_change": {key: rows[-1][key] / rows[-2][key] - 1.0
                                     for key in ("contact_area_cm2", "mean_pressure_kpa")}})
    print(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    main()
