"""Prony identification from relaxation and dynamic data, the CSV reader and the material file writer."""

import tomllib

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError
from shoetrib.materials.material_fit import (
    DataKind,
    PronyFit,
    fit_frequency,
    fit_material_file,
    fit_relaxation,
    read_viscoelastic_csv,
)
from shoetrib.plugins.materials.prony import make_prony

SYNTHETIC = PronyFit(1e6, np.array([5e6, 3e6, 2e6]), np.array([100.0, 1.0, 0.01]), 0.0, 0.0)


def test_relaxation_round_trip_recovers_parameters():
    # Exact 3-term data over 9 decades: moduli and times back to 1e-6 relative (the refinement
    # converges to the exact minimum; NNLS alone on the start grid would not).
    time_s = np.geomspace(1e-4, 1e5, 200)
    fit = fit_relaxation(time_s, SYNTHETIC.relaxation_modulus(time_s), term_count=3)
    np.testing.assert_allclose(fit.moduli_pa, SYNTHETIC.moduli_pa, rtol=1e-6)
    np.testing.assert_allclose(fit.relaxation_times_s, SYNTHETIC.relaxation_times_s, rtol=1e-6)
    assert fit.long_term_modulus_pa == pytest.approx(1e6, rel=1e-6)
    assert fit.rms_log_error < 1e-8


def test_frequency_round_trip_recovers_parameters():
    # Storage and loss of the same series sampled over 9 decades: parameters back to 1e-6.
    frequency_hz = np.geomspace(1e-4, 1e5, 150)
    modulus = SYNTHETIC.complex_modulus(2 * np.pi * frequency_hz)
    fit = fit_frequency(frequency_hz, modulus.real, modulus.imag, term_count=3)
    np.testing.assert_allclose(fit.moduli_pa, SYNTHETIC.moduli_pa, rtol=1e-6)
    np.testing.assert_allclose(fit.relaxation_times_s, SYNTHETIC.relaxation_times_s, rtol=1e-6)


def test_automatic_term_count_stops_at_what_the_data_needs():
    # 1..8 terms are tried; the smallest within 5 % of the best error is the true 3.
    time_s = np.geomspace(1e-4, 1e5, 60)
    fit = fit_relaxation(time_s, SYNTHETIC.relaxation_modulus(time_s))
    assert fit.term_count == 3


def write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_reader_accepts_both_header_styles(tmp_path):
    two_lines = read_viscoelastic_csv(write(tmp_path, "\ufefft,G_relax,T\ns,kPa,C\n1,30,20\n10,20,20\n"))
    assert two_lines.kind is DataKind.RELAXATION and two_lines.modulus == "G"
    np.testing.assert_allclose(two_lines.values[0], [30e3, 20e3])
    bracketed = read_viscoelastic_csv(write(tmp_path, "f [Hz], E_stor [MPa], E_loss [MPa]\n,,\n2,5,1\n1,4,2\n"))
    assert bracketed.kind is DataKind.FREQUENCY and bracketed.modulus == "E"
    np.testing.assert_allclose(bracketed.abscissa, [1.0, 2.0])  # sorted
    np.testing.assert_allclose(bracketed.values[1], [2e6, 1e6])


@pytest.mark.parametrize("text, line, key", [
    ("t,E_relax\ns,MPa\n1,30\n2,abc\n", 4, "E_relax"),
    ("t,E_relax\ns,MPa\n1,30\n-2,20\n", 4, "t"),
    ("f,E_stor,E_loss\nHz,MPa,MPa\n1,30\n", 3, "E_loss"),
    ("t,E_relax\nyears,MPa\n1,30\n2,20\n", 2, "t"),
    ("x,y\n-,-\n1,2\n2,3\n", 1, None),
])
def test_reader_errors_name_file_line_and_column(tmp_path, text, line, key):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as caught:
        read_viscoelastic_csv(path)
    assert caught.value.file == str(path) and caught.value.line == line and caught.value.key == key
    assert caught.value.valid


def test_material_file_round_trips_into_the_prony_law(tmp_path):
    # Written file -> tomllib -> prony factory reproduces the fitted shear series to the 9
    # significant digits written.
    time_s = np.geomspace(1e-3, 1e4, 120)
    youngs = 2 * (1 + 0.499) * SYNTHETIC.relaxation_modulus(time_s)
    rows = "\n".join(f"{float(t)!r},{float(e) / 1e6!r}" for t, e in zip(time_s, youngs))
    data = write(tmp_path, f"t,E_relax\ns,MPa\n{rows}\n")
    output = tmp_path / "fitted.toml"
    report = fit_material_file(data, output, term_count=3, poisson_ratio=0.499)
    text = output.read_text()
    assert "# source: data.csv" in text and "fit error" in text
    table = tomllib.loads(text)["material"]
    assert table["law"] == "prony" and table["poisson_ratio"] == 0.499
    law = make_prony(shear_moduli=[g * 1e6 for g in table["shear_moduli_mpa"]],
                     relaxation_times=table["relaxation_times_s"],
                     long_term_shear_modulus=table["long_term_shear_modulus_mpa"] * 1e6,
                     poisson_ratio=table["poisson_ratio"])
    np.testing.assert_allclose(law.relaxation_modulus(time_s), SYNTHETIC.relaxation_modulus(time_s), rtol=1e-6)
    assert report.shear_fit.term_count == 3 and report.point_count == 120


def test_fit_pyvisco_relaxation_master_curve(shared_data, tmp_path):
    # Real master curve (481 points over 31 decades of time). Eight terms cannot follow 31 decades
    # closely: measured rms ln-error 5.8 % (max 29 %); the bound 8 % guards against regressions.
    report = fit_material_file(shared_data("viscoelastic/pyvisco_time_user_master.csv"), tmp_path / "m.toml",
                               term_count=8)
    print(f"pyvisco relaxation: rms ln-error {report.fit.rms_log_error:.4f}, max {report.fit.max_log_error:.4f}, "
          f"{report.fit.term_count} terms")
    assert report.kind is DataKind.RELAXATION and report.point_count == 481
    assert report.fit.rms_log_error < 0.08
    assert report.shear_fit.long_term_modulus_pa == pytest.approx(report.fit.long_term_modulus_pa / 2.998)


def test_fit_pyvisco_frequency_master_curve(shared_data, tmp_path):
    # Real dynamic master curve (206 frequencies over 26 decades). With at most 8 terms the loss
    # modulus dips between the terms' peaks: measured rms ln-error 61 % overall (storage 35 %,
    # loss 80 %); over the 8 decades 1e-4..1e4 Hz it is 11 %. Bounds guard against regressions.
    path = shared_data("viscoelastic/pyvisco_freq_user_master.csv")
    report = fit_material_file(path, tmp_path / "m.toml", term_count=8)
    storage, loss = report.fit.component_rms_log_errors
    print(f"pyvisco frequency: rms ln-error {report.fit.rms_log_error:.4f} (storage {storage:.4f}, loss {loss:.4f})")
    assert report.kind is DataKind.FREQUENCY and report.fit.term_count == 8
    assert report.fit.rms_log_error < 0.7
    data = read_viscoelastic_csv(path)
    window = (data.abscissa >= 1e-4) & (data.abscissa <= 1e4)
    narrow = fit_frequency(data.abscissa[window], data.values[0][window], data.values[1][window], term_count=8)
    print(f"pyvisco frequency 1e-4..1e4 Hz: rms ln-error {narrow.rms_log_error:.4f}")
    assert narrow.rms_log_error < 0.15
