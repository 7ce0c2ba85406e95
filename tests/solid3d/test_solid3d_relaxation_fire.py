"""FIRE relaxation (kernels.fire3d): the same static answers as the damped relaxation, in fewer explicit steps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference import neo_hookean
from shoetrib.foundation.errors import InputError
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel
from shoetrib.solid3d.floor import PlaneFloor
from shoetrib.solid3d.heel import run_heel_contact
from shoetrib.solid3d.mesh import structured_solid_mesh
from shoetrib.solid3d.options import Solid3DOptions, TopConstraint
from shoetrib.solid3d.relaxation import RelaxationOptions, relax_to_normal_force
from shoetrib.solid3d.solver import SolidSolver3D
from solid3d_cases import elastic, symmetry_planes

LOAD = 250.0  # N
ANGLE = math.radians(7.0)


@pytest.mark.parametrize("fire_options", [{}, {"fire_translation_restart": True, "fire_translation_speedup": 4.0}],
                         ids=["fire", "fire-translation"])
def test_fire_compresses_a_block_to_the_closed_form(device, fire_options):
    """Quarter block on the frictionless floor, top held along the normal only (the lubricated-last path of the
    FIRE kernels) and symmetry planes (the fixed-direction masks): homogeneous uniaxial stress. Tolerance 1 %
    on the stress against F/A and on the stretch against the Neo-Hookean closed form (the relaxation's own
    1 % force tolerance; the state is affine, so the mesh adds nothing). Both with and without the rigid
    translation's own restart and speed-up (kernels.fire3d), which must not move the static answer."""
    lines = np.linspace(0.0, 0.01, 5)
    mesh = structured_solid_mesh(lines, lines, np.linspace(0.0, 0.01, 5))
    law = elastic()
    solver = SolidSolver3D(mesh, law, PlaneFloor(np.zeros(3), np.array([0.0, 0.0, 1.0])),
                           options=Solid3DOptions(mass_scaling_quantile=0.5), top_constraint=TopConstraint.NORMAL,
                           fixed_directions=symmetry_planes(mesh), device=device)
    load = 50.0  # N on the quarter, about 9 % strain
    report = relax_to_normal_force(solver, load, options=RelaxationOptions(relaxation="fire", **fire_options))
    x = solver.current_positions()
    area = np.ptp(x[:, 0]) * np.ptp(x[:, 1])
    stretch = (x[mesh.top_nodes, 2].mean() - x[mesh.contact_nodes, 2].mean()) / 0.01
    axial = solver.element_stress()[:, 2, 2]
    expected = neo_hookean.stretch_at_stress(-load / area, law.instantaneous_shear_modulus, law.bulk_modulus)
    stress_error = np.abs(axial / (-load / area) - 1.0).max()
    stretch_error = abs((1.0 - stretch) / (1.0 - expected) - 1.0)
    print(f"FIRE compression: stretch {stretch:.5f} vs {expected:.5f} ({stretch_error:.2e}), sigma_zz vs F/A "
          f"{stress_error:.2e}, {report.step_count} steps")
    assert report.converged and stress_error < 0.01 and stretch_error < 0.01


def test_fire_heel_agrees_with_the_damped_relaxation_in_fewer_steps(device):
    """The 8 mm parametric heel at 250 N / 7 deg, both drivers under the same convergence checks: contact
    area within 0.5 % and the face pressure field's relative L2 difference within 1 % (the issue's
    agreement tolerances); FIRE needs at most 80 % of the damped driver's steps (measured 1200 against
    1800 on this mesh). The gain is not general: on the 2.5 mm bench heel FIRE takes more steps than the
    damped driver (solid3d.relaxation), which is why it is an option and not the default."""
    mesh = GeometryParametricHeel().volume_mesh(element_size_m=8e-3)
    results = {method: run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, device=device,
                                        options=RelaxationOptions(relaxation=method))
               for method in ("damped", "fire")}
    damped, fire = results["damped"], results["fire"]
    area_error = abs(fire.contact_area_m2 / damped.contact_area_m2 - 1.0)
    pressure_error = np.linalg.norm(fire.face_pressure_pa - damped.face_pressure_pa) / np.linalg.norm(
        damped.face_pressure_pa)
    print(f"heel 8 mm: damped {damped.step_count} steps, FIRE {fire.step_count} steps; area difference "
          f"{area_error:.2e}, pressure L2 difference {pressure_error:.2e}")
    assert damped.converged and fire.converged and fire.force_balance_error < 0.01
    assert area_error < 0.005 and pressure_error < 0.01
    assert fire.step_count <= 0.8 * damped.step_count


def test_an_unknown_relaxation_method_is_refused():
    with pytest.raises(InputError, match="relaxation"):
        RelaxationOptions(relaxation="newton")


def test_bench_macro_refuses_an_unknown_relaxation_before_any_benchmark(capsys, monkeypatch):
    """`bench --micro --macro --relaxation ...` checks every method before the micro kernels are timed."""
    import shoetrib.bench.micro as micro_bench
    from shoetrib.cli import main

    def must_not_run(**_):
        raise AssertionError("a benchmark ran before the bad --relaxation was refused")

    monkeypatch.setattr(micro_bench, "kernel_throughput", must_not_run)
    assert main(["bench", "--micro", "--macro", "--relaxation", "damped", "newton"]) == 2
    err = capsys.readouterr().err
    assert "--relaxation" in err and "newton" in err and "damped or fire" in err


def test_fire_handed_over_to_the_damped_driver_gives_the_damped_answer(device):
    """"fire-damped": FIRE handed to the damped driver when it stalls. With fire_stall_checks = 1 the hand-over
    happens at the first check that passes the forces and the kinetic energy but not the travel, so this
    exercises the switch on the 8 mm heel (250 N / 7 deg): the answer must be the damped one within the
    issue's tolerances (area 0.5 %, pressure L2 1 %). Bad stall counts are refused."""
    mesh = GeometryParametricHeel().volume_mesh(element_size_m=8e-3)
    damped = run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, device=device)
    handed = run_heel_contact(mesh, elastic(), normal_force_n=LOAD, angle_rad=ANGLE, device=device,
                              options=RelaxationOptions(relaxation="fire-damped", fire_stall_checks=1))
    area_error = abs(handed.contact_area_m2 / damped.contact_area_m2 - 1.0)
    pressure_error = np.linalg.norm(handed.face_pressure_pa - damped.face_pressure_pa) / np.linalg.norm(
        damped.face_pressure_pa)
    print(f"heel 8 mm: damped {damped.step_count} steps, FIRE handed over {handed.step_count} steps (final rate "
          f"{handed.damping_rate:.3g} 1/s); area difference {area_error:.2e}, pressure L2 {pressure_error:.2e}")
    assert handed.converged and handed.damping_rate > 0.0  # the damped driver finished it
    assert area_error < 0.005 and pressure_error < 0.01
    for bad in (0, 2.5, True):
        with pytest.raises(InputError, match="fire_stall_checks"):
            RelaxationOptions(relaxation="fire-damped", fire_stall_checks=bad)
