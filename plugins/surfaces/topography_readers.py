"""Readers of measured topography files into one Topography record with heights and positions in m.

Formats: the Bruker Dektak CSV export (non-uniform line scan), the "matrix" text export with a
`pixel size` / `height conversion factor (-> m)` header, the Gwyddion text export (`# Width:` ...)
and ISO 25178-72 X3P (a zip of main.xml and bindata/data.bin). `read_topography` picks the reader
from the file's first bytes. Maps keep the file's row order: row j holds y = j * dy, and rows run
along x. A unit override replaces the unit the file states for its stored numbers.
"""

from __future__ import annotations

import hashlib
import re
import xml.etree.ElementTree as ElementTree
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shoetrib.api import InputError

LENGTH_UNITS_M = {
    "m": 1.0, "meter": 1.0, "metre": 1.0,
    "mm": 1e-3, "millimeter": 1e-3, "millimetre": 1e-3,
    "um": 1e-6, "\u00b5m": 1e-6, "\u03bcm": 1e-6, "micrometer": 1e-6, "micrometre": 1e-6, "micron": 1e-6,
    "nm": 1e-9, "nanometer": 1e-9, "nanometre": 1e-9,
    "a": 1e-10, "\u00e5": 1e-10, "angstrom": 1e-10,
    "pm": 1e-12,
}
FORMATS = "Dektak CSV, matrix text (h=/w=/pixel size=), Gwyddion text (# Width:), ISO 25178-72 X3P"


@dataclass(frozen=True, eq=False)
class Topography:
    """Heights read from a file, in m, with their lateral sampling in m."""

    heights_m: np.ndarray  # m, shape (n,) for a line scan or (ny, nx) for a map; NaN where invalid
    spacing_m: tuple[float, ...] | None  # m, (dx,) or (dx, dy) on a uniform grid; None if x_m is given
    x_m: np.ndarray | None  # m, shape (n,), positions of a non-uniform line scan
    source: Path
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def is_areal(self) -> bool:
        return self.heights_m.ndim == 2

    @property
    def is_uniform(self) -> bool:
        return self.x_m is None

    @property
    def size_m(self) -> tuple[float, ...]:
        """Physical size (m): n dx per axis on a uniform grid, x[-1] - x[0] for a non-uniform scan."""
        if self.x_m is not None:
            return (float(self.x_m[-1] - self.x_m[0]),)
        counts = self.heights_m.shape[::-1]  # (nx,) or (nx, ny)
        return tuple(float(count * spacing) for count, spacing in zip(counts, self.spacing_m))


def length_unit_m(symbol: str, *, file: Path, key: str, line: int | None = None) -> float:
    """Metres per unit `symbol` (m, mm, um, um as micro sign, nm, ...); an InputError if unknown."""
    factor = LENGTH_UNITS_M.get(symbol.strip().lower())
    if factor is None:
        raise InputError("not a length unit", file=str(file), key=key, value=symbol, line=line,
                         valid=", ".join(sorted({"m", "mm", "um", "nm", "pm", "A"})))
    return factor


def _text_lines(path: Path) -> list[str]:
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")  # instrument exports write the micro sign as one latin-1 byte
    return text.splitlines()


def _numbers(line: str, *, file: Path, line_number: int, separator: str | None = None) -> np.ndarray:
    try:
        return np.array([float(token) for token in line.split(separator) if token.strip()], dtype=np.float64)
    except ValueError:
        raise InputError("expected numbers only", file=str(file), line=line_number,
                         value=line[:60]) from None


def read_topography(path: str | Path, *, lateral_unit: str | None = None,
                    height_unit: str | None = None) -> Topography:
    """Read any supported topography file, choosing the reader from its content."""
    path = Path(path)
    if not path.is_file():
        raise InputError("topography file not found", file=str(path), valid=FORMATS)
    with open(path, "rb") as handle:
        head = handle.read(4096)
    if head.startswith(b"PK"):
        return read_x3p(path, lateral_unit=lateral_unit, height_unit=height_unit)
    first = head.lstrip().split(b"\n", 1)[0].strip()
    if re.match(rb"^[hw]\s*=", first):
        return read_matrix_text(path, lateral_unit=lateral_unit, height_unit=height_unit)
    if first.startswith(b"#"):
        return read_gwyddion_text(path, lateral_unit=lateral_unit, height_unit=height_unit)
    if b"Scan Data" in head or re.search(rb"^Lateral", head, re.MULTILINE):
        return read_dektak_csv(path, lateral_unit=lateral_unit, height_unit=height_unit)
    raise InputError("unknown topography file format", file=str(path), line=1, valid=FORMATS)


def read_dektak_csv(path: str | Path, *, lateral_unit: str | None = None,
                    height_unit: str | None = None) -> Topography:
    """A Bruker Dektak CSV export: a header block, then `Lateral <unit>,<Raw|...> <unit>` columns."""
    path = Path(path)
    lines = _text_lines(path)
    header_index = next((index for index, line in enumerate(lines) if line.lower().startswith("lateral")), None)
    if header_index is None:
        raise InputError("no 'Lateral ...' column header", file=str(path), line=len(lines))
    header = {}
    for line in lines[:header_index]:
        fields = line.split(",", 1)
        if len(fields) == 2 and fields[0].strip():
            header.setdefault(fields[0].strip(), fields[1].strip())
    columns = [name.strip() for name in lines[header_index].split(",") if name.strip()]
    if len(columns) < 2:
        raise InputError("expected two columns, lateral position and height", file=str(path),
                         line=header_index + 1, value=lines[header_index])
    line_number = header_index + 1
    lateral_factor = length_unit_m(lateral_unit or columns[0].split()[-1], file=path, key=columns[0],
                                   line=line_number)
    height_factor = length_unit_m(height_unit or columns[1].split()[-1], file=path, key=columns[1],
                                  line=line_number)
    samples = []
    for index in range(header_index + 1, len(lines)):
        if not lines[index].strip():
            continue
        values = _numbers(lines[index], file=path, line_number=index + 1, separator=",")
        if values.size < 2:
            raise InputError("expected a position and a height", file=str(path), line=index + 1,
                             value=lines[index])
        samples.append((values[0], values[1], index + 1))
    if len(samples) < 2:
        raise InputError("fewer than two data rows", file=str(path), line=len(lines))
    x, z, line_numbers = (np.array(column) for column in zip(*samples))
    backwards = np.flatnonzero(np.diff(x) <= 0.0)
    if backwards.size:
        raise InputError("lateral positions must increase", file=str(path), line=int(line_numbers[backwards[0] + 1]),
                         value=float(x[backwards[0] + 1]))
    metadata: dict[str, Any] = {"format": "dektak-csv", "header": header, "columns": columns}
    radius = re.search(r"Radius:\s*([0-9.eE+-]+)\s*(\S+)", header.get("Stylus", ""))
    if radius and radius.group(2).lower() in LENGTH_UNITS_M:
        metadata["tip_radius_m"] = float(radius.group(1)) * LENGTH_UNITS_M[radius.group(2).lower()]
    return Topography(heights_m=z * height_factor, spacing_m=None, x_m=x * lateral_factor, source=path,
                      metadata=metadata)


def _matrix_header(lines: list[str], path: Path) -> tuple[dict[str, str], int]:
    header: dict[str, str] = {}
    for index, line in enumerate(lines):
        tokens = line.split()
        if not tokens:
            continue
        if "=" not in line:
            return header, index
        if all("=" in token for token in tokens):  # several pairs on one line: h=650 w=650
            pairs = [token.split("=", 1) for token in tokens]
        else:
            pairs = [line.split("=", 1)]
        header.update({key.strip().lower(): value.strip() for key, value in pairs})
    raise InputError("no height data after the header", file=str(path), line=len(lines))


def read_matrix_text(path: str | Path, *, lateral_unit: str | None = None,
                     height_unit: str | None = None) -> Topography:
    """The matrix text export: `h= w=`, `pixel size=<v> <unit>`, `height conversion factor (-> m)=`."""
    path = Path(path)
    lines = _text_lines(path)
    header, first_data = _matrix_header(lines, path)
    try:
        row_count, column_count = int(header["h"]), int(header["w"])
        pixel_value, *pixel_unit = header["pixel size"].split()
        pixel_size = float(pixel_value)
    except (KeyError, ValueError):
        raise InputError("the header (which ends here) needs h=<rows>, w=<columns> and pixel size=<value> <unit>",
                         file=str(path), line=first_data,
                         valid="e.g. 'h=650 w=650' and 'pixel size=3.7e-007 m'") from None
    lateral_factor = length_unit_m(lateral_unit or (pixel_unit[0] if pixel_unit else "m"), file=path,
                                   key="pixel size")
    if height_unit:
        height_factor = length_unit_m(height_unit, file=path, key="height unit")
    elif "height conversion factor (-> m)" in header:
        try:
            height_factor = float(header["height conversion factor (-> m)"])
        except ValueError:
            raise InputError("height conversion factor is not a number", file=str(path),
                             key="height conversion factor (-> m)") from None
    else:
        height_factor = length_unit_m(header.get("data unit", ""), file=path, key="data unit")
    rows = []
    for index in range(first_data, len(lines)):
        if not lines[index].strip():
            continue
        values = _numbers(lines[index], file=path, line_number=index + 1)
        if values.size != column_count:
            raise InputError(f"expected {column_count} heights in the row", file=str(path), line=index + 1,
                             value=int(values.size))
        rows.append(values)
    if len(rows) != row_count:
        raise InputError(f"expected {row_count} rows of heights", file=str(path), line=len(lines),
                         value=len(rows))
    spacing = pixel_size * lateral_factor
    return Topography(heights_m=np.array(rows) * height_factor, spacing_m=(spacing, spacing), x_m=None,
                      source=path, metadata={"format": "matrix-text", "header": header})


def read_gwyddion_text(path: str | Path, *, lateral_unit: str | None = None,
                       height_unit: str | None = None) -> Topography:
    """Gwyddion's text export: `# Width: <v> <unit>`, `# Height:`, `# Value units:`, then rows of heights."""
    path = Path(path)
    lines = _text_lines(path)
    header: dict[str, str] = {}
    rows = []
    for index, line in enumerate(lines):
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            header[key.strip().lower()] = value.strip()
        elif line.strip():
            rows.append((_numbers(line, file=path, line_number=index + 1), index + 1))
    if not rows:
        raise InputError("no height data", file=str(path), line=len(lines))
    column_count = rows[0][0].size
    for values, line_number in rows:
        if values.size != column_count:
            raise InputError(f"expected {column_count} heights in the row, as in the first", file=str(path),
                             line=line_number, value=int(values.size))
    sizes = []
    for key in ("width", "height"):
        try:
            value, unit = header[key].split()
            sizes.append(float(value) * length_unit_m(lateral_unit or unit, file=path, key=f"# {key}"))
        except (KeyError, ValueError):
            raise InputError(f"header needs '# {key.title()}: <value> <unit>'", file=str(path),
                             key=f"# {key}", value=header.get(key)) from None
    height_factor = length_unit_m(height_unit or header.get("value units", ""), file=path, key="# Value units")
    heights = np.array([values for values, _ in rows]) * height_factor
    spacing = (sizes[0] / heights.shape[1], sizes[1] / heights.shape[0])
    return Topography(heights_m=heights, spacing_m=spacing, x_m=None, source=path,
                      metadata={"format": "gwyddion-text", "header": header})


# Little-endian; I and L are signed as in the openGPS reference library (SurfaceTopography reads them unsigned).
_X3P_TYPES = {"I": "<i2", "L": "<i4", "F": "<f4", "D": "<f8"}


def _child(element: ElementTree.Element, path: str, *, file: Path, required: bool = True):
    """The element at a slash-separated path of local names (namespaces ignored)."""
    for name in path.split("/"):
        found = next((child for child in element if child.tag.rsplit("}", 1)[-1] == name), None)
        if found is None:
            if required:
                raise InputError("missing element in main.xml", file=str(file), key=path)
            return None
        element = found
    return element


def _x3p_float(element, path: str, *, file: Path, default: float | None = None) -> float:
    node = _child(element, path, file=file, required=default is None)
    if node is None:
        return default
    try:
        return float(node.text)
    except (TypeError, ValueError):
        raise InputError("not a number in main.xml", file=str(file), key=path, value=node.text) from None


def read_x3p(path: str | Path, *, lateral_unit: str | None = None, height_unit: str | None = None) -> Topography:
    """ISO 25178-72 X3P: increments from Record1/Axes, size from Record3, heights from the binary link."""
    path = Path(path)
    try:
        archive = zipfile.ZipFile(path)
    except zipfile.BadZipFile:
        raise InputError("not a zip archive, so not X3P", file=str(path)) from None
    with archive:
        try:
            root = ElementTree.fromstring(archive.read("main.xml"))
        except KeyError:
            raise InputError("X3P archive has no main.xml", file=str(path)) from None
        except ElementTree.ParseError as error:
            raise InputError(f"main.xml is not valid XML: {error}", file=f"{path}:main.xml",
                             line=error.position[0]) from None
        axes = _child(root, "Record1/Axes", file=path)
        for axis in ("CX", "CY"):
            if _child(axes, f"{axis}/AxisType", file=path).text.strip() != "I":
                raise InputError("only incremental lateral axes are supported (point clouds are not)",
                                 file=str(path), key=f"Record1/Axes/{axis}/AxisType", valid="I")
        lateral_factor = length_unit_m(lateral_unit, file=path, key="lateral unit") if lateral_unit else 1.0
        height_factor = length_unit_m(height_unit, file=path, key="height unit") if height_unit else 1.0
        dx = _x3p_float(axes, "CX/Increment", file=path) * lateral_factor
        dy = _x3p_float(axes, "CY/Increment", file=path) * lateral_factor
        z_type = _child(axes, "CZ/DataType", file=path).text.strip()
        if z_type not in _X3P_TYPES:
            raise InputError("unknown Z data type", file=str(path), key="Record1/Axes/CZ/DataType",
                             value=z_type, valid=", ".join(_X3P_TYPES))
        z_increment = _x3p_float(axes, "CZ/Increment", file=path, default=1.0)
        z_offset = _x3p_float(axes, "CZ/Offset", file=path, default=0.0)
        dimension = _child(root, "Record3/MatrixDimension", file=path)
        size_x, size_y, size_z = (int(_x3p_float(dimension, f"Size{axis}", file=path)) for axis in "XYZ")
        if size_z != 1:
            raise InputError("only single-layer X3P files are supported", file=str(path),
                             key="Record3/MatrixDimension/SizeZ", value=size_z, valid="1")
        link = _child(root, "Record3/DataLink", file=path, required=False)
        if link is not None:
            data_name = _child(link, "PointDataLink", file=path).text.strip()
            try:
                payload = archive.read(data_name)
            except KeyError:
                raise InputError("X3P archive lacks its point data", file=str(path), key=data_name) from None
            checksum = _child(link, "MD5ChecksumPointData", file=path, required=False)
            if checksum is not None and checksum.text and \
                    hashlib.md5(payload).hexdigest() != checksum.text.strip().lower():
                raise InputError("point data fail their MD5 checksum", file=str(path), key=data_name)
            raw = np.frombuffer(payload, dtype=_X3P_TYPES[z_type])
            valid_link = _child(link, "ValidPointsLink", file=path, required=False)
        else:
            data_list = _child(root, "Record3/DataList", file=path)
            raw = np.array([float(datum.text) if datum.text and datum.text.strip() else np.nan
                            for datum in data_list], dtype=np.float64)
            valid_link = None
        if raw.size != size_x * size_y:
            raise InputError(f"expected {size_x} x {size_y} points", file=str(path), key="Record3", value=raw.size)
        heights = (raw.astype(np.float64) * z_increment + z_offset) * height_factor
        if valid_link is not None and valid_link.text:  # a bit per point, least significant bit first
            try:
                packed = archive.read(valid_link.text.strip())
            except KeyError:
                raise InputError("X3P archive lacks its valid-points file", file=str(path),
                                 key=valid_link.text.strip()) from None
            bits = np.unpackbits(np.frombuffer(packed, dtype=np.uint8), bitorder="little")
            if bits.size < heights.size:
                raise InputError("valid-points file is too short", file=str(path), key=valid_link.text.strip())
            heights[bits[:heights.size] == 0] = np.nan
    metadata = {"format": "x3p", "feature_type": _child(root, "Record1/FeatureType", file=path).text,
                "origin_m": (_x3p_float(axes, "CX/Offset", file=path, default=0.0) * lateral_factor,
                             _x3p_float(axes, "CY/Offset", file=path, default=0.0) * lateral_factor)}
    instrument = _child(root, "Record2/Instrument", file=path, required=False)
    if instrument is not None:
        metadata["instrument"] = {child.tag.rsplit("}", 1)[-1]: (child.text or "").strip() for child in instrument}
    if size_y == 1:  # an X3P profile (feature type PRF)
        return Topography(heights_m=heights, spacing_m=(dx,), x_m=None, source=path, metadata=metadata)
    # ISO 5436-2 stores x fastest, so rows of the (ny, nx) array run along x.
    return Topography(heights_m=heights.reshape(size_y, size_x), spacing_m=(dx, dy), x_m=None, source=path,
                      metadata=metadata)
