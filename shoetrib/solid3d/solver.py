"""The explicit time loop of the 3-D solid model: kernels built once, each step a short list of launches."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import warp as wp

from shoetrib.explicit.solver import SERIES_ROWS, ExplicitSolver
from shoetrib.kernels.contact3d import (
    launch_contact_faces,
    launch_contact_power,
    launch_height_map_contact,
    launch_height_map_face_contact,
    launch_plane_contact,
)
from shoetrib.kernels.element_hex import (
    HexParameters,
    launch_element_time_step,
    launch_hex_forces,
    make_hex_force_kernel,
)
from shoetrib.kernels.integrate3d import launch_central_difference_3d
from shoetrib.kernels.last3d import LAST_LOAD, LAST_VELOCITY, launch_last
from shoetrib.kernels.reductions3d import (
    SERIES_NAMES,
    launch_boundary_force_sum,
    launch_ledger,
)

from .floor import HeightMapFloor, PlaneFloor
from .mesh import SolidMesh
from .model import Contacts, Control, Ledger, Model, State, build_model
from .options import Solid3DOptions, TopConstraint

# What to do when an element inverts while a heel or block is pressed.
INVERTED_REMEDY = ("lower the load or the approach speed, refine the mesh near the contact, or raise "
                   "hourglass_coefficient")


class SolidSolver3D(ExplicitSolver):
    """Central-difference solver of a hexahedral body on a rigid floor, driven by a rigid last on its top.

    The element kernel is composed from the material law's Warp functions here, once; a step is
    the short list of launches in `_step_launches`, recorded once and replayed (as a captured graph
    of two steps where possible). The time loop (`advance`) reads nothing back within a block of
    steps; between blocks (at most time_step_check_interval steps) it copies the small series
    buffer and the status flag to the host and re-estimates the time step. Host-side set-up
    (`set_*`) changes the parameter structs between blocks. The series and status read-outs are
    shoetrib.explicit.solver's.
    """

    series_names = SERIES_NAMES
    inverted_remedy = INVERTED_REMEDY

    def __init__(self, mesh: SolidMesh, material, floor: PlaneFloor | HeightMapFloor, *,
                 options: Solid3DOptions = Solid3DOptions(), top_constraint: TopConstraint = TopConstraint.FULL,
                 fixed_directions=None, device: str = "cpu"):
        wp.init()
        self.options = options
        self.device = device
        self.model: Model = build_model(mesh, material, floor, options=options, top_constraint=top_constraint,
                                        fixed_directions=fixed_directions, device=device)
        self.element_kernel = make_hex_force_kernel(material.warp_struct_type, material.warp_stress,
                                                    material.warp_free_energy, material.warp_dissipation_rate)
        if isinstance(floor, PlaneFloor):
            self.launch_contact = launch_plane_contact
        elif self.model.contact_rule == "facet":
            self.launch_contact = launch_height_map_face_contact
        else:
            self.launch_contact = launch_height_map_contact
        # The face rule measures its contact area with its forces; the node rules need the face kernels.
        self.face_kernels = self.model.contact_rule != "facet"
        self.states = [State(self.model), State(self.model)]
        self.contacts = Contacts(self.model)
        self.control = Control(self.model)
        self.ledger = Ledger(self.model, options, SERIES_ROWS)
        self.time_step = float(self.model.time_step)
        self.element_parameters = HexParameters()
        self.element_parameters.time_step = self.time_step
        self.element_parameters.bulk_viscosity_linear = options.linear_viscosity
        self.element_parameters.bulk_viscosity_quadratic = options.quadratic_viscosity
        self.step_count = 0
        self.time = 0.0
        """s, the time reached (the sum of the steps taken)."""
        self._min_step = wp.zeros(1, dtype=float, device=device)
        self._current = 0
        self._series = []
        self._commands = None
        self._graphs: dict = {}
        self._step_hook = None

    def set_step_hook(self, hook) -> None:
        """`hook(state_in, state_out)` -> recorded launches run each step after the integration and before the
        ledger (e.g. a relaxation driver's velocity correction); None removes it."""
        self._invalidate()
        self._step_hook = hook

    def _invalidate(self) -> None:
        """Drop the recorded launches and graphs: a parameter struct they captured by value changed."""
        self._commands = None
        self._graphs = {}

    # -- set-up and phase changes (host side, between chunks) ------------------------------------

    def set_initial_velocity(self, velocity: np.ndarray) -> None:
        """Nodal velocities (nodes, 3), m/s, before the first step (prescribed nodes take the last's).

        Absolute velocities; the state holds them relative to the sliding frame."""
        velocity = np.asarray(velocity, dtype=np.float64)
        frame = self.control.frame_velocity.numpy()[0].astype(np.float64)
        self.state.velocity.assign((velocity - frame).astype(np.float32))
        kinetic = 0.5 * float((self.model.node_mass.numpy() * (velocity ** 2).sum(axis=1)).sum())
        self.set_energy_floor(kinetic)

    def set_energy_floor(self, energy: float) -> None:
        """J: energies below this are round-off for the blow-up check (e.g. the initial energy)."""
        self._invalidate()
        self.ledger.parameters.energy_floor = float(max(energy, self.ledger.parameters.energy_floor))

    def set_damping(self, rate: float) -> None:
        """Mass-proportional damping rate c (1/s) of the nodes (dynamic relaxation); 0 for dynamics."""
        self._invalidate()
        self.control.integrator.damping = float(rate)

    def set_last_push(self, push_speed: float) -> None:
        """Move the last towards the floor (along -normal) at `push_speed` (m/s; negative lifts it)."""
        self._invalidate()
        last = self.control.last
        last.mode = LAST_VELOCITY
        last.push_speed = float(push_speed)

    def set_last_load(self, load: float, *, damping: float, added_mass: float = 0.0,
                      ramp_time: float | None = None) -> None:
        """Push the last towards the floor with `load` (N) against a dashpot `damping` (N s/m).

        A change of load ramps linearly from the current one over `ramp_time` (s; default one step).
        """
        self._invalidate()
        last = self.control.last
        last.load_initial = self.current_load()
        last.load_start_time = float(self.time)
        last.load_ramp_time = float(ramp_time) if ramp_time else self.time_step
        last.mode = LAST_LOAD
        last.load = float(load)
        last.damping = float(damping)
        last.mass = float(self.model.boundary_mass + added_mass)
        # The float32 energy sums carry noise near 1e-11 J in the first steps (measured on a 11k-hex heel
        # at 50 N), when the work put in is as small; an instability outgrows this floor within a few
        # hundred steps, so it only keeps start-up noise from reading as a blow-up.
        self.set_energy_floor(1e-9 * abs(load) * self.model.height)

    def current_load(self) -> float:
        """The load (N) the last applies now: 0 unless load-controlled, and on its ramp while ramping."""
        last = self.control.last
        if last.mode != LAST_LOAD:
            return 0.0
        fraction = min(max((self.time - last.load_start_time) / last.load_ramp_time, 0.0), 1.0)
        return float(last.load_initial + (last.load - last.load_initial) * fraction)

    def set_sliding(self, velocity, *, ramp_time: float | None = None) -> None:
        """Slide the last at `velocity` (3,), m/s (its part in the floor plane), ramped over `ramp_time` (s)."""
        self._invalidate()
        last = self.control.last
        last.sliding_velocity = wp.vec3(*np.asarray(velocity, dtype=np.float32))
        last.slide_start_time = float(self.time)
        last.ramp_time = float(ramp_time) if ramp_time else self.time_step

    # -- the time loop ---------------------------------------------------------------------------

    def _step_launches(self, state_in: State, state_out: State) -> list:
        """The launches of one step from `state_in` to `state_out`, recorded as replayable commands."""
        model, ledger, control, contacts = self.model, self.ledger, self.control, self.contacts
        dt, record = self.time_step, {"device": self.device, "record_cmd": True}
        contact = self.launch_contact(model, state_in, contacts, model.floor, ledger, control.frame_offset, **record)
        return [
            launch_hex_forces(self.element_kernel, model, state_in, self.element_parameters, state_out, ledger,
                              energy_interval=self.options.record_interval, **record),
            *(contact if isinstance(contact, list) else [contact]),
            *(launch_contact_faces(model, state_in, contacts, ledger, **record)
              if self.options.track_contact_area and self.face_kernels else []),
            launch_boundary_force_sum(model, state_in, ledger, **record),
            launch_last(control, dt, ledger, **record),
            launch_central_difference_3d(model, state_in, control, control.integrator, state_out, ledger, **record),
            *(self._step_hook(state_in, state_out) if self._step_hook is not None else []),
            launch_contact_power(model, state_in, state_out, contacts, control, ledger, **record),
            launch_ledger(control, dt, ledger, **record),
        ]

    def _commands_from(self, parity: int) -> list:
        if self._commands is None:
            self._commands = [self._step_launches(self.states[0], self.states[1]),
                              self._step_launches(self.states[1], self.states[0])]
        return [command for command in self._commands[parity] if command is not None]  # zero-size launches: None

    def _step(self) -> None:
        # Replaying recorded launches skips Warp's per-launch argument packing, most of the cost of a
        # step on small meshes. Parameter structs are captured by value, so set_* drops the recording.
        for command in self._commands_from(self._current):
            command.launch()
        self._current = 1 - self._current

    def _step_pair_graph(self):
        """A captured graph of two steps from the current parity (built once per recording and parity)."""
        graph = self._graphs.get(self._current)
        if graph is None:
            commands = self._commands_from(self._current) + self._commands_from(1 - self._current)
            with wp.ScopedCapture(device=self.device) as capture:
                for command in commands:
                    command.launch()
            graph = self._graphs[self._current] = capture.graph
        return graph

    def _take_steps(self, count: int) -> None:
        if self.options.use_graphs and count >= 2:
            graph = self._step_pair_graph()
            for _ in range(count // 2):
                wp.capture_launch(graph)
            count %= 2
        for _ in range(count):
            self._step()

    def advance(self, step_count: int) -> np.ndarray:
        """Take at least `step_count` steps (rounded up to whole record intervals); return the new series rows.

        Rows are (rows, len(SERIES_NAMES)) float64 (kernels.reductions3d.SERIES_NAMES). Between
        blocks of at most `time_step_check_interval` steps the time step is re-estimated from the
        current element shapes (`update_time_step`). Raises SimulationError, naming the cause and a
        remedy, when the run goes unstable.
        """
        interval = self.options.record_interval
        rows_total = -(-int(step_count) // interval)
        rows_per_check = max(1, self.options.time_step_check_interval // interval)
        collected = []
        while rows_total > 0:
            rows = min(rows_total, SERIES_ROWS, rows_per_check)
            self._take_steps(rows * interval)
            self.step_count += rows * interval
            self.time += rows * interval * self.time_step
            collected.append(self._new_rows(rows))
            rows_total -= rows
            self.update_time_step()
        return self._keep_rows(collected)

    def update_time_step(self) -> float:
        """Re-estimate the stable step from the current element shapes; returns the step now taken, s.

        LS-DYNA re-estimates every cycle; here it is done between blocks of steps (quasi-static and
        sliding runs deform little within one). The step shrinks to time_step_safety times the
        current stable step when an element has been compressed, and returns towards the initial one
        as it recovers. At a change the leapfrog takes one step with mixed step lengths (first order).
        """
        self._min_step.fill_(1.0e30)
        launch_element_time_step(self.model, self.state, self.options.linear_viscosity, self._min_step,
                                 device=self.device)
        stable = float(self._min_step.numpy()[0])
        target = min(self.model.time_step, self.options.time_step_safety * stable)
        if target < 0.99 * self.time_step or target > 1.05 * self.time_step:
            self._set_time_step(target)
        return self.time_step

    def _set_time_step(self, time_step: float) -> None:
        self._invalidate()
        self.time_step = float(time_step)
        self.element_parameters.time_step = self.time_step
        self.control.integrator.time_step = self.time_step

    # -- host-side read-outs (outside the time loop) ---------------------------------------------

    def evaluate_contact_faces(self) -> tuple[np.ndarray, np.ndarray]:
        """(p_i (Pa), A_i (m^2)) per contact face at the current state, by the rule of kernels.contact3d.

        Re-evaluates the node contact forces at u(n) first, so the faces match the current state.
        """
        model, contacts, state = self.model, self.contacts, self.state
        # Scratch force and sums buffers, so the solver's own state and step sums stay untouched.
        scratch_state = SimpleNamespace(displacement=state.displacement,
                                        force=wp.zeros(model.node_count, dtype=wp.vec3, device=self.device))
        scratch_ledger = SimpleNamespace(step_sums=wp.zeros_like(self.ledger.step_sums))
        self.launch_contact(model, scratch_state, contacts, model.floor, scratch_ledger, self.control.frame_offset,
                            device=self.device)
        if self.face_kernels:
            launch_contact_faces(model, state, contacts, scratch_ledger, device=self.device)
        return contacts.face_pressure.numpy().astype(np.float64), contacts.face_contact_area.numpy().astype(np.float64)

    def current_positions(self) -> np.ndarray:
        """(nodes, 3) float64, m: x = X + u now (u absolute: relative to the sliding frame plus its offset)."""
        return self.model.mesh.node_positions + self.absolute_displacement()

    @property
    def frame_offset(self) -> np.ndarray:
        """(3,) float64, m: how far the sliding frame has moved (zero on a plane floor; z always zero)."""
        offset = self.control.frame_offset.numpy().astype(np.float64)
        return np.array([offset[0], offset[1], 0.0])

    def absolute_displacement(self) -> np.ndarray:
        """(nodes, 3) float64, m: x - X of every node now (the state's relative u plus the frame's offset)."""
        return self.state.displacement.numpy().astype(np.float64) + self.frame_offset

    def element_stress(self) -> np.ndarray:
        """(elements, 3, 3) float64, Pa: Cauchy stress of the last evaluation (at u(n-1))."""
        return self.state.stress.numpy().astype(np.float64)
