"""Macro benchmark: time to a converged 250 N / 7 degree contact of the parametric treaded heel (curved at the
rear, radius 15 mm) at three mesh sizes, with the contact area and mean pressure of each (mesh convergence)."""

from __future__ import annotations

import math
import time
from typing import Any

ELEMENT_SIZES_MM = (4.0, 2.5, 1.6)  # about 3 000, 12 000 and 45 000 hexahedra


def heel_convergence(*, device: str = "cpu", numpy_element_steps_per_s: float | None = None,
                     relaxation: str = "damped", element_sizes_mm=ELEMENT_SIZES_MM,
                     continuation: bool = False) -> list[dict[str, Any]]:
    """One record per mesh size; `relaxation` is RelaxationOptions.relaxation ("damped" or "fire"). Steps to
    converge do not depend on the machine's load, seconds do.

    continuation: each mesh after the first starts from the previous one's converged contact
    (solid3d.continuation.interpolated_start; give the sizes coarse to fine). Each record then also
    says whether it was warm-started and carries `chain_equivalent_steps`: the element-steps of the
    whole chain so far over this mesh's element count, the figure to set against a cold run's steps.
    Raises InputError when it is not a bool."""
    from shoetrib.foundation.errors import InputError

    if not isinstance(continuation, bool):
        raise InputError("continuation must be true or false", key="continuation", value=continuation,
                         valid="true or false")
    from shoetrib.bench.micro import MESH_CELLS_3D, _material, numpy_hex_throughput
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.studies.heel_contact import elastic_outsole
    from shoetrib.foundation.records import PluginKind
    from shoetrib.solid3d.continuation import interpolated_start
    from shoetrib.solid3d.heel import run_heel_contact
    from shoetrib.solid3d.relaxation import RelaxationOptions

    registry = PluginRegistry.default()
    if numpy_element_steps_per_s is None:  # the numpy hex step, measured in this run (bench.micro)
        numpy_element_steps_per_s = numpy_hex_throughput(MESH_CELLS_3D[1], _material("neo-hookean"))
    heel = registry.get(PluginKind.GEOMETRY_SOURCE, "parametric-heel").factory(
        heel_length=0.08, heel_width=0.07, heel_thickness=0.02, bevel_radius=0.015,
        block_length=0.01, block_width=0.01, groove_width=0.003, groove_depth=0.003)
    material = elastic_outsole(_material("S6"), registry)
    records = []
    options = RelaxationOptions(relaxation=relaxation)
    previous = None
    chain_element_steps = 0
    for size_mm in element_sizes_mm:
        mesh = heel.volume_mesh(element_size_m=size_mm * 1e-3)
        interpolation_started = time.perf_counter()
        start = interpolated_start(previous[1].start, previous[0], mesh) if continuation and previous else None
        interpolation_s = time.perf_counter() - interpolation_started
        result = run_heel_contact(mesh, material, normal_force_n=250.0, angle_rad=math.radians(7.0), device=device,
                                  options=options, start=start)
        previous = (mesh, result)
        chain_element_steps += result.step_count * len(mesh.elements)
        records.append({
            "kernel": "hex3d-heel-relaxation",
            "relaxation": relaxation,
            "device": device,
            "elements": len(mesh.elements),
            "element_size_mm": size_mm,
            "seconds_to_converge": result.wall_time_s + result.setup_time_s + interpolation_s,
            "interpolation_s": interpolation_s,
            "steps": result.step_count,
            "element_steps_per_s": result.element_steps_per_second,
            "numpy_element_steps_per_s": numpy_element_steps_per_s,
            "ratio": result.element_steps_per_second / numpy_element_steps_per_s,
            "contact_area_cm2": result.contact_area_m2 * 1e4,
            "mean_pressure_kpa": result.mean_pressure_pa / 1e3,
            "force_balance_error": result.force_balance_error,
            "continuation": continuation,
            "warm_started": result.warm_started,
            "chain_equivalent_steps": chain_element_steps / len(mesh.elements),
        })
    return records
