"""Frictionless penalty contact of the block's bottom nodes against a rigid floor z_f(x).

The floor is a periodic height function sampled at uniform spacing and linearly interpolated.
For a bottom node at x with vertical penetration g = z_f(x) - z > 0 the floor pushes with

    f = k g (-z_f'(x), 1),

the gradient of the penalty potential k g^2 / 2. The force is along the floor normal (so the
contact is frictionless and every tangential force is a deformation, i.e. hysteresis, force), and
being a potential force it stores and returns energy exactly; the vertical gap equals the normal
gap times sqrt(1 + z_f'^2), which only rescales the penalty on sloped flanks.

Real contact area (per metre of depth): a node in contact contributes half the current length of
each boundary facet it bounds, so a facet with both nodes in contact counts fully and a facet with
one node in contact counts half. A facet that a floor crest pushes (the corner pass below) is in
contact where the floor rises above it: that overlap, measured on the piecewise-linear floor, counts
where it exceeds what the facet's nodes already count (a sharp peak carrying a facet between two
nodes clear of the floor would otherwise carry load on no contact area at all).

The kernel also writes each node's contact force into a per-node buffer, whose power the integrator
takes every step with the mid-step velocity (every step: a node chattering on and off the floor
changes that power from one step to the next, so sampling it would not do). In continuous time
that work is minus the change of the stored penalty energy; in the discrete scheme a node entering,
leaving or crossing a kink of the floor within a step breaks that identity, and the difference is
reported on its own in the energy account as the energy the contact discretisation absorbed.
"""

import warp as wp

from .reductions import SUM_CONTACT_ENERGY, SUM_CONTACT_FORCE_X, SUM_CONTACT_LENGTH, SUM_NORMAL_FORCE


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


@wp.kernel
def floor_contact_kernel(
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
    # out
    force: wp.array(dtype=wp.vec2),
    node_contact_force: wp.array(dtype=wp.vec2),
    contact_force: wp.array(dtype=wp.vec2),
    contact_penetration: wp.array(dtype=float),
    contact_length: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    c = wp.tid()
    node = contact_nodes[c]
    u = displacement[node]
    position = node_reference_position[node] + u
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
    wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, 0.5 * stiffness * penetration * penetration)


def launch_floor_contact(model, state, contacts, ledger, *, device=None):
    """Add the floor's penalty forces at `state` into `state.force` and `state.contact_force`; fill `contacts`
    (shoetrib.micro.model)."""
    wp.launch(
        floor_contact_kernel,
        dim=model.contact_node_count,
        inputs=[model.node_reference_position, model.contact_nodes, model.contact_neighbors, model.contact_offset_left,
                model.contact_offset_right, model.contact_stiffness, model.floor, state.displacement],
        outputs=[state.force, state.contact_force, contacts.force, contacts.penetration, contacts.length, ledger.step_sums],
        device=device,
    )


@wp.struct
class FloorCorners:
    """The floor's convex vertices (peaks and every outward kink), which node-on-floor contact cannot see:
    between two block nodes a sharp floor peak would pass through the block's bottom facet unopposed.
    positions: (count,) float, m, x of each corner in [origin, origin + period), increasing. heights:
    (count,) float, m. crests: (count,) int, the crest (run of consecutive corners) each belongs to
    within the period; crests_per_period: crest n of period w is w * crests_per_period + n (see
    shoetrib.micro.model.floor_corners). period: m, the floor's. origin: m."""

    positions: wp.array(dtype=float)
    heights: wp.array(dtype=float)
    crests: wp.array(dtype=int)
    crests_per_period: int
    period: float
    origin: float


@wp.func
def first_corner_at_or_after(corners: FloorCorners, x: float) -> int:
    """Index (possibly >= count, meaning the next period) of the first corner at or right of x within x's period."""
    count = corners.positions.shape[0]
    low = int(0)
    high = count
    while low < high:
        middle = (low + high) // 2
        if corners.positions[middle] < x:
            low = middle + 1
        else:
            high = middle
    return low


@wp.func
def overlap_reach(floor: FloorProfile, x_peak: float, above_peak: float, a: wp.vec2, slope: float, limit: float,
                  direction: float) -> float:
    """How far (m, along x, at most `limit`) from a floor vertex at x_peak, standing `above_peak` > 0 over
    the facet line through `a` with `slope`, the floor stays above that line going in `direction` (+-1):
    a march over the floor's samples, with the crossing interpolated in the segment where it falls."""
    # No crest spreads over more than a floor period; the bound also keeps the loop short when an
    # unstable run (which the ledger reports) has stretched a facet without limit.
    limit = wp.min(limit, float(floor.heights.shape[0]) * floor.spacing)
    if not (limit > 0.0):
        return 0.0
    # A counted loop: stepping a float32 distance up to `limit` can stall a hair short of it.
    steps = int(wp.ceil(limit / floor.spacing))
    previous = above_peak
    reach = float(0.0)
    for n in range(steps):
        step = wp.min(floor.spacing, limit - reach)
        if n == steps - 1:
            step = limit - reach
        x = x_peak + direction * (reach + step)
        gap = floor_height_and_slope(floor, x)[0] - (a[1] + slope * (x - a[0]))
        if gap <= 0.0:
            return reach + step * previous / (previous - gap)
        previous = gap
        reach += step
    return limit


@wp.kernel
def floor_corner_contact_kernel(
    # model
    node_reference_position: wp.array(dtype=wp.vec2),
    contact_nodes: wp.array(dtype=int),
    contact_neighbors: wp.array(dtype=wp.vec2i),
    contact_offset_right: wp.array(dtype=wp.vec2),
    contact_stiffness: wp.array(dtype=float),
    floor: FloorProfile,
    corners: FloorCorners,
    # state in
    displacement: wp.array(dtype=wp.vec2),
    contact_penetration: wp.array(dtype=float),
    # out
    force: wp.array(dtype=wp.vec2),
    node_contact_force: wp.array(dtype=wp.vec2),
    contact_force: wp.array(dtype=wp.vec2),
    contact_length: wp.array(dtype=float),
    step_sums: wp.array(dtype=float),
):
    """One thread per bottom facet (a contact node and its right neighbour). Of each floor crest under the
    facet (corners with x in [x_a, x_b): a corner under a node belongs to one facet only), the vertex
    that rises highest above it pushes the facet up with the penalty potential k d^2 / 2, d its height
    above the facet at its x; the crests' potentials add. (Deepest per crest: on a finely sampled
    round crest every sample is a corner, and adding them all would stiffen the contact with the
    sampling; summed over crests: a facet spanning two peaks feels both, smoothly.) The gradient of
    one crest's potential with respect to the facet's two nodes is k d (-s, 1) (1 - t) and
    k d (-s, 1) t (s: the facet's slope, t: the vertex's place along it). The contact length the
    crests add is their overlap with the facet less what the node pass already counted for it (half
    the facet per end node in contact), when positive; it goes half to each end node's length."""
    c = wp.tid()
    right = contact_neighbors[c][1]
    if right < 0:
        return
    node = contact_nodes[c]
    u = displacement[node]
    a = node_reference_position[node] + u
    b = a + contact_offset_right[c] + displacement[right] - u
    span = b[0] - a[0]
    # A non-finite state (an unstable run, which the ledger reports) must not loop forever below.
    if not (span > 0.0) or not wp.isfinite(span) or not wp.isfinite(a[0]) or not wp.isfinite(a[1]):
        return
    count = corners.positions.shape[0]
    if count == 0:
        return
    last = count * (2 + int(span / corners.period))  # no facet holds more corners than this
    slope = (b[1] - a[1]) / span
    # The right neighbour's contact index: the facets run in x order, so it is the next one (periodic).
    c_right = (c + 1) % contact_nodes.shape[0]
    stiffness = 0.5 * (contact_stiffness[c] + contact_stiffness[c_right])
    shift = wp.floor((a[0] - corners.origin) / corners.period)
    local = a[0] - corners.origin - shift * corners.period
    k = first_corner_at_or_after(corners, local + corners.origin)
    total = wp.vec2(0.0, 0.0)
    energy = float(0.0)
    overlap = float(0.0)  # along x
    crest = int(-1)
    depth = float(0.0)
    place = float(0.0)
    while k <= last:
        wrap = k // count
        j = k - wrap * count
        x = corners.positions[j] + (shift + float(wrap)) * corners.period
        ended = x >= b[0] or k == last
        key = (int(shift) + wrap) * corners.crests_per_period + corners.crests[j]
        if ended or key != crest:
            # The crest before this corner is complete: apply its deepest vertex.
            if depth > 0.0:
                f = wp.vec2(-slope, 1.0) * (stiffness * depth)
                wp.atomic_add(force, node, f * (1.0 - place))
                wp.atomic_add(force, right, f * place)
                wp.atomic_add(node_contact_force, node, f * (1.0 - place))
                wp.atomic_add(node_contact_force, right, f * place)
                wp.atomic_add(contact_force, c, f * (1.0 - place))
                wp.atomic_add(contact_force, c_right, f * place)
                total += f
                energy += 0.5 * stiffness * depth * depth
                x_peak = a[0] + place * span
                overlap += overlap_reach(floor, x_peak, depth, a, slope, place * span, -1.0)
                overlap += overlap_reach(floor, x_peak, depth, a, slope, (1.0 - place) * span, 1.0)
            if ended:
                break
            crest = key
            depth = 0.0
        t = (x - a[0]) / span
        above = corners.heights[j] - (a[1] + t * (b[1] - a[1]))
        if above > depth:
            depth = above
            place = t
        k += 1
    if energy > 0.0:
        wp.atomic_add(step_sums, SUM_NORMAL_FORCE, total[1])
        wp.atomic_add(step_sums, SUM_CONTACT_FORCE_X, total[0])
        wp.atomic_add(step_sums, SUM_CONTACT_ENERGY, energy)
        facet_length = wp.length(b - a)
        counted = float(0.0)
        if contact_penetration[c] > 0.0:
            counted += 0.5 * facet_length
        if contact_penetration[c_right] > 0.0:
            counted += 0.5 * facet_length
        extra = wp.min(overlap, span) / span * facet_length - counted
        if extra > 0.0:
            wp.atomic_add(contact_length, c, 0.5 * extra)
            wp.atomic_add(contact_length, c_right, 0.5 * extra)
            wp.atomic_add(step_sums, SUM_CONTACT_LENGTH, extra)


def launch_floor_corner_contact(model, state, contacts, ledger, *, device=None):
    """Add the floor corners' penalty forces on the bottom facets (after `launch_floor_contact`, whose
    per-node outputs it adds to)."""
    wp.launch(
        floor_corner_contact_kernel,
        dim=model.contact_node_count,
        inputs=[model.node_reference_position, model.contact_nodes, model.contact_neighbors, model.contact_offset_right,
                model.contact_stiffness, model.floor, model.floor_corners, state.displacement, contacts.penetration],
        outputs=[state.force, state.contact_force, contacts.force, contacts.length, ledger.step_sums],
        device=device,
    )
