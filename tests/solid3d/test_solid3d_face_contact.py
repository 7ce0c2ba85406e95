"""The face-integrated height-map contact (kernels.contact3d, rule (c)): its forces are the gradient of
its energy, it conserves energy in a bounce, and a floor peak between nodes cannot pass through a face."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import warp as wp

from face_contact_energy import face_energy
from shoetrib.kernels.contact3d import launch_height_map_face_contact
from shoetrib.solid3d.floor import HeightMapFloor
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic

CELL = 10e-6  # m, element size


def small_block(columns=2, layers=2, periodic=False):
    lines = np.linspace(0.0, columns * CELL, columns + 1)
    return structured_solid_mesh(lines, lines, np.linspace(0.0, layers * CELL, layers + 1), periodic_x=periodic,
                                 periodic_y=periodic)


def kernel_forces(solver, displacement):
    """(nodes, 3) float64 forces of the face rule alone, and the step sums, at `displacement` (m)."""
    model = solver.model
    state = SimpleNamespace(displacement=wp.array(displacement.astype(np.float32), dtype=wp.vec3,
                                                  device=solver.device),
                            force=wp.zeros(model.node_count, dtype=wp.vec3, device=solver.device))
    ledger = SimpleNamespace(step_sums=wp.zeros_like(solver.ledger.step_sums))
    launch_height_map_face_contact(model, state, solver.contacts, model.floor, ledger, solver.control.frame_offset,
                                   device=solver.device)
    return state.force.numpy().astype(np.float64), ledger.step_sums.numpy().astype(np.float64)


def test_face_forces_are_the_gradient_of_the_face_energy(device):
    """Central differences of the numpy energy (float64, step 1e-9 m) against the kernel's float32 forces on
    a 2 x 2-face block over a random map with 3 floor cells per face side (m = 3 sub-cells): every force
    component within 1e-4 of the largest force (float32 round-off of positions near 1e-5 m with
    penetrations near 1e-6 m; measured 3e-7), and the kernel's energy sum within 1e-4 of the numpy one."""
    rng = np.random.default_rng(3)
    floor = HeightMapFloor(1e-6 * rng.standard_normal((6, 6)), CELL / 3, CELL / 3)
    mesh = small_block()
    solver = SolidSolver3D(mesh, elastic(), floor, device=device)
    model = solver.model
    assert model.contact_rule == "facet" and model.contact_subdivisions == 3
    displacement = 0.5e-6 * rng.standard_normal((mesh.node_count, 3))
    forces, sums = kernel_forces(solver, displacement)
    penalty = model.contact_face_penalty.numpy().astype(np.float64)
    faces = mesh.contact_faces

    def energy(u):
        return face_energy(mesh.contact_face_positions, faces, u, penalty, floor, model.contact_subdivisions)

    step = 1e-9
    gradient = np.zeros_like(displacement)
    for node in np.unique(faces):
        for axis in range(3):
            plus, minus = displacement.copy(), displacement.copy()
            plus[node, axis] += step
            minus[node, axis] -= step
            gradient[node, axis] = (energy(plus) - energy(minus)) / (2 * step)
    scale = np.abs(forces).max()
    assert scale > 0.0
    error = np.abs(forces + gradient).max() / scale
    print(f"max |f + dE/du| / max |f| = {error:.2e}; energy kernel {sums[9]:.6e} J, numpy {energy(displacement):.6e} J")
    assert error < 1e-4
    assert sums[9] == pytest.approx(energy(displacement), rel=1e-4)


def pushed_and_held(rule: str, safety: float):
    """The last pushes a periodic 8 x 8 x 4 block 0.6 um onto a random map (rms 0.3 um, 2 floor cells per face)
    at 0.02 m/s and then holds it: no bulk viscosity, an elastic material, so every joule the last put
    in must be in the block or the penalty springs, save the contact's discretisation loss."""
    rng = np.random.default_rng(5)
    heights = 0.3e-6 * rng.standard_normal((16, 16))
    floor = HeightMapFloor(heights - heights.max() - 1e-9, CELL / 2, CELL / 2)
    mesh = small_block(columns=8, layers=4, periodic=True)
    options = Solid3DOptions(bulk_viscosity=False, contact_rule=rule, time_step_safety=safety, record_interval=10,
                             time_step_check_interval=10 ** 9)
    solver = SolidSolver3D(mesh, elastic(5e6, 0.3), floor, options=options)
    steps = int(0.6e-6 / 0.02 / solver.time_step)
    solver.set_last_push(0.02)
    solver.advance(steps)
    solver.set_last_push(0.0)
    solver.advance(steps)
    series = {name: values[-1] for name, values in solver.series().items()}
    work = series["external_work"]
    stored = series["kinetic_energy"] + series["free_energy"] + series["hourglass_energy"] + series["contact_energy"]
    loss = -series["contact_work"] - series["contact_energy"]
    area = solver.series()["contact_area"]
    return (work - stored) / work, loss / work, float(area[len(area) // 2:].mean()) / mesh.nominal_area


def test_face_contact_conserves_energy():
    """The work the last put in is in the block and the penalty springs: (W - KE - free - hourglass -
    penalty energy) / W below 1e-3 at the default step and at half of it (measured 5e-5 and 4e-5 at
    the default penalty, 7e-5 and 1e-6 at the former 4 M, 1e-4 and 2e-5 at s = 1 M). The ledger's contact
    loss (the floor's work with the mid-step velocity less the penalty energy) stays below 1 % of the
    work (measured -0.03 % and +0.11 %; +0.06 % and -0.12 % at 4 M; +0.7 % and +0.4 % at 1 M): for a
    conservative force it is not dissipation but the
    leapfrog's staggering, the work f(n) . (u(n+1) - u(n)) / 2 of the half step not yet taken, which
    is O(dt) and does not grow with time. The contact area, averaged over the hold (the undamped block
    rings through it, by +-8 % of the area), agrees within 10 % at the two steps (measured 0.0554 and
    0.0533 at the default penalty, 5 E*; at the former 4 M (= 3.27 E* at this nu 0.3) the end-of-hold
    snapshots happened to agree to 4 digits, while the new penalty's were 0.0576 and 0.0517, 11 % apart:
    a snapshot compares the ringing's phase)."""
    results = {safety: pushed_and_held("facet", safety) for safety in (0.9, 0.45)}
    for safety, (closure, loss, area) in results.items():
        print(f"face rule, safety {safety}: (W - stored) / W {closure:+.2e}, contact loss {loss:+.2e} of the work, "
              f"A/A0 {area:.4f}")
        assert abs(closure) < 1e-3
        assert abs(loss) < 0.01
    assert results[0.45][2] == pytest.approx(results[0.9][2], rel=0.1)


def test_a_floor_peak_between_nodes_is_felt_by_the_face():
    """A single sharp peak (2 um above a flat floor, one floor sample wide) under the middle of a face of a
    4 x 4-column block pressed at 2 kPa: with the node rule no node meets it and it passes through the
    face until the flat floor carries the load (penetration = its full height, measured 1.00); the face
    rule carries the load on it, its penetration into the face set by the penalty (measured 0.76 of
    its height at s = 1 and 0.47 at s = 4: a point load on a penalty layer)."""
    from shoetrib.solid3d.relaxation import RelaxationOptions, relax_to_normal_force

    peak, sub, columns = 2e-6, 4, 4
    heights = np.zeros((columns * sub, columns * sub))
    index = sub + sub // 2  # mid-face of the face over cell (1, 1)
    heights[index, index] = peak
    floor = HeightMapFloor(heights - peak - 1e-9, CELL / sub, CELL / sub)
    mesh = small_block(columns=columns, layers=4, periodic=True)
    where = index * CELL / sub
    face = int(np.flatnonzero((mesh.contact_face_positions[:, :, 0].min(axis=1) < where)
                              & (mesh.contact_face_positions[:, :, 0].max(axis=1) > where)
                              & (mesh.contact_face_positions[:, :, 1].min(axis=1) < where)
                              & (mesh.contact_face_positions[:, :, 1].max(axis=1) > where))[0])
    depth = {}
    for rule, scale in (("nodes", 1.0), ("facet", 1.0), ("facet", 4.0)):
        options = RelaxationOptions(solver=Solid3DOptions(mass_scaling_quantile=0.5, contact_rule=rule,
                                                          contact_penalty_scale=scale))
        solver = SolidSolver3D(mesh, elastic(5e6, 0.3), floor, options=options.solver)
        relax_to_normal_force(solver, 2e3 * mesh.nominal_area, options=options)
        # The face's height at its centre, where the peak is: the mean of its corners (bilinear).
        centre = solver.current_positions()[mesh.contact_faces[face], 2].mean()
        depth[(rule, scale)] = (-1e-9 - centre) / peak
        print(f"{rule} rule, s = {scale}: the peak sinks {depth[(rule, scale)]:.3f} of its height into the face")
    assert depth[("nodes", 1.0)] > 0.98
    assert depth[("facet", 1.0)] < 0.85
    assert depth[("facet", 4.0)] < 0.75 * depth[("facet", 1.0)]
