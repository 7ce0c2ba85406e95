"""Figures for each study kind, drawn with matplotlib (imported only here, with the Agg backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pressure_map(run, path: Path) -> Path:
    """Contact pressure of every contact face over the outsole footprint (shoe frame, mm)."""
    from matplotlib.collections import PolyCollection

    plt = pyplot()
    nodes = run.field("node_positions")
    faces = run.field("contact_faces").astype(int)
    pressure = run.field("face_pressure") / 1e3
    polygons = nodes[faces][:, :, :2] * 1e3
    figure, axes = plt.subplots(figsize=(6.0, 5.0))
    collection = PolyCollection(polygons, array=pressure, cmap="viridis", edgecolors="none")
    axes.add_collection(collection)
    centre = run.field("centre_of_pressure") * 1e3
    axes.plot(centre[0], centre[1], "r+", markersize=12, label="centre of pressure")
    axes.autoscale_view()
    axes.set_aspect("equal")
    axes.set_xlabel("anteroposterior x (mm)")
    axes.set_ylabel("mediolateral y (mm)")
    loading = run.config.get("loading") or run.config["gait"]  # a heel-contact or a shoe-cof run
    area = run.scalars.get("contact_area") or run.scalars["nominal_contact_area"]
    axes.set_title(f"{loading['normal_force_n']:g} N at {loading['angle_deg']:g} deg: "
                   f"A = {area[0] * 1e4:.2f} cm^2, mean {run.scalar('mean_pressure') / 1e3:.0f} kPa")
    figure.colorbar(collection, ax=axes, label="contact pressure (kPa)")
    axes.legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def cof_micro(summary, path: Path) -> Path:
    """COF_hyst against nominal pressure with the exponential fit (Eq. 4-7), and A_c/F_N."""
    plt = pyplot()
    pressure = summary.field("mean_pressure") / 1e3
    figure, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    left.plot(pressure, summary.field("cof_hysteresis"), "o", label="micro model")
    if "cof_micro" in summary.fits:
        fit = summary.fits["cof_micro"]
        p = np.linspace(pressure.min(), pressure.max(), 200)
        beta = fit["beta"][0] * 1e3
        curve = fit["cof_inf"][0] + (fit["cof_0"][0] - fit["cof_inf"][0]) * np.exp(-beta * p)
        left.plot(p, curve, "-", label=f"fit, R^2 = {fit['r_squared'][0]:.3f}")
    left.set_xlabel("nominal pressure (kPa)")
    left.set_ylabel("COF_hyst")
    left.legend()
    right.plot(pressure, summary.field("contact_area_per_normal_force") * 1e6, "s-")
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
        series = run.series("apparent_shear_modulus")
        label = run.config["material"].get("_origin", {}).get("preset") or run.config["material"]["law"]
        axes.plot(series["time"], series["value"] / 1e6, label=f"{label} (Warp)")
        axes.plot(series["time"], run.field("relaxation_modulus_closed_form") / 1e6, "k:", linewidth=1)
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
    names = sorted({key[len("cof_"):] for run in runs for key in run.scalars if key.startswith("cof_")})
    figure, axes = plt.subplots(figsize=(max(4.0, 1.2 * len(runs) + 2.0), 4.0))
    bottom = np.zeros(len(runs))
    labels = [", ".join(f"{k.split('.')[-1]}={v}" for k, v in run.config["sweep"].items()) or run.run_id
              for run in runs]
    for name in names:
        values = np.array([run.scalars.get(f"cof_{name}", (0.0, ""))[0] for run in runs])
        axes.bar(labels, values, bottom=bottom, label=name)
        bottom += values
    axes.set_ylabel("COF")
    axes.legend(fontsize=8)
    axes.tick_params(axis="x", rotation=30, labelsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def _group_label(run, varying: tuple[str, ...]) -> str:
    return ", ".join(f"{k.split('.')[-1]}={v}" for k, v in run.config["sweep"].items() if k not in varying) or "all runs"


def cof_response(summary, runs, path: Path) -> Path:
    """A shoe-cof sweep: COF against load (with the Eq. 5-2 fit of each group), against angle, and the load x
    angle map of each group (dissertation Fig. 5-8) when a group spans two loads and two angles or more."""
    plt = pyplot()
    force, angle, cof = summary.field("normal_force"), summary.field("angle"), summary.field("cof")
    group = summary.field("group").astype(int)
    groups = np.unique(group)
    labels = {g: _group_label(runs[int(np.flatnonzero(group == g)[0])], ("gait.normal_force_n", "gait.angle_deg"))
              for g in groups}
    maps = [g for g in groups if len(np.unique(force[group == g])) >= 2 and len(np.unique(angle[group == g])) >= 2]
    columns = 2 + len(maps)
    figure, axes = plt.subplots(1, columns, figsize=(4.5 * columns, 4.0), squeeze=False)
    load_axes, angle_axes = axes[0][0], axes[0][1]
    for g in groups:
        members = group == g
        order = np.argsort(force[members])
        load_axes.plot(force[members][order], cof[members][order], "o-", label=labels[g])
        fit = summary.fits.get(f"cof_load_{g}")
        if fit:
            f = np.linspace(force[members].min(), force[members].max(), 200)
            curve = fit["cof_h"][0] + (fit["cof_l"][0] - fit["cof_h"][0]) * np.exp(-fit["lambda"][0] * f)
            load_axes.plot(f, curve, "--", label=f"Eq. 5-2, lambda = {fit['lambda'][0]:.2g} 1/N")
        order = np.lexsort((angle[members], force[members]))
        angle_axes.plot(angle[members][order], cof[members][order], "s", label=labels[g])
    load_axes.set_xlabel("normal force (N)")
    load_axes.set_ylabel("COF")
    load_axes.legend(fontsize=7)
    angle_axes.set_xlabel("shoe-floor angle (deg)")
    angle_axes.set_ylabel("COF")
    angle_axes.legend(fontsize=7)
    for axes_map, g in zip(axes[0][2:], maps):
        members = group == g
        contour = axes_map.tricontourf(force[members], angle[members], cof[members], levels=12, cmap="viridis")
        axes_map.plot(force[members], angle[members], "k.", markersize=3)
        figure.colorbar(contour, ax=axes_map, label="COF")
        axes_map.set_xlabel("normal force (N)")
        axes_map.set_ylabel("shoe-floor angle (deg)")
        axes_map.set_title(f"{labels[g]}: COF over load and angle", fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path
