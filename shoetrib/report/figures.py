"""Figures of the built-in study kinds, drawn with matplotlib (imported only here, with the Agg backend), and
the figures hooks the heel-contact, micro-sweep, shoe-cof and material-point records name."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shoetrib.report.figure import file_safe
from shoetrib.results.kind_outputs import heel_contact as heel_outputs
from shoetrib.results.kind_outputs import material_point as material_outputs
from shoetrib.results.kind_outputs import micro_sweep as micro_outputs
from shoetrib.results.kind_outputs import shoe_cof as shoe_outputs


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pressure_map(run, path: Path) -> Path:
    """Contact pressure of every contact face over the outsole footprint (shoe frame, mm)."""
    from matplotlib.collections import PolyCollection

    plt = pyplot()
    nodes = run.field(heel_outputs.NODE_POSITIONS.name)
    faces = run.field(heel_outputs.CONTACT_FACES.name).astype(int)
    pressure = run.field(heel_outputs.FACE_PRESSURE.name) / 1e3
    polygons = nodes[faces][:, :, :2] * 1e3
    figure, axes = plt.subplots(figsize=(6.0, 5.0))
    collection = PolyCollection(polygons, array=pressure, cmap="viridis", edgecolors="none")
    axes.add_collection(collection)
    centre = run.field(heel_outputs.CENTRE_OF_PRESSURE.name) * 1e3
    axes.plot(centre[0], centre[1], "r+", markersize=12, label="centre of pressure")
    axes.autoscale_view()
    axes.set_aspect("equal")
    axes.set_xlabel("anteroposterior x (mm)")
    axes.set_ylabel("mediolateral y (mm)")
    loading = run.config.get("loading") or run.config["gait"]  # a heel-contact or a shoe-cof run
    area = run.scalars.get(heel_outputs.CONTACT_AREA.name) or run.scalars[shoe_outputs.NOMINAL_CONTACT_AREA.name]
    axes.set_title(f"{loading['normal_force_n']:g} N at {loading['angle_deg']:g} deg: "
                   f"A = {area[0] * 1e4:.2f} cm^2, mean {run.scalar(heel_outputs.MEAN_PRESSURE.name) / 1e3:.0f} kPa")
    figure.colorbar(collection, ax=axes, label="contact pressure (kPa)")
    axes.legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def cof_micro(summary, path: Path) -> Path:
    """COF_hyst against nominal pressure with the exponential fit (Eq. 4-7), and A_c/F_N."""
    plt = pyplot()
    pressure = summary.field(micro_outputs.SUMMARY_MEAN_PRESSURE.name) / 1e3
    figure, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    left.plot(pressure, summary.field(micro_outputs.SUMMARY_COF_HYSTERESIS.name), "o", label="micro model")
    if micro_outputs.COF_MICRO.name in summary.fits:
        fit = summary.fits[micro_outputs.COF_MICRO.name]
        p = np.linspace(pressure.min(), pressure.max(), 200)
        cof_inf, cof_0 = fit[micro_outputs.COF_INF.name][0], fit[micro_outputs.COF_0.name][0]
        beta = fit[micro_outputs.BETA.name][0] * 1e3
        curve = cof_inf + (cof_0 - cof_inf) * np.exp(-beta * p)
        left.plot(p, curve, "-", label=f"fit, R^2 = {fit[micro_outputs.COF_MICRO_R_SQUARED.name][0]:.3f}")
    left.set_xlabel("nominal pressure (kPa)")
    left.set_ylabel("COF_hyst")
    left.legend()
    right.plot(pressure, summary.field(micro_outputs.SUMMARY_CONTACT_AREA_PER_NORMAL_FORCE.name) * 1e6, "s-")
    right.set_xlabel("nominal pressure (kPa)")
    right.set_ylabel("A_c / F_N (mm^2/N)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def relaxation(runs, path: Path) -> Path:
    """Apparent G(t) from the Warp material point against the closed form, per material."""
    plt = pyplot()
    figure, axes = plt.subplots(figsize=(6.0, 4.0))
    for run in runs:
        series = run.series(material_outputs.APPARENT_SHEAR_MODULUS.name)
        label = run.config["material"].get("_origin", {}).get("preset") or run.config["material"]["law"]
        axes.plot(series["time"], series["value"] / 1e6, label=f"{label} (Warp)")
        axes.plot(series["time"], run.field(material_outputs.RELAXATION_MODULUS_CLOSED_FORM.name) / 1e6, "k:",
                  linewidth=1)
    axes.set_xlabel("time (s)")
    axes.set_ylabel("G(t) (MPa); dotted: closed form")
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def mechanism_breakdown(runs, path: Path) -> Path:
    """COF of every run split by mechanism (stacked bars): what carries the friction."""
    plt = pyplot()
    names = sorted({shoe_outputs.COF_OF.part(key) for run in runs for key in run.scalars
                    if shoe_outputs.COF_OF.matches(key)})
    figure, axes = plt.subplots(figsize=(max(4.0, 1.2 * len(runs) + 2.0), 4.0))
    bottom = np.zeros(len(runs))
    labels = [", ".join(f"{k.split('.')[-1]}={v}" for k, v in run.config["sweep"].items()) or run.run_id
              for run in runs]
    for name in names:
        values = np.array([run.scalars.get(shoe_outputs.COF_OF.filled(mechanism=name), (0.0, ""))[0] for run in runs])
        axes.bar(labels, values, bottom=bottom, label=name)
        bottom += values
    axes.set_ylabel("COF")
    axes.legend(fontsize=8)
    axes.tick_params(axis="x", rotation=30, labelsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def _group_label(run, varying) -> str:
    return ", ".join(f"{k.split('.')[-1]}={v}" for k, v in run.config["sweep"].items() if not varying(k)) or "all runs"


# The response maps a shoe-cof sweep can have: (x, y, which swept keys move along them, log axes).
RESPONSE_MAPS = (
    (shoe_outputs.SUMMARY_NORMAL_FORCE.name, shoe_outputs.SUMMARY_ANGLE.name,
     lambda key: key in ("gait.normal_force_n", "gait.angle_deg"), False, "normal force (N)", "shoe-floor angle (deg)"),
    (shoe_outputs.SUMMARY_SPEED.name, shoe_outputs.SUMMARY_VISCOSITY.name,
     lambda key: key == "gait.speed_m_s" or key.startswith("contaminant."), True,
     "sliding speed (m/s)", "viscosity (Pa s)"),
)


def _groups(runs, varying) -> dict[str, np.ndarray]:
    """Run indices grouped by every swept value that does not move along the map's axes."""
    groups: dict[str, list[int]] = {}
    for index, run in enumerate(runs):
        groups.setdefault(_group_label(run, varying), []).append(index)
    return {label: np.array(members) for label, members in groups.items()}


def cof_response(summary, runs, path: Path) -> Path:
    """A shoe-cof sweep: COF against load (with each group's Eq. 5-2 fit) and against angle, and the COF maps
    over load x angle (dissertation Fig. 5-8) and over speed x viscosity (a Stribeck-like view), one per
    group of runs that spans two values or more on both axes."""
    plt = pyplot()
    cof = summary.field(shoe_outputs.SUMMARY_COF.name)
    maps = []
    for x_name, y_name, varying, log, x_label, y_label in RESPONSE_MAPS:
        x, y = summary.field(x_name), summary.field(y_name)
        for label, members in _groups(runs, varying).items():
            if len(np.unique(x[members])) >= 2 and len(np.unique(y[members])) >= 2:
                maps.append((x[members], y[members], cof[members], log, x_label, y_label, label))
    columns = 2 + len(maps)
    figure, axes = plt.subplots(1, columns, figsize=(4.5 * columns, 4.0), squeeze=False)
    load_axes, angle_axes = axes[0][0], axes[0][1]
    force, angle = summary.field(shoe_outputs.SUMMARY_NORMAL_FORCE.name), summary.field(shoe_outputs.SUMMARY_ANGLE.name)
    group = summary.field(shoe_outputs.SUMMARY_GROUP.name).astype(int)
    for g in np.unique(group):
        members = np.flatnonzero(group == g)
        label = _group_label(runs[members[0]], lambda key: key == "gait.normal_force_n")
        order = members[np.argsort(force[members])]
        load_axes.plot(force[order], cof[order], "o-", label=label)
        fit = summary.fits.get(shoe_outputs.COF_LOAD.filled(group=str(g)))
        if fit:
            f = np.linspace(force[members].min(), force[members].max(), 200)
            cof_h, cof_l = fit[shoe_outputs.COF_H.name][0], fit[shoe_outputs.COF_L.name][0]
            curve = cof_h + (cof_l - cof_h) * np.exp(-fit[shoe_outputs.LAMBDA.name][0] * f)
            load_axes.plot(f, curve, "--", color="grey", linewidth=0.8)
    for label, members in _groups(runs, lambda key: key == "gait.angle_deg").items():
        order = members[np.argsort(angle[members])]
        angle_axes.plot(angle[order], cof[order], "s-", label=label)
    load_axes.set_xlabel("normal force (N)")
    load_axes.set_ylabel("COF (dashed: Eq. 5-2 fits)")
    angle_axes.set_xlabel("shoe-floor angle (deg)")
    angle_axes.set_ylabel("COF")
    for panel in (load_axes, angle_axes):
        labelled = [line for line in panel.lines if not line.get_label().startswith("_")]
        if len(labelled) <= 12:
            panel.legend(fontsize=6)
    for panel, (x, y, z, log, x_label, y_label, label) in zip(axes[0][2:], maps):
        log_x, log_y = log and bool(np.all(x > 0)), log and bool(np.all(y > 0))  # a dry run has viscosity 0
        u, w = (np.log10(x) if log_x else x), (np.log10(y) if log_y else y)
        contour = panel.tricontourf(u, w, z, levels=12, cmap="viridis")
        panel.plot(u, w, "k.", markersize=3)
        figure.colorbar(contour, ax=panel, label="COF")
        panel.set_xlabel(f"log10 {x_label}" if log_x else x_label)
        panel.set_ylabel(f"log10 {y_label}" if log_y else y_label)
        panel.set_title(label, fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


# -- the study kinds' figures hooks (StudyKindRecord.figures): which figures each report has, named how ----------

def heel_contact_figures(results, folder: Path) -> list[Path]:
    """The contact pressure map of every run."""
    return [pressure_map(run, folder / f"pressure-map-{file_safe(run.run_id)}.png") for run in results.runs]


def micro_sweep_figures(results, folder: Path) -> list[Path]:
    """COF_hyst and A_c/F_N against pressure, from the summary (none without one)."""
    return [] if results.summary is None else [cof_micro(results.summary, folder / "cof-micro.png")]


def shoe_cof_figures(results, folder: Path) -> list[Path]:
    """The mechanism breakdown, a sweep's response maps, and the pressure map of every run that stored its faces."""
    written = [mechanism_breakdown(results.runs, folder / "mechanism-breakdown.png")]
    if results.summary is not None and len(results.runs) > 1:
        written.append(cof_response(results.summary, results.runs, folder / "cof-response.png"))
    return written + [pressure_map(run, folder / f"pressure-map-{file_safe(run.run_id)}.png")
                      for run in results.runs if heel_outputs.CONTACT_FACES.name in run.fields]


def material_point_figures(results, folder: Path) -> list[Path]:
    """The apparent relaxation modulus of every run against its closed form."""
    return [relaxation(results.runs, folder / "relaxation.png")]
