"""Topography readers and the measured surface, against the values SurfaceTopography publishes for its files.

The reference values are those of SurfaceTopography's own tests (see the shared SOURCES.md). They
are reproduced with these conventions of `statistics`: heights about their mean with no other
detrending; uniform data by sample sums; areal rms gradient from forward differences on the common
(ny - 1, nx - 1) grid without periodic wrap; the Dektak scan, whose spacing is not uniform,
integrated as a piecewise-linear curve in its file units (um for both axes, so the slope is
dimensionless and the height is 4.763596e-6 m). Sample sums would give 4.764233 um and 0.017341
for that scan, so the convention matters there.
"""

from __future__ import annotations

import functools
import hashlib
import json
import zipfile

import numpy as np
import pytest

from shoetrib.foundation.errors import InputError, ParameterError
from shoetrib.plugins.surfaces import statistics
from shoetrib.plugins.surfaces.measured import SurfaceMeasured, TilingWarning
from shoetrib.plugins.surfaces.topography_readers import read_topography

UM = 1e-6
TOPOGRAPHY = "topography/SurfaceTopography_{}"


@functools.lru_cache(maxsize=None)
def read_cached(path):
    return read_topography(path)


def uniform_statistics(topography) -> dict[str, float]:
    z = topography.heights_m
    dx, dy = topography.spacing_m
    return {"rms_height_area": statistics.rms_height_area(z), "rms_height_profile": statistics.rms_height_profile(z),
            "rms_gradient": statistics.rms_gradient(z, dx, dy)}


# (file, quantity, upstream value); quantities in m or dimensionless.
REFERENCES = [
    ("dektak-1.csv", "rms_height_profile", 4.763596e-6),
    ("dektak-1.csv", "rms_slope_profile", 0.015448),
    ("matrix-2.txt", "size_x", 0.0002404103),
    ("matrix-2.txt", "size_y", 0.0002404103),
    ("matrix-2.txt", "rms_height_area", 2.7722350e-07),
    ("matrix-2.txt", "rms_gradient", 0.35152685),
    ("matrix-3.txt", "size_x", 10e-6),
    ("matrix-3.txt", "rms_height_area", 3.5222919e-08),
    ("matrix-3.txt", "rms_gradient", 0.19235602),
    ("matrix-4.txt", "size_x", 2.773965e-05),
    ("matrix-4.txt", "size_y", 1.1280791e-04),
    ("matrix-4.txt", "rms_height_area", 1.1745892e-07),
    ("matrix-4.txt", "rms_height_profile", 7.198047e-08),
    ("matrix-4.txt", "rms_gradient", 0.06776317),
    ("x3p-2.x3p", "size_x", 8.29767e-05),
    ("x3p-2.x3p", "size_y", 2.04478e-04),
    ("x3p-2.x3p", "rms_height_area", 7.7280333e-08),
    ("x3p-2.x3p", "rms_gradient", 0.06207007),
]


@pytest.mark.parametrize("file_name, quantity, reference", REFERENCES,
                         ids=[f"{name}-{quantity}" for name, quantity, _ in REFERENCES])
def test_reader_and_statistics_reproduce_the_upstream_values(shared_data, file_name, quantity, reference):
    topography = read_cached(shared_data(TOPOGRAPHY.format(file_name)))
    if topography.is_uniform:
        values = uniform_statistics(topography)
        values["size_x"], values["size_y"] = topography.size_m
    else:
        values = {"rms_height_profile": statistics.rms_height_profile(topography.heights_m, x_m=topography.x_m),
                  "rms_slope_profile": statistics.rms_slope_profile(topography.heights_m, x_m=topography.x_m)}
    # The upstream values carry 5 to 8 digits; the brief asks for 1e-4 and all agree to 1.3e-6.
    assert values[quantity] == pytest.approx(reference, rel=1e-5)


@pytest.mark.parametrize("file_name, shape", [("matrix-2.txt", (650, 650)), ("matrix-3.txt", (256, 256)),
                                              ("matrix-4.txt", (305, 75)), ("x3p-2.x3p", (650, 650))])
def test_maps_are_read_as_rows_along_x(shared_data, file_name, shape):
    topography = read_cached(shared_data(TOPOGRAPHY.format(file_name)))
    assert topography.is_areal and topography.heights_m.shape == shape
    assert topography.heights_m.dtype == np.float64


def test_dektak_scan_is_non_uniform_with_its_tip_radius(shared_data):
    topography = read_cached(shared_data(TOPOGRAPHY.format("dektak-1.csv")))
    assert not topography.is_uniform and topography.heights_m.shape == (9600,)
    assert set(np.round(np.diff(topography.x_m) / UM, 6)) == {0.1, 0.2}
    assert topography.metadata["tip_radius_m"] == pytest.approx(2.5e-6)
    assert topography.size_m[0] == pytest.approx(1499.8 * UM)


def test_unit_override_replaces_the_file_unit(shared_data):
    path = shared_data(TOPOGRAPHY.format("dektak-1.csv"))
    in_mm = read_topography(path, lateral_unit="mm", height_unit="nm")
    as_filed = read_cached(path)
    np.testing.assert_allclose(in_mm.x_m, as_filed.x_m * 1e3)
    np.testing.assert_allclose(in_mm.heights_m, as_filed.heights_m * 1e-3)


# -- malformed and synthetic files -----------------------------------------------------------------

MATRIX_HEADER = "h=2 w=3\npixel size=1e-006 m\ndata unit=rad\nheight conversion factor (-> m)=2e-9\n"


@pytest.mark.parametrize("text, line", [
    (MATRIX_HEADER + "1 2 3\n4 x 6\n", 6),
    (MATRIX_HEADER + "1 2 3\n4 5\n", 6),
    (MATRIX_HEADER + "1 2 3\n", 5),
    ("h=2 w=3\ndata unit=rad\n1 2 3\n4 5 6\n", 2),  # the header, which ends on line 2, lacks the pixel size
    ("Scan Data\nLateral um,Raw Micrometer,\n0.0,1.0,,\n0.1,oops,,\n", 4),
    ("Scan Data\nLateral um,Raw Micrometer,\n0.0,1.0,,\n0.2,1.0,,\n0.1,1.0,,\n", 5),
    ("# Width: 1.0 um\n# Height: 1.0 um\n# Value units: m\n1\t2\n3\n", 5),
    ("nothing that looks like a topography\n", 1),
])
def test_malformed_text_files_name_the_file_and_line(tmp_path, text, line):
    path = tmp_path / "broken.txt"
    path.write_text(text)
    with pytest.raises(InputError) as raised:
        read_topography(path)
    assert raised.value.file == str(path) and raised.value.line == line
    assert f"broken.txt:{line}" in str(raised.value)


def test_matrix_text_header_gives_spacing_and_height_factor(tmp_path):
    path = tmp_path / "small.txt"
    path.write_text(MATRIX_HEADER + "1 2 3\n4 5 6\n")
    topography = read_topography(path)
    np.testing.assert_allclose(topography.heights_m, 2e-9 * np.array([[1, 2, 3], [4, 5, 6]]))
    assert topography.spacing_m == (1e-6, 1e-6) and topography.size_m == (3e-6, 2e-6)


def write_x3p(path, raw: np.ndarray, *, data_type="I", z_increment=None, z_offset=None, checksum=None,
              main_xml=None, valid=None):
    """A minimal ISO 5436-2 container: integer or float heights, x fastest."""
    size_y, size_x = raw.shape if raw.ndim == 2 else (1, raw.size)
    payload = np.ascontiguousarray(raw, dtype={"I": "<i2", "L": "<i4", "F": "<f4", "D": "<f8"}[data_type]).tobytes()
    z_scale = "" if z_increment is None else f"<Increment>{z_increment}</Increment><Offset>{z_offset}</Offset>"
    xml = main_xml or f"""<?xml version="1.0" encoding="UTF-8"?>
<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2">
  <Record1><Revision>ISO5436 - 2000</Revision><FeatureType>SUR</FeatureType><Axes>
    <CX><AxisType>I</AxisType><DataType>D</DataType><Increment>2e-7</Increment><Offset>0</Offset></CX>
    <CY><AxisType>I</AxisType><DataType>D</DataType><Increment>5e-7</Increment><Offset>0</Offset></CY>
    <CZ><AxisType>A</AxisType><DataType>{data_type}</DataType>{z_scale}</CZ></Axes></Record1>
  <Record3><MatrixDimension><SizeX>{size_x}</SizeX><SizeY>{size_y}</SizeY><SizeZ>1</SizeZ></MatrixDimension>
    <DataLink><PointDataLink>bindata/data.bin</PointDataLink>
      <MD5ChecksumPointData>{checksum or hashlib.md5(payload).hexdigest().upper()}</MD5ChecksumPointData>
      {"" if valid is None else "<ValidPointsLink>bindata/valid.bin</ValidPointsLink>"}
    </DataLink></Record3>
</p:ISO5436_2>"""
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("main.xml", xml)
        archive.writestr("bindata/data.bin", payload)
        if valid is not None:
            archive.writestr("bindata/valid.bin", np.packbits(valid.ravel(), bitorder="little").tobytes())


def test_x3p_integer_heights_use_the_z_increment_and_offset(tmp_path):
    raw = np.arange(12, dtype=np.int16).reshape(3, 4) - 5
    path = tmp_path / "scaled.x3p"
    write_x3p(path, raw, data_type="I", z_increment=1e-9, z_offset=3e-8)
    topography = read_topography(path)
    np.testing.assert_allclose(topography.heights_m, raw * 1e-9 + 3e-8)
    assert topography.spacing_m == (2e-7, 5e-7) and topography.size_m == pytest.approx((8e-7, 1.5e-6))


def test_x3p_valid_points_mark_missing_heights(tmp_path):
    raw = np.arange(12, dtype=np.int32).reshape(3, 4)
    valid = np.ones((3, 4), dtype=bool)
    valid[1, 2] = valid[2, 0] = False
    path = tmp_path / "holes.x3p"
    write_x3p(path, raw, data_type="L", z_increment=1e-9, z_offset=0.0, valid=valid)
    heights = read_topography(path).heights_m
    np.testing.assert_array_equal(np.isnan(heights), ~valid)
    with pytest.raises(InputError, match="missing or invalid"):
        SurfaceMeasured(path)


def test_x3p_profile_reads_as_a_line(tmp_path):
    path = tmp_path / "line.x3p"
    write_x3p(path, np.array([[1.0, 2.0, 4.0]]) * 1e-7, data_type="D")
    topography = read_topography(path)
    assert topography.heights_m.shape == (3,) and topography.spacing_m == (2e-7,)


@pytest.mark.parametrize("damage, message", [("checksum", "MD5"), ("xml", "not valid XML"),
                                             ("no-main", "no main.xml"), ("not-zip", "not a zip")])
def test_damaged_x3p_files_raise_input_errors(tmp_path, damage, message):
    path = tmp_path / "damaged.x3p"
    raw = np.zeros((2, 2))
    if damage == "checksum":
        write_x3p(path, raw, data_type="D", checksum="0" * 32)
    elif damage == "xml":
        write_x3p(path, raw, data_type="D", main_xml="<p:ISO5436_2>\n<Record1>\n</p:ISO5436_2>")
    elif damage == "no-main":
        with zipfile.ZipFile(path, "w") as archive:
            archive.writestr("bindata/data.bin", b"")
    else:
        path.write_bytes(b"PK\x03\x04 truncated")
    with pytest.raises(InputError, match=message) as raised:
        read_topography(path)
    assert "damaged.x3p" in str(raised.value)


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_topography(tmp_path / "absent.csv")


# -- the measured surface --------------------------------------------------------------------------

def test_measured_profile_resamples_the_detrended_scan(shared_data):
    path = shared_data(TOPOGRAPHY.format("dektak-1.csv"))
    surface = SurfaceMeasured(path, detrend="plane")
    x, z = surface.profile(1000.0 * UM, 0.5 * UM)
    assert x[-1] == pytest.approx(1000.0 * UM)
    topography = read_cached(path)
    raw = np.interp(x, topography.x_m, topography.heights_m)
    tilt = np.polyfit(x, raw - z, 1)  # what detrending removed is a straight line
    np.testing.assert_allclose(raw - z, np.polyval(tilt, x), rtol=0, atol=1e-12)
    assert abs(np.polyfit(surface.topography.x_m, surface.heights_m, 1)[0]) < 1e-12
    assert surface.period_m == pytest.approx(9600 * 1499.8 * UM / 9599)
    summary = json.loads(json.dumps(surface.describe()))
    assert summary["tiled"] is False and summary["parameters"]["detrend"]["value"] == "plane"


def test_measured_surface_tiles_with_a_warning(shared_data):
    surface = SurfaceMeasured(shared_data(TOPOGRAPHY.format("dektak-1.csv")))
    with pytest.warns(TilingWarning, match="tiled"):
        x, z = surface.profile(2.0 * surface.period_m, 1.0 * UM)
    period_samples = round(surface.period_m / (x[1] - x[0]))
    np.testing.assert_allclose(z[period_samples:2 * period_samples], z[:period_samples], rtol=0, atol=1e-12)
    assert surface.describe()["tiled"] is True


def test_measured_map_on_its_own_grid_returns_its_samples(shared_data):
    surface = SurfaceMeasured(shared_data(TOPOGRAPHY.format("matrix-4.txt")))
    dx, dy = surface.topography.spacing_m
    ny, nx = surface.heights_m.shape
    x, y, z = surface.height_map((nx - 1) * dx, (ny - 1) * dy, dx)
    assert z.shape == (ny, nx)
    np.testing.assert_allclose(z, surface.heights_m, rtol=0, atol=1e-15)
    assert abs(surface.heights_m.mean()) < 1e-20
    summary = surface.describe()
    assert summary["rms_height_m"] == pytest.approx(1.1745892e-07, rel=1e-5)  # mean removal keeps Sq
    np.testing.assert_allclose(surface.profile((nx - 1) * dx, dx)[1], surface.heights_m[0], rtol=0, atol=1e-15)


def test_measured_record_factory_takes_the_path_and_checks_its_choices(shared_data):
    from shoetrib.plugins.surfaces.measured import MEASURED

    path = str(shared_data(TOPOGRAPHY.format("x3p-2.x3p")))
    surface = MEASURED.factory(path=path, detrend="mean", lateral_unit="", height_unit="", profile_y=0.0)
    assert surface.describe()["format"] == "x3p"
    with pytest.raises(ParameterError) as raised:
        MEASURED.factory(path=path, detrend="quadratic")
    assert raised.value.key == "detrend"
    with pytest.raises(ParameterError) as raised:
        MEASURED.factory(path=path, height_unit="furlong")
    assert raised.value.key == "height_unit"
