"""The contract every geometry object follows.

A geometry object, as a geometry-source record's factory returns it, offers:

- ``volume_mesh(*, element_size_m, contact_refinement=4.0) -> shoetrib.meshing.VolumeMesh``:
  a solid mesh of the outsole (heel) in the shoe frame (x anterior, y mediolateral, z up, lowest
  point at z = 0, x = 0 at the posterior end, y = 0 on the mediolateral centre), with the
  ground-facing contact faces (outward normals down), the top nodes the rigid last holds and a
  quality report. `element_size_m` (m) is the largest in-plane element edge and the thickest
  layer; `contact_refinement` (>= 1) is how many times thinner the layer on the contact surface
  is, the layers in between growing by at most 1.3 from one to the next.
- ``describe() -> dict``: a JSON-ready summary: the record name, the parameters in their config
  units, and what the source found or computed (sizes, analytic volume, detected heel end).

String-valued parameters (file path, units, axes) are declared with unit "1" and a string
default, which the study config checks as a string; their closed sets of choices are enums
checked by the factory, which raises a ParameterError naming the key, the value and the choices.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from shoetrib.meshing.volume_mesh import VolumeMesh

DEFAULT_CONTACT_REFINEMENT = 4.0


@runtime_checkable
class Geometry(Protocol):
    """What studies and the FE model may rely on from any geometry source."""

    def volume_mesh(self, *, element_size_m: float,
                    contact_refinement: float = DEFAULT_CONTACT_REFINEMENT) -> VolumeMesh: ...

    def describe(self) -> dict[str, Any]: ...
