"""The `shoetrib` command: a thin layer over the public Python API.

Exit codes: 0 success, 2 bad input (nothing written), 1 internal error.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from shoetrib.foundation.errors import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_OK, InputError, ShoetribError


def _print_json(payload) -> None:
    print(json.dumps(payload, indent=2, sort_keys=False, default=str))


def command_run(args) -> int:
    from shoetrib.runner.study import run_study

    if args.report and args.output:  # the report folder is checked before the runs, not after
        from shoetrib.results.paths import check_output_folder

        output = Path(args.output)
        check_output_folder(output.with_name(output.stem + "-report"))
    study = args.study
    if args.verify:  # refused before any compute when the study is not a whole-shoe one
        from shoetrib.studies.verify import check_verifiable

        study = check_verifiable(args.study)
    result = run_study(study, output=args.output, resume=args.resume, overwrite=args.overwrite,
                       device=args.device, quiet=args.quiet, workers=args.workers,
                       scheduler=args.scheduler)
    print(f"wrote {result.executed} run(s), kept {result.skipped} already complete: {result.path}")
    if args.verify:  # each run's line with its discretisation uncertainty
        from shoetrib.studies.verify import verified_lines

        for line in verified_lines(result.path, device=args.device or "cpu"):
            print(f"  {line}")
    else:
        _print_headlines(result.path)
    if args.report:
        from shoetrib.report.page import make_report

        written = make_report(result.path)
        print(f"report: {written[-1]} ({len(written) - 1} figure(s))")
    return EXIT_OK


HEADLINE_RUNS = 20  # a longer sweep is better read with `shoetrib inspect` or `shoetrib report`


def _print_headlines(path) -> None:
    """The study kind's one-line summary of each run, when it has one."""
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind
    from shoetrib.results.reader import open_results

    results = open_results(path)
    record = PluginRegistry.default().get(PluginKind.STUDY_KIND, results.attributes.get("study_kind"))
    if record.headline is None:
        return
    for run in results.runs[:HEADLINE_RUNS]:
        print(f"  {run.run_id}: {record.headline(run)}")
    if len(results.runs) > HEADLINE_RUNS:
        print(f"  ... {len(results.runs) - HEADLINE_RUNS} more: shoetrib inspect {path}")


def command_plugins(args) -> int:
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    registry = PluginRegistry.default()
    plugins = [p for p in registry.plugins() if p.record.kind != PluginKind.PRESET]
    if args.kind:
        plugins = [p for p in plugins if p.record.kind.value == args.kind]
    if args.json:
        _print_json([p.describe() for p in plugins])
        return EXIT_OK
    current = None
    for plugin in plugins:
        if plugin.record.kind != current:
            current = plugin.record.kind
            print(f"\n{current.value}:")
        print(f"  {plugin.record.name:<24} {plugin.distribution} {plugin.version}  {plugin.record.description}")
        for parameter in plugin.record.parameters:
            described = parameter.describe()
            lo, hi = described["bounds"]
            default = "" if parameter.default is None else f" = {described['default']}"
            bounds = f" [{'' if lo is None else lo}, {'' if hi is None else hi}]" if lo is not None or hi is not None else ""
            free = " (free)" if parameter.free else ""
            print(f"      {parameter.key}{default}{bounds}{free}  {parameter.description}")
        outputs = getattr(plugin.record, "outputs", ())
        if outputs:  # a study kind's declared outputs; --json lists each with its unit and meaning
            print(f"      {len(outputs)} declared outputs (names, units and meanings: --json)")
    return EXIT_OK


def command_presets(args) -> int:
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    registry = PluginRegistry.default()
    presets = registry.plugins(PluginKind.PRESET)
    if args.kind:
        presets = [p for p in presets if p.record.preset_kind.value == args.kind]
    if args.json:
        _print_json([{"name": p.record.name, "kind": p.record.preset_kind.value, "target": p.record.target,
                      "source": p.record.source, "values": p.record.values,
                      "description": p.record.description, "distribution": p.distribution} for p in presets])
        return EXIT_OK
    for preset in presets:
        record = preset.record
        values = ", ".join(f"{k}={v}" for k, v in record.values.items())
        print(f"{record.preset_kind.value:<9} {record.name:<16} {record.target:<22} {values}  [{record.source.split(';')[0]}]")
    return EXIT_OK


SHOWN_CHARACTERS = 200  # a longer text attribute is cut in the text summary (--json gives it whole)


def _short(value) -> str:
    text = str(value)
    return text if len(text) <= SHOWN_CHARACTERS else f"{text[:SHOWN_CHARACTERS]}... ({len(text)} characters)"


def command_inspect(args) -> int:
    from shoetrib.results.inspect import summarise

    summary = summarise(args.file)
    if args.json:
        _print_json(summary)
        return EXIT_OK
    print(f"{summary['path']}: study {_short(summary['study_name'])!r} ({_short(summary['study_kind'])}), "
          f"format {_short(summary['format_version'])}, {len(summary['runs'])} complete run(s)")
    if summary["problems"]:
        print("layout problems:\n  " + "\n  ".join(summary["problems"]))
    for run in summary["runs"]:
        print(f"  {run['run_id']}  {run['wall_s']:.2f} s on {_short(run['device'])}")
        for name, (value, unit) in run["scalars"].items():
            shown = f"{value:.6g}" if isinstance(value, float) else f"array of shape {getattr(value, 'shape', '?')}"
            print(f"      {name} = {shown} {_short(unit)}")
        for kind in ("series", "fields", "fits"):
            if run[kind]:
                print(f"      {kind}: {', '.join(run[kind])}")
    return EXIT_OK


MAX_DATA_BYTES = 64 * 2**20  # a master curve is a few kB; a bigger "CSV" is not one


def _check_text_file(path: str) -> None:
    """A data file that exists, is a regular file and is UTF-8 text; else InputError (no traceback)."""
    where = Path(path)
    valid = "a CSV text file with two header lines (names, units) and data rows"
    if "\x00" in path:
        raise InputError("the path contains a NUL character", file=repr(path), valid=valid)
    if where.is_dir():
        raise InputError("is a folder, not a data file", file=path, valid=valid)
    try:
        with open(where, "rb") as handle:
            data = handle.read(MAX_DATA_BYTES + 1)
    except FileNotFoundError:
        raise InputError("data file not found", file=path) from None
    except OSError as error:
        raise InputError(f"cannot read data file: {error.strerror or error}", file=path) from None
    if len(data) > MAX_DATA_BYTES:
        raise InputError(f"data file larger than {MAX_DATA_BYTES // 2**20} MiB", file=path, valid=valid)
    try:
        data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise InputError(f"not a text file (not UTF-8 at byte {error.start})", file=path, valid=valid) from None


def _check_fitted_material(material_path: Path, data_path: str) -> None:
    """Read the fitted material file back as a study would, so `run` never refuses what fit-material wrote."""
    from shoetrib.inputs.config import build_plugin, resolve_plugin_table
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.foundation.records import PluginKind

    registry = PluginRegistry.default()
    spec = registry.get(PluginKind.STUDY_KIND, "material-point").schema["material"]
    try:
        resolved = resolve_plugin_table(spec, {"file": material_path.name}, "material", registry,
                                        base_dir=material_path.parent)
        build_plugin(registry, spec.kind, spec.selector, resolved, where="material")
    except InputError as error:
        raise InputError(f"the fitted Prony series is outside the material law's bounds ({error.message}); "
                         "no material file written", file=data_path, key=error.key, value=error.value,
                         valid=error.valid) from None


def command_fit_material(args) -> int:
    import contextlib
    import io
    import os

    import numpy as np

    from shoetrib.materials.material_fit import broadband_command, fit_material_file
    from shoetrib.results.paths import check_output_file

    _check_text_file(args.data)
    output = Path(args.output or Path(args.data).with_suffix(".material.toml").name)
    check_output_file(output)
    if output.exists() and not args.overwrite:
        raise InputError("output file exists", file=str(output), valid="pass --overwrite to replace it, or -o another path")
    # Fitted into a hidden copy beside the output, read back, and only then renamed into place.
    staging = output.with_name(f".{output.name}.{os.getpid()}.tmp")
    try:
        staging.touch(exist_ok=False)  # the folder is writable: found before the fit, not after
    except OSError as error:
        raise InputError(f"cannot write the material file: {error.strerror or error}", file=str(output)) from None
    try:
        broadband = args.broadband or args.raw_sweeps
        printed = io.StringIO()  # the broadband report is printed only once its file is checked and in place
        try:
            if broadband:
                with contextlib.redirect_stdout(printed):
                    code = broadband_command(args, staging, output)
            else:
                report = fit_material_file(args.data, staging, term_count=args.terms, poisson_ratio=args.poisson_ratio)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as error:
            raise InputError(f"the data cannot be fitted: {error}", file=args.data,
                             valid="moduli and times within the material law's bounds") from None
        except OSError as error:
            raise InputError(f"cannot write the material file: {error.strerror or error}", file=str(output)) from None
        _check_fitted_material(staging, args.data)
        os.replace(staging, output)
    finally:
        if staging.exists():
            staging.unlink()
    if broadband:
        print(printed.getvalue(), end="")
        return code
    report = dataclasses.replace(report, output_path=str(output))
    fit = report.shear_fit
    summary = {
        "source": report.source, "output": report.output_path, "data_kind": report.kind.value,
        "modulus": report.modulus, "points": report.point_count, "poisson_ratio": report.poisson_ratio,
        "terms": report.fit.term_count, "rms_log_error": report.fit.rms_log_error,
        "max_log_error": report.fit.max_log_error,
        "shear_moduli_mpa": [g / 1e6 for g in fit.moduli_pa],
        "relaxation_times_s": list(fit.relaxation_times_s),
        "long_term_shear_modulus_mpa": fit.long_term_modulus_pa / 1e6,
    }
    if args.json:
        _print_json(summary)
        return EXIT_OK
    print(f"{report.point_count} {report.kind.value} points of {report.modulus} from {report.source}: "
          f"{summary['terms']} Prony terms, rms error {100 * summary['rms_log_error']:.2f} % "
          f"(max {100 * summary['max_log_error']:.2f} %)")
    print(f"wrote {report.output_path}; use it in a study as [material] file = \"{report.output_path}\"")
    return EXIT_OK


def command_diagnose(args) -> int:
    from shoetrib.diagnosis.workflow import diagnose, summary_json

    result = diagnose(args.model, args.data, output=args.output, seed=args.seed, overwrite=args.overwrite,
                      figures=not args.no_figures, device=args.device)
    print(summary_json(result) if args.json else result.report_text())
    return EXIT_OK


def command_report(args) -> int:
    from shoetrib.report.page import make_report

    for path in make_report(args.file, args.output):
        print(f"wrote {path}")
    return EXIT_OK


def command_bench(args) -> int:
    sections = [name for name in ("micro", "macro", "study", "wear") if getattr(args, name)]
    if not sections:
        sections = ["micro"]
    if args.repeat < 1:
        raise InputError("the repeat count must be at least 1", key="--repeat", value=args.repeat, valid=">= 1")
    if "macro" in sections:
        from shoetrib.solid3d.relaxation import RELAXATION_METHODS

        for relaxation in args.relaxation:
            if relaxation not in RELAXATION_METHODS:
                raise InputError("unknown heel relaxation", key="--relaxation", value=relaxation,
                                 valid=" or ".join(RELAXATION_METHODS))
    records: list[dict] = []
    if "micro" in sections:
        from shoetrib.bench.micro import kernel_throughput, micro_run_times, resolved_run_times

        records += kernel_throughput(device=args.device)
        records += micro_run_times(device=args.device, sweep=not args.quick)
        records += resolved_run_times(device=args.device, sweep=not args.quick)
    if "macro" in sections:
        from shoetrib.bench.macro import heel_convergence

        numpy_rates = [r["numpy_element_steps_per_s"] for r in records  # the hex step's: the heel is hexahedra
                       if r.get("numpy_element_steps_per_s") and str(r.get("kernel", "")).startswith("hex3d")]
        for relaxation in args.relaxation:  # each method on the same meshes, in the same run
            records += heel_convergence(device=args.device, relaxation=relaxation,
                                        numpy_element_steps_per_s=max(numpy_rates, default=None))
    if "study" in sections:
        from shoetrib.bench.study import study_wall_times

        records += study_wall_times(device=args.device, quick=args.quick, repeat=args.repeat)
    if "wear" in sections:
        from shoetrib.bench.wear import wear_iterations

        records += wear_iterations(device=args.device, iterations=3 if args.quick else 30)
    if args.json:
        _print_json(records)
        return EXIT_OK
    for record in records:
        print("  ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in record.items()))
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="shoetrib", description="Predict shoe-floor friction and outsole "
                                     "wear from physics: micro-scale hysteresis, macro-scale heel contact, "
                                     "friction mechanisms and wear.")
    from shoetrib import __version__

    parser.add_argument("--version", action="version", version=f"shoetrib {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = commands.add_parser("run", help="run a TOML study and store its results in HDF5",
                              description="Validate a study file completely, then run it. Each completed run "
                                          "is committed to the results file atomically.")
    run.add_argument("study", help="study file (TOML)")
    run.add_argument("-o", "--output", help="results file (default: shoetrib-results/<study name>.h5)")
    run.add_argument("--resume", action="store_true", help="keep the runs already complete in the output "
                     "file (matched by config hash) and run the rest")
    run.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    run.add_argument("--device", help="Warp device: cpu (default) or cuda:0")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--report", action="store_true", help="then write the figures and HTML page "
                     "(as `shoetrib report`) beside the results file")
    run.add_argument("--workers", type=int, help="run the study's runs on a local Dask cluster of N "
                     "single-threaded worker processes (default: in-process, one after another)")
    run.add_argument("--scheduler", help="address of an existing Dask scheduler to run on")
    run.add_argument("--verify", action="store_true", help="whole-shoe studies: then rerun each run with the micro "
                     "contact element and the heel elements halved and print the COF's change as its discretisation "
                     "uncertainty (shoetrib.studies.verify)")
    run.set_defaults(handler=command_run)

    plugins = commands.add_parser("plugins", help="list installed plugins by kind with versions and parameters")
    plugins.add_argument("--json", action="store_true", help="machine-readable list")
    plugins.add_argument("--kind", help="only this kind (material-law, friction-mechanism, ...)")
    plugins.set_defaults(handler=command_plugins)

    presets = commands.add_parser("presets", help="list named materials and surfaces with their sources")
    presets.add_argument("--json", action="store_true", help="machine-readable list")
    presets.add_argument("--kind", choices=["material", "surface", "contaminant"], help="only this kind")
    presets.set_defaults(handler=command_presets)

    inspect = commands.add_parser("inspect", help="summarise a results file and check its layout")
    inspect.add_argument("file", help="results file (HDF5)")
    inspect.add_argument("--json", action="store_true", help="machine-readable summary")
    inspect.set_defaults(handler=command_inspect)

    fit = commands.add_parser("fit-material", help="fit a Prony series to relaxation or storage/loss data",
                              description="Fit a non-negative Prony series to a CSV of relaxation data "
                                          "(t, E or G) or storage/loss data (f, E', E'') and write a "
                                          "material file a study can use as [material] file = ...")
    fit.add_argument("data", help="CSV with two header lines (names, units)")
    fit.add_argument("-o", "--output", help="material file to write (TOML)")
    fit.add_argument("--terms", type=int, help="Prony terms, 1-8 (default: the fewest within 5 %% of "
                     "the best error of 1-8 terms)")
    fit.add_argument("--poisson-ratio", type=float, default=0.499, help="to convert E to G (default 0.499)")
    fit.add_argument("--overwrite", action="store_true", help="replace an existing material file")
    fit.add_argument("--broadband", action="store_true", help="master curve over all its decades: a broadband "
                     "master-curve law (about one arm per decade; needs --wlf)")
    fit.add_argument("--raw-sweeps", action="store_true", help="raw multi-temperature sweeps (f, E_stor, E_loss, "
                     "T, Set): fit the shift factors and WLF, then the broadband master curve")
    fit.add_argument("--shift-law", choices=("table", "wlf"), help="raw sweeps: the shift law written (default "
                     "table: the measured log10 a_T, linear between the sweep temperatures, refused outside them; "
                     "wlf: the WLF fit through them, printed either way with its misfit)")
    fit.add_argument("--reference-temperature-c", type=float, default=20.0, help="master-curve temperature (C)")
    fit.add_argument("--wlf", type=float, nargs=2, metavar=("C1", "C2_K"), help="WLF constants of a master curve")
    fit.add_argument("--storage-weight", type=float, help="broadband fit: weight of E' against tan delta "
                     "(default 1; 0: tan delta alone, E' sets the level)")
    fit.add_argument("--figure", help="broadband fit: PNG of data against fit")
    fit.add_argument("--json", action="store_true", help="machine-readable fit report")
    fit.set_defaults(handler=command_fit_material)

    diagnose = commands.add_parser("diagnose", help="find where the model and measured friction disagree, "
                                   "name the missing mechanism, add it and show the gap shrink",
                                   description="Run the baseline model at every measured condition, test its "
                                               "residuals for structure, fit every other registered friction "
                                               "mechanism in turn, name one only when it wins out of sample "
                                               "and leaves no structure, and write the augmented model.")
    diagnose.add_argument("--model", required=True, help="baseline model file (TOML)")
    diagnose.add_argument("--data", required=True, help="measured friction (CSV: shoe, floor, contaminant, "
                          "viscosity_pa_s, speed_m_s, normal_force_n, angle_deg, measured_cof, ...)")
    diagnose.add_argument("-o", "--output", help="results file (default: shoetrib-results/<model>-diagnosis.h5)")
    diagnose.add_argument("--seed", type=int, default=0, help="seed of the permutation tests and folds")
    diagnose.add_argument("--overwrite", action="store_true", help="replace an existing results file")
    diagnose.add_argument("--no-figures", action="store_true", help="skip the plots")
    diagnose.add_argument("--device", default="cpu", help="Warp device of the simulations a multiscale model "
                          "runs (default cpu); they are cached in cache/ beside the results file")
    diagnose.add_argument("--json", action="store_true", help="machine-readable summary")
    diagnose.set_defaults(handler=command_diagnose)

    report = commands.add_parser("report", help="PNG figures and a self-contained HTML page of a results file")
    report.add_argument("file", help="results file (HDF5)")
    report.add_argument("-o", "--output", help="folder (default: FILE-report/ beside the file)")
    report.set_defaults(handler=command_report)

    bench = commands.add_parser("bench", help="benchmarks: kernel throughput against numpy, run wall times",
                                description="Throughput and wall-time benchmarks. Each speed figure is "
                                            "reported next to a reference measured in the same run.")
    bench.add_argument("--micro", action="store_true", help="micro kernels; one micro run and a 16-pressure sweep "
                       "of the dissertation's case; the quickstart's resolved micro run (against its physical masses) and "
                       "a 10-pressure sweep of it")
    bench.add_argument("--macro", action="store_true", help="macro heel contact")
    bench.add_argument("--relaxation", nargs="+", default=["damped"],
                       help="with --macro: the heel's static drivers to time, each on the same meshes "
                            "(default damped; 'damped fire' compares them)")
    bench.add_argument("--study", action="store_true", help="whole-shoe study wall times")
    bench.add_argument("--wear", action="store_true", help="wear iterations of the treaded heel, remeshing "
                       "included (30; 3 with --quick)")
    bench.add_argument("--repeat", type=int, default=1, help="with --study: run the serial and the 2-worker sweep "
                       "this many times, alternating, and keep the fastest of each (default 1)")
    bench.add_argument("--quick", action="store_true", help="skip the long sweeps")
    bench.add_argument("--device", default="cpu", help="Warp device (default cpu)")
    bench.add_argument("--json", action="store_true", help="machine-readable records")
    bench.set_defaults(handler=command_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.handler(args)
    except InputError as error:
        print(f"shoetrib: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ShoetribError as error:
        print(f"shoetrib: {type(error).__name__}: {error}", file=sys.stderr)
        return error.exit_code or EXIT_INTERNAL
    except KeyboardInterrupt:
        print("shoetrib: interrupted; completed runs are kept (use --resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
