"""The names of ``[tool.kinematics]`` in a ``pyproject.toml``, and whether a file has one.

The pytest plugin asks :func:`has_arm_table` at the start of every test run of a repository
where the package is installed, arm or none, so this module imports the standard library
only; reading the table is :func:`arm_kinematics_gate.config.read_pyproject`.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

PYPROJECT = "pyproject.toml"
TABLE = "kinematics"
SPECS_KEY = "specs"


def has_arm_table(path: Path) -> bool:
    """Whether ``path`` may configure arms: it holds ``[tool.kinematics]`` or cannot be read.

    A file that exists but is not readable TOML counts, so that the full reader reports it.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return False
    except (OSError, UnicodeDecodeError):
        return True
    try:
        tool = tomllib.loads(text).get("tool", {})
    except tomllib.TOMLDecodeError:
        return True
    return not isinstance(tool, dict) or TABLE in tool
