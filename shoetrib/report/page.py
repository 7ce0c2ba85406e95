"""Write a report folder: the figures a results file supports and an HTML page that embeds them."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from shoetrib.foundation.errors import InputError
from shoetrib.foundation.records import PluginKind, StudyKindRecord
from shoetrib.report.figure import ReportFigure, as_report_figure
from shoetrib.report.material_figures import material_spectra
from shoetrib.results.paths import check_output_folder
from shoetrib.results.reader import open_results


def _cell(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return f"array of shape {getattr(value, 'shape', '?')}"


def _text(value) -> str:
    """Any value from the results file, escaped for the page (quotes included)."""
    return html.escape(str(value), quote=True)


def make_report(results_path: str | Path, output_dir: str | Path | None = None, *,
                registry=None) -> list[Path]:
    """Render every figure the file's study kind has; returns the written files (images, index.html, then
    the files written beside the page).

    The figures are the study kind's own, from its record's `figures` hook (looked up in `registry`, the
    installed plugins by default), built-in and third-party kinds alike, then the material spectra of any
    study with a [material] table. A kind with no hook, or not installed here, gets the material spectra
    and the page's tables. The file is read and the folder checked before anything is drawn; every text
    taken from the file is HTML-escaped, so names in a results file cannot inject markup into the page.
    """
    results = open_results(results_path)
    kind = results.attributes.get("study_kind")
    folder = Path(output_dir) if output_dir else Path(results_path).with_suffix("").with_name(
        Path(results_path).stem + "-report")
    check_output_folder(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"cannot create the report folder: {error.strerror}", file=str(folder), key="-o") from None
    record = _study_kind(kind, registry)
    try:
        drawn = _figures(results, record, folder)
    except (KeyError, ValueError, TypeError, IndexError) as error:
        raise InputError(f"the results file lacks data its {kind} figures need: {type(error).__name__}: {error}",
                         file=str(results.path), valid="a results file written by shoetrib") from None
    page = folder / "index.html"
    parts = [f"<h1>{_text(results.attributes.get('study_name'))}</h1>",
             f"<p>study kind {_text(kind)}, {len(results.runs)} run(s), file "
             f"{_text(results.path)}, shoetrib {_text(results.attributes.get('software_version'))}</p>"]
    shown = [figure for figure in drawn if figure.on_page]
    for figure in shown:
        encoded = base64.b64encode(figure.path.read_bytes()).decode()
        parts.append(f"<h2>{_text(figure.title)}</h2><img alt='{_text(figure.title)}' "
                     f"src='data:image/png;base64,{encoded}'>")
    parts.append("<h2>Runs</h2><table border='1' cellpadding='3'><tr><th>run</th><th>scalar</th><th>value</th>"
                 "<th>unit</th></tr>")
    for run in results.runs:
        for name, (value, unit) in run.scalars.items():
            parts.append(f"<tr><td>{_text(run.run_id)}</td><td>{_text(name)}</td><td>{_text(_cell(value))}</td>"
                         f"<td>{_text(unit)}</td></tr>")
    parts.append("</table>")
    page.write_text("<!doctype html><html><head><meta charset='utf-8'><title>shoetrib report</title></head><body>"
                    + "\n".join(parts) + "</body></html>", encoding="utf-8")
    return [figure.path for figure in shown] + [page] + [figure.path for figure in drawn if not figure.on_page]


def _study_kind(kind, registry) -> StudyKindRecord | None:
    """The record of the file's study kind among the registered ones; None when it is not installed here."""
    if registry is None:
        from shoetrib.foundation.plugin_registry import PluginRegistry

        registry = PluginRegistry.default()
    return next((plugin.record for plugin in registry.plugins(PluginKind.STUDY_KIND) if plugin.record.name == kind),
                None)


def _figures(results, record: StudyKindRecord | None, folder: Path) -> list[ReportFigure]:
    """The study kind's figures (its hook's, in its order), then the material spectra, written into `folder`."""
    drawn = list(record.figures(results, folder)) if record is not None and record.figures is not None else []
    drawn += material_spectra(results, folder)  # every study with a [material]: E'(f), tan delta(f)
    return [as_report_figure(item) for item in drawn]
