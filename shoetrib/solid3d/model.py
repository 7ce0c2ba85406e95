"""Containers of the 3-D explicit solid model, split by lifetime: Model, State, Contacts, Control, Ledger.

Vectors are (x, y, z) in the frame of the mesh (for a heel: the shoe frame, x anterior, y
mediolateral, z up). Quantities are whole-body: mass kg, force N, energy J, area m^2.
`build_model` assembles a Model from a mesh, a material law and a floor.
"""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from shoetrib.explicit.containers import LeapfrogState, LedgerArrays
from shoetrib.foundation.errors import InputError
from shoetrib.kernels.contact3d import HeightMap, RigidPlane
from shoetrib.kernels.element_hex import vec8i
from shoetrib.kernels.integrate3d import PRESCRIBED_FULL, PRESCRIBED_NORMAL, IntegratorParameters
from shoetrib.kernels.last3d import LAST_VELOCITY, LastParameters
from shoetrib.kernels.reductions3d import SERIES_CHANNELS, SUM_SLOTS, TOTAL_SLOTS, LedgerParameters

from .floor import HeightMapFloor, PlaneFloor
from .geometry import hex_geometry, quad_areas
from .mesh import SolidMesh
from .options import Solid3DOptions, TopConstraint


class Model:
    """Static description of the body: mesh, masses, element geometry, boundary sets, material, floor.

    Built once by `build_model`; never written during a run.
    """

    def __init__(self):
        self.device = "cpu"
        """Warp device of every array."""
        self.mesh: SolidMesh | None = None
        """The mesh the model was built from (numpy, host)."""
        self.node_count = 0
        self.element_count = 0
        self.contact_node_count = 0
        self.contact_face_count = 0
        self.boundary_node_count = 0
        self.node_reference_position = None
        """(nodes,) wp.vec3, m: reference coordinates."""
        self.node_mass = None
        """(nodes,) float, kg: lumped mass, after mass scaling."""
        self.node_prescribed = None
        """(nodes,) int: PRESCRIBED_NONE, _FULL (moves with the last) or _NORMAL (along the normal only)."""
        self.node_free_mask = None
        """(nodes,) wp.vec3, 1: 1 for a free direction (x, y, z), 0 for a fixed one."""
        self.boundary_nodes = None
        """(top nodes,) int: node indices held by the last."""
        self.contact_nodes = None
        """(contact nodes,) int: node indices on contact faces."""
        self.contact_stiffness = None
        """(contact nodes,) float, N/m: penalty stiffness."""
        self.contact_reference_area = None
        """(contact nodes,) float, m^2: tributary area in the reference configuration."""
        self.contact_face_nodes = None
        """(faces,) wp.vec4i: node indices of each contact face."""
        self.contact_face_slots = None
        """(faces,) wp.vec4i: the same nodes as indices into the contact-node arrays."""
        self.contact_face_reference = None
        """(faces, 4) wp.vec3, m: corner coordinates as the face sees them (periodic images)."""
        self.contact_rule = "nodes"
        """"nodes" (rules (a), (b) of kernels.contact3d) or "facet" (rule (c), height maps only)."""
        self.contact_face_penalty = None
        """(faces,) float, Pa/m: penalty per unit area k = s M / L_e of the face rule."""
        self.contact_subdivisions = 1
        """m: the face rule cuts each face into m x m sub-cells of 2 x 2 Gauss points."""
        self.element_nodes = None
        """(elements,) vec8i: node indices, VTK order."""
        self.element_gradient = None
        """(elements, 8) wp.vec3, 1/m: mean gradient b_I = (1/V0) dV/dX_I."""
        self.element_hourglass_shape = None
        """(elements, 8) wp.vec4, 1: Flanagan-Belytschko hourglass vectors of the four patterns."""
        self.element_volume = None
        """(elements,) float, m^3: reference volume."""
        self.element_hourglass_stiffness = None
        """(elements,) float, N/m: hourglass spring k."""
        self.element_length = None
        """(elements,) float, m: characteristic length V / A_max."""
        self.element_density = None
        """(elements,) float, kg/m^3: density after mass scaling."""
        self.element_wave_speed = None
        """(elements,) float, m/s: dilatational wave speed sqrt((K + 4/3 G0) / density)."""
        self.element_extra_omega_sq = None
        """(elements,) float, 1/s^2: the hourglass and contact-penalty parts of the element's omega_max^2."""
        self.material = None
        """The law's Warp struct value (material.warp_material())."""
        self.material_law = None
        """The material law object (shoetrib.contracts.material.MaterialLaw)."""
        self.history_slots = 0
        self.floor = None
        """Warp struct of the floor: RigidPlane or HeightMap (shoetrib.kernels.contact3d)."""
        self.floor_geometry: PlaneFloor | HeightMapFloor | None = None
        """The host description of the floor."""
        self.floor_normal = np.array([0.0, 0.0, 1.0])
        """(3,) float64, unit: the plane's normal, or z for a height map; the last moves along -normal."""
        self.top_constraint = TopConstraint.FULL
        self.physical_mass = 0.0
        """kg, body mass before mass scaling."""
        self.added_mass_fraction = 0.0
        """(scaled mass - physical mass) / physical mass."""
        self.boundary_mass = 0.0
        """kg, mass of the nodes held by the last."""
        self.height = 0.0
        """m, extent of the body along the floor normal."""
        self.lowest_mode_estimate = 0.0
        """rad/s, the sway (shear) mode of the body held at its top: (pi / 2) c_s / height."""
        self.stable_time_step = 0.0
        """s, 2 / omega_max of the scaled model (before the safety factor)."""
        self.time_step = 0.0
        """s, the step the solver starts with: safety * stable_time_step (it shrinks as elements are
        compressed, see SolidSolver3D.update_time_step)."""


class State(LeapfrogState):
    """One time level of the leapfrog scheme (shoetrib.explicit.containers.LeapfrogState), in (x, y, z).

    Displacement and velocity are relative to the frame sliding with the last (Control.frame_offset; at
    rest on a plane floor).
    """

    def __init__(self, model: Model):
        super().__init__(model, wp.vec3)


class Contacts:
    """Per-node and per-face contact output of the last step (faces: when evaluated)."""

    def __init__(self, model: Model):
        device = model.device
        nodes, faces = model.contact_node_count, model.contact_face_count
        self.force = wp.zeros(nodes, dtype=wp.vec3, device=device)
        """(contact nodes,) wp.vec3, N: force of the floor on the node."""
        self.normal_force = wp.zeros(nodes, dtype=float, device=device)
        """(contact nodes,) float, N: its normal component (plane: f.n; height map: |f|)."""
        self.penetration = wp.zeros(nodes, dtype=float, device=device)
        """(contact nodes,) float, m: penetration into the floor, positive in contact."""
        self.tributary_area = wp.zeros(nodes, dtype=float, device=device)
        """(contact nodes,) float, m^2: a quarter of the current area of each adjacent contact face."""
        self.face_area = wp.zeros(faces, dtype=float, device=device)
        """(faces,) float, m^2: current area of each contact face."""
        self.face_contact_area = wp.zeros(faces, dtype=float, device=device)
        """(faces,) float, m^2: A_i, the face's real contact area."""
        self.face_pressure = wp.zeros(faces, dtype=float, device=device)
        """(faces,) float, Pa: p_i, the face's contact pressure (0 out of contact)."""
        self.face_normal_force = wp.zeros(faces, dtype=float, device=device)
        """(faces,) float, N: the face rule's force along z on each face."""


class Control:
    """The rigid last and the step parameters: structs set by the host between chunks, and the last's state."""

    def __init__(self, model: Model):
        device = model.device
        normal = wp.vec3(*model.floor_normal.astype(np.float32))
        self.last = LastParameters()
        """LastParameters struct (shoetrib.kernels.last3d): mode, speeds, load, mass, damping."""
        self.last.mode = LAST_VELOCITY
        self.last.normal = normal
        self.last.mass = model.boundary_mass
        self.last.boundary_mass = model.boundary_mass
        self.last.ramp_time = 1.0
        self.last.load_ramp_time = 1.0
        self.last.normal_only = int(model.top_constraint is TopConstraint.NORMAL)
        self.integrator = IntegratorParameters()
        """IntegratorParameters struct: time step (s), damping rate (1/s), floor normal."""
        self.integrator.time_step = model.time_step
        self.integrator.damping = 0.0
        self.integrator.normal = normal
        self.last_velocity = wp.zeros(1, dtype=wp.vec3, device=device)
        """(1,) wp.vec3, m/s: last velocity of the current half step."""
        self.last_displacement = wp.zeros(1, dtype=wp.vec3, device=device)
        """(1,) wp.vec3, m: last displacement since the start."""
        self.last_reaction = wp.zeros(1, dtype=wp.vec3, device=device)
        """(1,) wp.vec3, N: force of the last on the body's top nodes."""
        # On a height map (the micro path) the body's state is relative to a frame sliding with the last,
        # so float32 displacements do not carry the distance slid; on a plane (heel) the frame stays at rest.
        self.last.sliding_frame = int(isinstance(model.floor_geometry, HeightMapFloor))
        self.frame_velocity = wp.zeros(1, dtype=wp.vec3, device=device)
        """(1,) wp.vec3, m/s: velocity of the sliding frame over the current half step (kernels.last3d)."""
        self.frame_velocity_previous = wp.zeros(1, dtype=wp.vec3, device=device)
        """(1,) wp.vec3, m/s: the same over the half step before."""
        self.frame_offset = wp.zeros(2, dtype=wp.float64, device=device)
        """(2,) float64, m: how far the sliding frame has moved in x and y (absolute x = X + u + this)."""


class Ledger(LedgerArrays):
    """Per-step sums (N, m^2, J, W by slot), float64 running totals, the recorded series and the status flag
    of the 3-D ledger kernel (kernels.reductions3d)."""

    def __init__(self, model: Model, options: Solid3DOptions, row_count: int):
        super().__init__(model, options, row_count, sum_slots=SUM_SLOTS, total_slots=TOTAL_SLOTS,
                         series_channels=SERIES_CHANNELS, parameters=LedgerParameters())
        self.parameters.normal = wp.vec3(*model.floor_normal.astype(np.float32))


def _contact_sets(mesh: SolidMesh, geometry):
    """Contact nodes, face slots, reference tributary areas and the element height under each node."""
    nodes = mesh.contact_nodes
    slot_of = np.full(mesh.node_count, -1, dtype=np.int64)
    slot_of[nodes] = np.arange(len(nodes))
    slots = slot_of[mesh.contact_faces]
    face_area = quad_areas(mesh.contact_face_positions)
    if np.any(face_area <= 0.0):
        raise InputError("degenerate contact face", key="mesh.contact_faces",
                         value=f"face {int(np.argmin(face_area))}", valid="area > 0")
    element_height = geometry.volume[mesh.contact_face_elements] / face_area
    tributary = np.zeros(len(nodes))
    height_sum = np.zeros(len(nodes))
    count = np.zeros(len(nodes))
    np.add.at(tributary, slots.ravel(), np.repeat(0.25 * face_area, 4))
    np.add.at(height_sum, slots.ravel(), np.repeat(element_height, 4))
    np.add.at(count, slots.ravel(), 1.0)
    return nodes, slots, tributary, height_sum / count


def face_subdivisions(mesh: SolidMesh, floor: HeightMapFloor, *, limit: int = 16) -> int:
    """m of the face rule: the fewest sub-cells per face side such that no sub-cell is wider than a
    floor cell in x or y (then every floor cell under a face holds Gauss points; kernels.contact3d).

    InputError when more than `limit` are needed: the floor is then much finer than the mesh, which
    cannot follow it; the mesh resolves no more than its element size.
    """
    corners = mesh.contact_face_positions
    span_x = np.ptp(corners[:, :, 0], axis=1).max()
    span_y = np.ptp(corners[:, :, 1], axis=1).max()
    needed = int(math.ceil(max(span_x / floor.spacing_x, span_y / floor.spacing_y) - 1e-9))
    if needed > limit:
        raise InputError("the floor's height map is much finer than the contact faces", key="floor.spacing",
                         value=f"faces {max(span_x, span_y):.3e} m, floor cells "
                               f"{min(floor.spacing_x, floor.spacing_y):.3e} m",
                         valid=f"at most {limit} floor cells per face side: refine the mesh or resample the map")
    return max(1, needed)


def _free_mask(mesh: SolidMesh, fixed_directions) -> np.ndarray:
    mask = np.ones((mesh.node_count, 3))
    if fixed_directions is not None:
        fixed = np.asarray(fixed_directions, dtype=bool)
        if fixed.shape != (mesh.node_count, 3):
            raise InputError("fixed_directions must flag (x, y, z) for every node", key="fixed_directions",
                             value=fixed.shape, valid=f"shape ({mesh.node_count}, 3)")
        mask[fixed] = 0.0
    return mask


def build_model(mesh: SolidMesh, material, floor: PlaneFloor | HeightMapFloor, *,
                options: Solid3DOptions = Solid3DOptions(), top_constraint: TopConstraint = TopConstraint.FULL,
                fixed_directions=None, device: str = "cpu") -> Model:
    """Assemble the Model: geometry, (scaled) masses, hourglass and penalty stiffness, stable time step.

    `material` follows shoetrib.contracts.material.MaterialLaw. `fixed_directions`: optional (nodes, 3) bool,
    True where a node's velocity component (x, y, z) is held at zero (symmetry planes, plane strain).
    """
    top_constraint = TopConstraint(top_constraint)
    if isinstance(floor, HeightMapFloor):
        for period, floor_period, axis in ((mesh.periodic_lengths[0], floor.period_x, "x"),
                                           (mesh.periodic_lengths[1], floor.period_y, "y")):
            ratio = period / floor_period
            if period > 0.0 and (abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1):
                raise InputError(f"a block periodic in {axis} must span a whole number of floor periods",
                                 key=f"floor.period_{axis}",
                                 value=f"block {period:.6e} m, floor period {floor_period:.6e} m",
                                 valid="block length = n * floor period, n >= 1")
    elif not isinstance(floor, PlaneFloor):
        raise InputError("unknown floor", key="floor", value=type(floor).__name__, valid="PlaneFloor or HeightMapFloor")
    geometry = hex_geometry(mesh.element_node_positions)
    shear_modulus = float(material.instantaneous_shear_modulus)
    wave_modulus = float(material.bulk_modulus) + 4.0 / 3.0 * shear_modulus
    density = float(material.density)
    gradient_sq = (geometry.gradient ** 2).sum(axis=(1, 2))
    # For a cube of side h, k = (8/3) G V b.b = 4 G h, and the bending patterns (u_x ~ xi eta, ...) of
    # amplitude a store k a^2 / 2 = 2 G h a^2, the exact pure-bending energy (2/3) E a^2 h of an
    # incompressible cube (E = 3 G). It is the 2-D quad's formula (shoetrib.micro.model) in 3-D.
    hourglass_modulus = shear_modulus if options.hourglass_shear_modulus is None else options.hourglass_shear_modulus
    hourglass_stiffness = options.hourglass_coefficient * (8.0 / 3.0) * hourglass_modulus * geometry.volume * gradient_sq

    contact_nodes, face_slots, tributary, element_height = _contact_sets(mesh, geometry)
    face_rule = isinstance(floor, HeightMapFloor) and options.contact_rule == "facet"
    penalty_modulus = options.penalty_modulus(face_rule, float(material.bulk_modulus), shear_modulus)
    # The face rule's consistent penalty matrix K_ab = k int N_a N_b dA has positive entries, so by
    # Gershgorin its largest eigenvalue over the node masses is at most max_a (sum_b K_ab) / m_a =
    # k t_a / m_a: the node rule's spring, which therefore bounds both in the stable step.
    contact_stiffness = penalty_modulus * tributary / element_height
    face_element_height = geometry.volume[mesh.contact_face_elements] / quad_areas(mesh.contact_face_positions)
    face_penalty = penalty_modulus / face_element_height
    subdivisions = face_subdivisions(mesh, floor) if face_rule else 1
    # On a height-map slope s the penalty pushes along (-s_x, -s_y, 1): its stiffness along the floor
    # normal is k (1 + |s|^2), which is what the node rings with (the 2-D model counts it the same way).
    normal_stiffness_factor = 1.0 + floor.max_slope_sq if isinstance(floor, HeightMapFloor) else 1.0

    def frequencies_sq(element_density):
        """Per-element omega^2 (1/s^2), per-node contact omega^2, node masses and wave speeds."""
        wave_speed = np.sqrt(wave_modulus / element_density)
        q = options.linear_viscosity * wave_speed
        element_step = geometry.length / (q + np.sqrt(q * q + wave_speed ** 2))
        omega_sq = (2.0 / element_step) ** 2 + hourglass_stiffness / (element_density * geometry.volume)
        masses = np.zeros(mesh.node_count)
        np.add.at(masses, mesh.element_nodes.ravel(), np.repeat(element_density * geometry.volume / 8.0, 8))
        node_contact_sq = np.zeros(mesh.node_count)
        node_contact_sq[contact_nodes] = normal_stiffness_factor * contact_stiffness / masses[contact_nodes]
        return omega_sq, node_contact_sq, masses, wave_speed

    def local_omega_sq(omega_sq, node_contact_sq):
        """omega^2 bound per element: its own, plus the stiffest penalty spring on its nodes."""
        return omega_sq + node_contact_sq[mesh.element_nodes].max(axis=1)

    element_density = np.full(mesh.element_count, density)
    omega_sq, node_contact_sq, masses, wave_speed = frequencies_sq(element_density)
    physical_mass = float(masses.sum())
    target_step = options.mass_scaling_time_step
    if options.mass_scaling_quantile is not None:
        element_steps = 2.0 / np.sqrt(local_omega_sq(omega_sq, node_contact_sq))
        target_step = options.time_step_safety * float(np.quantile(element_steps, options.mass_scaling_quantile))
    if target_step is not None:
        target_sq = (2.0 * options.time_step_safety / target_step) ** 2
        for _ in range(3):  # the penalty term depends on the node masses, which the scaling changes
            worst = local_omega_sq(omega_sq, node_contact_sq)
            element_density = element_density * np.maximum(1.0, worst / target_sq)
            omega_sq, node_contact_sq, masses, wave_speed = frequencies_sq(element_density)
    stable_step = 2.0 / math.sqrt(float(local_omega_sq(omega_sq, node_contact_sq).max()))
    extra_omega_sq = hourglass_stiffness / (element_density * geometry.volume) \
        + node_contact_sq[mesh.element_nodes].max(axis=1)

    if isinstance(floor, PlaneFloor):
        floor_normal = floor.normal
        floor_struct = RigidPlane()
        floor_struct.point = wp.vec3(*floor.point.astype(np.float32))
        floor_struct.normal = wp.vec3(*floor.normal.astype(np.float32))
    else:
        floor_normal = np.array([0.0, 0.0, 1.0])
        floor_struct = HeightMap()
        floor_struct.heights = wp.array(floor.heights.astype(np.float32), dtype=float, device=device)
        floor_struct.spacing_x, floor_struct.spacing_y = float(floor.spacing_x), float(floor.spacing_y)
        floor_struct.origin_x, floor_struct.origin_y = float(floor.origin_x), float(floor.origin_y)

    prescribed = np.zeros(mesh.node_count, dtype=np.int32)
    prescribed[mesh.top_nodes] = PRESCRIBED_FULL if top_constraint is TopConstraint.FULL else PRESCRIBED_NORMAL
    heights = mesh.node_positions @ floor_normal
    total_volume = float(geometry.volume.sum())
    shear_speed = math.sqrt(shear_modulus * total_volume / float(masses.sum()))

    def array(values, dtype):
        return wp.array(np.ascontiguousarray(values), dtype=dtype, device=device)

    model = Model()
    model.device = device
    model.mesh = mesh
    model.node_count = mesh.node_count
    model.element_count = mesh.element_count
    model.contact_node_count = len(contact_nodes)
    model.contact_face_count = len(mesh.contact_faces)
    model.boundary_node_count = len(mesh.top_nodes)
    model.node_reference_position = array(mesh.node_positions.astype(np.float32), wp.vec3)
    model.node_mass = array(masses.astype(np.float32), float)
    model.node_prescribed = array(prescribed, int)
    model.node_free_mask = array(_free_mask(mesh, fixed_directions).astype(np.float32), wp.vec3)
    model.boundary_nodes = array(mesh.top_nodes.astype(np.int32), int)
    model.contact_nodes = array(contact_nodes.astype(np.int32), int)
    model.contact_stiffness = array(contact_stiffness.astype(np.float32), float)
    model.contact_reference_area = array(tributary.astype(np.float32), float)
    model.contact_face_nodes = array(mesh.contact_faces.astype(np.int32), wp.vec4i)
    model.contact_face_slots = array(face_slots.astype(np.int32), wp.vec4i)
    model.contact_face_reference = array(mesh.contact_face_positions.astype(np.float32), wp.vec3)
    model.contact_rule = "facet" if face_rule else "nodes"
    model.contact_face_penalty = array(face_penalty.astype(np.float32), float)
    model.contact_subdivisions = int(subdivisions)
    model.element_nodes = array(mesh.element_nodes.astype(np.int32), vec8i)
    model.element_gradient = array(geometry.gradient.astype(np.float32), wp.vec3)
    model.element_hourglass_shape = array(geometry.hourglass_shape.astype(np.float32), wp.vec4)
    model.element_volume = array(geometry.volume.astype(np.float32), float)
    model.element_hourglass_stiffness = array(hourglass_stiffness.astype(np.float32), float)
    model.element_length = array(geometry.length.astype(np.float32), float)
    model.element_density = array(element_density.astype(np.float32), float)
    model.element_wave_speed = array(wave_speed.astype(np.float32), float)
    model.element_extra_omega_sq = array(extra_omega_sq.astype(np.float32), float)
    model.material_law = material
    model.material = material.warp_material()
    model.history_slots = int(material.history_slots)
    model.floor = floor_struct
    model.floor_geometry = floor
    model.floor_normal = np.asarray(floor_normal, dtype=float)
    model.top_constraint = top_constraint
    model.physical_mass = physical_mass
    model.added_mass_fraction = float(masses.sum()) / physical_mass - 1.0
    model.boundary_mass = float(masses[mesh.top_nodes].sum())
    model.height = float(heights.max() - heights.min())
    model.lowest_mode_estimate = 0.5 * math.pi * shear_speed / model.height
    model.stable_time_step = stable_step
    model.time_step = options.time_step_safety * stable_step
    return model
