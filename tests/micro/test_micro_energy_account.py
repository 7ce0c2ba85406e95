"""The energy account of a strongly dynamic micro run: the seed's rubber snapping over a sharp sawtooth floor.

With the seed's Prony series the rubber is nearly elastic at asperity frequencies, so its sawtooth
tips snap over the floor's peaks and ring (kinetic/internal energy ratio near 1). Those runs are the
hard case for the account: the bulk-viscous power must be taken with the leapfrog's mid-step velocity
and the contact's own discretisation loss must be booked, or the account misses 5-8 % of the work.
"""

from __future__ import annotations

import pytest

from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study


def snap_run(tmp_path, safety: float):
    config = {"study": {"kind": "micro-sweep", "name": f"snap-{safety}"}, "material": {"preset": "rubber"},
              "shoe_surface": {"preset": "shoe-rubber", "tip_radius_um": 0.0, "allow_unresolved": True},
              "floor_surface": {"preset": "floor-medium", "tip_radius_um": 0.0, "allow_unresolved": True},
              "loading": {"speed_m_s": 0.1, "pressures_kpa": [160.0]},
              "block": {"contact_element_um": 20.0}, "solver": {"time_step_safety": safety}}
    path = tmp_path / f"snap-{safety}.h5"
    run_study(config, output=path)
    return open_results(path).runs[0]


def test_a_snapping_run_closes_its_account_and_books_the_contact_loss_on_its_own(tmp_path):
    """Closure within 2 % of the work; the contact's numerical loss falls when the time step is halved
    (second order: measured 1.3 % and 0.34 % of the work at safety 0.9 and 0.45 with the facet rule; the
    former corner pass lost more than 2 %, which this test used to require); the run is flagged not
    physical by the audit (bulk viscosity takes ~45 % of the friction work on this sharp floor)."""
    fractions = {}
    for safety in (0.9, 0.45):
        run = snap_run(tmp_path, safety)
        work = run.scalar("energy_external_work")
        loss = run.scalar("energy_contact_discretisation_loss") / work
        closure = run.scalar("energy_closure_error")
        print(f"safety {safety}: COF {run.scalar('cof_hysteresis'):.4f}, KE/IE "
              f"{run.scalar('kinetic_to_internal_ratio'):.2f}, closure {closure:.2e}, contact loss {loss:.3%}, "
              f"bulk viscosity {run.scalar('energy_bulk_viscous_dissipation') / work:.3f}, "
              f"material {run.scalar('energy_viscous_dissipation') / work:.2e} of the work")
        assert run.scalar("kinetic_to_internal_ratio") > 0.2  # the case is as dynamic as intended
        assert closure < 0.02
        assert run.scalar("physical") == 0.0
        assert run.scalar("audit_bulk_viscosity") > 0.05
        assert run.fits["dissipation_audit"]["model"].startswith("not physical")
        fractions[safety] = loss
    assert abs(fractions[0.9]) > 0.005  # the term is booked and visible
    assert abs(fractions[0.45]) < 0.4 * abs(fractions[0.9])
