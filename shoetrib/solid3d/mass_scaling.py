"""Mass scaling chosen from the sliding speed for the 3-D micro block: the rule of shoetrib.explicit.mass_scaling
(the sliding speed a stated fraction of the densest element's long-term shear wave speed), on the hex model."""

from __future__ import annotations

from dataclasses import replace

from shoetrib.explicit.mass_scaling import mach_step

from .geometry import hex_geometry
from .mesh import SolidMesh
from .model import build_model
from .options import Solid3DOptions


def mach_limited_time_step_3d(mesh: SolidMesh, material, floor, sliding_speed: float, mach: float,
                              options: Solid3DOptions = Solid3DOptions()) -> float | None:
    """s: the mass-scaling target step of the 3-D block at which its densest element's shear wave speed, on
    the law's long-term shear modulus, is sliding_speed / mach; None where no scaling is needed."""
    def densest(step: float) -> float:
        model = build_model(mesh, material, floor, options=replace(options, mass_scaling_time_step=step))
        return float(model.element_density.numpy().max())

    shortest = float(hex_geometry(mesh.element_node_positions).length.min())
    return mach_step(material, sliding_speed, mach, shortest_element_m=shortest, options=options,
                     densest_density_at=densest)
