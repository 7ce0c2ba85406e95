"""The outputs of the operating-point study kind (shoetrib.studies.operating_point): each mechanism's force
and COF at a prescribed contact state, and their sum."""

from __future__ import annotations

from shoetrib.results.declared import run_scalar

FRICTION_FORCE_OF = run_scalar("friction_force_<mechanism>", "N", "friction force of one [[mechanisms]] entry")
COF_OF = run_scalar("cof_<mechanism>", "1", "that mechanism's force over the normal force")
FRICTION_FORCE = run_scalar("friction_force", "N", "sum of the mechanisms' forces")
COF = run_scalar("cof", "1", "the summed force over the normal force")

RUN = (FRICTION_FORCE_OF, COF_OF, FRICTION_FORCE, COF,
       run_scalar("mean_pressure", "Pa", "normal force over the nominal contact area"))

OUTPUTS = RUN
