"""`shoetrib report` draws a study kind's figures through the kind's own `figures` hook, for a third-party kind
as for a built-in one, and the page itself knows no study kind.

The third-party kind here is written against `shoetrib.api` only, as a plugin package would be, and is
registered in a registry of its own (entry points plus this one plugin), the way an installed plugin arrives.
"""

from __future__ import annotations

import base64
import re

import numpy as np

from shoetrib.api import NUMBER, Field, ReportFigure, RunOutput, StudyKindRecord, Table, hookimpl
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.report.page import make_report
from shoetrib.runner.study import run_study

CAPTION = "spring force against stretch"


def _execute(run_config, context):
    output = RunOutput()
    stiffness = run_config["spring"]["stiffness_n_m"]
    stretch = np.linspace(0.0, 0.01, 5)
    output.field("stretch", stretch, "m")
    output.field("force", stiffness * stretch, "N")
    output.scalar("stiffness", stiffness, "N/m")
    return output


def _figures(results, folder):
    """One figure for the whole study, captioned by the hook; a data file beside the page, not shown."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(3.0, 2.0))
    for run in results.runs:
        axes.plot(run.field("stretch"), run.field("force"))
    path = folder / "spring.png"
    figure.savefig(path, dpi=40)
    plt.close(figure)
    table = folder / "spring.csv"
    table.write_text("stiffness_n_m\n" + "\n".join(f"{run.scalar('stiffness'):g}" for run in results.runs) + "\n")
    return [ReportFigure(path, caption=CAPTION), ReportFigure(table, on_page=False)]


class SpringStudyPlugin:
    @hookimpl
    def shoetrib_study_kinds(self):
        table = Table((Field("stiffness_n_m", NUMBER, "spring stiffness", required=True, bounds=(0.0, 1e9), unit="N/m"),))
        return [StudyKindRecord(name="third-party-spring", description="a linear spring, for the report test",
                                schema={"spring": table}, expand=None, execute=_execute, figures=_figures)]


def _headings(page: str) -> list[str]:
    return re.findall(r"<h2>([^<]*)</h2><img", page)


def test_a_third_party_study_kind_gets_its_figures_on_the_report_page(tmp_path):
    registry = PluginRegistry(make_plugin_manager(plugins=[SpringStudyPlugin()]))
    study = {"study": {"kind": "third-party-spring", "name": "spring"}, "spring": {"stiffness_n_m": 200.0},
             "sweep": {"spring.stiffness_n_m": [100.0, 200.0]}}
    path = run_study(study, output=tmp_path / "spring.h5", registry=registry).path
    written = make_report(path, tmp_path / "report", registry=registry)
    # The figure first, then the page, then the file written beside it (the order the CLI prints).
    assert [p.name for p in written] == ["spring.png", "index.html", "spring.csv"]
    page = (tmp_path / "report" / "index.html").read_text()
    assert _headings(page) == [CAPTION]
    encoded = base64.b64encode((tmp_path / "report" / "spring.png").read_bytes()).decode()
    assert f"alt='{CAPTION}' src='data:image/png;base64,{encoded}'" in page
    assert "spring.csv" not in page and (tmp_path / "report" / "spring.csv").read_text().count("\n") == 3
    # Where the kind is not installed (the default registry), the report still writes the page and its
    # tables, with no figure: the figures belong to the kind, not to the page.
    bare = make_report(path, tmp_path / "bare")
    assert [p.name for p in bare] == ["index.html"]
    assert _headings(bare[0].read_text()) == [] and "stiffness" in bare[0].read_text()
