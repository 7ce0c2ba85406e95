"""The quickstart from Python: the whole-shoe COF with its breakdown by mechanism, read back as numbers.

    python examples/quickstart.py [OUTPUT.h5]

The same study as `shoetrib run examples/quickstart.toml --report`; the micro sweep and heel contact
are cached beside the output, so a second call only composes the friction.
"""

from __future__ import annotations

import sys
from pathlib import Path

from shoetrib.report.page import make_report
from shoetrib.results.reader import open_results
from shoetrib.runner.study import run_study
from shoetrib.studies.shoe_cof import term_names

HERE = Path(__file__).resolve().parent


def main(output: str = "shoetrib-results/quickstart-script.h5") -> None:
    result = run_study(HERE / "quickstart.toml", output=output, overwrite=True)
    run = open_results(result.path).runs[0]
    print(f"COF {run.scalar('cof'):.3f}")
    for name in term_names(run):  # the mechanisms, with hysteresis_sub_mesh after hysteresis where there is one
        print(f"  {name:>20}: {run.scalar('cof_' + name):.4f} ({run.scalar('friction_force_' + name):.1f} N)")
    print(f"numerical share of the resolved hysteresis {100 * run.scalar('hysteresis_numerical_share'):.1f} % "
          f"(micro runs not physical: {run.scalar('micro_runs_not_physical'):.0f})")
    print(f"contact area {run.scalar('nominal_contact_area') * 1e4:.2f} cm^2 (real {run.scalar('real_contact_area') * 1e4:.3f} "
          f"cm^2), mean pressure {run.scalar('mean_pressure') / 1e3:.0f} kPa, film {run.scalar('film_thickness') * 1e6:.2f} um "
          f"against a composite roughness of {run.scalar('composite_roughness') * 1e6:.2f} um")
    print(f"micro sweep from the cache: {bool(run.scalar('micro_reused_from_cache'))}, "
          f"heel contact from the cache: {bool(run.scalar('macro_reused_from_cache'))}")
    figures = make_report(result.path)
    print(f"results: {result.path}\nreport: {figures[-1]}")


if __name__ == "__main__":
    main(*sys.argv[1:])
