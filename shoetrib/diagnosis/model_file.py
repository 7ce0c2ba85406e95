"""Model files of the diagnosis: read one (TOML path or dict), add a fitted mechanism, write it back as TOML.

A model file has a `[model]` table whose `kind` picks the `ConditionModel` implementation, that
implementation's own tables, and a `[[mechanisms]]` array of registered friction mechanisms (by
`name`, parameters in config units) that belong to the baseline.
"""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

from shoetrib.diagnosis.model import MECHANISM_SELECTOR, TabulatedShoeModel
from shoetrib.foundation.errors import InputError


def _multiscale_model(document: dict[str, Any], registry, **options):
    # Imported on use: the multiscale model pulls in the orchestrator, which a tabulated diagnosis never needs.
    from shoetrib.diagnosis.multiscale_model import MultiscaleShoeModel

    return MultiscaleShoeModel(document, registry, **options)


MODEL_KINDS = {"tabulated": TabulatedShoeModel, "multiscale": _multiscale_model}
"""Model implementations by `[model].kind`; each is built as
`cls(document, registry, file=, base_dir=, cache_dir=, device=)`. Kept here, with the loader that
picks one, so that `model` (the protocol and the tabulated kind) imports no model kind built on it."""


def read_model_document(source: str | Path | dict[str, Any]) -> tuple[dict[str, Any], str, Path]:
    """The model document, the name of where it came from, and the folder relative paths start in."""
    if isinstance(source, dict):
        return copy.deepcopy(source), "<model>", Path(".")
    path = Path(source)
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle), str(path), path.parent
    except FileNotFoundError:
        raise InputError("model file not found", file=str(path)) from None
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"not valid TOML: {error}", file=str(path)) from None


def model_header(document: dict[str, Any], file: str) -> dict[str, Any]:
    """The checked `[model]` table (kind, name, description) of a model document."""
    from shoetrib.inputs.config import resolve_table
    from shoetrib.diagnosis.model import MODEL_TABLE

    header = document.get("model")
    if not isinstance(header, dict):
        raise InputError("missing table", file=file, key="model", valid="[model] with kind and name")
    if header.get("kind") not in MODEL_KINDS:
        raise InputError("unknown model kind", file=file, key="model.kind", value=header.get("kind"),
                         valid=", ".join(sorted(MODEL_KINDS)))
    try:
        return resolve_table(MODEL_TABLE, header, "model")
    except InputError as error:
        raise error.located(file=file) from None


def model_name(source: str | Path | dict[str, Any]) -> str:
    """The `[model].name` of a model file, checked; results are named after it."""
    document, file, _ = read_model_document(source)
    return model_header(document, file)["name"]


def load_condition_model(source: str | Path | dict[str, Any], registry, *, cache_dir: Path | None = None,
                         device: str = "cpu"):
    """Read and validate a model file completely; returns its `ConditionModel`.

    `cache_dir` is where a model that runs simulations keeps them for reuse (the diagnosis passes the
    results folder's `cache/`, as a study does) and `device` the Warp device they run on; a model that
    runs none ignores both.
    """
    document, file, base_dir = read_model_document(source)
    kind = model_header(document, file)["kind"]
    return MODEL_KINDS[kind](document, registry, file=file, base_dir=base_dir, cache_dir=cache_dir,
                             device=device)


def augmented_document(document: dict[str, Any], mechanism: str, values: dict[str, Any]) -> dict[str, Any]:
    """A copy of `document` with a `[[mechanisms]]` entry for `mechanism` (config keys, config units)."""
    augmented = copy.deepcopy(document)
    entries = augmented.setdefault("mechanisms", [])
    if any(entry.get(MECHANISM_SELECTOR) == mechanism for entry in entries):
        raise ValueError(f"mechanism {mechanism!r} is in the model already")
    entries.append({MECHANISM_SELECTOR: mechanism, **values})
    return augmented


def write_model_document(path: str | Path, document: dict[str, Any], *, header: str = "") -> Path:
    """Write `document` as TOML (tables, arrays of tables, scalars and lists of scalars)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    comment = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    path.write_text(comment + toml_text(document), encoding="utf-8")
    return path


def toml_text(document: dict[str, Any]) -> str:
    """TOML for a document of nested tables; enough for model files, not a general serialiser."""
    lines: list[str] = []
    scalars = {k: v for k, v in document.items() if not _is_table(v) and not _is_table_array(v)}
    for key, value in scalars.items():
        lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in document.items():
        if _is_table(value):
            _table(lines, [key], value)
        elif _is_table_array(value):
            for entry in value:
                lines.append("")
                lines.append(f"[[{_key(key)}]]")
                _body(lines, [key], entry, array=True)
    return "\n".join(lines).lstrip("\n") + "\n"


def _table(lines: list[str], path: list[str], table: dict[str, Any]) -> None:
    lines.append("")
    lines.append(f"[{'.'.join(_key(p) for p in path)}]")
    _body(lines, path, table)


def _body(lines: list[str], path: list[str], table: dict[str, Any], *, array: bool = False) -> None:
    for key, value in table.items():
        if not _is_table(value) and not _is_table_array(value):
            lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in table.items():
        if _is_table(value):
            _table(lines, [*path, key], value)
        elif _is_table_array(value):
            raise ValueError(f"nested arrays of tables are not written: {'.'.join([*path, key])}")


def _is_table(value: Any) -> bool:
    return isinstance(value, dict)


def _is_table_array(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _key(key: str) -> str:
    bare = key.replace("_", "").replace("-", "").isalnum() and key.isascii()
    return key if bare else _string(key)


def _string(text: str) -> str:
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    return f'"{escaped}"'


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")
