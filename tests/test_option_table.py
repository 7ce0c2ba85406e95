"""Solver option tables generated from the options dataclasses (shoetrib.inputs.option_table): each numerical
setting and its default is declared once, on its dataclass field, and the study tables and the options a
run builds agree with it."""

from __future__ import annotations

import enum
import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from shoetrib.inputs.config import BOOLEAN, NUMBER, STRING
from shoetrib.inputs.option_table import offered, option, option_fields, options_from_table, table_key
from shoetrib.micro.options import SolverOptions
from shoetrib.solid3d.options import Solid3DOptions
from shoetrib.studies import micro_contact, micro_sweep

STUDIES = Path(micro_sweep.__file__).parent


class Rule(str, enum.Enum):
    SOFT = "soft"
    HARD = "hard"


@dataclass(frozen=True)
class ToyOptions:
    safety: float = field(default=0.5, metadata=option("a fraction", bounds=(0.0, 1.0)))
    step: float | None = field(default=None, metadata=option("a target step (0: off)", unit="s", off=0.0))
    damped: bool = field(default=True, metadata=option("damping on"))
    rule: Rule = field(default=Rule.SOFT, metadata=option("the rule"))
    scale: float = field(default=2.0, metadata=option("a scale the table leaves to the solver", table_default=None))
    internal: int = 3


def test_a_table_is_generated_from_the_fields_and_reads_back_to_the_same_options():
    fields = {f.key: f for f in option_fields(ToyOptions)}
    assert list(fields) == ["safety", "step_s", "damped", "rule", "scale"]  # `internal` has no option metadata
    assert (fields["safety"].type, fields["safety"].default, fields["safety"].bounds) == (NUMBER, 0.5, (0.0, 1.0))
    assert (fields["step_s"].default, fields["step_s"].unit) == (0.0, "s")  # None is written as its off value
    assert fields["damped"].type == BOOLEAN
    assert (fields["rule"].type, fields["rule"].default, fields["rule"].choices) == (STRING, "soft", ("soft", "hard"))
    assert fields["scale"].default is None
    defaults = {key: f.default for key, f in fields.items()}
    assert ToyOptions(**options_from_table(ToyOptions, defaults)) == ToyOptions()
    given = options_from_table(ToyOptions, {**defaults, "step_s": 1e-9, "scale": 4.0, "rule": "hard"})
    assert given == {"safety": 0.5, "step": 1e-9, "damped": True, "rule": "hard", "scale": 4.0}
    with pytest.raises(TypeError, match="internal"):
        table_key(ToyOptions, "internal")


@pytest.mark.parametrize("options_type, table", [(SolverOptions, micro_sweep.SOLVER),
                                                 (Solid3DOptions, micro_contact.SOLVER)])
def test_the_study_tables_defaults_are_the_solvers_defaults(options_type, table):
    """A study that leaves [solver] alone runs the solver's own defaults (the table's None / off values
    read back as the dataclass's)."""
    defaults = {f.key: f.default for f in table.fields}
    assert options_type(**options_from_table(options_type, defaults)) == options_type()
    keys = {f.key for f in table.fields}
    assert {table_key(options_type, name) for name in offered(options_type)} <= keys


def test_no_study_kind_writes_an_offered_setting_by_hand():
    """Each offered setting is declared on its dataclass only: a study module that spells one as its own
    Field (with a second default that could drift) fails here."""
    keys = {table_key(t, name) for t in (SolverOptions, Solid3DOptions) for name in offered(t)}
    pattern = re.compile(r'Field\(\s*"(' + "|".join(map(re.escape, sorted(keys))) + r')"')
    found = {path.name: pattern.findall(path.read_text(encoding="utf-8")) for path in STUDIES.glob("*.py")}
    assert not {name: keys for name, keys in found.items() if keys}
    # The check finds a hand-written one.
    assert pattern.findall('Field("hourglass_coefficient", NUMBER, "hourglass stiffness scale", default=1.0)')
