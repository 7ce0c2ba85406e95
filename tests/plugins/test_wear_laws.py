"""Wear laws (Archard, power law, frictional energy) and the capped wear-step helpers."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

import shoetrib.plugins.wear as wear
from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.plugins.wear import WearArchard, WearFrictionalEnergy, WearPowerLaw

MG_PER_KJ = 1e-9  # kg/J in one mg/kJ
from shoetrib.plugins.wear.base import WearLaw, volume_removed
from shoetrib.plugins.wear.stepping import DEPTH_CAP_M, location_mode_increment, slip_schedule, split_slip
from shoetrib.foundation.records import PluginKind

K_SHOE = 0.005e-9  # m^3/(N m): the middle of the measured shoe range 0.002-0.008 mm^3/(N m)


def hertz_field(node_count: int = 101):
    """Nodal pressure (Pa) and equal tributary areas (m^2) of a Hertz-like circular contact, radius 10 mm."""
    axis = np.linspace(-10e-3, 10e-3, node_count)
    x, y = np.meshgrid(axis, axis)
    r2 = (x**2 + y**2) / 10e-3**2
    pressure = 0.6e6 * np.sqrt(np.clip(1.0 - r2, 0.0, None))
    area = np.full(pressure.shape, (axis[1] - axis[0]) ** 2)
    return pressure.ravel(), area.ravel()


def area_fraction_for_half_the_wear(depth: np.ndarray) -> float:
    """Smallest fraction of the contact nodes (equal areas) that together carry 50 % of the worn volume."""
    worn = np.sort(depth[depth > 0.0])[::-1]
    return (np.searchsorted(np.cumsum(worn), 0.5 * worn.sum()) + 1) / worn.size


@pytest.fixture(scope="module")
def registry():
    # Registered in-test until the `wear` entry point is in pyproject.toml.
    return PluginRegistry(make_plugin_manager(load_entry_points=False, plugins=[wear]))


def test_wear_laws_register_and_build_from_their_defaults(registry):
    assert registry.names(PluginKind.WEAR_LAW) == ["archard", "frictional-energy", "power-law"]
    for name in registry.names(PluginKind.WEAR_LAW):
        record = registry.get(PluginKind.WEAR_LAW, name)
        law = record.factory(**{p.name: p.default * p.si_factor for p in record.parameters})
        assert isinstance(law, WearLaw)
        assert law.describe()["name"] == name


def test_archard_flat_punch_volume_is_k_f_s():
    # Uniform pressure F/A over a flat punch meshed with unequal tributary areas: V = k F s.
    rng = np.random.default_rng(3)
    area = rng.uniform(0.5, 1.5, 400)
    area *= 4e-4 / area.sum()  # 4 cm^2 punch
    force_n, slip_m = 40.0, 2.4 * 20.0  # the ch. 6 wear trial: 40 N at 2.4 m/s for 20 s
    law = WearArchard(k=K_SHOE)
    depth = law.wear_depth(np.full(area.size, force_n / 4e-4), slip_m)
    assert law.volume_removed(depth, area) == pytest.approx(K_SHOE * force_n * slip_m, rel=1e-9)


def test_archard_volume_is_k_f_s_for_any_pressure_field():
    pressure, area = hertz_field()
    force_n = float(np.sum(pressure * area))
    law = WearArchard(k=K_SHOE)
    assert law.volume_removed(law.wear_depth(pressure, 10.0), area) == pytest.approx(K_SHOE * force_n * 10.0, rel=1e-9)


def test_power_law_with_n_one_or_at_the_reference_pressure_is_archard():
    pressure, _ = hertz_field(21)
    archard = WearArchard(k=K_SHOE).wear_depth(pressure, 3.0)
    assert WearPowerLaw(k=K_SHOE, n=1.0, p_ref=0.2e6).wear_depth(pressure, 3.0) == pytest.approx(archard, rel=1e-12)
    for exponent in (0.5, 1.5, 3.0):
        law = WearPowerLaw(k=K_SHOE, n=exponent, p_ref=0.2e6)
        assert law.wear_depth(0.2e6, 3.0) == pytest.approx(K_SHOE * 0.2e6 * 3.0, rel=1e-12)


def test_power_law_above_one_concentrates_wear():
    pressure, _ = hertz_field()
    fractions = [area_fraction_for_half_the_wear(WearPowerLaw(k=K_SHOE, n=n, p_ref=0.2e6).wear_depth(pressure, 1.0))
                 for n in (1.0, 2.0, 3.0)]
    assert fractions[0] > fractions[1] > fractions[2]
    # For p = p0 sqrt(1 - r^2/a^2) and n = 1 half the volume lies within r^2/a^2 = 1 - 2^(-2/3): 37 %.
    assert fractions[0] == pytest.approx(1.0 - 2.0 ** (-2.0 / 3.0), abs=0.01)


def test_frictional_energy_wear_is_alpha_times_frictional_work():
    pressure, area = hertz_field(41)
    shear = 0.4 * pressure
    law = WearFrictionalEnergy.from_parameters(alpha=5.0 * MG_PER_KJ, density=1200.0)
    depth = law.wear_depth(pressure, 2.0, shear_stress_pa=-shear)  # the sign of the shear does not matter
    worn_mass_kg = 1200.0 * law.volume_removed(depth, area)
    frictional_work_j = float(np.sum(shear * 2.0 * area))
    assert worn_mass_kg == pytest.approx(5.0e-9 * frictional_work_j, rel=1e-12)
    # No contact, no frictional work.
    assert law.wear_depth([0.0, -1.0], 2.0, shear_stress_pa=[1e5, 1e5]).tolist() == [0.0, 0.0]


def _sheet_rows(path, sheet_name: str) -> list[dict[str, str]]:
    """Rows of one worksheet as {column letter: text}, read with the standard library only."""
    ns = {"m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main",
          "r": "http://schemas.openxmlformats.org/officeDocument/2006/relationships"}
    with zipfile.ZipFile(path) as book:
        strings = ["".join(t.text or "" for t in si.iter(f"{{{ns['m']}}}t"))
                   for si in ET.fromstring(book.read("xl/sharedStrings.xml")).findall("m:si", ns)]
        sheet = next(s for s in ET.fromstring(book.read("xl/workbook.xml")).iter(f"{{{ns['m']}}}sheet")
                     if s.get("name") == sheet_name)
        rels = ET.fromstring(book.read("xl/_rels/workbook.xml.rels"))
        target = next(r.get("Target") for r in rels if r.get("Id") == sheet.get(f"{{{ns['r']}}}id"))
        root = ET.fromstring(book.read("xl/" + target.lstrip("/").removeprefix("xl/")))
    rows = []
    for row in root.iter(f"{{{ns['m']}}}row"):
        cells = {}
        for cell in row.findall("m:c", ns):
            value = cell.find("m:v", ns)
            if value is not None:
                text = strings[int(value.text)] if cell.get("t") == "s" else value.text
                cells[re.match(r"[A-Z]+", cell.get("r")).group()] = text
        rows.append(cells)
    return rows


def test_frictional_energy_law_against_tyre_abrasion_data(shared_data):
    path = shared_data("wear/rivm_TWP_emission_data_IDIADA_v01_andSIML.xlsx")
    rows = _sheet_rows(path, "Cenek et al. 1997")
    header = rows[0]
    columns = {text: letter for letter, text in header.items()}
    alpha_col = columns["abrasion coefficient (mg / KJ)"]
    density_col = columns["tyre wear density g /dm^3"]
    ct_col = columns["CT (dm^3 /MJ)"]
    tyres = [r for r in rows[1:] if alpha_col in r and density_col in r and ct_col in r]
    assert len(tyres) >= 10
    alphas = np.array([float(r[alpha_col]) for r in tyres])
    for row in tyres:
        law = WearFrictionalEnergy.from_parameters(alpha=float(row[alpha_col]) * MG_PER_KJ, density=float(row[density_col]))
        # CT in dm^3/MJ is 1e-9 m^3/J: the law's alpha / rho must give the tabulated volume per energy.
        assert law.volume_per_energy_m3_j == pytest.approx(float(row[ct_col]) * 1e-9, rel=1e-6)
    # The default abrasion coefficient lies inside the measured tyre range (1.8-11 mg/kJ).
    default = wear.frictional_energy.ALPHA.default
    assert alphas.min() <= default <= alphas.max()
    assert 1.5 < alphas.min() and alphas.max() < 12.0


def test_location_mode_caps_the_largest_nodal_wear_whatever_k():
    pressure, _ = hertz_field(31)
    increments = [location_mode_increment(WearArchard(k=k), pressure) for k in (0.002e-9, 0.008e-9)]
    for increment in increments:
        assert increment.depth_m.max() == pytest.approx(DEPTH_CAP_M, rel=1e-12)
    # Where the outsole wears does not depend on k in location mode; only the implied slip does.
    assert increments[0].depth_m == pytest.approx(increments[1].depth_m, rel=1e-12)
    assert increments[0].slip_m == pytest.approx(4.0 * increments[1].slip_m, rel=1e-12)
    energy = location_mode_increment(WearFrictionalEnergy.from_parameters(alpha=5.0 * MG_PER_KJ, density=1200.0),
                                     pressure, cap_m=1e-4, shear_stress_pa=0.5 * pressure)
    assert energy.depth_m.max() == pytest.approx(1e-4, rel=1e-12)


def test_physical_mode_splits_slip_into_the_fewest_capped_steps():
    pressure, _ = hertz_field(31)
    law = WearPowerLaw(k=K_SHOE, n=1.5, p_ref=0.2e6)
    total = 5.0e4  # m
    steps = split_slip(law, pressure, total)
    assert steps.sum() == pytest.approx(total, rel=1e-12)
    assert np.all(steps == steps[0])
    assert law.wear_depth(pressure, steps[0]).max() <= DEPTH_CAP_M * (1.0 + 1e-12)
    assert law.wear_depth(pressure, total / (steps.size - 1)).max() > DEPTH_CAP_M
    assert split_slip(law, pressure, 1e-3).tolist() == [1e-3]


def test_bad_parameters_raise_parameter_errors_naming_the_key():
    with pytest.raises(ParameterError) as error:
        WearArchard.from_parameters(k=-0.001e-9)
    assert error.value.key == "k_mm3_nm" and error.value.value == pytest.approx(-0.001)
    with pytest.raises(ParameterError) as error:
        WearPowerLaw.from_parameters(k=K_SHOE, n=3.5, p_ref=0.2e6)
    assert error.value.key == "n" and "0.5 to 3" in error.value.valid
    with pytest.raises(ParameterError) as error:
        WearPowerLaw.from_parameters(k=K_SHOE, n=1.0, p_ref=0.0)
    assert error.value.key == "p_ref_mpa"
    with pytest.raises(ParameterError) as error:
        WearFrictionalEnergy.from_parameters(alpha=-1.0 * MG_PER_KJ, density=1200.0)
    assert error.value.key == "alpha_mg_kj"
    # Values on a bound survive the unit round trip.
    assert WearArchard.from_parameters(k=1.0 * 1e-9).k == pytest.approx(1e-9)


def test_bad_inputs_raise_input_errors():
    law = WearArchard(k=K_SHOE)
    with pytest.raises(InputError, match="slip_m"):
        law.wear_depth([1e5], -1.0)
    with pytest.raises(InputError, match="pressure_pa"):
        law.wear_depth([np.nan], 1.0)
    with pytest.raises(InputError, match="shear_stress_pa"):
        WearFrictionalEnergy.from_parameters(alpha=5.0 * MG_PER_KJ, density=1200.0).wear_depth([1e5], 1.0)
    with pytest.raises(InputError) as error:
        slip_schedule([10.0, 0.0, 5.0])
    assert error.value.key == "slip_schedule_m[1]"
    with pytest.raises(InputError, match="slip_m"):
        split_slip(law, [1e5], 0.0)
    with pytest.raises(InputError, match="no node wears"):
        location_mode_increment(law, np.zeros(5))
    with pytest.raises(InputError, match="depth_cap_m"):
        location_mode_increment(law, [1e5], cap_m=0.0)
    with pytest.raises(InputError, match="area_m2"):
        volume_removed(np.ones(3), np.ones(4))
