"""This project's own pytest configuration (its users get the plugin, not this file).

The arm checks come from the package's plugin, which finds the CX4-A601C in ``pyproject.toml``
(``[tool.kinematics] specs``) exactly as a user's repository would configure an arm. Here this
project's own tests also load the hypothesis profile ``HYPOTHESIS_PROFILE`` names (``ci`` by
default); the shipped checks take theirs from
``arm_kinematics_gate.checks.profiles`` regardless.

When another repository runs the checks from this checkout (an editable install, or this
project's own pytester tests), pytest loads this file too, as an ancestor of
``kinematics/arm_kinematics_gate/checks``: it then does nothing.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from arm_kinematics_gate.checks.profiles import active_profile, register_profiles

ROOT = Path(__file__).resolve().parent


def pytest_configure(config: pytest.Config) -> None:
    if config.rootpath.resolve() != ROOT:
        return
    register_profiles()
    settings.load_profile(active_profile().value)
