"""Containers of the 2-D explicit micro model, split by lifetime: Model, State, Contacts, Control, Ledger.

Plane strain: every extensive quantity is per metre of depth (mass kg/m, force N/m, energy J/m,
area m^2/m). Vectors are (x, z): x is the sliding direction, z points up, away from the floor.
`build_model` assembles a Model from a mesh, a material law and a floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from shoetrib.explicit.containers import LeapfrogState, LedgerArrays
from shoetrib.foundation.errors import InputError
from shoetrib.kernels.contact2d import FloorProfile
from shoetrib.kernels.plate2d import PLATE_VELOCITY, PlateParameters
from shoetrib.kernels.reductions2d import SERIES_CHANNELS, SUM_SLOTS, TOTAL_SLOTS, LedgerParameters

from .floor import SampledFloor
from .mesh import BlockMesh
from .options import ContactRule, SolverOptions

HOURGLASS_PATTERN = np.array([1.0, -1.0, 1.0, -1.0])


@dataclass(frozen=True)
class ElementGeometry:
    """Reference geometry of each quad at its centre (numpy, float64).

    gradient: (elements, 4, 2), 1/m, b0_I = dN_I/dX. area: (elements,), m^2 per m. length:
    (elements,), m, characteristic length area / longest edge. hourglass_shape: (elements, 4), 1.
    """

    gradient: np.ndarray
    area: np.ndarray
    length: np.ndarray
    hourglass_shape: np.ndarray


def element_geometry(element_node_positions: np.ndarray) -> ElementGeometry:
    """One-point gradients, areas, characteristic lengths and hourglass vectors of quads (E, 4, 2)."""
    x = element_node_positions[..., 0]
    z = element_node_positions[..., 1]
    area = 0.5 * ((x[:, 2] - x[:, 0]) * (z[:, 3] - z[:, 1]) - (x[:, 3] - x[:, 1]) * (z[:, 2] - z[:, 0]))
    if np.any(area <= 0.0):
        bad = int(np.argmin(area))
        raise InputError("element with non-positive area (nodes must run counter-clockwise)", key="mesh",
                         value=f"element {bad}, area {area[bad]:.3e} m^2", valid="area > 0")
    right = [1, 2, 3, 0]
    left = [3, 0, 1, 2]
    bx = (z[:, right] - z[:, left]) / (2.0 * area[:, None])
    bz = (x[:, left] - x[:, right]) / (2.0 * area[:, None])
    hx = x @ HOURGLASS_PATTERN
    hz = z @ HOURGLASS_PATTERN
    shape = 0.25 * (HOURGLASS_PATTERN[None, :] - hx[:, None] * bx - hz[:, None] * bz)
    edges = np.linalg.norm(element_node_positions[:, right] - element_node_positions, axis=-1)
    length = area / edges.max(axis=1)
    return ElementGeometry(np.stack([bx, bz], axis=-1), area, length, shape)


class Model:
    """Static description of the block: mesh, masses, element geometry, boundary sets, material, floor.

    Built once by `build_model`; never written during a run. Periodic node pairing: a periodic block
    has no separate right-boundary nodes; each right node is merged with its left partner (one node,
    one set of unknowns), and the elements across the seam see that node at its reference position
    shifted by +periodic_length, which their gradients and hourglass vectors carry, as do the
    contact neighbour offsets. Since the kernels work on displacements, nothing else needs the seam.
    """

    def __init__(self):
        self.device = "cpu"
        """Warp device of every array."""
        self.mesh: BlockMesh | None = None
        """The mesh the model was built from (numpy, host)."""
        self.node_count = 0
        self.element_count = 0
        self.contact_node_count = 0
        self.boundary_node_count = 0
        self.periodic_length = 0.0
        """m; 0 for a block with free sides."""
        self.nominal_length = 0.0
        """m, length of the block along x: the nominal contact area per metre of depth, m^2/m."""
        self.node_reference_position = None
        """(nodes,) wp.vec2, m: reference coordinates."""
        self.node_mass = None
        """(nodes,) float, kg/m: lumped mass, after mass scaling."""
        self.node_prescribed = None
        """(nodes,) int: 1 for the top nodes driven by the plate, 0 for free nodes."""
        self.boundary_nodes = None
        """(top nodes,) int: node indices driven by the plate."""
        self.contact_nodes = None
        """(contact nodes,) int: bottom node indices, ordered by x."""
        self.contact_neighbors = None
        """(contact nodes,) wp.vec2i: left and right neighbours along the bottom (-1: none)."""
        self.contact_offset_left = None
        """(contact nodes,) wp.vec2, m: reference vector from the node to its left neighbour (periodic image)."""
        self.contact_offset_right = None
        """(contact nodes,) wp.vec2, m: reference vector to the right neighbour."""
        self.contact_reference_length = None
        """(contact nodes,) float, m: the node's share of the bottom facets in the reference configuration."""
        self.contact_stiffness = None
        """(contact nodes,) float, N/m per m of depth (Pa): the node rule's penalty stiffness."""
        self.facet_stiffness = None
        """(contact nodes,) float, Pa/m: the facet rule's penalty per unit length of the facet from the node
        to its right neighbour (0 where there is none)."""
        self.contact_rule = ContactRule.FACET
        self.element_nodes = None
        """(elements,) wp.vec4i: node indices, counter-clockwise."""
        self.element_gradient_x = None
        """(elements,) wp.vec4, 1/m: dN_I/dX at the element centre."""
        self.element_gradient_z = None
        """(elements,) wp.vec4, 1/m: dN_I/dZ at the element centre."""
        self.element_hourglass_shape = None
        """(elements,) wp.vec4, 1: Flanagan-Belytschko hourglass vector gamma."""
        self.element_area = None
        """(elements,) float, m^2 per m: reference area."""
        self.element_hourglass_stiffness = None
        """(elements,) float, N/m per m (Pa): hourglass spring k."""
        self.element_length = None
        """(elements,) float, m: characteristic length (area / longest edge)."""
        self.element_density = None
        """(elements,) float, kg/m^3: density after mass scaling."""
        self.element_wave_speed = None
        """(elements,) float, m/s: dilatational wave speed sqrt((K + 4/3 G0) / density)."""
        self.material = None
        """The law's Warp struct value (material.warp_material())."""
        self.material_law = None
        """The material law object (shoetrib.contracts.material.MaterialLaw)."""
        self.history_slots = 0
        self.floor: FloorProfile | None = None
        """Warp struct of the floor samples."""
        self.floor_samples: SampledFloor | None = None
        self.physical_mass = 0.0
        """kg/m, block mass before mass scaling."""
        self.added_mass_fraction = 0.0
        """(scaled mass - physical mass) / physical mass."""
        self.stable_time_step = 0.0
        """s, 2 / omega_max of the scaled model (before the safety factor)."""
        self.time_step = 0.0
        """s, the step the solver takes: safety * stable_time_step."""


class State(LeapfrogState):
    """One time level of the leapfrog scheme (shoetrib.explicit.containers.LeapfrogState), in (x, z).

    Displacement and velocity are relative to a frame that slides with the top plate along x
    (Control.frame_offset, float64, and the plate's x velocity): the absolute displacement is
    u + (frame_offset, 0). Float32 then carries only the deformation, not the sliding distance,
    whose round-off (its ulp doubles at every power of two of metres) would otherwise enter the
    strains and the bulk-viscous rates of a long run.
    """

    def __init__(self, model: Model):
        super().__init__(model, wp.vec2)
        self.contact_force = wp.zeros(model.node_count, dtype=wp.vec2, device=model.device)
        """(nodes,) wp.vec2, N/m: the floor's share of `force` (zero off the contact)."""


class Contacts:
    """Contact output of the last step: per node (node rule) or per facet (facet rule; facet c runs from
    contact node c to its right neighbour). `node_forces` and `node_lengths` give either per node."""

    def __init__(self, model: Model):
        device = model.device
        count = model.contact_node_count
        self.rule = model.contact_rule
        self.neighbor_index = _right_neighbor_index(model)
        self.force = wp.zeros(count, dtype=wp.vec2, device=device)
        """(contact nodes,) wp.vec2, N/m: force of the floor on the node (node rule)."""
        self.penetration = wp.zeros(count, dtype=float, device=device)
        """(contact nodes,) float, m: z_f(x) - z at the node, positive below the floor (both rules)."""
        self.length = wp.zeros(count, dtype=float, device=device)
        """(contact nodes,) float, m: the node's contribution to the real contact area per depth (node rule)."""
        self.facet_force_start = wp.zeros(count, dtype=wp.vec2, device=device)
        """(contact nodes,) wp.vec2, N/m: force of the floor through facet c on its start node (facet rule)."""
        self.facet_force_end = wp.zeros(count, dtype=wp.vec2, device=device)
        """(contact nodes,) wp.vec2, N/m: force of the floor through facet c on its end node (facet rule)."""
        self.facet_length = wp.zeros(count, dtype=float, device=device)
        """(contact nodes,) float, m: length of facet c below the floor (facet rule)."""

    def node_forces(self) -> np.ndarray:
        """(contact nodes, 2) float64, N/m: the floor's force on each contact node (host copy)."""
        if self.rule == ContactRule.NODES:
            return self.force.numpy().astype(float)
        forces = self.facet_force_start.numpy().astype(float)
        end = self.facet_force_end.numpy().astype(float)
        has_end = self.neighbor_index >= 0
        np.add.at(forces, self.neighbor_index[has_end], end[has_end])
        return forces

    def node_lengths(self) -> np.ndarray:
        """(contact nodes,) float64, m: contact length per node (a facet's goes half to each end node)."""
        if self.rule == ContactRule.NODES:
            return self.length.numpy().astype(float)
        facet = self.facet_length.numpy().astype(float)
        lengths = 0.5 * facet
        has_end = self.neighbor_index >= 0
        np.add.at(lengths, self.neighbor_index[has_end], 0.5 * facet[has_end])
        return lengths


def _right_neighbor_index(model: Model) -> np.ndarray:
    """(contact nodes,) int: the contact index of each contact node's right neighbour, -1 for none."""
    neighbors = model.contact_neighbors.numpy()[:, 1]
    index_of = {int(n): i for i, n in enumerate(model.contact_nodes.numpy())}
    return np.array([index_of.get(int(n), -1) if n >= 0 else -1 for n in neighbors], dtype=np.int64)


class Control:
    """The top plate: its parameters (set by the host between chunks of steps) and its state."""

    def __init__(self, model: Model):
        device = model.device
        self.plate = PlateParameters()
        """PlateParameters struct (see shoetrib.kernels.plate2d): mode, speeds, load, damping."""
        self.plate.mode = PLATE_VELOCITY
        self.plate.ramp_time = 1.0
        self.plate.boundary_mass = 0.0
        self.plate_velocity = wp.zeros(1, dtype=wp.vec2, device=device)
        """(1,) wp.vec2, m/s: plate velocity of the current half step."""
        self.plate_velocity_previous = wp.zeros(1, dtype=wp.vec2, device=device)
        """(1,) wp.vec2, m/s: plate velocity of the half step before (the frame's velocity change)."""
        self.frame_offset = wp.zeros(1, dtype=wp.float64, device=device)
        """(1,) float64, m: how far the sliding frame (and the plate) has moved along x since the start."""
        self.plate_displacement = wp.zeros(1, dtype=wp.vec2, device=device)
        """(1,) wp.vec2, m: plate displacement since the start."""
        self.plate_reaction = wp.zeros(1, dtype=wp.vec2, device=device)
        """(1,) wp.vec2, N/m: force of the plate on the block's top nodes."""


class Ledger(LedgerArrays):
    """Per-step sums (N/m, m, J/m, W/m by slot), float64 running totals, the recorded series and the status
    flag of the 2-D ledger kernel (kernels.reductions2d)."""

    def __init__(self, model: Model, options: SolverOptions, row_count: int):
        super().__init__(model, options, row_count, sum_slots=SUM_SLOTS, total_slots=TOTAL_SLOTS,
                         series_channels=SERIES_CHANNELS, parameters=LedgerParameters())


def _bottom_facets(mesh: BlockMesh):
    """Left-right neighbours, reference offsets and the element above each bottom facet."""
    bottom = mesh.bottom_nodes
    order = {int(n): i for i, n in enumerate(bottom)}
    count = len(bottom)
    neighbors = -np.ones((count, 2), dtype=np.int64)
    offsets = np.zeros((count, 2, 2))
    facet_element = {}
    for e, (ids, positions) in enumerate(zip(mesh.element_nodes, mesh.element_node_positions)):
        for a in range(4):
            b = (a + 1) % 4
            if int(ids[a]) in order and int(ids[b]) in order:
                ia, ib = order[int(ids[a])], order[int(ids[b])]
                # Counter-clockwise: a bottom edge runs left (a) to right (b).
                neighbors[ia, 1] = ids[b]
                neighbors[ib, 0] = ids[a]
                offsets[ia, 1] = positions[b] - positions[a]
                offsets[ib, 0] = positions[a] - positions[b]
                facet_element[(ia, ib)] = e
    return neighbors, offsets, facet_element


def build_model(mesh: BlockMesh, material, floor: SampledFloor, *, options: SolverOptions = SolverOptions(),
                device: str = "cpu") -> Model:
    """Assemble the Model: geometry, (scaled) masses, hourglass and penalty stiffness, stable time step.

    `material` follows shoetrib.contracts.material.MaterialLaw (Warp struct and functions plus density,
    instantaneous shear modulus and bulk modulus).
    """
    if mesh.periodic_length > 0.0:
        ratio = mesh.periodic_length / floor.period
        if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
            raise InputError("a periodic block must span a whole number of floor periods", key="floor.period",
                             value=f"block {mesh.periodic_length:.6e} m, floor period {floor.period:.6e} m",
                             valid="block length = n * floor period, n >= 1")
    geometry = element_geometry(mesh.element_node_positions)
    shear_modulus = float(material.instantaneous_shear_modulus)
    wave_modulus = float(material.bulk_modulus) + 4.0 / 3.0 * shear_modulus
    density = float(material.density)
    gradient_sq = (geometry.gradient ** 2).sum(axis=(1, 2))
    hourglass_modulus = shear_modulus if options.hourglass_shear_modulus is None else options.hourglass_shear_modulus
    hourglass_stiffness = options.hourglass_coefficient * (8.0 / 3.0) * hourglass_modulus * geometry.area * gradient_sq

    neighbors, offsets, facet_element = _bottom_facets(mesh)
    count = len(mesh.bottom_nodes)
    facet_length = np.zeros((count, 2))
    facet_height = np.zeros((count, 2))
    for (ia, ib), e in facet_element.items():
        length = np.linalg.norm(offsets[ia, 1])
        facet_length[ia, 1] = facet_length[ib, 0] = length
        facet_height[ia, 1] = facet_height[ib, 0] = geometry.length[e]
    reference_length = 0.5 * facet_length.sum(axis=1)
    heights = np.where(facet_height > 0.0, facet_height, np.nan)
    element_height = np.nanmean(heights, axis=1)
    contact_stiffness = options.contact_penalty_scale * wave_modulus * reference_length / element_height
    facet_stiffness = np.zeros(count)
    for (ia, _), e in facet_element.items():
        facet_stiffness[ia] = options.contact_penalty_scale * wave_modulus / geometry.length[e]
    # On a flank of slope s the penalty pushes along (-s, 1): its stiffness along the normal is k (1 + s^2).
    # The facet rule's stiffness on a node (row sum of k L [[1/3, 1/6], [1/6, 1/3]] over its two facets)
    # is the node rule's k l, so one bound serves both.
    normal_stiffness_factor = 1.0 + float(np.max(floor.facet_slopes ** 2))

    adjacent = [[] for _ in range(mesh.node_count)]
    for e, ids in enumerate(mesh.element_nodes):
        for n in ids:
            adjacent[int(n)].append(e)

    def frequencies_sq(element_density):
        """Per-element omega^2 (1/s^2) and the contact nodes' added omega^2 at these densities."""
        wave_speed = np.sqrt(wave_modulus / element_density)
        q = options.linear_viscosity * wave_speed
        element_step = geometry.length / (q + np.sqrt(q * q + wave_speed ** 2))
        omega_sq = (2.0 / element_step) ** 2 + hourglass_stiffness / (element_density * geometry.area)
        masses = np.zeros(mesh.node_count)
        np.add.at(masses, mesh.element_nodes.ravel(), np.repeat(element_density * geometry.area / 4.0, 4))
        contact_sq = normal_stiffness_factor * contact_stiffness / masses[mesh.bottom_nodes]
        return omega_sq, contact_sq, masses, wave_speed

    def local_omega_sq(omega_sq, contact_sq):
        """omega^2 bound per element: its own, plus the penalty springs on its bottom nodes."""
        worst = omega_sq.copy()
        for c, node in enumerate(mesh.bottom_nodes):
            for e in adjacent[int(node)]:
                worst[e] = max(worst[e], omega_sq[e] + contact_sq[c])
        return worst

    element_density = np.full(mesh.element_count, density)
    omega_sq, contact_sq, masses, wave_speed = frequencies_sq(element_density)
    physical_mass = float(masses.sum())
    if options.mass_scaling_time_step is not None:
        target_sq = (2.0 * options.time_step_safety / options.mass_scaling_time_step) ** 2
        for _ in range(3):  # the penalty term depends on the node masses, which the scaling changes
            worst = local_omega_sq(omega_sq, contact_sq)
            element_density = element_density * np.maximum(1.0, worst / target_sq)
            omega_sq, contact_sq, masses, wave_speed = frequencies_sq(element_density)
    stable_step = 2.0 / math.sqrt(float(local_omega_sq(omega_sq, contact_sq).max()))

    model = Model()
    model.device = device
    model.mesh = mesh
    model.node_count = mesh.node_count
    model.element_count = mesh.element_count
    model.contact_node_count = count
    model.boundary_node_count = len(mesh.top_nodes)
    model.periodic_length = mesh.periodic_length
    model.nominal_length = mesh.width
    prescribed = np.zeros(mesh.node_count, dtype=np.int32)
    prescribed[mesh.top_nodes] = 1

    def array(values, dtype):
        return wp.array(np.ascontiguousarray(values), dtype=dtype, device=device)

    model.node_reference_position = array(mesh.node_positions.astype(np.float32), wp.vec2)
    model.node_mass = array(masses.astype(np.float32), float)
    model.node_prescribed = array(prescribed, int)
    model.boundary_nodes = array(mesh.top_nodes.astype(np.int32), int)
    model.contact_nodes = array(mesh.bottom_nodes.astype(np.int32), int)
    model.contact_neighbors = array(neighbors.astype(np.int32), wp.vec2i)
    model.contact_offset_left = array(offsets[:, 0].astype(np.float32), wp.vec2)
    model.contact_offset_right = array(offsets[:, 1].astype(np.float32), wp.vec2)
    model.contact_reference_length = array(reference_length.astype(np.float32), float)
    model.contact_stiffness = array(contact_stiffness.astype(np.float32), float)
    model.facet_stiffness = array(facet_stiffness.astype(np.float32), float)
    model.contact_rule = options.contact_rule
    model.element_nodes = array(mesh.element_nodes.astype(np.int32), wp.vec4i)
    model.element_gradient_x = array(geometry.gradient[..., 0].astype(np.float32), wp.vec4)
    model.element_gradient_z = array(geometry.gradient[..., 1].astype(np.float32), wp.vec4)
    model.element_hourglass_shape = array(geometry.hourglass_shape.astype(np.float32), wp.vec4)
    model.element_area = array(geometry.area.astype(np.float32), float)
    model.element_hourglass_stiffness = array(hourglass_stiffness.astype(np.float32), float)
    model.element_length = array(geometry.length.astype(np.float32), float)
    model.element_density = array(element_density.astype(np.float32), float)
    model.element_wave_speed = array(wave_speed.astype(np.float32), float)
    model.material_law = material
    model.material = material.warp_material()
    model.history_slots = int(material.history_slots)
    model.floor_samples = floor
    model.floor = FloorProfile()
    model.floor.heights = array(floor.heights.astype(np.float32), float)
    model.floor.spacing = float(floor.spacing)
    model.floor.origin = float(floor.origin)
    model.physical_mass = physical_mass
    model.added_mass_fraction = float(masses.sum()) / physical_mass - 1.0
    model.stable_time_step = stable_step
    model.time_step = options.time_step_safety * stable_step
    return model
