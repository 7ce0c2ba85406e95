"""Output paths checked before any compute: a file we can create, in a folder we can write.

Each check raises InputError naming the path and what would have been accepted, so a study that
cannot store its results stops before its first run instead of after its last.
"""

from __future__ import annotations

import os
from pathlib import Path

from shoetrib.foundation.errors import InputError

_VALID_FILE = "a file path in a writable folder (not a folder, not below a file)"


def _nearest_existing(folder: Path) -> Path:
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def check_output_file(path: str | Path, *, key: str = "-o") -> Path:
    """The output file path if it can be created or replaced; else InputError. Creates nothing."""
    path = Path(path)
    if path.name in ("", ".", ".."):
        raise InputError("the output names no file", key=key, value=str(path), valid=_VALID_FILE)
    if "\x00" in str(path):
        raise InputError("the output path contains a NUL character", key=key, value=str(path), valid=_VALID_FILE)
    if path.is_dir():
        raise InputError("the output is a folder", file=str(path), key=key, valid=_VALID_FILE)
    if path.exists() and not path.is_file():
        raise InputError("the output is not a regular file", file=str(path), key=key, valid=_VALID_FILE)
    _check_folder_writable(path.parent, path, key)
    return path


def check_output_folder(folder: str | Path, *, key: str = "-o") -> Path:
    """A folder to write into (existing or to be created) if writable; else InputError. Creates nothing."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise InputError("the output folder is a file", file=str(folder), key=key,
                         valid="a folder path (existing or new) in a writable folder")
    _check_folder_writable(folder, folder, key)
    return folder


def _check_folder_writable(folder: Path, path: Path, key: str) -> None:
    existing = _nearest_existing(folder)
    if not existing.is_dir():
        raise InputError(f"{existing} is a file, so no folder can be made there", file=str(path), key=key,
                         valid=_VALID_FILE)
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"folder {existing} is not writable", file=str(path), key=key, valid=_VALID_FILE)


def make_parent_folders(path: Path) -> list[Path]:
    """Create the missing folders above `path`; returns them (outermost first) so a refusal can remove them."""
    missing = []
    folder = path.parent
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"cannot create the output folder: {error.strerror}", file=str(path),
                         valid=_VALID_FILE) from None
    return list(reversed(missing))


def remove_folders(created: list[Path]) -> None:
    """Remove folders `make_parent_folders` created, innermost first, where they are still empty."""
    for folder in reversed(created):
        try:
            folder.rmdir()
        except OSError:
            return
