"""Discretisation uncertainty of a whole-shoe COF: the same runs one refinement finer (issue 16, point 3).

`verify_results(path)` reads a shoe-cof results file and recomputes each of its runs with the micro
sweeps' contact element halved (`micro.contact_element_um / 2`) and the heel mesh halved
(`mesh.element_size_mm / 2`), both at once, through the same composition as the study itself
(`shoe_cof.compose`). The refined sub-studies go to the same `cache/` as the study's own, so a second
verification computes nothing. The change of the COF, refined minus as run, is reported as the run's
discretisation uncertainty: one refinement of ratio 2 says how far the COF still moves with the mesh,
not an error bound (Richardson extrapolation would need a third level and a known order).

`shoetrib run STUDY --verify` calls it after the study and prints one line per run.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path

from shoetrib.results.kind_outputs import shoe_cof as shoe_outputs

REFINEMENT = 2.0  # ratio of element sizes between the run and its verification


@dataclass(frozen=True)
class VerifiedRun:
    """One run and its refined twin: COFs (1), per-term COFs ({name: 1}), element sizes (um, mm)."""

    run_id: str
    cof: float
    cof_refined: float
    terms: dict = field(default_factory=dict)
    terms_refined: dict = field(default_factory=dict)
    micro_element_um: tuple[float, float] = (math.nan, math.nan)
    heel_element_mm: tuple[float, float] = (math.nan, math.nan)

    @property
    def change(self) -> float:
        """COF refined minus COF as run (1): the discretisation uncertainty."""
        return self.cof_refined - self.cof

    @property
    def relative_change(self) -> float:
        return self.change / self.cof if self.cof else math.nan

    def line(self) -> str:
        terms = ", ".join(f"{name} {self.terms.get(name, math.nan):.4f} -> {value:.4f}"
                          for name, value in self.terms_refined.items())
        return (f"discretisation uncertainty {self.change:+.4f} ({100 * self.relative_change:+.1f} %): COF "
                f"{self.cof:.4f} -> {self.cof_refined:.4f} at micro {self.micro_element_um[0]:g} -> "
                f"{self.micro_element_um[1]:g} um, heel {self.heel_element_mm[0]:g} -> {self.heel_element_mm[1]:g} mm "
                f"({terms})")


def refined_config(run_config: dict, ratio: float = REFINEMENT) -> dict:
    """The shoe-cof run config with the micro contact element and the heel element size divided by `ratio`."""
    refined = copy.deepcopy(run_config)
    refined["micro"]["contact_element_um"] = run_config["micro"]["contact_element_um"] / ratio
    refined["mesh"]["element_size_mm"] = run_config["mesh"]["element_size_mm"] / ratio
    return refined


def verify_run(run_config: dict, *, registry=None, cache_dir: Path, device: str = "cpu",
               file: str | None = None) -> tuple[float, dict]:
    """(COF, {term: COF}) of the run config one refinement finer, sub-studies run or read from `cache_dir`."""
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.studies.micro_sweep import check_sub_sweeps_resolved
    from shoetrib.studies.shoe_cof import compose

    registry = registry or PluginRegistry.default()
    refined = refined_config(run_config)
    check_sub_sweeps_resolved(refined, registry)  # the finer mesh resolves at least what the run's did
    _, composed, _ = compose(refined, registry=registry, cache_dir=Path(cache_dir), device=device, file=file)
    normal_force = run_config["gait"]["normal_force_n"]
    return composed["cof"], {name: force / normal_force for name, force in composed["forces_n"].items()}


def verify_results(path: str | Path, *, device: str = "cpu", registry=None,
                   cache_dir: str | Path | None = None) -> list[VerifiedRun]:
    """Every run of the shoe-cof results file `path` against its refined twin (see the module docstring).
    `cache_dir` defaults to the study's own: `cache/` beside the results file."""
    from shoetrib.foundation.errors import InputError
    from shoetrib.results.folders import cache_dir_beside
    from shoetrib.results.reader import open_results

    path = Path(path)
    results = open_results(path)
    kind = results.attributes.get("study_kind")
    if kind != "shoe-cof":
        raise InputError("--verify refines whole-shoe studies only", file=str(path), key="study.kind", value=kind,
                         valid="shoe-cof")
    cache = Path(cache_dir) if cache_dir is not None else cache_dir_beside(path)
    verified = []
    for run in results.runs:
        config = run.config
        cof_refined, terms_refined = verify_run(config, registry=registry, cache_dir=cache, device=device)
        terms = {name: run.scalar(shoe_outputs.COF_OF.filled(mechanism=name)) for name in terms_refined
                 if shoe_outputs.COF_OF.filled(mechanism=name) in run.scalars}
        micro, heel = config["micro"]["contact_element_um"], config["mesh"]["element_size_mm"]
        cof = run.scalar(shoe_outputs.COF.name)
        verified.append(VerifiedRun(run_id=run.run_id, cof=cof, cof_refined=cof_refined, terms=terms,
                                    terms_refined=terms_refined, micro_element_um=(micro, micro / REFINEMENT),
                                    heel_element_mm=(heel, heel / REFINEMENT)))
    return verified


def check_verifiable(study: str | Path, registry=None):
    """The resolved StudyConfig of the study file, refused (InputError, exit 2) unless it is a shoe-cof study."""
    from shoetrib.foundation.errors import InputError
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.inputs.config import load_study

    config = load_study(study, registry or PluginRegistry.default())
    if config.kind != "shoe-cof":
        raise InputError("--verify refines whole-shoe studies only", file=str(study), key="study.kind",
                         value=config.kind, valid="shoe-cof")
    return config


def verified_lines(path: str | Path, *, device: str = "cpu", registry=None) -> list[str]:
    """'run_id: <the study's printed line>; discretisation uncertainty ...' for every run of the file."""
    from shoetrib.studies.shoe_cof import headline
    from shoetrib.results.reader import open_results

    runs = {run.run_id: run for run in open_results(path).runs}
    return [f"{verified.run_id}: {headline(runs[verified.run_id])}; {verified.line()}"
            for verified in verify_results(path, device=device, registry=registry)]
