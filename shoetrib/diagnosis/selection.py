"""Forward selection over the candidate mechanisms: name the effects the data carry, one at a time.

Starting from the baseline, each step fits every remaining candidate added to the current model
(its own parameters, the model's held) and checks it (alpha = 0.05 by default):

1. structure: the current model's residuals show at least one significant structure (Holm-corrected
   permutation tests over every condition, model-internal quantity, factor and the offset); without
   it there is nothing left to explain and the selection stops;
2. out of sample: its grouped cross-validation error (every row predicted by a fit that left its
   whole condition group out) is below the current model's by more than 0.1 % of the held-out
   MSE, and the reduction is significant (one-sided paired sign-flip test of the held-out squared
   errors, rows as pairs, p <= alpha);
3. beyond an offset: with a constant COF offset added to both, its held-out errors are still
   significantly below the current model's (same test): any mechanism with a scale parameter can
   absorb an offset, so an offset alone (an angle effect's mean, a calibration shift) names nothing,
   while an effect that comes with an offset is still tested on what it explains beyond it;
4. parsimony: its AICc (which charges for the fitted parameters) is below the current model's.

The candidate with the lowest cross-validation error is added when it passes all four, and every
parameter of the model is refitted together (an effect named earlier adjusts to the new one);
otherwise the selection stops. Structure left in the final residuals is reported, not held against the named
effects (real data never follow a plugin's form exactly): "partly explained; what remains: ...".
Because check 1 at the first step holds the false-naming rate of a correct baseline at alpha (Holm
controls the family-wise rate) and checks 2 to 4 must hold as well, the rate of naming anything in
data with only noise is at most alpha.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from shoetrib.diagnosis.candidates import Candidate
from shoetrib.diagnosis.fitting import CrossValidationScore, ModelFit, ModelFitter, ParameterEstimate
from shoetrib.diagnosis.residuals import TrendTable
from shoetrib.foundation.errors import InputError

# Below this share of the held-out MSE a reduction is within the fits' tolerance, and counts as none
# (a Coulomb term and a fitted offset differ by round-off, whose sign-flip p is anything).
MIN_RELATIVE_GAIN = 1e-3

RULE = ("forward selection: starting from the baseline, add the candidate with the lowest grouped "
        "cross-validation error if (1) the current residuals show significant structure (Holm-corrected "
        "permutation tests), (2) its held-out errors are significantly below the current model's (paired "
        "sign-flip test), (3) still below them with a constant offset added to both, and (4) its "
        "AICc is lower; refit every named effect with it and repeat until no candidate passes; structure "
        "left at the end is reported, not a veto")


class Verdict(str, enum.Enum):
    NAMED = "named"  # effects named, no significant structure remains
    PARTLY_EXPLAINED = "partly-explained"  # effects named, some structure remains
    UNEXPLAINED = "unexplained-trend"  # nothing named, structure remains
    NO_STRUCTURE = "no-structure"  # nothing named, nothing to explain


@dataclass
class Step:
    """One step of the selection: the model it starts from, what was tried, and what was added."""

    number: int
    current: ModelFit
    tried: list[ModelFit] = field(default_factory=list)
    skipped: list[tuple[str, str]] = field(default_factory=list)  # (candidate, why it was not tried)
    added: ModelFit | None = None


@dataclass(frozen=True)
class NamedEffect:
    """A named effect: its parameters in the final model, and its own share of the RMSE reduction."""

    name: str
    step: int
    estimates: tuple[ParameterEstimate, ...]
    rmse_before: float  # COF, the model before this effect was added
    rmse_after: float  # COF, right after it was added
    share_of_reduction: float  # (rmse_before - rmse_after) / (baseline RMSE - final RMSE)
    cv_p_value: float
    delta_aicc: float
    delta_cv_rmse: float

    def describe(self) -> dict:
        return {"name": self.name, "step": self.step,
                "parameters": {e.name: e.describe() for e in self.estimates},
                "rmse_before": self.rmse_before, "rmse_after": self.rmse_after,
                "share_of_rmse_reduction": self.share_of_reduction, "cv_p_value": self.cv_p_value,
                "delta_aicc": self.delta_aicc, "delta_cv_rmse": self.delta_cv_rmse}


@dataclass
class Selection:
    steps: list[Step]
    baseline: ModelFit
    final: ModelFit
    named: list[NamedEffect]

    @property
    def tried(self) -> list[tuple[int, ModelFit]]:
        return [(step.number, fit) for step in self.steps for fit in step.tried]


def significantly_better(score: CrossValidationScore, alpha: float) -> bool:
    """Held-out MSE lower than the reference's by more than the fits' tolerance, and p <= alpha."""
    mse, reference = float(score.squared_error.mean()), float(score.squared_error_reference.mean())
    return bool(reference - mse > MIN_RELATIVE_GAIN * reference and score.p_value <= alpha)


def check(fit: ModelFit, current: ModelFit, offset: CrossValidationScore, fit_offset: CrossValidationScore,
          alpha: float) -> None:
    """Fill `fit.checks`: the conditions for adding its last effect to `current`.

    `offset` and `fit_offset` are the held-out scores of `current` and of `fit`, each plus a constant offset.
    """
    beyond_offset = CrossValidationScore(fit_offset.held_out, offset.squared_error, fit.cv.seed)
    fit.checks = {
        "structure_before": bool(current.trends is not None and current.trends.significant()),
        "cv_better": significantly_better(fit.cv, alpha),
        "beyond_offset": significantly_better(beyond_offset, alpha),
        "aicc_better": bool(fit.aicc < current.aicc),
    }


def select_effects(fitter: ModelFitter, candidates: list[Candidate], trends: Callable[[np.ndarray], TrendTable],
                   alpha: float, *, on_failure=None) -> Selection:
    """Forward selection (module docstring). `trends(residual)` tests a residual vector.

    `on_failure(candidate, error)` is told of a candidate whose fit raised a bad-input or numerical
    error; it is left out of that step.
    """
    baseline = fitter.baseline()
    baseline.trends = trends(baseline.residual)
    current, remaining, steps = baseline, list(candidates), []
    while remaining:
        step = Step(number=len(steps) + 1, current=current)
        steps.append(step)
        if not current.trends.significant():
            # Check 1 fails for every candidate alike: nothing is left to explain, so none is fitted.
            step.skipped = [(c.name, "the residuals show no significant structure") for c in remaining]
            break
        has_film = any(effect.film for effect in current.effects)
        offset = fitter.with_offset(current)
        for candidate in remaining:
            if has_film and candidate.film:
                step.skipped.append((candidate.name, "the model has a film mechanism already and the "
                                                     "composition allows one"))
                continue
            try:
                fit = fitter.extend(current, candidate)
            except (InputError, ValueError, ArithmeticError) as error:
                if on_failure is not None:
                    on_failure(candidate, error)
                step.skipped.append((candidate.name, f"fit failed: {error}"))
                continue
            fit.trends = trends(fit.residual)
            check(fit, current, offset, fitter.with_offset(fit), alpha)
            step.tried.append(fit)
        if not step.tried:
            break
        best = min(step.tried, key=lambda f: f.cv.rmse)
        if not all(best.checks.values()):
            break
        # The named effects adjust to the new one: every parameter refitted together.
        step.added = fitter.refit(best, current) if current.effects else best
        step.added.trends = trends(step.added.residual)
        current = step.added
        remaining = [c for c in remaining if c.name != best.name]
    return Selection(steps=steps, baseline=baseline, final=current, named=_named(steps, baseline, current))


def _named(steps: list[Step], baseline: ModelFit, final: ModelFit) -> list[NamedEffect]:
    total = baseline.rmse - final.rmse
    named = []
    for step in steps:
        if step.added is None:
            continue
        before, after = step.current, step.added
        named.append(NamedEffect(
            name=after.name, step=step.number, estimates=final.effect_estimates(after.name),
            rmse_before=before.rmse, rmse_after=after.rmse,
            share_of_reduction=(before.rmse - after.rmse) / total if total > 0 else float("nan"),
            cv_p_value=after.cv.p_value, delta_aicc=after.aicc - before.aicc,
            delta_cv_rmse=after.cv.rmse - after.cv.rmse_reference))
    return named
