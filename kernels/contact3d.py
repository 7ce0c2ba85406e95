"""Frictionless penalty contact of a body's bottom with a rigid floor: a tilted plane (node rule) or a height
map (facet rule (c), the default, or node rule (b) for comparison).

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

(c) Height map, facet-integrated (contact_rule "facet", the default for height maps; (b) is kept
as the comparison rule "nodes"). The penalty energy is integrated over each bottom quadrilateral face,

    E = sum over faces of  integral over the face of  k/2 <z_f(x, y) - z>^2 dA,

with x(xi, eta) the face's bilinear interpolation of its 4 current corners, dA the reference area
element and k (Pa/m) the penalty per unit area. The integral is taken by a sub-cell Gauss rule:
the face's parameter square is cut into m x m sub-cells with 2 x 2 Gauss points each, m chosen at
build time (shoetrib.solid3d.model) so that a sub-cell is no wider than a floor cell. Every floor
cell under a face then holds Gauss points, so a floor peak (a sample higher than its neighbours)
is felt by the face over all four cells around it, wherever it sits: it cannot pass through the
face between the nodes, which is what the node rule lets it do. The force on corner a is the exact
negative gradient of the discrete sum,

    f_a = sum over the face's points q of  w_q J0_q k <d_q> N_a(q) (-dz_f/dx, -dz_f/dy, 1),

(d the vertical penetration, N_a the bilinear shape function, w_q J0_q the point's reference
area), so the force field is conservative by construction and the step's penalty energy is the
same sum. The contact area is the measure of the faces' overlap with the floor: the current area
weights w_q J_q of the points in contact, summed; a face's pressure is its force along z over that
area, so sum_i p_i A_i is exactly F_N.

Contact pressure and area per contact face under the node rule (b) (evaluated by the two face kernels below):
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
def frame_shift(floor: HeightMap, frame_offset: wp.array(dtype=wp.float64)) -> wp.vec2:
    """m, the sliding frame's offset (x, y) reduced modulo the floor's periods in float64.

    The body's displacements are relative to a frame sliding with the last (kernels.last3d); the
    floor is looked up at X + u + this shift. Reduced first, the shift is below one period, so the
    float32 sum keeps the round-off of a position within one period however far the block has slid."""
    period_x = wp.float64(floor.heights.shape[0]) * wp.float64(floor.spacing_x)
    period_y = wp.float64(floor.heights.shape[1]) * wp.float64(floor.spacing_y)
    offset_x = frame_offset[0]
    offset_y = frame_offset[1]
    offset_x = offset_x - wp.floor(offset_x / period_x) * period_x
    offset_y = offset_y - wp.floor(offset_y / period_y) * period_y
    return wp.vec2(float(offset_x), float(offset_y))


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
    frame_offset: wp.array(dtype=wp.float64),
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
    shift = frame_shift(floor, frame_offset)
    surface = height_map_sample(floor, position[0] + shift[0], position[1] + shift[1])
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


@wp.func
def _face_point(reference: wp.array2d(dtype=wp.vec3), displacement: wp.array(dtype=wp.vec3), nodes: wp.vec4i,
                k: int, xi: float, eta: float, current: int) -> wp.mat33:
    """Rows: the point x(xi, eta), dx/dxi and dx/deta of face k, current (current = 1) or reference (0)."""
    x = wp.vec3(0.0)
    dxi = wp.vec3(0.0)
    deta = wp.vec3(0.0)
    for a in range(4):
        # Corners 0, 1, 2, 3 at (xi, eta) = (-1, -1), (1, -1), (1, 1), (-1, 1): any cyclic order works.
        sa = float(1.0)
        ta = float(1.0)
        if a == 0 or a == 3:
            sa = -1.0
        if a == 0 or a == 1:
            ta = -1.0
        p = reference[k, a]
        if current == 1:
            p = p + displacement[nodes[a]]
        x += p * (0.25 * (1.0 + sa * xi) * (1.0 + ta * eta))
        dxi += p * (0.25 * sa * (1.0 + ta * eta))
        deta += p * (0.25 * ta * (1.0 + sa * xi))
    return wp.matrix_from_rows(x, dxi, deta)


@wp.kernel
def height_map_face_contact_kernel(
    # model
    face_nodes: wp.array(dtype=wp.vec4i),
    face_slots: wp.array(dtype=wp.vec4i),
    face_reference: wp.array2d(dtype=wp.vec3),
    face_penalty: wp.array(dtype=float),
    subdivisions: int,
    floor: HeightMap,
    # state in
    displacement: wp.array(dtype=wp.vec3),
    frame_offset: wp.array(dtype=wp.float64),
    # out (contact_force, face_contact_area and face_normal_force must be zero on entry)
    force: wp.array(dtype=wp.vec3),
    contact_force: wp.array(dtype=wp.vec3),
    face_contact_area: wp.array(dtype=float),
    face_normal_force: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """One Gauss point of one face per thread: rule (c) of the module docstring."""
    tid = wp.tid()
    side = 2 * subdivisions
    per_face = side * side
    k = tid // per_face
    q = tid - k * per_face
    qi = q % side
    qj = q // side
    gauss = 0.5773502691896258  # 1 / sqrt(3)
    width = 1.0 / float(subdivisions)  # half the sub-cell's width in (xi, eta)
    gi = -gauss
    if qi % 2 == 1:
        gi = gauss
    gj = -gauss
    if qj % 2 == 1:
        gj = gauss
    xi = -1.0 + width * (2.0 * float(qi // 2) + 1.0 + gi)
    eta = -1.0 + width * (2.0 * float(qj // 2) + 1.0 + gj)
    nodes = face_nodes[k]
    now = _face_point(face_reference, displacement, nodes, k, xi, eta, 1)
    x = now[0]
    shift = frame_shift(floor, frame_offset)
    surface = height_map_sample(floor, x[0] + shift[0], x[1] + shift[1])
    penetration = surface[0] - x[2]
    if penetration <= 0.0:
        return
    before = _face_point(face_reference, displacement, nodes, k, xi, eta, 0)
    weight = width * width  # the Gauss weight of the point in (xi, eta)
    reference_area = weight * wp.length(wp.cross(before[1], before[2]))
    current_area = weight * wp.length(wp.cross(now[1], now[2]))
    magnitude = face_penalty[k] * penetration * reference_area
    f = wp.vec3(-surface[1], -surface[2], 1.0) * magnitude
    slots = face_slots[k]
    for a in range(4):
        sa = float(1.0)
        ta = float(1.0)
        if a == 0 or a == 3:
            sa = -1.0
        if a == 0 or a == 1:
            ta = -1.0
        share = f * (0.25 * (1.0 + sa * xi) * (1.0 + ta * eta))
        wp.atomic_add(force, nodes[a], share)
        wp.atomic_add(contact_force, slots[a], share)
    wp.atomic_add(face_contact_area, k, current_area)
    wp.atomic_add(face_normal_force, k, f[2])
    wp.atomic_add(step_sums, SUM_CONTACT_NORMAL_FORCE, f[2])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_X, f[0])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_Y, f[1])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_Z, f[2])
    wp.atomic_add(step_sums, SUM_CONTACT_AREA, current_area)
    wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, 0.5 * magnitude * penetration)


@wp.kernel
def clear_face_contact_kernel(contact_force: wp.array(dtype=wp.vec3), face_contact_area: wp.array(dtype=float),
                              face_normal_force: wp.array(dtype=float)):
    """Zero the accumulators of rule (c); thread i clears contact node i and face i (where they exist)."""
    i = wp.tid()
    if i < contact_force.shape[0]:
        contact_force[i] = wp.vec3(0.0)
    if i < face_contact_area.shape[0]:
        face_contact_area[i] = 0.0
        face_normal_force[i] = 0.0


@wp.kernel
def finish_face_contact_kernel(
    contact_force: wp.array(dtype=wp.vec3),
    face_contact_area: wp.array(dtype=float),
    face_normal_force: wp.array(dtype=float),
    # out
    contact_normal_force: wp.array(dtype=float),
    face_pressure: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """Node normal forces |f| (N) and counts of rule (c), and each face's pressure F_z / A (Pa)."""
    i = wp.tid()
    if i < contact_force.shape[0]:
        magnitude = wp.length(contact_force[i])
        contact_normal_force[i] = magnitude
        if magnitude > 0.0:
            wp.atomic_add(step_sums, SUM_CONTACT_NODES, 1.0)
    if i < face_contact_area.shape[0]:
        area = face_contact_area[i]
        pressure = float(0.0)
        if area > 0.0:
            pressure = face_normal_force[i] / area
        face_pressure[i] = pressure


@wp.kernel
def contact_power_kernel(
    # model
    contact_nodes: wp.array(dtype=int),
    # state: the contact forces of this step and the velocities either side of it
    contact_force: wp.array(dtype=wp.vec3),
    velocity_old: wp.array(dtype=wp.vec3),
    velocity_new: wp.array(dtype=wp.vec3),
    frame_velocity_previous: wp.array(dtype=wp.vec3),
    frame_velocity: wp.array(dtype=wp.vec3),
    # out
    step_sums: wp.array(dtype=float),
):
    """Power of the floor's forces on the body with the mid-step velocity, f . (v(n-1/2) + v(n+1/2)) / 2,
    absolute velocities (the state's are relative to the sliding frame, kernels.integrate3d)."""
    c = wp.tid()
    f = contact_force[c]
    if f[0] != 0.0 or f[1] != 0.0 or f[2] != 0.0:
        node = contact_nodes[c]
        absolute_old = velocity_old[node] + frame_velocity_previous[0]
        absolute_new = velocity_new[node] + frame_velocity[0]
        wp.atomic_add(step_sums, SUM_CONTACT_POWER, 0.5 * wp.dot(f, absolute_old + absolute_new))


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


def launch_plane_contact(model, state, contacts, floor, ledger, frame_offset=None, *, device=None,
                         record_cmd=False):
    """Add the plane's penalty forces at `state` into `state.force`; fill the node arrays of `contacts`.

    frame_offset is not used: on a plane the state is absolute (the sliding frame stays at rest)."""
    return wp.launch(plane_contact_kernel, dim=model.contact_node_count,
                     inputs=[model.node_reference_position, model.contact_nodes, model.contact_stiffness, floor,
                             state.displacement],
                     outputs=[state.force, contacts.force, contacts.normal_force, contacts.penetration,
                              ledger.step_sums],
                     device=device, record_cmd=record_cmd)


def launch_height_map_contact(model, state, contacts, floor, ledger, frame_offset, *, device=None,
                              record_cmd=False):
    """Add the height map's penalty forces at `state` into `state.force`; fill the node arrays of `contacts`.

    frame_offset: (2,) float64 wp.array, m, the sliding frame's (x, y) offset (kernels.last3d)."""
    return wp.launch(height_map_contact_kernel, dim=model.contact_node_count,
                     inputs=[model.node_reference_position, model.contact_nodes, model.contact_stiffness, floor,
                             state.displacement, frame_offset],
                     outputs=[state.force, contacts.force, contacts.normal_force, contacts.penetration,
                              ledger.step_sums],
                     device=device, record_cmd=record_cmd)


def launch_height_map_face_contact(model, state, contacts, floor, ledger, frame_offset, *, device=None,
                                   record_cmd=False):
    """Rule (c): add the face-integrated penalty forces at `state` into `state.force`; fill the node and face
    arrays of `contacts` (three launches; a list of their commands when recording). frame_offset: (2,)
    float64 wp.array, m, the sliding frame's (x, y) offset (kernels.last3d)."""
    threads = max(model.contact_node_count, model.contact_face_count)
    points = model.contact_face_count * (2 * model.contact_subdivisions) ** 2
    return [
        wp.launch(clear_face_contact_kernel, dim=threads, inputs=[],
                  outputs=[contacts.force, contacts.face_contact_area, contacts.face_normal_force], device=device,
                  record_cmd=record_cmd),
        wp.launch(height_map_face_contact_kernel, dim=points,
                  inputs=[model.contact_face_nodes, model.contact_face_slots, model.contact_face_reference,
                          model.contact_face_penalty, model.contact_subdivisions, floor, state.displacement,
                          frame_offset],
                  outputs=[state.force, contacts.force, contacts.face_contact_area, contacts.face_normal_force,
                           ledger.step_sums], device=device, record_cmd=record_cmd),
        wp.launch(finish_face_contact_kernel, dim=threads,
                  inputs=[contacts.force, contacts.face_contact_area, contacts.face_normal_force],
                  outputs=[contacts.normal_force, contacts.face_pressure, ledger.step_sums], device=device,
                  record_cmd=record_cmd),
    ]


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


def launch_contact_power(model, state_before, state_after, contacts, control, ledger, *, device=None,
                         record_cmd=False):
    """Add the contact forces' power of the step from `state_before` to `state_after` (after the integrator;
    `control` holds the sliding frame's velocities of the step)."""
    return wp.launch(contact_power_kernel, dim=model.contact_node_count,
                     inputs=[model.contact_nodes, contacts.force, state_before.velocity, state_after.velocity,
                             control.frame_velocity_previous, control.frame_velocity],
                     outputs=[ledger.step_sums], device=device, record_cmd=record_cmd)
