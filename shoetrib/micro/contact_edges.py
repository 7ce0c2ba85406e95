"""Contact length from the nodal contact forces, with each contact edge fitted as a square-root edge.

Why: the facet overlap (kernels.contact2d) is the penalty's own quantity on a curved convex
floor. A straight facet pressed onto a rigid arc touches it at one point as the penalty stiffens, so
the overlap near each contact edge shrinks with the penalty (-20 to -24 % per doubling on rounded
sawtooth tips). The nodal forces do not: as the penalty stiffens they tend to the constraint's
nodal reactions, a mesh quantity.

The estimate: at a frictionless, non-adhesive contact edge of smooth surfaces the pressure falls as
p = C sqrt(e - x) (Johnson, Contact Mechanics, 1985, ch. 5; it holds at both edges of a
viscoelastic sliding contact as well, since the edge is where the gap closes smoothly). The
consistent nodal force of such a pressure on the hat function of node i is F_i = int p N_i dx. At a
patch's last loaded node n (spacing h to the inner node n - 1) the ratio F_n / F_{n-1} depends on the
edge position xi = (e - x_n) / h alone, not on C: `edge_position` inverts it. The patch's length is
then the span between its outermost loaded nodes plus the two fitted extensions xi h, xi in [-1, 1].
A patch of one loaded node has no inner node to fit against; it counts the contact rule's own length.
A periodic block whose every node is loaded is in full contact: its whole bottom length.

Error: on the consistent nodal forces of an exact Hertz pressure, +0.4 / +0.09 / +0.02 % at 5 / 10 /
20 elements per half-width (second order: the Hertz pressure departs from C sqrt(e - x) by a factor
1 - (e - x) / 4b over the last two elements; tests/micro/test_micro_contact_edges.py). The touching
measure (whole loaded facets) errs by up to one element per edge.

How well the mesh resolves the contact (`EdgeFittedContact.elements_per_half_width`): the patches'
mean half-width, length / 2 / patches, over the element size at the contact. The fit itself is
second order, but the FE contact it reads converges (2 % per mesh halving and per penalty doubling)
only from about 5 elements per half-width (shoetrib.micro.resolution.RESOLVED_CONTACT_ELEMENTS_PER_HALF_WIDTH).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_XI = np.linspace(-1.0, 1.0, 801)


def _hat_moment(edge: float, centre: float) -> float:
    """int sqrt(<edge - x>) N(x) dx with N the unit hat on [centre - 1, centre + 1] (h = 1), closed form."""
    total = 0.0
    # N = 1 - |x - centre| on the two halves; on each, N = alpha + beta (edge - x) with w = edge - x.
    for lo, hi, sign in ((centre - 1.0, centre, 1.0), (centre, centre + 1.0, -1.0)):
        top = min(hi, edge)
        if top <= lo:
            continue
        # N(x) = 1 + sign * (x - centre) = (1 + sign * (edge - centre)) - sign * w
        alpha, beta = 1.0 + sign * (edge - centre), -sign
        w_hi, w_lo = edge - lo, edge - top
        total += alpha * 2.0 / 3.0 * (w_hi ** 1.5 - w_lo ** 1.5) + beta * 2.0 / 5.0 * (w_hi ** 2.5 - w_lo ** 2.5)
    return total


def _ratio_table() -> np.ndarray:
    """F_n / F_{n-1} against xi = (e - x_n) / h, nodes at x_n = 0 and x_{n-1} = -1 (h = 1)."""
    return np.array([_hat_moment(xi, 0.0) / _hat_moment(xi, -1.0) for xi in _XI])


_RATIO = _ratio_table()  # rises monotonically from 0 at xi = -1


def edge_position(force_ratio: float) -> float:
    """xi = (e - x_n) / h in [-1, 1] of a sqrt-edge whose last two nodal forces have ratio F_n / F_{n-1}."""
    return float(np.interp(force_ratio, _RATIO, _XI))


@dataclass(frozen=True)
class EdgeFittedContact:
    """The edge-fitted contact of a block's bottom at one instant.

    length: m per m of depth, the patches' summed length. patches: how many separate contact patches
    (runs of loaded nodes); a block whose every node is loaded is one patch without edges (`full`).
    element_size: m, the mean x-extent of the bottom's facets at the contact (those with a loaded end;
    all of them where nothing is loaded).
    """

    length: float
    patches: int
    full: bool
    element_size: float

    @property
    def half_width(self) -> float:
        """m: the patches' mean contact half-width, length / 2 / patches (0 without contact)."""
        return self.length / (2.0 * self.patches) if self.patches else 0.0

    @property
    def elements_per_half_width(self) -> float:
        """The mean half-width over the element size: how many elements span half a contact patch.
        In full contact, half the bottom's length (there are no edges to resolve)."""
        return self.half_width / self.element_size if self.element_size > 0.0 else math.nan


def edge_fitted_contact(x: np.ndarray, normal_force: np.ndarray, right_neighbor: np.ndarray,
                        node_contact_length: np.ndarray, period: float = 0.0) -> EdgeFittedContact:
    """Contact length (m per m of depth) of the block's bottom, each patch's edges fitted as sqrt-edges,
    with the number of patches and the element size at the contact.

    x: (contact nodes,) m, current x of each bottom node. normal_force: (contact nodes,) N/m, the
    floor's normal force on each node (> 0 in contact). right_neighbor: (contact nodes,) int, the
    index of the node's right neighbour along the bottom, -1 at a free right end. node_contact_length:
    (contact nodes,) m, the contact rule's own length per node (the facet rule: half of each adjacent
    facet's overlap), the fallback for one-node patches. period: m, the block's periodic length
    (0: not periodic).
    """
    x = np.asarray(x, dtype=float)
    force = np.asarray(normal_force, dtype=float)
    right = np.asarray(right_neighbor, dtype=int)
    own_length = np.asarray(node_contact_length, dtype=float)
    count = len(x)
    left = -np.ones(count, dtype=int)
    left[right[right >= 0]] = np.nonzero(right >= 0)[0]
    loaded = force > 0.0

    def span(a: int, b: int) -> float:
        """Distance from node a to its right neighbour b along x, m (wrapped on a periodic block)."""
        d = x[b] - x[a]
        return d + period if period > 0.0 and d < 0.0 else d

    # The element size at the contact: the mean x-extent of the facets with a loaded end (all of them
    # without contact), so that a mesh graded away from the contact is measured where it touches.
    starts = np.nonzero(right >= 0)[0]
    spans = x[right[starts]] - x[starts]
    if period > 0.0:
        spans = np.where(spans < 0.0, spans + period, spans)
    touched = loaded[starts] | loaded[right[starts]]
    measured = spans[touched] if touched.any() else spans
    element_size = float(np.mean(measured)) if measured.size else 0.0
    if loaded.all() and (right >= 0).all():
        return EdgeFittedContact(length=float(sum(span(i, right[i]) for i in range(count))), patches=1, full=True,
                                 element_size=element_size)
    total = 0.0
    patches = 0
    for start in np.nonzero(loaded & ((left < 0) | ~loaded[np.maximum(left, 0)]))[0]:
        patches += 1
        nodes = [int(start)]
        while right[nodes[-1]] >= 0 and loaded[right[nodes[-1]]] and right[nodes[-1]] != start:
            nodes.append(int(right[nodes[-1]]))
        if len(nodes) == 1:
            total += own_length[nodes[0]]
            continue
        interior = sum(span(a, b) for a, b in zip(nodes[:-1], nodes[1:]))
        right_h, left_h = span(nodes[-2], nodes[-1]), span(nodes[0], nodes[1])
        extension = (edge_position(force[nodes[-1]] / force[nodes[-2]]) * right_h
                     + edge_position(force[nodes[0]] / force[nodes[1]]) * left_h)
        total += max(interior + extension, 0.0)
    return EdgeFittedContact(length=float(total), patches=patches, full=False, element_size=element_size)


def edge_fitted_contact_length(x: np.ndarray, normal_force: np.ndarray, right_neighbor: np.ndarray,
                               node_contact_length: np.ndarray, period: float = 0.0) -> float:
    """Contact length (m per m of depth) of the block's bottom, each patch's edges fitted as sqrt-edges
    (`edge_fitted_contact`'s length; same arguments)."""
    return edge_fitted_contact(x, normal_force, right_neighbor, node_contact_length, period).length
