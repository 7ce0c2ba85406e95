"""Mass scaling chosen from the sliding speed for the 2-D micro block: the Mach rule of
shoetrib.explicit.mass_scaling (the sliding speed a stated fraction of the densest element's long-term shear
wave speed), on the quad model."""

from __future__ import annotations

from dataclasses import replace

from shoetrib.explicit.mass_scaling import mach_step

from .mesh import BlockMesh
from .model import build_model, element_geometry
from .options import SolverOptions


def mach_limited_time_step(mesh: BlockMesh, material, floor, sliding_speed: float, mach: float,
                           options: SolverOptions = SolverOptions()) -> float | None:
    """s: the mass-scaling target step of the 2-D block at which the densest element's shear wave speed,
    on the law's long-term shear modulus, is sliding_speed / mach; None where the physical density
    already is that heavy (the run then needs no scaling). See `mach_step` for how it is found."""
    def densest(step: float) -> float:
        model = build_model(mesh, material, floor, options=replace(options, mass_scaling_time_step=step))
        return float(model.element_density.numpy().max())

    shortest = float(element_geometry(mesh.element_node_positions).length.min())
    return mach_step(material, sliding_speed, mach, shortest_element_m=shortest, options=options,
                     densest_density_at=densest)
