"""Outsole geometry from a mesh file: a scanned or CAD surface, or a ready volume mesh, cut to the heel slab.

Surfaces (STL, OBJ, PLY, OFF; read by trimesh, repaired where safe) are meshed in hexahedra with
the bottom snapped to the scanned underside (`shoetrib.meshing.surface_snapped`), so lugs and
grooves are resolved to the element size. Volume meshes (any format meshio reads, linear
tetrahedra or hexahedra) are used element for element, cropped to the heel slab
(`shoetrib.meshing.volume_crop`). The file's unit and axes are declared; a shape whose length
after the unit is outside 50-500 mm is refused as a probable unit error.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.api import (DEFAULT_CONTACT_REFINEMENT, PLAUSIBLE_LENGTH_M, SURFACE_SUFFIXES, AnteriorAxis, Axis,
                          GeometrySourceRecord, LengthUnit, Parameter, ParameterError, VolumeMesh, boundary_faces,
                          cropped_volume_mesh, find_heel, longer_horizontal_axis, read_surface, read_volume,
                          rotation_to_shoe_frame, snapped_slab_mesh)
from shoetrib.plugins.geometry.base import (check_element_count, checked_choice, checked_mesh_size, checked_number,
                                            describe_parameters, parameter_error)

PATH = Parameter("path", "1", "mesh file: a surface (.stl, .obj, .ply, .off) or a volume mesh meshio reads "
                 "(.vtu, .msh, .xdmf ...), relative to the study file", default="", is_path=True)
UNITS = Parameter("units", "1", "length unit of the file's coordinates: 'mm', 'cm', 'm' or 'in'", default="mm",
                  choices=("mm", "cm", "m", "in"))
UP = Parameter("up", "1", "file axis pointing up from the floor: '+x', '-x', '+y', '-y', '+z' or '-z'",
               default="+z", choices=("+x", "-x", "+y", "-y", "+z", "-z"))
ANTERIOR = Parameter("anterior", "1", "file axis pointing from heel to toe ('+x' ... '-z'), or 'auto': "
                     "the longer horizontal axis, the heel found from the shape", default="auto",
                     choices=("auto", "+x", "-x", "+y", "-y", "+z", "-z"))
POSTERIOR_LENGTH = Parameter("posterior_length", "mm", "keep the rearmost length of the sole (the heel); "
                             "unset keeps the whole length", bounds=(1.0, 500.0), required=False)
SLAB_HEIGHT = Parameter("slab_height", "mm", "keep the material within this height above the lowest point "
                        "of the kept part", default=20.0, bounds=(0.5, 200.0))
PARAMETERS = (PATH, UNITS, UP, ANTERIOR, POSTERIOR_LENGTH, SLAB_HEIGHT)


def _triangles_of(nodes: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Triangles (t, 3, 3) of triangle or quad faces (quads split along one diagonal)."""
    if faces.shape[1] == 3:
        return nodes[faces]
    return np.concatenate([nodes[faces[:, [0, 1, 2]]], nodes[faces[:, [0, 2, 3]]]])


def _millimetres(length_m: float) -> str:
    return f"{length_m * 1e3:.0f}" if length_m >= 1e-3 else f"{length_m * 1e3:.3g}"


class GeometryMeshFile:
    """A heel cut from a mesh file; lengths in m (the record factory's SI arguments)."""

    def __init__(self, *, path: str, units: str = "mm", up: str = "+z", anterior: str = "auto",
                 posterior_length: float | None = None, slab_height: float = 0.02):
        if not isinstance(path, str) or not path.strip():
            raise parameter_error(PATH, path, "no mesh file given", "a path to a surface or volume mesh file")
        self.path = Path(path)
        self.unit = checked_choice(UNITS, units, LengthUnit)
        self.up = checked_choice(UP, up, Axis)
        self.anterior_choice = checked_choice(ANTERIOR, anterior, AnteriorAxis)
        self.posterior_length_m = None if posterior_length is None else checked_number(POSTERIOR_LENGTH,
                                                                                       posterior_length)
        self.slab_height_m = checked_number(SLAB_HEIGHT, slab_height)
        self.values = dict(path=path, units=units, up=up, anterior=anterior,
                           posterior_length=posterior_length, slab_height=slab_height)

        self.is_surface = self.path.suffix.lower() in SURFACE_SUFFIXES
        if self.is_surface:
            surface = read_surface(self.path)
            points, self.faces = surface.vertices, surface.faces
            self.repair = {"holes_filled": surface.holes_filled, "triangles_added": surface.triangles_added,
                           "winding_fixed": surface.winding_fixed, "inverted": surface.inverted}
        else:
            volume = read_volume(self.path)
            points, self.faces = volume.nodes, volume.elements
            self.element_type = volume.element_type
            self.repair = {}
        points = points * self.unit.metres
        self._place_in_shoe_frame(points)

    def _outer_triangles(self, points_shoe: np.ndarray) -> np.ndarray:
        if self.is_surface:
            return points_shoe[self.faces]
        faces, _ = boundary_faces(self.faces, self.element_type)
        return _triangles_of(points_shoe, faces)

    def _check_length(self, length_m: float) -> None:
        """Refuse a shape too short or too long for a shoe: the declared unit is probably wrong."""
        low, high = PLAUSIBLE_LENGTH_M
        if low <= length_m <= high:
            return
        in_file_units = length_m / self.unit.metres
        fits = [unit for unit in LengthUnit if low <= in_file_units * unit.metres <= high]
        hint = f"; with units {fits[0].value!r} it would be {_millimetres(in_file_units * fits[0].metres)} mm" \
            if fits else ""
        raise ParameterError(f"probable unit error: the shape is {_millimetres(length_m)} mm long along its anterior "
                             f"axis, outside the {low * 1e3:.0f}-{high * 1e3:.0f} mm of a shoe or heel{hint}",
                             key=UNITS.key, value=self.unit.value, file=str(self.path),
                             valid=", ".join(repr(unit.value) for unit in LengthUnit))

    def _place_in_shoe_frame(self, points: np.ndarray) -> None:
        up = self.up.vector
        if self.anterior_choice is AnteriorAxis.AUTO:
            anterior = longer_horizontal_axis(points, self.up)
        else:
            anterior = Axis(self.anterior_choice.value).vector
        if abs(float(np.dot(up, anterior))) > 0.0:
            raise parameter_error(ANTERIOR, self.anterior_choice.value, f"runs along the up axis {self.up.value!r}",
                                  "an axis perpendicular to the up axis")
        shoe = points @ rotation_to_shoe_frame(up, anterior).T
        self.length_m = float(np.ptp(shoe[:, 0]))
        self._check_length(self.length_m)
        self.heel_finding = find_heel(self._outer_triangles(shoe))
        if self.anterior_choice is AnteriorAxis.AUTO:
            if not self.heel_finding.decisive:
                raise parameter_error(ANTERIOR, "auto", "cannot tell the heel end from the toe end of this shape "
                                      f"(its top stands {100 * self.heel_finding.top_centroid_offset:+.1f} % "
                                      "of the length from mid-length)", "the file axis from heel to toe, e.g. '+x'")
            if not self.heel_finding.heel_at_minus_x:
                anterior = -anterior
                shoe = points @ rotation_to_shoe_frame(up, anterior).T
        self.anterior_axis = next(("+" if value > 0 else "-") + "xyz"[index]
                                  for index, value in enumerate(anterior) if value != 0.0)
        shoe[:, 0] -= shoe[:, 0].min()
        shoe[:, 2] -= shoe[:, 2].min()
        self.points_m = shoe
        self.last_mesh_summary: dict[str, Any] = {}

    @classmethod
    def from_parameters(cls, **values: Any) -> "GeometryMeshFile":
        """The record factory: SI values keyed by parameter name."""
        return cls(**values)

    def volume_mesh(self, *, element_size_m: float,
                    contact_refinement: float = DEFAULT_CONTACT_REFINEMENT) -> VolumeMesh:
        element_size_m, contact_refinement = checked_mesh_size(element_size_m, contact_refinement)
        if not self.is_surface:
            mesh = cropped_volume_mesh(self.points_m, self.faces, self.element_type,
                                       posterior_length_m=self.posterior_length_m,
                                       slab_height_m=self.slab_height_m, source=str(self.path))
            self.last_mesh_summary = {"element_size_applied": False}
            return mesh
        window = self.length_m if self.posterior_length_m is None else min(self.posterior_length_m, self.length_m)
        width = float(np.ptp(self.points_m[:, 1]))
        layers = math.ceil(self.slab_height_m / element_size_m) + math.ceil(math.log(contact_refinement, 1.3))
        check_element_count(math.ceil(window / element_size_m) * math.ceil(width / element_size_m) * layers,
                            element_size_m)
        mesh, summary = snapped_slab_mesh(self.points_m, self.faces, posterior_length_m=window,
                                          slab_height_m=self.slab_height_m, element_size_m=element_size_m,
                                          contact_refinement=contact_refinement, source=str(self.path))
        self.last_mesh_summary = {"element_size_applied": True, "plan_area_m2": summary.plan_area_m2,
                                  "column_count": summary.column_count, "width_m": summary.width_m,
                                  "window_length_m": summary.window_length_m,
                                  "inconsistent_line_count": summary.inconsistent_line_count}
        return mesh

    def describe(self) -> dict[str, Any]:
        return {"name": MESH_FILE.name, "parameters": describe_parameters(PARAMETERS, self.values),
                "file": str(self.path), "kind": "surface" if self.is_surface else "volume",
                "length_m": self.length_m, "anterior_axis": self.anterior_axis,
                "heel_top_centroid_offset": self.heel_finding.top_centroid_offset,
                "repair": self.repair, "last_mesh": self.last_mesh_summary}


MESH_FILE = GeometrySourceRecord(
    name="mesh-file",
    description="heel slab from a surface scan or CAD file (snapped hexahedra) or a ready volume mesh",
    parameters=PARAMETERS,
    factory=GeometryMeshFile.from_parameters,
)
