"""Frictionless penalty contact of the block's bottom against a rigid periodic floor z_f(x).

The floor is a periodic height function sampled at uniform spacing and linearly interpolated.
Two contact rules (shoetrib.micro.options.ContactRule):

Facet rule (the default). Each bottom facet, the straight segment p(t) = a + t (b - a), t in [0, 1],
between two neighbouring bottom nodes, stores the penalty energy

    E = k/2 L int_0^1 <d(t)>^2 dt,    d(t) = z_f(x(t)) - z(t),    L = |b - a|,

with k the penalty per unit facet length (Pa/m) and d the vertical gap (positive in contact). The
vertical gap, not the normal one: z_f is a function of x, so d is exactly piecewise linear in t, with
breaks where x(t) crosses a floor sample; the integral is evaluated in closed form on each piece,
clipped where d changes sign. Nothing is sampled, so a floor peak anywhere inside a facet is felt
(a node-only rule lets a sharp peak pass between two nodes). The nodal forces are the exact
negative gradient of E: with e = (b - a) / L and s(x) the floor slope,

    F_a = k L (-int <d> s (1 - t) dt, int <d> (1 - t) dt) + k/2 I e,
    F_b = k L (-int <d> s t dt,       int <d> t dt)       - k/2 I e,    I = int <d>^2 dt,

(the breakpoints move with the nodes, but the integrand is continuous across them, so they add no
term). The force field is therefore conservative, and it is continuous in the node positions
(E is C1: a floor kink is integrated over, not jumped at), which is what keeps the explicit
scheme's contact energy error of order dt^2 instead of a loss at every kink crossing. On a
sloped flank the vertical gap is the normal gap times sqrt(1 + s^2), which only rescales the
penalty there (its stiffness enters the stable step with that factor). Real contact length is the
measure of each facet where d > 0 (along the facet), the area the results report. A second
measure, the touching length, counts every facet the floor pushes in full: on a convex curved floor
a straight facet can touch only at a point as the penalty stiffens, so the overlap measure there is
the penalty's own, while the touching facets are a mesh quantity (first order in the element size).
A uniformly penetrated facet of the default
penalty k = s_p M / L_e loads each of its nodes with k d L / 2: the same as the node rule.

Node rule (comparison only). Each bottom node at x with d = z_f(x) - z > 0 is pushed with
k_n d (-z_f'(x), 1), the gradient of k_n d^2 / 2; a node's contact length is half of each facet it
bounds. A floor peak between two nodes passes through the facet unopposed.

Frame. The nodal displacements are relative to a reference frame that slides with the top plate
(shoetrib.micro.model.State): the rigid sliding offset lives in float64 (`frame_offset`) and is only
added here, reduced modulo the floor period in float64, so the float32 floor lookup sees a
coordinate no larger than the block plus one period however far the block has slid.

Both kernels also write each node's contact force into a per-node buffer, whose power the
integrator takes every step with the mid-step velocity. In continuous time that work is minus the
change of the stored penalty energy; the difference is the contact discretisation's own loss,
reported on its own in the energy account.
"""

import warp as wp

from .reductions2d import (
    SUM_CONTACT_ENERGY,
    SUM_CONTACT_FORCE_X,
    SUM_CONTACT_LENGTH,
    SUM_NORMAL_FORCE,
    SUM_TOUCHING_LENGTH,
)


@wp.struct
class FloorProfile:
    """heights: (count,) float, m, z_f at x = origin + i spacing. spacing: m. origin: m.
    The floor repeats with period count * spacing."""

    heights: wp.array(dtype=float)
    spacing: float
    origin: float


@wp.func
def floor_height_and_slope(floor: FloorProfile, x: float) -> wp.vec2:
    """(z_f, dz_f/dx) at x: m and 1, from the periodic piecewise-linear samples."""
    count = floor.heights.shape[0]
    s = (x - floor.origin) / floor.spacing
    cell = wp.floor(s)
    t = s - cell
    i = int(cell) % count
    if i < 0:
        i += count
    j = (i + 1) % count
    z0 = floor.heights[i]
    z1 = floor.heights[j]
    return wp.vec2(z0 + t * (z1 - z0), (z1 - z0) / floor.spacing)


@wp.func
def floor_frame_shift(floor: FloorProfile, frame_offset: wp.float64) -> float:
    """The frame's sliding offset (m, float64) reduced modulo the floor's period in float64, as float, m.

    The period is the one the lookup repeats with (count times the float32 spacing), so adding the
    result to a frame coordinate gives the same floor height as adding the whole offset would."""
    period = wp.float64(floor.heights.shape[0]) * wp.float64(floor.spacing)
    turns = wp.floor(frame_offset / period)
    return float(frame_offset - turns * period)


@wp.func
def clipped_gap_moments(ta: float, tb: float, da: float, db: float) -> wp.vec4:
    """Over t in [ta, tb] with d linear from da to db: (int <d>^2 dt, int <d> (1 - t) dt, int <d> t dt,
    measure of d > 0); units m^2, m, m, 1 (t is dimensionless)."""
    if da <= 0.0 and db <= 0.0:
        return wp.vec4(0.0, 0.0, 0.0, 0.0)
    t0 = ta
    t1 = tb
    d0 = da
    d1 = db
    if d0 < 0.0:
        t0 = ta + (tb - ta) * da / (da - db)
        d0 = 0.0
    elif d1 < 0.0:
        t1 = ta + (tb - ta) * da / (da - db)
        d1 = 0.0
    w = t1 - t0
    square = w * (d0 * d0 + d0 * d1 + d1 * d1) / 3.0
    mean = w * (d0 + d1) / 2.0
    first = w * (d0 * (2.0 * t0 + t1) + d1 * (t0 + 2.0 * t1)) / 6.0
    return wp.vec4(square, mean - first, first, w)


@wp.kernel
def floor_facet_contact_kernel(
    # model
    node_reference_position: wp.array(dtype=wp.vec2),
    contact_nodes: wp.array(dtype=int),
    contact_neighbors: wp.array(dtype=wp.vec2i),
    contact_offset_right: wp.array(dtype=wp.vec2),
    facet_stiffness: wp.array(dtype=float),
    floor: FloorProfile,
    # state in
    displacement: wp.array(dtype=wp.vec2),
    frame_offset: wp.array(dtype=wp.float64),
    # out
    force: wp.array(dtype=wp.vec2),
    node_contact_force: wp.array(dtype=wp.vec2),
    contact_penetration: wp.array(dtype=float),
    facet_force_start: wp.array(dtype=wp.vec2),
    facet_force_end: wp.array(dtype=wp.vec2),
    facet_length: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """One thread per contact node c: the facet from c to its right neighbour (none at a free right end).
    Writes the node's own vertical penetration, the facet's forces on its start and end node and its
    contact length; adds the forces into the nodal buffers and the sums."""
    c = wp.tid()
    node = contact_nodes[c]
    shift = floor_frame_shift(floor, frame_offset[0])
    u = displacement[node]
    a = node_reference_position[node] + u + wp.vec2(shift, 0.0)
    contact_penetration[c] = floor_height_and_slope(floor, a[0])[0] - a[1]
    facet_force_start[c] = wp.vec2(0.0, 0.0)
    facet_force_end[c] = wp.vec2(0.0, 0.0)
    facet_length[c] = 0.0
    right = contact_neighbors[c][1]
    if right < 0:
        return
    b = a + contact_offset_right[c] + displacement[right] - u
    count = floor.heights.shape[0]
    sa = (a[0] - floor.origin) / floor.spacing
    sb = (b[0] - floor.origin) / floor.spacing
    # A non-finite or wildly stretched facet belongs to an unstable run, which the ledger reports.
    if not wp.isfinite(sa) or not wp.isfinite(sb) or not wp.isfinite(a[1]) or not wp.isfinite(b[1]):
        return
    if wp.abs(sb - sa) > float(4 * count):
        return
    # Walk the floor cells the facet spans, in its direction, one piece per cell; the sample index and
    # the gap are carried from piece to piece (no modulo or division per piece).
    direction = int(1)
    cell = int(wp.floor(sa))
    if sb < sa:
        direction = -1
        cell = int(wp.ceil(sa)) - 1
    span = sb - sa
    inverse_span = float(0.0)
    if span != 0.0:
        inverse_span = 1.0 / span
    index = cell % count
    if index < 0:
        index += count
    z0 = floor.heights[index]
    z1 = floor.heights[(index + 1) % count]
    rise_z = b[1] - a[1]
    t_prev = float(0.0)
    d_prev = z0 + (sa - float(cell)) * (z1 - z0) - a[1]
    square = float(0.0)
    moment = wp.vec2(0.0, 0.0)     # int <d> (1 - t), int <d> t
    slope_moment = wp.vec2(0.0, 0.0)
    overlap = float(0.0)
    done = int(0)
    while done == 0:
        # The piece ends at the cell's far side, or at the facet's end.
        s_next = float(cell + 1)
        if direction < 0:
            s_next = float(cell)
        t_next = (s_next - sa) * inverse_span
        if (direction > 0 and s_next >= sb) or (direction < 0 and s_next <= sb):
            s_next = sb
            t_next = 1.0
            done = 1
        d_next = z0 + (s_next - float(cell)) * (z1 - z0) - (a[1] + t_next * rise_z)
        piece = clipped_gap_moments(t_prev, t_next, d_prev, d_next)
        slope = (z1 - z0) / floor.spacing
        square += piece[0]
        moment += wp.vec2(piece[1], piece[2])
        slope_moment += wp.vec2(piece[1], piece[2]) * slope
        overlap += piece[3]
        t_prev = t_next
        d_prev = d_next
        cell += direction
        if direction > 0:
            index += 1
            if index == count:
                index = 0
            following = index + 1
            if following == count:
                following = 0
            z0 = z1
            z1 = floor.heights[following]
        else:
            index -= 1
            if index < 0:
                index = count - 1
            z1 = z0
            z0 = floor.heights[index]
    if square <= 0.0:
        return
    stiffness = facet_stiffness[c]
    chord = b - a
    length = wp.length(chord)
    along = chord / length
    f_start = wp.vec2(-slope_moment[0], moment[0]) * (stiffness * length) + along * (0.5 * stiffness * square)
    f_end = wp.vec2(-slope_moment[1], moment[1]) * (stiffness * length) - along * (0.5 * stiffness * square)
    facet_force_start[c] = f_start
    facet_force_end[c] = f_end
    contact = overlap * length
    facet_length[c] = contact
    wp.atomic_add(force, node, f_start)
    wp.atomic_add(force, right, f_end)
    wp.atomic_add(node_contact_force, node, f_start)
    wp.atomic_add(node_contact_force, right, f_end)
    total = f_start + f_end
    wp.atomic_add(step_sums, SUM_NORMAL_FORCE, total[1])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_X, total[0])
    wp.atomic_add(step_sums, SUM_CONTACT_LENGTH, contact)
    wp.atomic_add(step_sums, SUM_TOUCHING_LENGTH, length)
    wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, 0.5 * stiffness * length * square)


def launch_floor_facet_contact(model, state, frame_offset, contacts, ledger, *, device=None):
    """Add the facet rule's penalty forces at `state` into `state.force` and `state.contact_force`; fill the
    facet outputs of `contacts` (containers of shoetrib.micro.model; frame_offset: (1,) float64, m)."""
    wp.launch(
        floor_facet_contact_kernel,
        dim=model.contact_node_count,
        inputs=[model.node_reference_position, model.contact_nodes, model.contact_neighbors, model.contact_offset_right,
                model.facet_stiffness, model.floor, state.displacement, frame_offset],
        outputs=[state.force, state.contact_force, contacts.penetration, contacts.facet_force_start,
                 contacts.facet_force_end, contacts.facet_length, ledger.step_sums],
        device=device,
    )


@wp.kernel
def floor_node_contact_kernel(
    # model
    node_reference_position: wp.array(dtype=wp.vec2),
    contact_nodes: wp.array(dtype=int),
    contact_neighbors: wp.array(dtype=wp.vec2i),
    contact_offset_left: wp.array(dtype=wp.vec2),
    contact_offset_right: wp.array(dtype=wp.vec2),
    contact_stiffness: wp.array(dtype=float),
    floor: FloorProfile,
    # state in
    displacement: wp.array(dtype=wp.vec2),
    frame_offset: wp.array(dtype=wp.float64),
    # out
    force: wp.array(dtype=wp.vec2),
    node_contact_force: wp.array(dtype=wp.vec2),
    contact_force: wp.array(dtype=wp.vec2),
    contact_penetration: wp.array(dtype=float),
    contact_length: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """The node rule: one thread per contact node."""
    c = wp.tid()
    node = contact_nodes[c]
    u = displacement[node]
    position = node_reference_position[node] + u + wp.vec2(floor_frame_shift(floor, frame_offset[0]), 0.0)
    surface = floor_height_and_slope(floor, position[0])
    penetration = surface[0] - position[1]
    contact_penetration[c] = penetration
    if penetration <= 0.0:
        contact_force[c] = wp.vec2(0.0, 0.0)
        contact_length[c] = 0.0
        return

    stiffness = contact_stiffness[c]
    f = wp.vec2(-surface[1], 1.0) * (stiffness * penetration)
    contact_force[c] = f
    wp.atomic_add(force, node, f)
    node_contact_force[node] = f

    neighbors = contact_neighbors[c]
    length = float(0.0)
    if neighbors[0] >= 0:
        length += 0.5 * wp.length(contact_offset_left[c] + displacement[neighbors[0]] - u)
    if neighbors[1] >= 0:
        length += 0.5 * wp.length(contact_offset_right[c] + displacement[neighbors[1]] - u)
    contact_length[c] = length

    wp.atomic_add(step_sums, SUM_NORMAL_FORCE, f[1])
    wp.atomic_add(step_sums, SUM_CONTACT_FORCE_X, f[0])
    wp.atomic_add(step_sums, SUM_CONTACT_LENGTH, length)
    wp.atomic_add(step_sums, SUM_TOUCHING_LENGTH, length)
    wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, 0.5 * stiffness * penetration * penetration)


def launch_floor_node_contact(model, state, frame_offset, contacts, ledger, *, device=None):
    """Add the node rule's penalty forces at `state` into `state.force` and `state.contact_force`; fill the
    per-node outputs of `contacts` (containers of shoetrib.micro.model; frame_offset: (1,) float64, m)."""
    wp.launch(
        floor_node_contact_kernel,
        dim=model.contact_node_count,
        inputs=[model.node_reference_position, model.contact_nodes, model.contact_neighbors, model.contact_offset_left,
                model.contact_offset_right, model.contact_stiffness, model.floor, state.displacement, frame_offset],
        outputs=[state.force, state.contact_force, contacts.force, contacts.penetration, contacts.length,
                 ledger.step_sums],
        device=device,
    )
