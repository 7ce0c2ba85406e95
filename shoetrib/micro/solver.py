"""The explicit time loop of the 2-D micro model: kernels built once, each step a short list of launches."""

from __future__ import annotations

import numpy as np
import warp as wp

from shoetrib.explicit.solver import SERIES_ROWS, ExplicitSolver
from shoetrib.kernels.contact2d import launch_floor_facet_contact, launch_floor_node_contact
from shoetrib.kernels.element_quad import ElementParameters, launch_element_forces, make_element_force_kernel
from shoetrib.kernels.integrate2d import launch_central_difference
from shoetrib.kernels.plate2d import PLATE_LOAD, PLATE_VELOCITY, launch_plate
from shoetrib.kernels.reductions2d import (
    SERIES_NAMES,
    launch_boundary_force_sum,
    launch_ledger,
)

from .floor import SampledFloor
from .mesh import BlockMesh
from .model import Contacts, Control, Ledger, Model, State, build_model
from .options import ContactRule, SolverOptions

# What to do when an element inverts while a block slides over asperities.
INVERTED_REMEDY = ("if the energies grew just before (series), the explicit step is unstable: lower "
                   "time_step_safety (now {safety}) or contact_penalty_scale; otherwise the mesh is driven too hard "
                   "near the contact: lower the approach or sliding speed, refine the mesh there, or raise "
                   "hourglass_coefficient")


class MicroSolver2D(ExplicitSolver):
    """Central-difference solver of a plane-strain block on a rigid floor, driven by a top plate.

    The element kernel is composed from the material law's Warp functions here, once; the time
    loop (`advance`) only launches kernels and, every SERIES_ROWS * record_interval steps, copies
    the small series buffer and the status flag to the host (shoetrib.explicit.solver).
    """

    series_names = SERIES_NAMES
    inverted_remedy = INVERTED_REMEDY

    def __init__(self, mesh: BlockMesh, material, floor: SampledFloor, *, options: SolverOptions = SolverOptions(),
                 device: str = "cpu"):
        wp.init()
        self.options = options
        self.device = device
        self.model: Model = build_model(mesh, material, floor, options=options, device=device)
        self.element_kernel = make_element_force_kernel(material.warp_struct_type, material.warp_stress,
                                                        material.warp_free_energy, material.warp_dissipation_rate)
        self.states = [State(self.model), State(self.model)]
        self.contacts = Contacts(self.model)
        self.control = Control(self.model)
        self.control.plate.boundary_mass = float(self.model.node_mass.numpy()[mesh.top_nodes].sum())
        self.ledger = Ledger(self.model, options, SERIES_ROWS)
        self.time_step = float(self.model.time_step)
        self._launch_contact = (launch_floor_facet_contact if options.contact_rule == ContactRule.FACET
                                else launch_floor_node_contact)
        self.element_parameters = ElementParameters()
        self.element_parameters.time_step = self.time_step
        self.element_parameters.bulk_viscosity_linear = options.linear_viscosity
        self.element_parameters.bulk_viscosity_quadratic = options.quadratic_viscosity
        self.element_parameters.energy_step = 0
        self._energy_parameters = ElementParameters()
        for name in ("time_step", "bulk_viscosity_linear", "bulk_viscosity_quadratic"):
            setattr(self._energy_parameters, name, getattr(self.element_parameters, name))
        self._energy_parameters.energy_step = 1
        self._graph = None
        self._compiled = False
        self.step_count = 0
        self._current = 0
        self._series = []

    @property
    def time(self) -> float:
        return self.step_count * self.time_step

    # -- set-up and phase changes (host side, between chunks) ------------------------------------

    def set_initial_velocity(self, velocity: np.ndarray) -> None:
        """Nodal velocities (nodes, 2), m/s, before the first step; top nodes take the plate's.

        Absolute velocities; the state holds them relative to the sliding frame (at rest before the first step)."""
        frame = np.array([self.control.plate_velocity.numpy()[0, 0], 0.0])
        self.state.velocity.assign((np.asarray(velocity) - frame).astype(np.float32))
        kinetic = 0.5 * float((self.model.node_mass.numpy() * (np.asarray(velocity) ** 2).sum(axis=1)).sum())
        self.set_energy_floor(kinetic)

    def set_energy_floor(self, energy: float) -> None:
        """J/m: energies below this are round-off for the blow-up check (e.g. the initial energy)."""
        self.ledger.parameters.energy_floor = float(max(energy, self.ledger.parameters.energy_floor))
        self._graph = None

    def set_plate_velocity(self, *, sliding_speed: float = 0.0, vertical_velocity: float = 0.0,
                           ramp_time: float | None = None) -> None:
        """Drive the plate at a vertical velocity (m/s, up positive) and slide it at `sliding_speed` (m/s)."""
        self._graph = None
        plate = self.control.plate
        plate.mode = PLATE_VELOCITY
        plate.vertical_velocity = float(vertical_velocity)
        self._set_sliding(sliding_speed, ramp_time)

    def set_plate_load(self, load: float, *, damping: float, added_mass: float = 0.0, sliding_speed: float = 0.0,
                       ramp_time: float | None = None) -> None:
        """Push the plate down with `load` (N/m) against a dashpot `damping` (N s/m per m); slide at m/s."""
        self._graph = None
        plate = self.control.plate
        plate.mode = PLATE_LOAD
        plate.load = float(load)
        plate.damping = float(damping)
        plate.added_mass = float(added_mass)
        self.set_energy_floor(1e-12 * abs(load) * self.model.mesh.height)
        self._set_sliding(sliding_speed, ramp_time)

    def _set_sliding(self, speed: float, ramp_time: float | None) -> None:
        plate = self.control.plate
        if float(speed) != plate.sliding_speed:
            plate.slide_start_time = float(self.time)
            plate.ramp_time = float(ramp_time) if ramp_time else self.time_step
            plate.sliding_speed = float(speed)

    # -- the time loop ---------------------------------------------------------------------------

    def _step(self, energy_step: bool) -> None:
        """One leapfrog step as six launches; `energy_step` samples energies and dissipation rates."""
        model, ledger, control, dt = self.model, self.ledger, self.control, self.time_step
        state_in, state_out = self.states[self._current], self.states[1 - self._current]
        parameters = self._energy_parameters if energy_step else self.element_parameters
        energy_dt = dt * self.options.energy_interval if energy_step else 0.0
        launch_element_forces(self.element_kernel, model, state_in, parameters, state_out, ledger, device=self.device)
        self._launch_contact(model, state_in, control.frame_offset, self.contacts, ledger, device=self.device)
        launch_boundary_force_sum(model, state_in, ledger, device=self.device)
        launch_plate(control, dt, ledger, device=self.device)
        launch_central_difference(model, state_in, control, dt, energy_step, state_out, ledger, device=self.device)
        launch_ledger(control, dt, energy_dt, ledger, device=self.device)
        self._current = 1 - self._current

    def _record_interval_steps(self) -> None:
        """The steps of one record interval, in order (an even count, so the state parity is restored)."""
        energy_interval = self.options.energy_interval
        for k in range(self.options.record_interval):
            self._step((k + 1) % energy_interval == 0)

    def _interval_graph(self):
        """The launches of one record interval captured once (Warp graph on CUDA, APIC replay on CPU).

        Replaying a capture costs a few microseconds per launch instead of the tens that Python
        argument packing costs; it is re-captured after any change of the plate parameters. None
        where this Warp cannot capture on the device (then the launches are issued one by one).
        """
        if self._graph is None:
            try:
                with wp.ScopedCapture(device=self.device) as capture:
                    self._record_interval_steps()
            except RuntimeError:
                self._graph = False  # capture recorded nothing; the state is untouched
            else:
                self._graph = capture.graph
        return self._graph or None

    def advance(self, step_count: int) -> np.ndarray:
        """Take at least `step_count` steps (rounded up to whole record intervals); return the new series rows.

        Rows are (rows, len(SERIES_NAMES)) float64 (kernels.reductions2d.SERIES_*). Raises
        SimulationError, naming the cause and a remedy, when the run goes unstable.
        """
        interval = self.options.record_interval
        rows_total = -(-int(step_count) // interval)
        collected = []
        if rows_total > 0 and not self._compiled:
            # The first interval runs uncaptured, so every module is compiled and loaded before capture.
            self._record_interval_steps()
            self._compiled = True
            self._finish_rows(1, collected)
            rows_total -= 1
        while rows_total > 0:
            rows = min(rows_total, SERIES_ROWS)
            graph = self._interval_graph()
            for _ in range(rows):
                if graph is None:
                    self._record_interval_steps()
                else:
                    wp.capture_launch(graph)
            self._finish_rows(rows, collected)
            rows_total -= rows
        return self._keep_rows(collected)

    def _finish_rows(self, rows: int, collected: list) -> None:
        self.step_count += rows * self.options.record_interval
        collected.append(self._new_rows(rows))

    # -- host-side read-outs (outside the time loop) ---------------------------------------------

    def contact_pressure(self) -> tuple[np.ndarray, np.ndarray]:
        """(x (m), p (Pa)) of the contact nodes now: normal force over the reference tributary length."""
        model = self.model
        x = model.node_reference_position.numpy()[model.mesh.bottom_nodes, 0] + \
            self.state.displacement.numpy()[model.mesh.bottom_nodes, 0] + self.frame_offset
        force = self.contacts.node_forces()
        return x, force[:, 1] / model.contact_reference_length.numpy()

    @property
    def frame_offset(self) -> float:
        """m, how far the sliding frame has moved along x (absolute x = reference + displacement + this)."""
        return float(self.control.frame_offset.numpy()[0])

    def absolute_displacement(self) -> np.ndarray:
        """(nodes, 2) float64, m: x - X of every node now (host copy)."""
        return self.state.displacement.numpy().astype(float) + np.array([self.frame_offset, 0.0])
