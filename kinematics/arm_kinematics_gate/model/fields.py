"""Reading the fields of this package's TOML files (specs, task tables), naming file and field."""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from arm_kinematics_gate.errors import FileFormatError, listed


def is_number(value: object) -> bool:
    """Whether a TOML value is a finite number (bool is an int subclass: true is not one)."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class FieldReader:
    """Field access on one parsed TOML document; every refusal is ``error`` naming the field.

    Attributes:
        source: the file (or ``<string>``), named in every message.
        error: the file format's error type (a :class:`FileFormatError`).
    """

    source: str
    error: type[FileFormatError]

    def fail(self, where: str, problem: str) -> FileFormatError:
        """The error for ``problem`` at field ``where`` (raise it)."""
        return self.error(self.source, where, problem)

    def read(self, path: Path) -> str:
        """The text of the UTF-8 file ``path``."""
        try:
            return path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise self.fail("file", "no such file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise self.fail("file", f"cannot read ({exc})") from None

    def toml(self, text: str) -> dict[str, Any]:
        """The document ``text`` parsed."""
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise self.fail("file", f"not valid TOML ({exc})") from None

    def known(self, table: Any, keys: Iterable[str], where: str) -> None:
        """Refuse anything but a table whose keys are among ``keys``.

        A misspelt key would otherwise be dropped silently (a "rnage" makes a joint unlimited).
        """
        if not isinstance(table, Mapping):
            raise self.fail(where, f"expected a table, got {type(table).__name__}")
        unknown = sorted(set(table) - set(keys))
        if unknown:
            raise self.fail(
                where, f"unknown field(s) {', '.join(map(repr, unknown))}; valid: {listed(keys)}"
            )
