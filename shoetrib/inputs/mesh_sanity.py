"""Meshes that cannot give a right answer, refused at config validation with the remedy named.

An explicit hexahedral (3-D) or quadrilateral (2-D) model with one element through a body has no
bending and no pressure gradient in that direction: with one-point integration nearly all its
strain energy goes into the hourglass control, and the "result" is the stabilisation's. These
checks need only the resolved config (no mesh is built), so they run before any compute:

- a parametric heel gets at least MIN_ELEMENTS elements through its length, width and thickness;
- a micro block's contact element is smaller than the block: at least MIN_ELEMENTS elements
  along its length and through its height.

They apply to every study whose resolved tables describe such a mesh (heel-contact, shoe-cof,
wear and the micro sweep), whatever their study kind is called.
"""

from __future__ import annotations

from typing import Any

from shoetrib.foundation.errors import InputError

MIN_ELEMENTS = 2
PARAMETRIC_HEEL = "parametric-heel"
MICRO_SWEEP_KIND = "micro-sweep"


def check_meshes(sections: dict[str, Any], registry) -> None:
    """Raise InputError for the first mesh in a resolved run's tables that cannot resolve its body."""
    geometry, mesh = sections.get("geometry"), sections.get("mesh")
    if isinstance(geometry, dict) and isinstance(mesh, dict):
        check_heel_mesh(geometry, mesh)
    block = sections.get("block")
    if isinstance(block, dict) and "contact_element_um" in block:
        check_micro_block(block, where="block")
    micro = sections.get("micro")
    if isinstance(micro, dict) and "contact_element_um" in micro:
        # Whole-shoe studies run their micro sweeps on the micro-sweep study's default block, with
        # the height the whole-shoe study gives where it gives one.
        block = {"contact_element_um": micro["contact_element_um"], **_default_block(registry)}
        if _number(micro, "block_height_um") is not None:
            block["height_um"] = _number(micro, "block_height_um")
        check_micro_block(block, where="micro", defaults=True)


def _number(table: dict[str, Any], key: str) -> float | None:
    value = table.get(key)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def check_heel_mesh(geometry: dict[str, Any], mesh: dict[str, Any]) -> None:
    """At least MIN_ELEMENTS elements through the parametric heel's length, width and thickness."""
    if geometry.get("source") != PARAMETRIC_HEEL:
        return  # a mesh file's dimensions are known only once the file is read and meshed
    element_mm = _number(mesh, "element_size_mm")
    refinement = _number(mesh, "contact_refinement") or 1.0
    if element_mm is None or element_mm <= 0.0:
        return
    for key in ("heel_length_mm", "heel_width_mm"):
        size_mm = _number(geometry, key)
        if size_mm is not None and size_mm / element_mm < MIN_ELEMENTS - 1e-9:
            raise InputError(
                f"the element is larger than half the heel ({key.removeprefix('heel_').removesuffix('_mm')} "
                f"{size_mm:g} mm): fewer than {MIN_ELEMENTS} elements through it, so the heel cannot bend "
                "and the hourglass control carries the load", key="mesh.element_size_mm", value=element_mm,
                valid=f"<= {size_mm / MIN_ELEMENTS:g} mm (geometry.{key} / {MIN_ELEMENTS})")
    thickness_mm = _number(geometry, "heel_thickness_mm")
    if thickness_mm is not None:
        layers = _thickness_layers(thickness_mm, element_mm, refinement)
        if layers < MIN_ELEMENTS:
            raise InputError(
                f"the mesh puts {layers} element(s) through the heel thickness ({thickness_mm:g} mm), fewer "
                f"than {MIN_ELEMENTS}", key="mesh.element_size_mm", value=element_mm,
                valid=f"element_size_mm / contact_refinement <= {thickness_mm / MIN_ELEMENTS:g} mm "
                      "(a smaller element size or a larger mesh.contact_refinement)")


def _thickness_layers(thickness_mm: float, element_mm: float, refinement: float) -> int:
    import numpy as np

    from shoetrib.meshing.hex_structured import graded_levels

    levels = graded_levels(np.array([0.0, thickness_mm * 1e-3]), first_m=element_mm * 1e-3 / max(refinement, 1.0),
                           largest_m=element_mm * 1e-3)
    return int(levels.size - 1)


def _default_block(registry) -> dict[str, float]:
    from shoetrib.foundation.records import PluginKind

    try:
        schema = registry.get(PluginKind.STUDY_KIND, MICRO_SWEEP_KIND).schema["block"]
    except (InputError, KeyError):
        return {}
    defaults = {}
    for key in ("length_um", "height_um"):
        spec = schema.field(key)
        if spec is not None and spec.default is not None:
            defaults[key] = float(spec.default)
    return defaults


def check_micro_block(block: dict[str, Any], *, where: str, defaults: bool = False) -> None:
    """The micro contact element smaller than the block: MIN_ELEMENTS along its length and height."""
    element_um = _number(block, "contact_element_um")
    if element_um is None or element_um <= 0.0:
        return
    for key in ("length_um", "height_um"):
        size_um = _number(block, key)
        if size_um is not None and size_um > 0.0 and size_um / element_um < MIN_ELEMENTS - 1e-9:  # 0: automatic
            which = (f"the micro block's {key} ({size_um:g} um: the micro sweep's default block, its height "
                     "micro.block_height_um where given)") if defaults else f"block.{key} ({size_um:g} um)"
            raise InputError(f"the micro contact element is not smaller than the block: fewer than {MIN_ELEMENTS} "
                             f"elements through {which}", key=f"{where}.contact_element_um", value=element_um,
                             valid=f"<= {size_um / MIN_ELEMENTS:g} um")
