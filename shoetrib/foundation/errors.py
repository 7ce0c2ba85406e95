"""User-facing errors: bad input names the file, key, value and valid range and exits with code 2."""

from __future__ import annotations

from typing import Any

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2


class ShoetribError(Exception):
    """Base class of the errors shoetrib reports to users without a traceback."""

    exit_code = EXIT_INTERNAL


class InputError(ShoetribError):
    """Bad input found before any compute: a config key, a data file row, a plugin parameter.

    `key` is the dotted config key (`material.shear_moduli_mpa`) or a column name, `valid` says
    what would have been accepted, and `file`/`line` locate it when known.
    """

    exit_code = EXIT_BAD_INPUT

    def __init__(self, message: str, *, file: str | None = None, key: str | None = None,
                 value: Any = None, valid: str | None = None, line: int | None = None):
        self.message = message
        self.file = file
        self.key = key
        self.value = value
        self.valid = valid
        self.line = line
        super().__init__(self.__str__())

    def located(self, *, file: str | None = None, prefix: str | None = None) -> "InputError":
        """The same error, placed in a file and under a table prefix (`material` + `g_mpa`)."""
        key = self.key
        if prefix and key:
            key = f"{prefix}.{key}"
        elif prefix:
            key = prefix
        return InputError(self.message, file=file or self.file, key=key, value=self.value,
                          valid=self.valid, line=self.line)

    def __str__(self) -> str:
        where = self.file or ""
        if self.line is not None:
            where += f":{self.line}"
        parts = [f"{where}: " if where else ""]
        if self.key:
            parts.append(f"{self.key}: ")
        parts.append(self.message)
        if self.value is not None:
            parts.append(f" (got {self.value!r})")
        if self.valid:
            parts.append(f"; valid: {self.valid}")
        return "".join(parts)


class ParameterError(InputError):
    """A plugin parameter out of its declared bounds or inconsistent with another parameter."""


class SimulationError(ShoetribError):
    """A run that cannot produce a valid result (went unstable, cannot reach the target load).

    The message names the cause and a remedy; nothing that looks like a valid result is written.
    """

    exit_code = EXIT_INTERNAL


def require_fields(owner: Any, checks: list[tuple[str, bool, str]], *, what: str) -> None:
    """Raise an InputError for the first failed (attribute, ok, valid range) check of an options object."""
    for key, ok, valid in checks:
        if not ok:
            raise InputError(f"{what} out of range", key=key, value=getattr(owner, key), valid=valid)
