"""The containers the 2-D and 3-D explicit models share: one time level of the leapfrog scheme, and the
arrays of the ledger that sums each step's forces and energies.

Each dimension's model module (shoetrib.micro.model, shoetrib.solid3d.model) subclasses them with its
vector type, its ledger kernel's slot counts and whatever only it needs. Units are those of the model:
per metre of depth in 2-D (N/m, J/m), whole-body in 3-D (N, J).
"""

from __future__ import annotations

import warp as wp


class LeapfrogState:
    """One time level of the leapfrog scheme; the solver keeps two and swaps them every step.

    Between steps a state holds u(n), v(n-1/2) and the history of the last stress evaluation (at
    u(n-1)); the step evaluates stress at u(n), writing the new history into the other state.
    """

    def __init__(self, model, vector_type):
        device = model.device
        self.displacement = wp.zeros(model.node_count, dtype=vector_type, device=device)
        """(nodes,) wp.vec2 or wp.vec3, m: u = x - X, relative to the frame sliding with the top (at rest on a
        3-D plane floor)."""
        self.velocity = wp.zeros(model.node_count, dtype=vector_type, device=device)
        """(nodes,) wp.vec2 or wp.vec3, m/s: velocity of the half step before this level, relative to that frame."""
        self.force = wp.zeros(model.node_count, dtype=vector_type, device=device)
        """(nodes,) wp.vec2 or wp.vec3, N/m (2-D) or N: net nodal force at this level (internal + contact),
        filled by the step."""
        self.viscous_force = wp.zeros(model.node_count, dtype=vector_type, device=device)
        """(nodes,) wp.vec2 or wp.vec3, N/m (2-D) or N: the bulk-viscous share of `force`, for its power (2-D:
        on energy steps only, zero otherwise); cleared by the integrator once used."""
        self.history = wp.zeros((model.element_count, model.history_slots), dtype=wp.mat33, device=device)
        """(elements, slots) wp.mat33: the material law's internal variables, one point per element."""
        self.stress = wp.zeros(model.element_count, dtype=wp.mat33, device=device)
        """(elements,) wp.mat33, Pa: Cauchy stress of the material (without bulk viscosity)."""


class LedgerArrays:
    """Per-step sums, float64 running totals, the recorded series and the status flag of a ledger kernel.

    The slot and channel counts and the parameter struct are the ledger kernel module's
    (kernels.reductions2d or kernels.reductions3d); units by slot and channel are listed there.
    """

    def __init__(self, model, options, row_count: int, *, sum_slots: int, total_slots: int,
                 series_channels: int, parameters):
        device = model.device
        self.step_sums = wp.zeros(sum_slots, dtype=float, device=device)
        """(sum_slots,) float: this step's sums (forces, lengths or areas, energies, powers by slot)."""
        self.totals = wp.zeros(total_slots, dtype=wp.float64, device=device)
        """(total_slots,) float64: time (s), steps, work and dissipation, impulses, contact area times time."""
        self.series = wp.zeros((row_count, series_channels), dtype=wp.float64, device=device)
        """(rows, series_channels) float64: ring buffer of recorded rows (units by channel)."""
        self.status = wp.zeros(1, dtype=int, device=device)
        """(1,) int: 0, or the first STATUS_* failure seen (kernels.status)."""
        self.parameters = parameters
        """The ledger kernel's LedgerParameters struct."""
        self.parameters.record_interval = options.record_interval
        self.parameters.row_count = row_count
        self.parameters.blowup_factor = options.blowup_factor
        self.parameters.energy_floor = 0.0
