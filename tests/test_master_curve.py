"""Broadband master curves: checks, the one-arm-per-decade fit, multi-temperature shifting, band cuts, presets."""

import math

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.materials.master_curve import (
    MasterCurve,
    check_master_curve,
    fit_broadband,
    prony_complex_modulus,
    read_master_curve,
)
from shoetrib.materials.shift_laws import ArrheniusShift, WLFShift
from shoetrib.materials.temperature_shift_fit import read_raw_sweeps, shift_sweeps


def test_round_trip_prony_to_curve_to_fit():
    # Tolerance 1 %: an arbitrary (off-grid) 6-arm series, sampled 10 points per decade over 1e-3..1e7 Hz,
    # refitted at two arms per decade, must give back its own G', G''.
    rng = np.random.default_rng(3)
    times = 10.0 ** rng.uniform(-7.5, 1.5, 6)
    moduli = 10.0 ** rng.uniform(5.0, 7.0, 6)
    f = np.geomspace(1e-3, 1e7, 101)
    original = prony_complex_modulus(2e5, moduli, times, 2 * np.pi * f)
    fit = fit_broadband(f, original.real, original.imag, arms_per_decade=2.0)
    refitted = fit.complex_modulus(2 * np.pi * f)
    assert np.max(np.abs(refitted.real / original.real - 1)) < 0.01
    assert np.max(np.abs(refitted.imag / original.imag - 1)) < 0.01


def _tread_like_curve(shared_data):
    curve = check_master_curve(read_master_curve(shared_data("viscoelastic/tread_like_dma_master.txt")))
    keep = curve.frequency_hz <= 1e10  # SOURCES: the points above 1e10 Hz scatter
    return curve.frequency_hz[keep], curve.storage_pa[keep], curve.loss_pa[keep]


def _pointwise_rms(f, storage, loss, fit, band):
    """(E' rms, tan delta rms) of the fit's relative errors over the data points in `band`."""
    model = fit.complex_modulus(2 * np.pi * f)
    storage_error = model.real / storage - 1
    tangent_error = (model.imag / model.real) / (loss / storage) - 1
    return float(np.sqrt(np.mean(storage_error[band] ** 2))), float(np.sqrt(np.mean(tangent_error[band] ** 2)))


def test_tread_like_master_curve_fit(shared_data):
    """The issue's test: tan delta within 10 % rms over 1e-2..1e8 Hz, pointwise over the data points there.

    The data are not Kramers-Kronig consistent, so no non-negative Prony series follows E' and tan delta
    both (test_tread_like_curve_is_not_kramers_kronig_consistent): the fit that targets tan delta alone
    (storage_weight 0; the level from E') meets 10 %; the default balanced fit keeps E' within 10 %."""
    f, storage, loss = _tread_like_curve(shared_data)
    band = (f >= 1e-2) & (f <= 1e8)
    loss_target = fit_broadband(f, storage, loss, storage_weight=0.0)
    storage_rms, tangent_rms = _pointwise_rms(f, storage, loss, loss_target, band)
    print(f"tread-like, tan-delta target, over 1e-2..1e8 Hz: E' {storage_rms:.4f}, tan delta {tangent_rms:.4f}")
    # Tolerance 10 % rms (the issue's); measured 0.0978. It is the floor of any Prony series on this data:
    # 2 and 4 arms per decade give 0.096, and one point (0.418 Hz, tan 0.068 beside 0.12) is 0.63 off alone.
    assert tangent_rms < 0.10
    assert storage_rms < 0.23  # the price in E' (measured 0.209 over the band, up to 0.55 per decade above 1e8)
    balanced = fit_broadband(f, storage, loss)
    storage_rms, tangent_rms = _pointwise_rms(f, storage, loss, balanced, band)
    print(f"tread-like, balanced (default), over 1e-2..1e8 Hz: E' {storage_rms:.4f}, tan delta {tangent_rms:.4f}")
    # The default fit (storage_weight 1): measured E' 0.092, tan delta 0.139 pointwise over the band
    # (per-decade medians of tan delta 0.099); regression guards at 10 % and 15 %.
    assert storage_rms < 0.10
    assert tangent_rms < 0.15
    for fit in (loss_target, balanced):
        assert fit.term_count <= 1 + math.ceil(np.log10(f.max() / f.min())) + 2  # about one arm per decade


def test_tread_like_curve_is_not_kramers_kronig_consistent(shared_data):
    """A Prony series fitted to E' alone (storage_weight 10) follows E' to 2 %, and its loss (fixed by E'
    through Kramers-Kronig) then misses the measured tan delta by over 20 % rms: the measured E'' is not the
    E'' of the measured E'. Against the tan-delta fit (E' 21 % off), no series does both within 10 %."""
    f, storage, loss = _tread_like_curve(shared_data)
    band = (f >= 1e-2) & (f <= 1e8)
    storage_rms, tangent_rms = _pointwise_rms(f, storage, loss, fit_broadband(f, storage, loss, storage_weight=10.0),
                                              band)
    print(f"tread-like, E' target (w 10), over 1e-2..1e8 Hz: E' {storage_rms:.4f}, tan delta {tangent_rms:.4f}")
    assert storage_rms < 0.025  # measured 0.019 (the E' scatter about a smooth curve)
    assert tangent_rms > 0.20  # measured 0.234: the loss data sit above what E' implies


def test_pyvisco_sweeps_shift_and_master(shared_data):
    sweeps = read_raw_sweeps(shared_data("viscoelastic/pyvisco_freq_user_raw.csv"))
    result = shift_sweeps(sweeps, reference_temperature_c=3.0)
    # The raw frequency sweeps hold the same numbers as the raw relaxation sets at f = 1/t, so the set's
    # published shift factors are those of the relaxation data (reference 3 C).
    published = np.loadtxt(shared_data("viscoelastic/pyvisco_time_user_raw__shift_factors.csv"), delimiter=",",
                           skiprows=2)
    expected = np.array([published[np.argmin(np.abs(published[:, 0] - t)), 1] for t in result.temperatures_c])
    error = np.abs(result.log10_shifts - expected)
    warm = result.temperatures_c >= -5.0
    for t, ours, sigma, theirs in zip(result.temperatures_c, result.log10_shifts, result.log10_shift_errors, expected):
        print(f"{t:7.2f} C  log10 a_T {ours:+8.3f} +- {sigma:.3f}  published {theirs:+8.3f}  off {ours - theirs:+.3f}")
    # Tolerance 0.3 decades (the issue's) from -5 C up: measured max 0.280 (at -5 C), 0.125 from the reference up.
    assert error[warm].max() < 0.3
    # Colder, in the glass, E' changes by 1.4-2.6 % per decade against 0.3-1.1 % scatter: each neighbour step
    # is uncertain by 0.1-0.35 decades (its standard error, checked on synthetic sweeps below), and the
    # chain's error grows to 0.59 decades at -50 C. The published shifts (pyvisco's own chain on the same
    # numbers) lie within 1.1 standard errors of ours below -5 C (measured 0.38-0.56 decades off, 0.85-1.08
    # sigma); a 0.3-decade agreement there is beyond what the data determine. Guards: within 2 standard
    # errors, and the measured max 0.56 at 0.6.
    assert np.all(error[~warm] < 2.0 * result.log10_shift_errors[~warm])
    assert error.max() < 0.6
    assert result.log10_shift_errors[~warm].min() > 0.3  # the glass's own uncertainty (measured 0.385 at -12 C)
    # The master curve: our shifted points' broadband fit against every raw point placed at the published
    # shift. E' within 10 % rms (the issue's; measured 0.081 on our own shifts, 0.093 at the published ones).
    # E'' cannot be: even a free cubic spline (a knot per half decade) through ln E'' of the points at the
    # published shifts leaves 20 % rms (23 % with a knot per decade), as the sweeps' loss does not superpose
    # (each 100 Hz point jumps ~50 %; below -5 C the loss curves of sweeps ~1 decade apart coincide), while
    # E' superposes to 1.1 %. Measured E'' 0.220 (own), 0.332 (published placement); guards 0.25 and 0.36.
    master = result.master
    fit = fit_broadband(master.frequency_hz, master.storage_pa, master.loss_pa)
    assert fit.storage_rms < 0.10
    assert fit.loss_rms < 0.25
    reduced = sweeps.frequency_hz * 10.0 ** np.array(
        [published[np.argmin(np.abs(published[:, 0] - t)), 1] for t in sweeps.temperature_c])
    model = fit.complex_modulus(2 * np.pi * reduced)
    placed = [float(np.sqrt(np.mean((part - 1) ** 2))) for part in (model.real / sweeps.storage_pa,
                                                                   model.imag / sweeps.loss_pa)]
    print(f"master fit: own E' {fit.storage_rms:.3f} E'' {fit.loss_rms:.3f}; at the published shifts "
          f"E' {placed[0]:.3f} E'' {placed[1]:.3f}")
    assert placed[0] < 0.10
    assert placed[1] < 0.36


def test_shift_standard_errors_match_the_actual_errors_on_synthetic_sweeps():
    """Sweeps cut from a known master curve (Cole-Cole E', 5 MPa to 2 GPa), shifted by a known WLF law and
    given 0.5 % log-normal scatter: the chain's actual shift errors, over its own standard errors, have rms
    near 1 (measured 0.98 over 40 sets). Tolerance 0.7-1.4: the rms of ~600 correlated ratios (the errors
    add down the chain) is known to about 15 %; a standard error off by 1.5x either way fails."""
    from shoetrib.materials.temperature_shift_fit import RawSweeps

    rng = np.random.default_rng(7)
    wlf = WLFShift(10.0, 120.0, 0.0)
    temperatures = np.arange(-40.0, 81.0, 8.0)
    f = np.geomspace(0.1, 100.0, 10)

    def storage(reduced_hz):
        iwt = (1j * 2 * np.pi * reduced_hz * 1e-3) ** 0.35
        return (5e6 + (2e9 - 5e6) * iwt / (1 + iwt)).real

    ratios = []
    for _ in range(40):
        moduli = [storage(f * 10 ** wlf.log10_shift(t)) * np.exp(0.005 * rng.standard_normal(f.size))
                  for t in temperatures]
        sweeps = RawSweeps(np.tile(f, temperatures.size), np.concatenate(moduli), 0.1 * np.concatenate(moduli),
                           np.repeat(temperatures, f.size), np.repeat(np.arange(temperatures.size), f.size))
        result = shift_sweeps(sweeps, 0.0)
        truth = np.array([wlf.log10_shift(t) for t in result.temperatures_c])
        placed = result.log10_shift_errors > 0.0
        ratios.append((result.log10_shifts - truth)[placed] / result.log10_shift_errors[placed])
    rms = float(np.sqrt(np.mean(np.concatenate(ratios) ** 2)))
    print(f"synthetic sweeps: rms of actual error over standard error {rms:.3f}")
    assert 0.7 < rms < 1.4


def test_loss_of_pyvisco_sweeps_does_not_superpose(shared_data):
    """The check behind the E'' note above: at the published shifts, the best smooth curve through ln E''
    (cubic B-spline, a knot per half decade) leaves > 15 % rms, through ln E' < 2 %."""
    from scipy.interpolate import make_lsq_spline

    sweeps = read_raw_sweeps(shared_data("viscoelastic/pyvisco_freq_user_raw.csv"))
    published = np.loadtxt(shared_data("viscoelastic/pyvisco_time_user_raw__shift_factors.csv"), delimiter=",",
                           skiprows=2)
    shift = np.array([published[np.argmin(np.abs(published[:, 0] - t)), 1] for t in sweeps.temperature_c])
    x = np.log10(sweeps.frequency_hz) + shift
    order = np.argsort(x)
    x = x[order]
    knots = np.r_[[x[0]] * 4, np.arange(x[0] + 0.5, x[-1] - 0.25, 0.5), [x[-1]] * 4]
    scatter = []
    for values in (sweeps.storage_pa, sweeps.loss_pa):
        y = np.log(values[order])
        smooth = make_lsq_spline(x, y, knots, k=3)
        scatter.append(float(np.sqrt(np.mean((np.exp(y - smooth(x)) - 1) ** 2))))
    print(f"smooth-curve scatter at the published shifts: E' {scatter[0]:.4f}, E'' {scatter[1]:.4f}")
    assert scatter[0] < 0.02  # measured 0.011
    assert scatter[1] > 0.15  # measured 0.201


@pytest.mark.parametrize("change, problem", [
    (lambda s, l: (s, np.where(np.arange(l.size) == 5, -1.0, l)), "< 0"),
    (lambda s, l: (s[::-1].copy(), l), "falls with frequency"),
])
def test_bad_master_curves_name_the_problem(change, problem):
    f = np.geomspace(1e-2, 1e6, 40)
    storage, loss = change(np.geomspace(5e6, 5e8, 40), np.full(40, 1e6))
    with pytest.raises(InputError, match=problem):
        check_master_curve(MasterCurve(f, storage, loss))


def test_too_few_decades_is_refused():
    f = np.geomspace(1.0, 100.0, 10)
    with pytest.raises(InputError, match="decades"):
        check_master_curve(MasterCurve(f, np.geomspace(1e6, 2e6, 10), np.full(10, 1e5)))


def test_shift_laws():
    wlf = WLFShift(17.44, 51.6, -25.0)
    assert wlf.log10_shift(-25.0) == 0.0
    assert wlf.log10_shift(25.0) == pytest.approx(-17.44 * 50 / 101.6)
    with pytest.raises(InputError):
        wlf.log10_shift(-80.0)  # below T_ref - C2
    arrhenius = ArrheniusShift(100e3, 20.0)
    expected = 100e3 / (8.314462618 * math.log(10)) * (1 / 273.15 - 1 / 293.15)
    assert arrhenius.log10_shift(0.0) == pytest.approx(expected)


def test_band_cut_follows_full_series_and_shifts_with_temperature():
    from shoetrib.materials.material_band import material_for_run
    from shoetrib.plugins.materials.families import family_material

    tread = family_material("tread-like")
    warm = material_for_run(tread, temperature_c=20.0, band_low_hz=400.0, band_high_hz=5e3)
    cold = material_for_run(tread, temperature_c=0.0, band_low_hz=400.0, band_high_hz=5e3)
    for cut in (warm, cold):
        band = cut.band
        assert band.kept_arms <= 8
        # Tolerance 2 % (the issue's): the cut's G', G'' against the full series, closed form and the
        # harmonic material-point test (the kernels' stress update); measured ~0.1 %.
        assert max(band.storage_max_error, band.loss_max_error) < 0.02
        assert max(band.harmonic_storage_max_error, band.harmonic_loss_max_error) < 0.02
    # Colder: slower relaxation, the band sits higher on the 20 C master curve, and more loss.
    assert cold.band.log10_shift_factor > 1.0
    assert cold.band.reduced_band_low_hz == pytest.approx(400.0 * 10 ** cold.band.log10_shift_factor)
    assert cold.band.loss_tangent_centre > warm.band.loss_tangent_centre


def test_family_presets_have_sources_and_loss_at_walking_frequencies():
    from shoetrib.foundation.plugin_registry import PluginRegistry
    from shoetrib.plugins.materials.families import FAMILIES, family_material
    from shoetrib.foundation.records import PluginKind, PresetKind

    registry = PluginRegistry.default()
    for name in FAMILIES:
        preset = registry.get(PluginKind.PRESET, name, preset_kind=PresetKind.MATERIAL)
        assert preset.source and "assumed" in preset.description
        material = family_material(name)
        g = material.complex_modulus(2 * np.pi * np.array([1e3, 1e5]))
        assert np.all(g.imag / g.real > 0.1)  # the point of these presets: hysteresis at 1e3-1e5 Hz, 20 C
    rubber = registry.get(PluginKind.PRESET, "rubber", preset_kind=PresetKind.MATERIAL)
    assert "relaxation test only" in rubber.description


def test_tread_like_preset_reproduces_its_data(shared_data):
    from shoetrib.plugins.materials.families import family_material

    curve = read_master_curve(shared_data("viscoelastic/tread_like_dma_master.txt"))
    keep = curve.frequency_hz <= 1e10
    g = family_material("tread-like").complex_modulus(2 * np.pi * curve.frequency_hz[keep])
    young = 2 * (1 + 0.499) * g
    # The preset's rounded series must still be the fit to the file: E' within 12 % rms (fit: 9.5 %).
    assert np.sqrt(np.mean((young.real / curve.storage_pa[keep] - 1) ** 2)) < 0.12


def test_branch_keeps_seed_relaxation_and_adds_loss():
    from shoetrib.plugins.materials.families import with_branch

    moduli = np.array([2.595, 0.04515, 0.24, 0.2417, 4.211e-05]) * 1e6  # shoe S3, Table 4-2
    times = 1999.6 * 10.0 ** -np.arange(5)
    branched = with_branch(moduli, times, 0.0)
    t = np.array([1.0, 10.0, 240.0])
    seed = (moduli * np.exp(-t[:, None] / times)).sum(-1)
    # over the relaxation test (t >= 1 s) the added arms (tau < 0.16 s) have relaxed: G(t) within 0.1 %
    assert np.allclose(branched.relaxation_modulus(t), seed, rtol=1e-3)
    g = branched.complex_modulus(2 * np.pi * 3e3)
    assert g.imag / g.real > 0.1  # the seed alone: about 2e-6 at 3 kHz


def test_fit_material_broadband_writes_a_law_a_study_runs(tmp_path, capsys, shared_data):
    from shoetrib.cli import main
    from shoetrib.results.reader import open_results

    data = shared_data("viscoelastic/tread_like_dma_master.txt")
    material, figure = tmp_path / "tread.toml", tmp_path / "fit.png"
    assert main(["fit-material", str(data), "--broadband", "--wlf", "7.72", "116.6", "-o", str(material),
                 "--figure", str(figure)]) == 0
    printed = capsys.readouterr().out
    assert "tan delta" in printed and "1e5-1e6 Hz" in printed and figure.stat().st_size > 0
    study = tmp_path / "study.toml"
    study.write_text('[study]\nkind = "material-point"\nname = "tread"\n\n[material]\nfile = "tread.toml"\n'
                     '[relaxation]\nhold_s = 1.0\nstep_count = 200\n')
    assert main(["run", str(study), "-o", str(tmp_path / "tread.h5"), "--quiet"]) == 0
    run = open_results(tmp_path / "tread.h5").runs[0]
    # the relaxation test ran the band cut (<= 8 arms); its G(t) follows the cut's closed form (kernel test)
    assert run.scalar("material_kept_arms") <= 8
    assert run.scalar("relaxation_max_relative_error") < 1e-3


def test_fit_material_broadband_bad_curve_exits_2(tmp_path, capsys):
    from shoetrib.cli import main

    data = tmp_path / "falling.csv"
    data.write_text("f, E_stor, E_loss\nHz, MPa, MPa\n1,9,1\n10,8,1\n100,7,1\n1000,6,1\n10000,5,1\n")
    assert main(["fit-material", str(data), "--broadband", "--wlf", "8.86", "101.6", "-o",
                 str(tmp_path / "m.toml")]) == 2
    assert "falls with frequency" in capsys.readouterr().err
    assert not (tmp_path / "m.toml").exists()


def test_fit_material_broadband_refuses_moduli_outside_the_laws_bounds(tmp_path, capsys):
    """A curve at 1e300 MPa fits, but `run` would refuse the law it gives: fit-material refuses it
    instead (exit 2), and neither the material file nor its staging copy is left behind."""
    from shoetrib.cli import main

    data = tmp_path / "huge.csv"
    rows = "".join(f"{f:g},{1e300 * (1 + 0.1 * k)},{1e299}\n" for k, f in enumerate(np.logspace(0, 6, 13)))
    data.write_text("f, E_stor, E_loss\nHz, MPa, MPa\n" + rows)
    assert main(["fit-material", str(data), "--broadband", "--wlf", "8.86", "101.6", "-o",
                 str(tmp_path / "m.toml")]) == 2
    assert capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["huge.csv"]


def test_bulk_modulus_is_a_constant_of_the_material():
    """A broadband law's K is the same at every temperature and in every band cut (2 GPa unless given), and a
    branch keeps its seed's K (nu at the seed's instantaneous modulus): the glassy arms must not raise it to
    hundreds of times a rubber's, nor make it depend on which arms a run keeps."""
    from shoetrib.materials.material_band import cut_to_band
    from shoetrib.plugins.materials.families import family_material, with_branch
    from shoetrib.plugins.materials.master_curve import DEFAULT_BULK_MODULUS_PA
    from shoetrib.materials.prony import MaterialProny

    tread = family_material("tread-like")
    assert tread.bulk_modulus == DEFAULT_BULK_MODULUS_PA == 2.0e9
    for temperature in (-10.0, 20.0, 60.0):
        shifted = tread.at_temperature(temperature)
        assert shifted.bulk_modulus == tread.bulk_modulus
        for band in ((1.0, 1e2), (1e3, 1e5), (1e5, 1e7)):
            cut = cut_to_band(shifted, *band, harmonic_check=False)
            assert cut.bulk_modulus == tread.bulk_modulus
            assert cut.warp_material().bulk_modulus == pytest.approx(tread.bulk_modulus, rel=1e-6)
    moduli, times = [1.2e6, 0.8e6, 0.5e6], [0.2, 2.0, 20.0]
    seed = MaterialProny(moduli, times, poisson_ratio=0.499)
    branched = with_branch(moduli, times, 0.0)
    assert branched.instantaneous_shear_modulus > 10 * seed.instantaneous_shear_modulus
    assert branched.bulk_modulus == pytest.approx(seed.bulk_modulus, rel=1e-12)


def test_fit_material_storage_weight_zero_targets_tan_delta(tmp_path, capsys, shared_data):
    """`--storage-weight 0` is the tan-delta-only fit: lower tan delta error than the default on the same file
    (all 105 points, the scattering ones above 1e10 Hz too: measured 0.113 against 0.149); w < 0 is exit 2."""
    import json

    from shoetrib.cli import main

    data = shared_data("viscoelastic/tread_like_dma_master.txt")
    tangent = {}
    for weight in ("0", "1"):
        assert main(["fit-material", str(data), "--broadband", "--wlf", "7.72", "116.6", "--storage-weight", weight,
                     "--json", "-o", str(tmp_path / f"w{weight}.toml")]) == 0
        tangent[weight] = json.loads(capsys.readouterr().out)["loss_tangent_rms"]
    assert tangent["0"] < 0.9 * tangent["1"]
    assert main(["fit-material", str(data), "--broadband", "--wlf", "7.72", "116.6", "--storage-weight", "-1",
                 "-o", str(tmp_path / "bad.toml")]) == 2
    assert "storage-weight" in capsys.readouterr().err and not (tmp_path / "bad.toml").exists()
