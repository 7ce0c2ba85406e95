"""The contract every material-law plugin follows, and virtual tests that drive a law's Warp function.

`MaterialLaw` is what a `MaterialLawRecord.factory` returns. The drivers below run one material
point through a prescribed deformation-gradient history with the law's own `warp_stress`, the same
function the explicit FE kernels call, so these tests check the code that runs in a simulation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class MaterialLaw(Protocol):
    """A constitutive law: closed-form moduli for analysis, Warp functions for the kernels.

    Moduli are shear moduli in Pa unless the name says otherwise; times in s; omega in rad/s.
    `warp_stress(material, F, dt, point, history_in, history_out) -> wp.mat33` returns the Cauchy
    stress (Pa) and advances the point's history (shape (points, history_slots), wp.mat33);
    `warp_free_energy` and `warp_dissipation_rate(material, F, point, history) -> float` give
    J/m^3 and W/m^3 per reference volume, or are None for a law that does not provide them.
    """

    name: str

    @property
    def poisson_ratio(self) -> float: ...
    @property
    def density(self) -> float:
        """Mass density, kg/m^3."""
    @property
    def instantaneous_shear_modulus(self) -> float:
        """G_0 = G(t = 0), Pa."""
    @property
    def long_term_shear_modulus(self) -> float:
        """G_inf = G(t -> infinity), Pa."""
    @property
    def bulk_modulus(self) -> float:
        """K from G_0 and the Poisson ratio, Pa."""
    @property
    def youngs_modulus_instantaneous(self) -> float:
        """E_0 = 2 G_0 (1 + nu), Pa."""
    def relaxation_modulus(self, t_s: Any) -> np.ndarray:
        """Shear relaxation modulus G(t), Pa, at times t_s (s)."""
    def complex_modulus(self, omega_rad_s: Any) -> np.ndarray:
        """Complex shear modulus G*(omega), Pa: storage = real part, loss = imaginary part."""
    @property
    def warp_struct_type(self) -> Any: ...
    @property
    def warp_stress(self) -> Any: ...
    @property
    def warp_free_energy(self) -> Any: ...
    @property
    def warp_dissipation_rate(self) -> Any: ...
    @property
    def history_slots(self) -> int: ...
    def warp_material(self) -> Any:
        """A filled instance of `warp_struct_type`."""
    def describe(self) -> dict[str, Any]:
        """A JSON-ready description of the law and its values, SI units in the keys."""


@dataclass(frozen=True)
class MaterialPointResponse:
    """What a material point did along a prescribed path, one row per step.

    stress_pa: (steps, 3, 3) Cauchy stress, Pa. free_energy_j_m3: (steps,) J/m^3 and
    dissipation_rate_w_m3: (steps,) W/m^3, both per reference volume (zeros for a law without them).
    """

    stress_pa: np.ndarray
    free_energy_j_m3: np.ndarray
    dissipation_rate_w_m3: np.ndarray


def material_point_response(law: MaterialLaw, deformation_gradients: np.ndarray, time_step_s, *,
                            device: str = "cpu") -> MaterialPointResponse:
    """Drive one material point of `law` through `deformation_gradients` (steps, 3, 3).

    Step n goes from the state after step n-1 (the undeformed, relaxed state before step 0) to
    deformation_gradients[n] over time_step_s (s; a scalar or one value per step; 0 is a jump).
    """
    import warp as wp

    from shoetrib.kernels.material_point import launch_material_point, make_material_point_kernel

    wp.init()
    gradients = np.asarray(deformation_gradients, dtype=np.float32)
    if gradients.ndim != 3 or gradients.shape[1:] != (3, 3):
        raise ValueError(f"deformation_gradients must have shape (steps, 3, 3), got {gradients.shape}")
    step_count = gradients.shape[0]
    time_steps = np.broadcast_to(np.asarray(time_step_s, dtype=np.float32), (step_count,))
    kernel = make_material_point_kernel(law.warp_struct_type, law.warp_stress,
                                        law.warp_free_energy, law.warp_dissipation_rate)
    history_a = wp.zeros((1, law.history_slots), dtype=wp.mat33, device=device)
    history_b = wp.zeros_like(history_a)
    stress = wp.zeros((step_count, 1), dtype=wp.mat33, device=device)
    free_energy = wp.zeros((step_count, 1), dtype=float, device=device)
    dissipation = wp.zeros_like(free_energy)
    launch_material_point(
        kernel, law.warp_material(),
        wp.array(gradients.reshape(step_count, 1, 3, 3), dtype=wp.mat33, device=device),
        wp.array(np.ascontiguousarray(time_steps), dtype=float, device=device),
        history_a, history_b, stress, free_energy, dissipation, device=device)
    return MaterialPointResponse(stress.numpy()[:, 0].astype(np.float64),
                                 free_energy.numpy()[:, 0].astype(np.float64),
                                 dissipation.numpy()[:, 0].astype(np.float64))


def drive_material_point(law: MaterialLaw, deformation_gradients: np.ndarray, time_step_s, *,
                         device: str = "cpu") -> np.ndarray:
    """Cauchy stress (steps, 3, 3), Pa, of one material point; see `material_point_response`."""
    return material_point_response(law, deformation_gradients, time_step_s, device=device).stress_pa


@dataclass(frozen=True)
class RelaxationTest:
    """An isochoric uniaxial compression step held in time.

    time_s: (steps,) s, 0 at the step. shear_modulus_pa: apparent G(t), Pa, from
    sigma11 - sigma22 = G (lambda^2 - 1/lambda). axial_stress_pa: sigma11, Pa. stretch: lambda, 1.
    """

    time_s: np.ndarray
    shear_modulus_pa: np.ndarray
    axial_stress_pa: np.ndarray
    stretch: float


def relaxation_test(law: MaterialLaw, *, compression_strain: float = 0.1, hold_s: float = 240.0,
                    step_count: int = 2400, device: str = "cpu") -> RelaxationTest:
    """Compress by `compression_strain` at constant volume at t = 0 and hold for `hold_s` (s).

    The stretch lambda = 1 - compression_strain is applied as a jump (zero-length first step),
    then held over `step_count` equal steps; the apparent G(t) is exact for a Neo-Hookean shape.
    """
    stretch = 1.0 - compression_strain
    lateral = stretch ** -0.5  # keeps det F = 1
    gradients = np.tile(np.diag([stretch, lateral, lateral]), (step_count + 1, 1, 1))
    time_steps = np.full(step_count + 1, hold_s / step_count)
    time_steps[0] = 0.0
    stress = drive_material_point(law, gradients, time_steps, device=device)
    shear_modulus = (stress[:, 0, 0] - stress[:, 1, 1]) / (stretch ** 2 - 1.0 / stretch)
    time_s = np.concatenate([[0.0], np.cumsum(time_steps[1:])])
    return RelaxationTest(time_s, shear_modulus, stress[:, 0, 0], stretch)


@dataclass(frozen=True)
class HarmonicTest:
    """Steady harmonic simple shear gamma(t) = amplitude sin(omega t).

    storage_modulus_pa, loss_modulus_pa: apparent G' and G'', Pa, from the in-phase and
    quadrature parts of sigma12 over the last two cycles.
    """

    omega_rad_s: float
    amplitude: float
    storage_modulus_pa: float
    loss_modulus_pa: float


def harmonic_test(law: MaterialLaw, omega_rad_s: float, amplitude: float = 1e-3, *, cycles: int = 8,
                  steps_per_cycle: int = 200, device: str = "cpu") -> HarmonicTest:
    """Shear one material point harmonically at `omega_rad_s` (rad/s) and read off G' and G''.

    The start-up transient of arms with tau near 1/omega has decayed after a few cycles; a constant
    term in the fit absorbs the slowly decaying offset of arms with tau >> 1/omega.
    """
    time_step = 2.0 * np.pi / omega_rad_s / steps_per_cycle
    time_s = np.arange(cycles * steps_per_cycle + 1) * time_step
    gradients = np.tile(np.eye(3), (time_s.size, 1, 1))
    gradients[:, 0, 1] = amplitude * np.sin(omega_rad_s * time_s)
    time_steps = np.full(time_s.size, time_step)
    time_steps[0] = 0.0
    shear_stress = drive_material_point(law, gradients, time_steps, device=device)[:, 0, 1]
    window = slice(-2 * steps_per_cycle, None)
    phase = omega_rad_s * time_s[window]
    basis = np.column_stack([np.sin(phase), np.cos(phase), np.ones_like(phase)])
    coefficients, *_ = np.linalg.lstsq(basis, shear_stress[window], rcond=None)
    return HarmonicTest(omega_rad_s, amplitude, coefficients[0] / amplitude, coefficients[1] / amplitude)
