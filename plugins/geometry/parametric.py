"""A parametric heel: flat or beveled block with optional tread grooves and fine texture, meshed in hexahedra.

The heel is a rectangular block, x from 0 (posterior end) to the heel length, y across the
width centred on 0, z from the floor (0) to the thickness where the last holds it. Its mesh is a
structured column mesh (`shoetrib.meshing.hex_structured`): the bottom follows the bevel, the
layer heights pass through the texture and groove depths, and a groove or texture cell simply
has no elements below its depth. With the tread at 0 or 90 deg the groove walls lie on grid
lines, so the mesh volume and footprint equal the designed solid's (to rounding); a turned tread
is resolved cell by cell (a cell whose centre lies in a groove is cut), walls staircased at the
element size. Texture walls always lie on grid lines, so switching the texture off (S6' against
S6 in the dissertation, ch. 4.4) changes the contact area by exactly the texture's share.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shoetrib.api import (DEFAULT_CONTACT_REFINEMENT, GeometrySourceRecord, Parameter, VolumeMesh, extrude_columns,
                          graded_levels, subdivided_lines)
from shoetrib.plugins.geometry.base import (check_element_count, checked_mesh_size, checked_number, checked_switch,
                                            describe_parameters, parameter_error)
from shoetrib.plugins.geometry.heel_tread import Bevel, TexturePattern, TreadPattern, interval_measure

HEEL_LENGTH = Parameter("heel_length", "mm", "heel length, posterior end to heel breast (x)",
                        default=80.0, bounds=(10.0, 500.0))
HEEL_WIDTH = Parameter("heel_width", "mm", "heel width, mediolateral (y)", default=70.0, bounds=(10.0, 300.0))
HEEL_THICKNESS = Parameter("heel_thickness", "mm", "heel thickness from the floor to the last (z)",
                           default=20.0, bounds=(1.0, 100.0))
BEVEL_ANGLE = Parameter("bevel_angle", "deg", "straight bevel: rise angle of the bottom at the posterior end; "
                        "0 for none", default=0.0, bounds=(0.0, 60.0), required=False)
BEVEL_LENGTH = Parameter("bevel_length", "mm", "straight bevel: length in x over which the bottom rises",
                         default=20.0, bounds=(0.0, 500.0), required=False)
BEVEL_RADIUS = Parameter("bevel_radius", "mm", "rounded bevel: radius of the posterior bottom edge; 0 for none "
                         "(not with bevel_angle_deg)", default=0.0, bounds=(0.0, 100.0), required=False)
BLOCK_LENGTH = Parameter("block_length", "mm", "tread block length along the pattern direction",
                         default=15.0, bounds=(0.5, 500.0), required=False)
BLOCK_WIDTH = Parameter("block_width", "mm", "tread block width across the pattern direction",
                        default=15.0, bounds=(0.5, 300.0), required=False)
GROOVE_WIDTH = Parameter("groove_width", "mm", "tread groove width; the spacing is block + groove",
                         default=4.0, bounds=(0.1, 100.0), required=False)
GROOVE_DEPTH = Parameter("groove_depth", "mm", "tread groove depth; 0 for an untreaded heel",
                         default=0.0, bounds=(0.0, 100.0), required=False)
TREAD_ANGLE = Parameter("tread_angle", "deg", "turn of the block pattern from x towards y",
                        default=0.0, bounds=(-180.0, 180.0), required=False)
TEXTURE = Parameter("texture", "1", "true to cut the fine texture grooves, false for the same heel without "
                    "them (S6 against S6')", default=False, required=False)
TEXTURE_PITCH = Parameter("texture_pitch", "mm", "distance in x between fine mediolateral texture grooves",
                          default=2.0, bounds=(0.05, 50.0), required=False)
TEXTURE_WIDTH = Parameter("texture_width", "mm", "width of a texture groove (less than the pitch)",
                          default=1.0, bounds=(0.01, 50.0), required=False)
TEXTURE_DEPTH = Parameter("texture_depth", "mm", "depth of a texture groove (less than the tread groove depth)",
                          default=0.5, bounds=(0.001, 20.0), required=False)
PARAMETERS = (HEEL_LENGTH, HEEL_WIDTH, HEEL_THICKNESS, BEVEL_ANGLE, BEVEL_LENGTH, BEVEL_RADIUS,
              BLOCK_LENGTH, BLOCK_WIDTH, GROOVE_WIDTH, GROOVE_DEPTH, TREAD_ANGLE,
              TEXTURE, TEXTURE_PITCH, TEXTURE_WIDTH, TEXTURE_DEPTH)


def _si_default(parameter: Parameter) -> float:
    return parameter.default * parameter.si_factor


class GeometryParametricHeel:
    """A designed heel; lengths in m, angles in rad (the record factory's SI arguments)."""

    def __init__(self, *, heel_length: float = _si_default(HEEL_LENGTH),
                 heel_width: float = _si_default(HEEL_WIDTH),
                 heel_thickness: float = _si_default(HEEL_THICKNESS),
                 bevel_angle: float = 0.0, bevel_length: float = _si_default(BEVEL_LENGTH),
                 bevel_radius: float = 0.0,
                 block_length: float = _si_default(BLOCK_LENGTH), block_width: float = _si_default(BLOCK_WIDTH),
                 groove_width: float = _si_default(GROOVE_WIDTH), groove_depth: float = 0.0,
                 tread_angle: float = 0.0, texture: bool = False,
                 texture_pitch: float = _si_default(TEXTURE_PITCH),
                 texture_width: float = _si_default(TEXTURE_WIDTH),
                 texture_depth: float = _si_default(TEXTURE_DEPTH)):
        self.values = dict(heel_length=heel_length, heel_width=heel_width, heel_thickness=heel_thickness,
                           bevel_angle=bevel_angle, bevel_length=bevel_length, bevel_radius=bevel_radius,
                           block_length=block_length, block_width=block_width, groove_width=groove_width,
                           groove_depth=groove_depth, tread_angle=tread_angle, texture=texture,
                           texture_pitch=texture_pitch, texture_width=texture_width, texture_depth=texture_depth)
        for parameter in PARAMETERS:
            if parameter is not TEXTURE:
                checked_number(parameter, self.values[parameter.name])
        self.texture_on = checked_switch(TEXTURE, texture)
        self.length_m = float(heel_length)
        self.width_m = float(heel_width)
        self.thickness_m = float(heel_thickness)
        self.bevel = self._checked_bevel(bevel_angle, bevel_length, bevel_radius)
        self.tread = None
        if groove_depth > 0.0:
            self.tread = TreadPattern(block_length_m=float(block_length), block_width_m=float(block_width),
                                      groove_width_m=float(groove_width), depth_m=float(groove_depth),
                                      angle_rad=float(tread_angle), centre_x_m=0.5 * self.length_m)
        self.texture = self._checked_texture(texture_pitch, texture_width, texture_depth) \
            if self.texture_on else None
        if self.bevel.height_m + self.tread_depth_m >= self.thickness_m:
            if self.bevel.height_m == 0.0:
                culprit, value = GROOVE_DEPTH, groove_depth
            elif self.bevel.is_round:
                culprit, value = BEVEL_RADIUS, bevel_radius
            else:
                culprit, value = BEVEL_ANGLE, bevel_angle
            raise parameter_error(culprit, value, "bevel rise plus groove depth leave no material under the last",
                                  "bevel rise + groove or texture depth < heel_thickness_mm "
                                  f"({self.thickness_m * 1e3:g})")

    def _checked_bevel(self, angle_rad: float, length_m: float, radius_m: float) -> Bevel:
        if angle_rad > 0.0 and radius_m > 0.0:
            raise parameter_error(BEVEL_RADIUS, radius_m, "give a straight bevel (angle) or a rounded "
                                  "one (radius), not both", "bevel_radius_mm = 0 when bevel_angle_deg > 0")
        limit = f"({self.length_m * 1e3:g})"
        if angle_rad > 0.0 and not 0.0 < length_m <= self.length_m:
            raise parameter_error(BEVEL_LENGTH, length_m, "a straight bevel needs a length within the heel",
                                  f"0 < bevel_length_mm <= heel_length_mm {limit}")
        if radius_m > self.length_m:
            raise parameter_error(BEVEL_RADIUS, radius_m, "the rounded bevel is longer than the heel",
                                  f"bevel_radius_mm <= heel_length_mm {limit}")
        return Bevel(angle_rad=float(angle_rad), length_m=float(length_m), radius_m=float(radius_m))

    def _checked_texture(self, pitch_m: float, width_m: float, depth_m: float) -> TexturePattern:
        if width_m >= pitch_m:
            raise parameter_error(TEXTURE_WIDTH, width_m, "texture grooves as wide as their pitch leave no tread",
                                  f"texture_width_mm < texture_pitch_mm ({pitch_m * 1e3:g})")
        if self.tread is not None and depth_m >= self.tread.depth_m:
            raise parameter_error(TEXTURE_DEPTH, depth_m, "texture deeper than the tread grooves",
                                  f"texture_depth_mm < groove_depth_mm ({self.tread.depth_m * 1e3:g})")
        return TexturePattern(pitch_m=float(pitch_m), width_m=float(width_m), depth_m=float(depth_m))

    @classmethod
    def from_parameters(cls, **values_si: float) -> "GeometryParametricHeel":
        """The record factory: SI values keyed by parameter name."""
        return cls(**values_si)

    @property
    def tread_depth_m(self) -> float:
        """Depth (m) of the deepest cut into the bottom: tread grooves, else texture, else 0."""
        if self.tread is not None:
            return self.tread.depth_m
        return self.texture.depth_m if self.texture is not None else 0.0

    def _x_breaks(self) -> np.ndarray:
        breaks = [np.array([0.0, self.length_m, self.bevel.extent_m])]
        if self.tread is not None:
            breaks.append(self.tread.x_walls(self.length_m))
        if self.texture is not None:
            breaks.append(self.texture.x_walls(self.length_m))
        return np.concatenate(breaks)

    def _y_breaks(self) -> np.ndarray:
        breaks = [np.array([-0.5 * self.width_m, 0.5 * self.width_m])]
        if self.tread is not None:
            breaks.append(self.tread.y_walls(self.width_m))
        return np.concatenate(breaks)

    def _cut_depth_m(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Depth (m) above the bottom at which material starts, per plan position: 0 on a block face,
        the texture depth in a texture groove, the groove depth in a tread groove."""
        depth = np.zeros(np.broadcast(x_m, y_m).shape)
        in_tread_groove = np.zeros(depth.shape, dtype=bool)
        if self.tread is not None:
            in_tread_groove = np.broadcast_to(self.tread.in_groove(x_m, y_m), depth.shape)
        if self.texture is not None:
            in_texture = np.broadcast_to(self.texture.in_groove(x_m), depth.shape) & ~in_tread_groove
            depth[in_texture] = self.texture.depth_m
        if self.tread is not None:
            depth[in_tread_groove] = self.tread.depth_m
        return depth

    def volume_mesh(self, *, element_size_m: float,
                    contact_refinement: float = DEFAULT_CONTACT_REFINEMENT) -> VolumeMesh:
        element_size_m, contact_refinement = checked_mesh_size(element_size_m, contact_refinement)
        x_breaks = self._x_breaks()
        if self.bevel.is_round:
            # Equal arc steps along the quarter circle: its chords then converge at second order,
            # also near the posterior end where the circle turns vertical.
            steps = max(2, math.ceil(0.5 * math.pi * self.bevel.radius_m / element_size_m))
            angle = np.linspace(0.0, 0.5 * math.pi, steps + 1)
            x_breaks = np.concatenate([x_breaks, self.bevel.radius_m * (1.0 - np.cos(angle))])
        x_lines = subdivided_lines(x_breaks, element_size_m)
        y_lines = subdivided_lines(self._y_breaks(), element_size_m)
        tread_top = self.tread_depth_m
        level_breaks = [0.0, self.thickness_m, tread_top]
        if self.texture is not None:
            level_breaks.append(self.texture.depth_m)
        levels = graded_levels(np.array(level_breaks), first_m=element_size_m / contact_refinement,
                               largest_m=element_size_m)
        check_element_count((x_lines.size - 1) * (y_lines.size - 1) * (levels.size - 1), element_size_m)

        # Levels up to the deepest cut follow the bottom rigidly (cuts keep their depth on the
        # bevel); the ones above stretch linearly from there to the flat top.
        bottom = self.bevel.bottom_m(x_lines)[:, None, None]
        level = levels[None, None, :]
        body_fraction = (level - tread_top) / (self.thickness_m - tread_top)
        z_nodes = np.where(level <= tread_top, bottom + level,
                           bottom + tread_top + body_fraction * (self.thickness_m - bottom - tread_top))
        z_nodes = np.broadcast_to(z_nodes, (x_lines.size, y_lines.size, levels.size))

        x_mid = 0.5 * (x_lines[:-1] + x_lines[1:])
        y_mid = 0.5 * (y_lines[:-1] + y_lines[1:])
        cut = self._cut_depth_m(x_mid[:, None], y_mid[None, :])
        active = levels[None, None, :-1] >= cut[:, :, None] - 1e-12
        return extrude_columns(x_lines, y_lines, z_nodes, active)

    def _x_on_block(self, x_m: np.ndarray) -> np.ndarray:
        """For an aligned tread: whether x lies on a block row (y taken on the central block)."""
        if self.tread is None:
            return np.ones(np.shape(x_m), dtype=bool)
        return ~self.tread.in_groove(x_m, np.full(np.shape(x_m), self.tread.centre_y_m))

    def _y_on_block(self, y_m: np.ndarray) -> np.ndarray:
        if self.tread is None:
            return np.ones(np.shape(y_m), dtype=bool)
        return ~self.tread.in_groove(np.full(np.shape(y_m), self.tread.centre_x_m), y_m)

    def _x_in_texture(self, x_m: np.ndarray) -> np.ndarray:
        if self.texture is None:
            return np.zeros(np.shape(x_m), dtype=bool)
        return self.texture.in_groove(x_m)

    def footprint_area_m2(self) -> float | None:
        """Plan area (m^2) of the block faces that can touch the floor; None for a turned tread.

        An aligned groove network is the complement of (x on a block row) x (y on a block row),
        and the texture runs along y, so the footprint is a product of two interval lengths.
        """
        if self.tread is not None and not self.tread.aligned:
            return None
        half = 0.5 * self.width_m
        x_contact = interval_measure(self._x_breaks(), 0.0, self.length_m,
                                     lambda x: self._x_on_block(x) & ~self._x_in_texture(x))
        return x_contact * interval_measure(self._y_breaks(), -half, half, self._y_on_block)

    def volume_m3(self) -> float | None:
        """Volume (m^3) of the designed solid; None for a turned tread (resolved only to the mesh size).

        Cuts follow the bottom vertically, so each removes its plan area times its depth.
        """
        if self.tread is not None and not self.tread.aligned:
            return None
        half = 0.5 * self.width_m
        solid = self.width_m * (self.length_m * self.thickness_m - self.bevel.wedge_area_m2)
        y_on_block = interval_measure(self._y_breaks(), -half, half, self._y_on_block)
        texture_area = y_on_block * interval_measure(self._x_breaks(), 0.0, self.length_m,
                                                     lambda x: self._x_on_block(x) & self._x_in_texture(x))
        groove_area = self.length_m * self.width_m - self.footprint_area_m2() - texture_area
        groove_depth = self.tread.depth_m if self.tread is not None else 0.0
        texture_depth = self.texture.depth_m if self.texture is not None else 0.0
        return solid - groove_area * groove_depth - texture_area * texture_depth

    def describe(self) -> dict[str, Any]:
        return {"name": PARAMETRIC_HEEL.name, "parameters": describe_parameters(PARAMETERS, self.values),
                "bevel_height_m": self.bevel.height_m, "tread_exact": self.tread is None or self.tread.aligned,
                "footprint_area_m2": self.footprint_area_m2(), "volume_m3": self.volume_m3()}


PARAMETRIC_HEEL = GeometrySourceRecord(
    name="parametric-heel",
    description="designed heel block: flat or beveled, tread blocks and fine texture, structured hexahedra",
    parameters=PARAMETERS,
    factory=GeometryParametricHeel.from_parameters,
)
