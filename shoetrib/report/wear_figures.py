"""Figures of a wear study: wear-depth maps per iteration, an animated GIF of the progression, volume lost and COF
over the distance slid, and every iteration's worn outsole exported to STL (surface) and VTU (volume)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shoetrib.report.figure import ReportFigure
from shoetrib.report.figures import pyplot
from shoetrib.results.kind_outputs import wear as wear_outputs


def _worn_runs(results):
    return [run for run in results.runs if run.scalar(wear_outputs.STOPPED.name) == 0.0]


def _depth_map(axes, run, vmax_mm: float):
    x, y = run.field(wear_outputs.GRID_X.name) * 1e3, run.field(wear_outputs.GRID_Y.name) * 1e3
    image = axes.pcolormesh(x, y, run.field(wear_outputs.WEAR_DEPTH.name).T * 1e3, shading="gouraud", cmap="magma_r",
                            vmin=0.0, vmax=vmax_mm)
    axes.set_aspect("equal")
    axes.set_xlabel("anteroposterior x (mm)")
    axes.set_ylabel("mediolateral y (mm)")
    axes.set_title(f"iteration {int(run.scalar(wear_outputs.ITERATION.name))}: volume lost "
                   f"{run.scalar(wear_outputs.WEAR_VOLUME.name) * 1e9:.1f} mm^3, "
                   f"slid {run.scalar(wear_outputs.DISTANCE_SLID.name):.3g} m")
    return image


def wear_depth_maps(results, folder: Path) -> list[Path]:
    """One PNG per iteration: accumulated wear depth (mm) over the outsole plan."""
    plt = pyplot()
    runs = _worn_runs(results)
    vmax = max(float(run.field(wear_outputs.WEAR_DEPTH.name).max()) for run in runs) * 1e3 or 1.0
    written = []
    for run in runs:
        figure, axes = plt.subplots(figsize=(6.0, 5.0))
        figure.colorbar(_depth_map(axes, run, vmax), ax=axes, label="wear depth (mm)")
        figure.tight_layout()
        path = folder / f"wear-depth-{int(run.scalar(wear_outputs.ITERATION.name)):04d}.png"
        figure.savefig(path, dpi=100)
        plt.close(figure)
        written.append(path)
    return written


def wear_animation(results, path: Path) -> Path:
    """The wear-depth maps of every iteration as an animated GIF (one frame per iteration)."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    plt = pyplot()
    runs = _worn_runs(results)
    vmax = max(float(run.field(wear_outputs.WEAR_DEPTH.name).max()) for run in runs) * 1e3 or 1.0
    figure, axes = plt.subplots(figsize=(6.0, 5.0))
    figure.colorbar(_depth_map(axes, runs[0], vmax), ax=axes, label="wear depth (mm)")

    def draw(index):
        for artist in list(axes.collections):
            artist.remove()
        _depth_map(axes, runs[index], vmax)

    animation = FuncAnimation(figure, draw, frames=len(runs))
    animation.save(str(path), writer=PillowWriter(fps=4))
    plt.close(figure)
    return path


def wear_history(results, path: Path) -> Path:
    """Volume lost, contact area and (when computed) COF at the reference state against distance slid."""
    plt = pyplot()
    runs = _worn_runs(results)
    distance = np.array([run.scalar(wear_outputs.DISTANCE_SLID.name) for run in runs])
    volume_name = wear_outputs.VOLUME.name
    volume = np.array([runs[0].scalar(volume_name) - run.scalar(volume_name) for run in runs]) * 1e9
    area = np.array([run.scalar(wear_outputs.CONTACT_AREA.name) for run in runs]) * 1e4
    has_cof = wear_outputs.COF.name in runs[0].scalars
    figure, panels = plt.subplots(1, 3 if has_cof else 2, figsize=(13.0 if has_cof else 9.0, 3.8))
    panels[0].plot(distance, volume, "o-")
    panels[0].set_ylabel("volume lost (mm^3)")
    panels[1].plot(distance, area, "s-")
    panels[1].set_ylabel("contact area at the reference state (cm^2)")
    if has_cof:
        panels[2].plot(distance, [run.scalar(wear_outputs.COF.name) for run in runs], "^-")
        panels[2].set_ylabel("whole-shoe COF")
    for panel in panels:
        panel.set_xlabel("distance slid (m)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def export_outsoles(results, folder: Path) -> list[Path]:
    """Every iteration's worn outsole: its contact surface as STL (mm) and its volume mesh as VTU (m)."""
    import meshio
    import trimesh

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for run in _worn_runs(results):
        iteration = int(run.scalar(wear_outputs.ITERATION.name))
        nodes = run.field(wear_outputs.NODE_POSITIONS.name)
        elements = run.field(wear_outputs.ELEMENTS.name).astype(np.int64)
        quads = run.field(wear_outputs.CONTACT_FACES.name).astype(np.int64)
        triangles = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        stl = folder / f"outsole-{iteration:04d}.stl"
        trimesh.Trimesh(vertices=nodes * 1e3, faces=triangles, process=False).export(str(stl))
        vtu = folder / f"outsole-{iteration:04d}.vtu"
        meshio.Mesh(nodes, [("hexahedron", elements)]).write(str(vtu))
        written += [stl, vtu]
    return written


def wear_report(results, folder: Path) -> list[Path | ReportFigure]:
    """The wear record's figures hook: the PNGs and the GIF for the page, then the exported meshes (STL and VTU
    per iteration), written beside the page and not shown on it."""
    images = [wear_history(results, folder / "wear-history.png"), *wear_depth_maps(results, folder),
              wear_animation(results, folder / "wear-progression.gif")]
    return images + [ReportFigure(path, on_page=False) for path in export_outsoles(results, folder / "outsoles")]
