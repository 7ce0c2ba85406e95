"""The Maxwell law's free energy and dissipation (generic, plane-strain and fused one-pass functions)
against the law's definitions evaluated in float64 from the same state, and the fused functions
against the separate ones, at finite strain with eight arms."""

import numpy as np
import warp as wp

from shoetrib.kernels.element_quad import ElementParameters, launch_element_forces, make_element_force_kernel
from shoetrib.kernels.law_hooks import energy_and_dissipation_func
from shoetrib.kernels.material_point import launch_material_point, make_material_point_kernel
from shoetrib.kernels.reductions2d import SUM_FREE_ENERGY, SUM_VISCOUS_POWER
from shoetrib.kernels.viscoelastic import (
    HISTORY_SLOTS,
    MaxwellMaterial,
    maxwell_cauchy_stress,
    maxwell_dissipation_rate,
    maxwell_dissipation_rate_plane_strain,
    maxwell_energy_and_dissipation,
    maxwell_energy_and_dissipation_plane_strain,
    maxwell_free_energy_density,
    maxwell_free_energy_density_plane_strain,
)
from shoetrib.micro import MicroSolver2D, SolverOptions, sinusoid_floor, structured_block_mesh
from shoetrib.materials.prony import MaterialProny

# Eight arms a decade apart around the path's time scale, so that some arms are relaxed, some glassy
# and some in between when the path stops.
MODULI_PA = np.array([2.0, 1.5, 1.0, 3.0, 0.5, 2.5, 1.0, 0.7]) * 1e6
TIMES_S = 10.0 ** np.arange(-4.0, 4.0)
LONG_TERM_PA = 1e6


def law() -> MaterialProny:
    return MaterialProny(MODULI_PA, TIMES_S, long_term_shear_modulus_pa=LONG_TERM_PA, poisson_ratio=0.49)


def plane_strain_paths(points: int, steps: int, seed: int) -> np.ndarray:
    """Random isochoric plane-strain paths (steps, points, 3, 3) to stretches of 0.75-1.35, shears up to
    0.4 and rotations up to 1 rad, each ramped with a random wobble of up to 30 %; F22 = 1."""
    rng = np.random.default_rng(seed)
    progress = np.linspace(0.0, 1.0, steps)[:, None]
    s = progress * (1.0 + 0.3 * np.sin(rng.uniform(3.0, 9.0, points) * progress))
    stretch = np.exp(np.log(rng.uniform(0.75, 1.35, points)) * s)
    shear = rng.uniform(-0.4, 0.4, points) * s
    angle = rng.uniform(-1.0, 1.0, points) * s
    f = np.zeros((steps, points, 3, 3))
    cos, sin = np.cos(angle), np.sin(angle)
    # R(angle) [[1, shear], [0, 1]] diag(stretch, 1/stretch): det = 1
    u = np.stack([np.stack([stretch, shear / stretch], -1), np.stack([np.zeros_like(stretch), 1.0 / stretch], -1)], -2)
    r = np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], -2)
    f[..., :2, :2] = r @ u
    f[..., 2, 2] = 1.0
    return f


def drive(material, gradients, time_step_s, device):
    """Run the law along `gradients` (steps, points, 3, 3); the final history (points, slots, 3, 3) and
    the last F (float32 as the kernels saw it)."""
    steps, points = gradients.shape[:2]
    kernel = make_material_point_kernel(MaxwellMaterial, maxwell_cauchy_stress, maxwell_free_energy_density,
                                        maxwell_dissipation_rate)
    history_a = wp.zeros((points, HISTORY_SLOTS), dtype=wp.mat33, device=device)
    history_b = wp.zeros_like(history_a)
    stress = wp.zeros((steps, points), dtype=wp.mat33, device=device)
    energy = wp.zeros((steps, points), dtype=float, device=device)
    dissipation = wp.zeros_like(energy)
    f32 = gradients.astype(np.float32)
    launch_material_point(kernel, material, wp.array(f32, dtype=wp.mat33, device=device),
                          wp.array(np.full(steps, time_step_s, dtype=np.float32), dtype=float, device=device),
                          history_a, history_b, stress, energy, dissipation, device=device)
    final = history_b if steps % 2 == 1 else history_a
    return final, f32[-1]


@wp.kernel
def evaluate_energies(material: MaxwellMaterial, gradients: wp.array(dtype=wp.mat33),
                      history: wp.array2d(dtype=wp.mat33), out: wp.array2d(dtype=float)):
    """Columns: generic free energy, dissipation, fused (2); plane-strain free energy, dissipation, fused (2)."""
    p = wp.tid()
    f = gradients[p]
    out[p, 0] = maxwell_free_energy_density(material, f, p, history)
    out[p, 1] = maxwell_dissipation_rate(material, f, p, history)
    generic = maxwell_energy_and_dissipation(material, f, p, history)
    out[p, 2] = generic[0]
    out[p, 3] = generic[1]
    out[p, 4] = maxwell_free_energy_density_plane_strain(material, f, p, history)
    out[p, 5] = maxwell_dissipation_rate_plane_strain(material, f, p, history)
    plane = maxwell_energy_and_dissipation_plane_strain(material, f, p, history)
    out[p, 6] = plane[0]
    out[p, 7] = plane[1]


def reference_energies(material: MaterialProny, gradients: np.ndarray, history: np.ndarray):
    """Float64, from the definitions (kernels.viscoelastic's docstring): psi = G_inf/2 (tr C_bar - 3)
    + K/4 (J^2 - 1 - 2 ln J) + sum G_m/2 (tr c_m - 3 - ln det c_m), dissipation
    sum G_m/(2 tau_m) tr(c_m + c_m^-1 - 2I), with c_m = C_bar A_m = I + C_bar D_m (D_m in history slot m)."""
    f = gradients.astype(float)
    j = np.linalg.det(f)
    c_bar = j[:, None, None] ** (-2.0 / 3.0) * np.swapaxes(f, 1, 2) @ f
    k = material.bulk_modulus
    energy = 0.5 * LONG_TERM_PA * (np.trace(c_bar, axis1=1, axis2=2) - 3.0) + 0.25 * k * (j**2 - 1.0 - 2.0 * np.log(j))
    rate = np.zeros(len(f))
    for m, (g, tau) in enumerate(zip(material.shear_moduli_pa, material.relaxation_times_s)):
        c = np.eye(3) + c_bar @ history[:, m + 1].astype(float)
        energy += 0.5 * g * (np.trace(c, axis1=1, axis2=2) - 3.0 - np.log(np.linalg.det(c)))
        rate += 0.5 * g / tau * np.trace(c + np.linalg.inv(c) - 2.0 * np.eye(3), axis1=1, axis2=2)
    return energy, rate


def test_energies_match_the_definitions_and_fused_equals_separate(device):
    # 64 random finite plane-strain paths, 8 arms (which hold >= 80 % of the energy at the end).
    # Tolerances: 5e-6 relative to the float64 definitions (float32 evaluation with every term formed
    # without cancellation; measured 3e-7); the fused functions repeat the separate functions' per-arm
    # expressions, so they agree to 1e-6 (measured: bit-equal); plane-strain and generic forms agree
    # to 1e-5 (float32 round-off).
    material = law()
    points = 64
    history, final_f = drive(material.warp_material(), plane_strain_paths(points, 60, seed=3), 5e-3, device)
    out = wp.zeros((points, 8), dtype=float, device=device)
    wp.launch(evaluate_energies, dim=points,
              inputs=[material.warp_material(), wp.array(final_f, dtype=wp.mat33, device=device), history],
              outputs=[out], device=device)
    values = out.numpy().astype(float)
    energy, rate = reference_energies(material, final_f, history.numpy())
    assert np.all(rate > 0.0) and np.all(energy > 0.0)
    arms_energy = energy - reference_energies(MaterialProny([], [], long_term_shear_modulus_pa=LONG_TERM_PA,
                                                            poisson_ratio=0.49), final_f, history.numpy())[0]
    assert np.all(arms_energy > 0.5 * energy)  # the arms carry most of the energy being checked
    for column, expected in ((0, energy), (2, energy), (4, energy), (6, energy),
                             (1, rate), (3, rate), (5, rate), (7, rate)):
        assert np.abs(values[:, column] / expected - 1.0).max() < 5e-6, column
    for fused, separate in ((2, 0), (3, 1), (6, 4), (7, 5)):
        assert np.abs(values[:, fused] / values[:, separate] - 1.0).max() < 1e-6
    for plane, generic in ((4, 0), (5, 1)):
        assert np.abs(values[:, plane] / values[:, generic] - 1.0).max() < 1e-5


def test_the_quad_kernel_calls_the_fused_function_with_the_same_sums(device):
    # One energy step of a 6 x 6 block of 8-arm rubber after a loaded history: the element kernel
    # built with the law's functions (fused pass) and one built with the separate plane-strain
    # functions (no fused hook) give the same free energy and dissipation sums (tolerance 1e-6:
    # float32 sums of identical per-element values).
    assert energy_and_dissipation_func(maxwell_free_energy_density, maxwell_dissipation_rate) is \
        maxwell_energy_and_dissipation
    assert energy_and_dissipation_func(maxwell_free_energy_density_plane_strain,
                                       maxwell_dissipation_rate_plane_strain) is None
    size = 1e-4
    mesh = structured_block_mesh(np.linspace(0.0, size, 7), np.linspace(0.0, size, 7))
    solver = MicroSolver2D(mesh, law(), sinusoid_floor(size, 1e-6, mean_height=-size), options=SolverOptions(),
                           device=device)
    separate = make_element_force_kernel(MaxwellMaterial, maxwell_cauchy_stress, maxwell_free_energy_density_plane_strain,
                                         maxwell_dissipation_rate_plane_strain)
    x, z = mesh.node_positions.T
    displacement = np.stack([0.2 * z + 0.05 * np.sin(6.0 * x / size) * size, -0.1 * z], -1).astype(np.float32)
    state_in, state_out = solver.states
    sums = {}
    for name, kernel in (("fused", solver.element_kernel), ("separate", separate)):
        parameters = ElementParameters()
        parameters.bulk_viscosity_linear = parameters.bulk_viscosity_quadratic = 0.0
        state_in.history.zero_()
        for step, fraction in enumerate(np.linspace(0.1, 1.0, 10)):  # load the arms over 10 steps of 2 ms
            state_in.displacement.assign(displacement * fraction)
            solver.ledger.step_sums.zero_()
            parameters.time_step = 2e-3
            parameters.energy_step = 1
            launch_element_forces(kernel, solver.model, state_in, parameters, state_out, solver.ledger, device=device)
            wp.copy(state_in.history, state_out.history)
        sums[name] = solver.ledger.step_sums.numpy()[[SUM_FREE_ENERGY, SUM_VISCOUS_POWER]].astype(float)
    assert np.all(sums["fused"] > 0.0)
    assert np.abs(sums["fused"] / sums["separate"] - 1.0).max() < 1e-6
