"""Frictionless penalty contact of a body's boundary nodes with a rigid floor: a tilted plane or a height map.

(a) Plane through `point` with unit `normal` (pointing out of the floor, into the body). A node at
x with gap g = n.(x - point) < 0 is pushed with f = k (-g) n: the floor under a heel, tilted by
the shoe-floor angle about the mediolateral axis (and optionally laterally), in the shoe frame.

(b) Height map z_f(x, y), sampled on a uniform grid that repeats in x and y, bilinear in each cell
(for 3-D micro runs). With the vertical penetration d = z_f(x, y) - z > 0 the floor pushes with

    f = k d (-dz_f/dx, -dz_f/dy, 1),

the gradient of the penalty potential k d^2 / 2, so the force is along the floor normal (the
contact is frictionless: every tangential force is deformation, i.e. hysteresis, force) and it
stores and returns energy exactly (the potential is continuous across cells). The vertical
penetration is the normal one times sqrt(1 + |grad z_f|^2), which only rescales the penalty on
slopes. The node's normal force (for its pressure) is |f|; the summed normal force of the step is
the z part, the nominal load F_N the last balances (sum_i p_i A_i exceeds it on sloped flanks).

Both are potential forces; k per node is set at build time (shoetrib.solid3d.model). In discrete
time a node that enters or leaves contact, or crosses a cell edge, within a step does not return its
penalty energy exactly; so the contact forces' work is integrated every step with the mid-step
velocity (contact_power_kernel, launched after the integrator), and the work less the penalty energy
stored is the contact's numerical loss, shown on its own in the energy account.

Contact pressure and area per contact face (the rule, evaluated by the two face kernels below):
each node's tributary area t_n is a quarter of the current area of every contact face it belongs
to, and its pressure is p_n = f_n / t_n with f_n its normal force. A face with c of its 4 nodes in
contact has contact area A_i = c/4 * (its current area) and pressure p_i = mean of p_n over those
c nodes (the other nodes carry no force). Then p_i A_i = sum over its nodes of f_n times the
node's share of the face, so sum_i p_i A_i equals the total normal force exactly, and the total
contact area sum_i A_i is the tributary area of the nodes in contact (the 3-D form of the 2-D
micro rule: a node in contact contributes its share of each facet it bounds).
"""

import warp as wp

from .reductions3d import (
    SUM_CONTACT_AREA,
    SUM_CONTACT_ENERGY,
    SUM_CONTACT_FORCE_X,
    SUM_CONTACT_FORCE_Y,
    SUM_CONTACT_FORCE_Z,
    SUM_CONTACT_NODES,
    SUM_CONTACT_NORMAL_FORCE,
    SUM_CONTACT_POWER,
)


@wp.struct
class RigidPlane:
    """point: wp.vec3, m, a point of the floor plane. normal: wp.vec3, unit, out of the floor into the body."""

    point: wp.vec3
    normal: wp.vec3


@wp.struct
class HeightMap:
    """heights: (count_x, count_y) float, m, z_f at (origin_x + i spacing_x, origin_y + j spacing_y).
    spacing_x, spacing_y, origin_x, origin_y: m. The floor repeats with periods count * spacing."""

    heights: wp.array2d(dtype=float)
    spacing_x: float
    spacing_y: float
    origin_x: float
    origin_y: float


@wp.func
def _wrapped_cell(s: float, count: int) -> wp.vec2:
    """(cell index in [0, count), fraction in [0, 1)) of the grid coordinate s, periodic."""
    cell = wp.floor(s)
    i = int(cell) % count
    if i < 0:
        i += count
    return wp.vec2(float(i), s - cell)


@wp.func
def height_map_sample(floor: HeightMap, x: float, y: float) -> wp.vec3:
    """(z_f, dz_f/dx, dz_f/dy) at (x, y): m, 1, 1, from the periodic bilinear samples."""
    count_x = floor.heights.shape[0]
    count_y = floor.heights.shape[1]
    cx = _wrapped_cell((x - floor.origin_x) / floor.spacing_x, count_x)
    cy = _wrapped_cell((y - floor.origin_y) / floor.spacing_y, count_y)
    i = int(cx[0])
    j = int(cy[0])
    tx = cx[1]
    ty = cy[1]
    i1 = (i + 1) % count_x
    j1 = (j + 1) % count_y
    z00 = floor.heights[i, j]
    z10 = floor.heights[i1, j]
    z01 = floor.heights[i, j1]
    z11 = floor.heights[i1, j1]
    z0 = z00 + tx * (z10 - z00)
    z1 = z01 + tx * (z11 - z01)
    slope_x = ((1.0 - ty) * (z10 - z00) + ty * (z11 - z01)) / floor.spacing_x
    slope_y = (z1 - z0) / floor.spacing_y
    return wp.vec3(z0 + ty * (z1 - z0), slope_x, slope_y)


@wp.func
def _add_contact_sums(step_sums: wp.array(dtype=float), f: wp.vec3, normal_force: float, energy: float):
    wp.atomic_add(step_sums, SUM_CONTACT_NORMAL_FORCE, normal_force)
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_X, f[0])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_Y, f[1])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_Z, f[2])
    wp.atomic_add(step_sums, SUM_CONTACT_NODES, 1.0)
    wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, energy)


@wp.kernel
def plane_contact_kernel(
    # model
    node_reference_position: wp.array(dtype=wp.vec3),
    contact_nodes: wp.array(dtype=int),
    contact_stiffness: wp.array(dtype=float),
    plane: RigidPlane,
    # state in
    displacement: wp.array(dtype=wp.vec3),
    # out
    force: wp.array(dtype=wp.vec3),
    contact_force: wp.array(dtype=wp.vec3),
    contact_normal_force: wp.array(dtype=float),
    contact_penetration: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    c = wp.tid()
    node = contact_nodes[c]
    position = node_reference_position[node] + displacement[node]
    penetration = -wp.dot(plane.normal, position - plane.point)
    contact_penetration[c] = penetration
    if penetration <= 0.0:
        contact_force[c] = wp.vec3(0.0)
        contact_normal_force[c] = 0.0
        return
    stiffness = contact_stiffness[c]
    magnitude = stiffness * penetration
    f = plane.normal * magnitude
    contact_force[c] = f
    contact_normal_force[c] = magnitude
    wp.atomic_add(force, node, f)
    _add_contact_sums(step_sums, f, magnitude, 0.5 * magnitude * penetration)


@wp.kernel
def height_map_contact_kernel(
    # model
    node_reference_position: wp.array(dtype=wp.vec3),
    contact_nodes: wp.array(dtype=int),
    contact_stiffness: wp.array(dtype=float),
    floor: HeightMap,
    # state in
    displacement: wp.array(dtype=wp.vec3),
    # out
    force: wp.array(dtype=wp.vec3),
    contact_force: wp.array(dtype=wp.vec3),
    contact_normal_force: wp.array(dtype=float),
    contact_penetration: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    c = wp.tid()
    node = contact_nodes[c]
    position = node_reference_position[node] + displacement[node]
    surface = height_map_sample(floor, position[0], position[1])
    penetration = surface[0] - position[2]
    contact_penetration[c] = penetration
    if penetration <= 0.0:
        contact_force[c] = wp.vec3(0.0)
        contact_normal_force[c] = 0.0
        return
    stiffness = contact_stiffness[c]
    f = wp.vec3(-surface[1], -surface[2], 1.0) * (stiffness * penetration)
    contact_force[c] = f
    contact_normal_force[c] = wp.length(f)
    wp.atomic_add(force, node, f)
    # The summed normal force is the part along z, the direction the last pushes in: F_N.
    _add_contact_sums(step_sums, f, f[2], 0.5 * stiffness * penetration * penetration)


@wp.kernel
def contact_power_kernel(
    # model
    contact_nodes: wp.array(dtype=int),
    # state: the contact forces of this step and the velocities either side of it
    contact_force: wp.array(dtype=wp.vec3),
    velocity_old: wp.array(dtype=wp.vec3),
    velocity_new: wp.array(dtype=wp.vec3),
    # out
    step_sums: wp.array(dtype=float),
):
    """Power of the floor's forces on the body with the mid-step velocity, f . (v(n-1/2) + v(n+1/2)) / 2."""
    c = wp.tid()
    f = contact_force[c]
    if f[0] != 0.0 or f[1] != 0.0 or f[2] != 0.0:
        node = contact_nodes[c]
        wp.atomic_add(step_sums, SUM_CONTACT_POWER, 0.5 * wp.dot(f, velocity_old[node] + velocity_new[node]))


@wp.kernel
def zero_kernel(values: wp.array(dtype=float)):
    values[wp.tid()] = 0.0


@wp.kernel
def contact_face_area_kernel(
    # model
    face_slots: wp.array(dtype=wp.vec4i),
    face_nodes: wp.array(dtype=wp.vec4i),
    face_reference: wp.array2d(dtype=wp.vec3),
    # state in
    displacement: wp.array(dtype=wp.vec3),
    # out (tributary_area must be zero on entry)
    face_area: wp.array(dtype=float),
    tributary_area: wp.array(dtype=float),
):
    """Current area of each contact face (half the cross product of its diagonals) and the nodes' quarters."""
    k = wp.tid()
    nodes = face_nodes[k]
    slots = face_slots[k]
    p0 = face_reference[k, 0] + displacement[nodes[0]]
    p1 = face_reference[k, 1] + displacement[nodes[1]]
    p2 = face_reference[k, 2] + displacement[nodes[2]]
    p3 = face_reference[k, 3] + displacement[nodes[3]]
    area = 0.5 * wp.length(wp.cross(p2 - p0, p3 - p1))
    face_area[k] = area
    for i in range(4):
        wp.atomic_add(tributary_area, slots[i], 0.25 * area)


@wp.kernel
def contact_face_pressure_kernel(
    # model
    face_slots: wp.array(dtype=wp.vec4i),
    # state in
    contact_normal_force: wp.array(dtype=float),
    tributary_area: wp.array(dtype=float),
    face_area: wp.array(dtype=float),
    # out
    face_contact_area: wp.array(dtype=float),
    face_pressure: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """Contact area A_i (m^2) and pressure p_i (Pa) of each face by the rule in the module docstring."""
    k = wp.tid()
    slots = face_slots[k]
    count = float(0.0)
    pressure_sum = float(0.0)
    for i in range(4):
        f = contact_normal_force[slots[i]]
        if f > 0.0:
            count += 1.0
            pressure_sum += f / tributary_area[slots[i]]
    area = 0.25 * count * face_area[k]
    pressure = float(0.0)
    if count > 0.0:
        pressure = pressure_sum / count
    face_contact_area[k] = area
    face_pressure[k] = pressure
    wp.atomic_add(step_sums, SUM_CONTACT_AREA, area)


def launch_plane_contact(model, state, contacts, floor, ledger, *, device=None, record_cmd=False):
    """Add the plane's penalty forces at `state` into `state.force`; fill the node arrays of `contacts`."""
    return wp.launch(plane_contact_kernel, dim=model.contact_node_count,
                     inputs=[model.node_reference_position, model.contact_nodes, model.contact_stiffness, floor,
                             state.displacement],
                     outputs=[state.force, contacts.force, contacts.normal_force, contacts.penetration,
                              ledger.step_sums],
                     device=device, record_cmd=record_cmd)


def launch_height_map_contact(model, state, contacts, floor, ledger, *, device=None, record_cmd=False):
    """Add the height map's penalty forces at `state` into `state.force`; fill the node arrays of `contacts`."""
    return wp.launch(height_map_contact_kernel, dim=model.contact_node_count,
                     inputs=[model.node_reference_position, model.contact_nodes, model.contact_stiffness, floor,
                             state.displacement],
                     outputs=[state.force, contacts.force, contacts.normal_force, contacts.penetration,
                              ledger.step_sums],
                     device=device, record_cmd=record_cmd)


def launch_contact_faces(model, state, contacts, ledger, *, device=None, record_cmd=False):
    """Per-face contact area and pressure from the node forces of the last contact launch (three launches;
    a list of their commands when recording)."""
    return [
        wp.launch(zero_kernel, dim=model.contact_node_count, inputs=[], outputs=[contacts.tributary_area],
                  device=device, record_cmd=record_cmd),
        wp.launch(contact_face_area_kernel, dim=model.contact_face_count,
                  inputs=[model.contact_face_slots, model.contact_face_nodes, model.contact_face_reference,
                          state.displacement],
                  outputs=[contacts.face_area, contacts.tributary_area], device=device, record_cmd=record_cmd),
        wp.launch(contact_face_pressure_kernel, dim=model.contact_face_count,
                  inputs=[model.contact_face_slots, contacts.normal_force, contacts.tributary_area,
                          contacts.face_area],
                  outputs=[contacts.face_contact_area, contacts.face_pressure, ledger.step_sums], device=device,
                  record_cmd=record_cmd),
    ]


def launch_contact_power(model, state_before, state_after, contacts, ledger, *, device=None, record_cmd=False):
    """Add the contact forces' power of the step from `state_before` to `state_after` (after the integrator)."""
    return wp.launch(contact_power_kernel, dim=model.contact_node_count,
                     inputs=[model.contact_nodes, contacts.force, state_before.velocity, state_after.velocity],
                     outputs=[ledger.step_sums], device=device, record_cmd=record_cmd)
