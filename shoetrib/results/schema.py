"""The HDF5 layout of a shoetrib results file, as data: paths, kinds, dtypes, units, required or not.

One file per study. The README's "Results file" section is checked against `describe()` by a test,
and `validate()` checks a file against this layout.
"""

from __future__ import annotations

from dataclasses import dataclass

FORMAT_VERSION = "1.1.0"  # 1.1: datasets a study kind declares carry `meaning`
FORMAT_MAJOR = 1


def format_major(version) -> int | None:
    """The major number of a `format_version` attribute ("1.0.0" -> 1), or None if it is not one."""
    if isinstance(version, bytes):
        version = version.decode("utf-8", "replace")
    head = str(version).split(".")[0].strip()
    return int(head) if head.isdigit() and len(head) < 6 else None


@dataclass(frozen=True)
class Entry:
    """One path of the layout. `<run>` and `<name>` stand for any run id and any dataset name."""

    path: str
    kind: str  # "group", "dataset" or "attribute"
    dtype: str
    unit: str
    required: bool
    description: str


LAYOUT: tuple[Entry, ...] = (
    Entry("/@format_version", "attribute", "str", "", True, "layout version MAJOR.MINOR.PATCH; readers refuse an unknown major"),
    Entry("/@software", "attribute", "str", "", True, "always 'shoetrib'"),
    Entry("/@software_version", "attribute", "str", "", True, "shoetrib version that wrote the file"),
    Entry("/@created_utc", "attribute", "str", "", True, "ISO 8601 time the file was first written"),
    Entry("/@study_name", "attribute", "str", "", True, "the study's [study].name"),
    Entry("/@study_kind", "attribute", "str", "", True, "the study's [study].kind"),
    Entry("/@study_source_json", "attribute", "str", "", True, "the study file as read (JSON)"),
    Entry("/runs", "group", "", "", True, "one group per completed run"),
    Entry("/runs/<run>/@config_hash", "attribute", "str", "", True, "SHA-256 of the canonical resolved run config"),
    Entry("/runs/<run>/@status", "attribute", "str", "", True, "'complete' (only complete runs are ever committed)"),
    Entry("/runs/<run>/@index", "attribute", "int64", "", True, "position of the run in the study's expansion"),
    Entry("/runs/<run>/config", "dataset", "str", "", True, "resolved run config (JSON), every key with its unit suffix"),
    Entry("/runs/<run>/provenance/@shoetrib_version", "attribute", "str", "", True, "shoetrib version"),
    Entry("/runs/<run>/provenance/@warp_version", "attribute", "str", "", True, "warp-lang version, or 'not loaded'"),
    Entry("/runs/<run>/provenance/@device", "attribute", "str", "", True, "Warp device the run used"),
    Entry("/runs/<run>/provenance/@git_revision", "attribute", "str", "", True, "git revision of shoetrib, or 'unknown'"),
    Entry("/runs/<run>/provenance/@plugins_json", "attribute", "str", "", True, "plugins used: name, kind, version, distribution (JSON)"),
    Entry("/runs/<run>/provenance/@python", "attribute", "str", "", True, "Python version"),
    Entry("/runs/<run>/provenance/@platform", "attribute", "str", "", True, "operating system and machine"),
    Entry("/runs/<run>/provenance/@started_utc", "attribute", "str", "", True, "ISO 8601 start of the run"),
    Entry("/runs/<run>/provenance/@finished_utc", "attribute", "str", "", True, "ISO 8601 end of the run"),
    Entry("/runs/<run>/provenance/@wall_s", "attribute", "float64", "s", True, "wall-clock duration of the run"),
    Entry("/runs/<run>/provenance/@model_version_json", "attribute", "str", "", False, "model that computed the run: shoetrib version, SHA-256 of the computing source code, plugin distribution versions (JSON); caches recompute on a mismatch"),
    Entry("/runs/<run>/scalars/<name>", "dataset", "float64", "per dataset", False, "one number, attribute `unit` (and `meaning` where the study kind declares it)"),
    Entry("/runs/<run>/inputs/<name>", "dataset", "float64", "per dataset", False, "an input array, attribute `unit` (and `meaning` where the study kind declares it)"),
    Entry("/runs/<run>/fields/<name>", "dataset", "float64|int64", "per dataset", False, "an output array, attribute `unit` (and `meaning` where the study kind declares it)"),
    Entry("/runs/<run>/series/<name>/step", "dataset", "int64", "", False, "H5MD-style time series: step index"),
    Entry("/runs/<run>/series/<name>/time", "dataset", "float64", "per dataset", False, "time of each sample, attribute `unit`"),
    Entry("/runs/<run>/series/<name>/value", "dataset", "float64", "per dataset", False, "sampled value, attribute `unit` (and `meaning` where the study kind declares it)"),
    Entry("/runs/<run>/fits/<name>/@model", "attribute", "str", "", False, "the fitted formula"),
    Entry("/runs/<run>/fits/<name>/<parameter>", "dataset", "float64", "per dataset", False, "a fitted parameter, attribute `unit` (and `meaning` where the study kind declares it)"),
    Entry("/runs/<run>/scalars/physical", "dataset", "float64", "1", False, "micro runs: 1 when the window's numerical share of the friction work is within 5 %, the window stationary and the load held within 1 %, else 0 (reasons in fits/dissipation_audit/@model)"),
    Entry("/runs/<run>/scalars/audit_friction_work", "dataset", "float64", "J/m", False, "micro runs: friction work F_T V T of the averaging window"),
    Entry("/runs/<run>/scalars/audit_<name>", "dataset", "float64", "1", False, "micro runs: share of the window's friction work: material, bulk_viscosity, hourglass, contact, kinetic, stored, closure, non_material"),
    Entry("/runs/<run>/scalars/window_stationarity", "dataset", "float64", "1", False, "micro runs: largest relative change of the means of F_N, F_T, A_c from the window before to the window"),
    Entry("/runs/<run>/scalars/window_load_error", "dataset", "float64", "1", False, "micro runs: F_N window mean / target - 1"),
    Entry("/runs/<run>/scalars/creep_time", "dataset", "float64", "s", False, "micro runs: the material's creep time (mean relaxation time x G_0 / G_inf)"),
    Entry("/runs/<run>/fits/dissipation_audit/@model", "attribute", "str", "", False, "micro runs: 'physical', or 'not physical: <reasons>'; its datasets are the shares"),
    Entry("/runs/<run>/fits/averaging_window/@model", "attribute", "str", "", False, "micro runs: the rule that placed the averaging window"),
    Entry("/summary", "group", "", "", False, "study-level results across runs (fits over a sweep), written when all runs are stored"),
    Entry("/summary/@run_hashes_json", "attribute", "str", "", False, "config hashes of the runs the summary was computed from"),
    Entry("/summary/@finished_utc", "attribute", "str", "", False, "ISO 8601 time the summary was written"),
    Entry("/summary/scalars/<name>", "dataset", "float64", "per dataset", False, "as in a run"),
    Entry("/summary/fields/<name>", "dataset", "float64|int64", "per dataset", False, "as in a run"),
    Entry("/summary/series/<name>/step", "dataset", "int64", "", False, "as in a run"),
    Entry("/summary/series/<name>/time", "dataset", "float64", "per dataset", False, "as in a run"),
    Entry("/summary/series/<name>/value", "dataset", "float64", "per dataset", False, "as in a run"),
    Entry("/summary/fits/<name>/@model", "attribute", "str", "", False, "as in a run"),
    Entry("/summary/fits/<name>/<parameter>", "dataset", "float64", "per dataset", False, "as in a run"),
)


def describe() -> str:
    """The layout as a Markdown table (the README embeds this text)."""
    lines = ["| path | kind | dtype | unit | required | meaning |", "|---|---|---|---|---|---|"]
    for entry in LAYOUT:
        lines.append(f"| `{entry.path}` | {entry.kind} | {entry.dtype} | {entry.unit} | "
                     f"{'yes' if entry.required else 'no'} | {entry.description} |")
    return "\n".join(lines)


if __name__ == "__main__":  # print the README table
    print(describe())
