"""Write a report folder: the figures a results file supports and an HTML page that embeds them."""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

from shoetrib.errors import InputError
from shoetrib.report import figures
from shoetrib.results.paths import check_output_folder
from shoetrib.results.reader import open_results


def _file_safe(text: str) -> str:
    """A run id as part of a file name: letters, digits and '-_.' only, at most 80 characters."""
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", text)[:80].lstrip(".")
    return safe or "run"


def _cell(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return f"array of shape {getattr(value, 'shape', '?')}"


def _text(value) -> str:
    """Any value from the results file, escaped for the page (quotes included)."""
    return html.escape(str(value), quote=True)


def make_report(results_path: str | Path, output_dir: str | Path | None = None) -> list[Path]:
    """Render every figure the file's study kind has; returns the written files (PNGs, then index.html).

    The file is read and the folder checked before anything is drawn; every text taken from the
    file is HTML-escaped, so names in a results file cannot inject markup into the page.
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
    try:
        written, exported = _figures(results, kind, folder)
    except (KeyError, ValueError, TypeError, IndexError) as error:
        raise InputError(f"the results file lacks data its {kind} figures need: {type(error).__name__}: {error}",
                         file=str(results.path), valid="a results file written by shoetrib") from None
    page = folder / "index.html"
    parts = [f"<h1>{_text(results.attributes.get('study_name'))}</h1>",
             f"<p>study kind {_text(kind)}, {len(results.runs)} run(s), file "
             f"{_text(results.path)}, shoetrib {_text(results.attributes.get('software_version'))}</p>"]
    for png in written:
        encoded = base64.b64encode(png.read_bytes()).decode()
        parts.append(f"<h2>{_text(png.stem)}</h2><img alt='{_text(png.stem)}' "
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
    written.append(page)
    return written + exported


def _figures(results, kind, folder: Path) -> tuple[list[Path], list[Path]]:
    """(images, exported mesh files) of the study kind's figures, written into `folder`."""
    written: list[Path] = []
    exported: list[Path] = []  # mesh files, listed after the page
    if kind == "heel-contact":
        for run in results.runs:
            written.append(figures.pressure_map(run, folder / f"pressure-map-{_file_safe(run.run_id)}.png"))
    elif kind == "micro-contact":
        from shoetrib.studies.micro_contact import area_against_load_figure, pressure_map_figure

        if results.summary is not None:
            written.append(area_against_load_figure(results.summary, folder / "contact-area-against-load.png"))
        for run in results.runs:
            written.append(pressure_map_figure(run, folder / f"pressure-map-{_file_safe(run.run_id)}.png"))
    elif kind == "micro-sweep" and results.summary is not None:
        written.append(figures.cof_micro(results.summary, folder / "cof-micro.png"))
    elif kind == "shoe-cof":
        written.append(figures.mechanism_breakdown(results.runs, folder / "mechanism-breakdown.png"))
        if results.summary is not None and len(results.runs) > 1:
            written.append(figures.cof_response(results.summary, results.runs, folder / "cof-response.png"))
        for run in results.runs:
            if "contact_faces" in run.fields:
                written.append(figures.pressure_map(run, folder / f"pressure-map-{_file_safe(run.run_id)}.png"))
    elif kind == "material-point":
        written.append(figures.relaxation(results.runs, folder / "relaxation.png"))
    elif kind == "wear":
        from shoetrib.report.wear_figures import wear_report

        images, exported = wear_report(results, folder)
        written.extend(images)
    from shoetrib.report.material_figures import material_spectra

    written.extend(material_spectra(results, folder))  # every study with a [material]: E'(f), tan delta(f)
    return written, exported
