"""Write a report folder: the figures a results file supports and an HTML page that embeds them."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from shoetrib.report import figures
from shoetrib.results.reader import open_results


def make_report(results_path: str | Path, output_dir: str | Path | None = None) -> list[Path]:
    """Render every figure the file's study kind has; returns the written files (PNGs, then index.html)."""
    results = open_results(results_path)
    kind = results.attributes.get("study_kind")
    folder = Path(output_dir) if output_dir else Path(results_path).with_suffix("").with_name(
        Path(results_path).stem + "-report")
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    exported: list[Path] = []  # mesh files, listed after the page
    if kind == "heel-contact":
        for run in results.runs:
            written.append(figures.pressure_map(run, folder / f"pressure-map-{run.run_id}.png"))
    elif kind == "micro-sweep" and results.summary is not None:
        written.append(figures.cof_micro(results.summary, folder / "cof-micro.png"))
    elif kind == "shoe-cof":
        written.append(figures.mechanism_breakdown(results.runs, folder / "mechanism-breakdown.png"))
        if results.summary is not None and len(results.runs) > 1:
            written.append(figures.cof_response(results.summary, results.runs, folder / "cof-response.png"))
        for run in results.runs:
            if "contact_faces" in run.fields:
                written.append(figures.pressure_map(run, folder / f"pressure-map-{run.run_id}.png"))
    elif kind == "material-point":
        written.append(figures.relaxation(results.runs, folder / "relaxation.png"))
    elif kind == "wear":
        from shoetrib.report.wear_figures import wear_report

        images, exported = wear_report(results, folder)
        written.extend(images)
    page = folder / "index.html"
    parts = [f"<h1>{html.escape(str(results.attributes.get('study_name')))}</h1>",
             f"<p>study kind {html.escape(str(kind))}, {len(results.runs)} run(s), file "
             f"{html.escape(str(results.path))}, shoetrib {html.escape(str(results.attributes.get('software_version')))}</p>"]
    for png in written:
        encoded = base64.b64encode(png.read_bytes()).decode()
        parts.append(f"<h2>{html.escape(png.stem)}</h2><img alt='{html.escape(png.stem)}' "
                     f"src='data:image/png;base64,{encoded}'>")
    parts.append("<h2>Runs</h2><table border='1' cellpadding='3'><tr><th>run</th><th>scalar</th><th>value</th>"
                 "<th>unit</th></tr>")
    for run in results.runs:
        for name, (value, unit) in run.scalars.items():
            parts.append(f"<tr><td>{run.run_id}</td><td>{html.escape(name)}</td><td>{value:.6g}</td>"
                         f"<td>{html.escape(unit)}</td></tr>")
    parts.append("</table>")
    page.write_text("<!doctype html><html><head><meta charset='utf-8'><title>shoetrib report</title></head><body>"
                    + "\n".join(parts) + "</body></html>", encoding="utf-8")
    written.append(page)
    return written + exported
