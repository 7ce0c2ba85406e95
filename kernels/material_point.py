"""A kernel that drives independent material points through prescribed deformation histories.

It calls a material law's own Warp stress function, with the signature the FE kernels use,
    stress_func(material, deformation_gradient, time_step, point, history_in, history_out) -> mat33,
so a test of a law through this kernel exercises exactly the code an element kernel runs.
The optional energy functions have the signature
    energy_func(material, deformation_gradient, point, history) -> float.
One thread per point walks all steps, ping-ponging two history buffers, so a whole path is one
launch (a launch per step would dominate the run time of a 2400-step relaxation test on CPU).
"""

import functools
from typing import Any

import warp as wp

from .law_hooks import energy_and_dissipation_func


@wp.func
def _no_energy(material: Any, deformation_gradient: wp.mat33, point: int,
               history: wp.array2d(dtype=wp.mat33)) -> float:
    return 0.0


@functools.cache
def make_material_point_kernel(material_struct_type, stress_func, free_energy_func=None, dissipation_func=None):
    """Build (once per law) the material-point kernel for a law's struct type and Warp functions.

    Launch it with `launch_material_point`. Laws without energy functions get zeros there. A law's
    fused `energy_and_dissipation` function (kernels.law_hooks) is called in place of the two, as
    the element kernels call it, so a test through this kernel checks the code they run.
    """
    energy_and_dissipation = energy_and_dissipation_func(free_energy_func, dissipation_func)
    free_energy_func = free_energy_func or _no_energy
    dissipation_func = dissipation_func or _no_energy

    @wp.kernel(module="unique")
    def material_point_kernel(
        # model
        material: material_struct_type,
        # prescribed path: deformation gradient at the end of each step, and the step lengths (s)
        deformation_gradients: wp.array2d(dtype=wp.mat33),
        time_steps: wp.array(dtype=float),
        # state: two history buffers, read and written alternately
        history_a: wp.array2d(dtype=wp.mat33),
        history_b: wp.array2d(dtype=wp.mat33),
        # out
        stress_out: wp.array2d(dtype=wp.mat33),
        free_energy_out: wp.array2d(dtype=float),
        dissipation_out: wp.array2d(dtype=float),
    ):
        point = wp.tid()
        for step in range(deformation_gradients.shape[0]):
            deformation_gradient = deformation_gradients[step, point]
            # Ping-pong: even steps read history_a and write history_b, odd steps the reverse.
            history_in = history_a
            history_out = history_b
            if step % 2 == 1:
                history_in = history_b
                history_out = history_a
            stress_out[step, point] = stress_func(material, deformation_gradient, time_steps[step], point,
                                                  history_in, history_out)
            if wp.static(energy_and_dissipation is not None):
                energies = wp.static(energy_and_dissipation)(material, deformation_gradient, point, history_out)
                free_energy_out[step, point] = energies[0]
                dissipation_out[step, point] = energies[1]
            else:
                free_energy_out[step, point] = free_energy_func(material, deformation_gradient, point, history_out)
                dissipation_out[step, point] = dissipation_func(material, deformation_gradient, point, history_out)

    return material_point_kernel


def launch_material_point(kernel, material, deformation_gradients, time_steps, history_a, history_b,
                          stress_out, free_energy_out, dissipation_out, *, device=None):
    """Run `kernel` from `make_material_point_kernel` over all points and steps.

    deformation_gradients: (steps, points) wp.mat33, 1. time_steps: (steps,) float, s; step n
    goes from the state after step n-1 (the history in `history_a` before step 0) to
    deformation_gradients[n]. history_a, history_b: (points, slots) wp.mat33, the law's history;
    after the run the final state is in history_b when the step count is odd, else history_a.
    stress_out: (steps, points) wp.mat33, Cauchy stress, Pa. free_energy_out: (steps, points)
    float, J/m^3 per reference volume. dissipation_out: (steps, points) float, W/m^3.
    """
    wp.launch(
        kernel,
        dim=deformation_gradients.shape[1],
        inputs=[material, deformation_gradients, time_steps, history_a, history_b],
        outputs=[stress_out, free_energy_out, dissipation_out],
        device=device,
    )
