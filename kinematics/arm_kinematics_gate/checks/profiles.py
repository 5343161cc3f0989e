"""Hypothesis profiles of the checks, picked by ``HYPOTHESIS_PROFILE`` (default ``ci``).

``dev`` is fast (15 examples), ``ci`` extends hypothesis's built-in ``ci`` profile
(derandomised, no deadline, ``print_blob``) at 100 examples, ``thorough`` runs 2,000. The
plugin registers them under these names when an arm is configured; the shipped checks take
their settings from :func:`check_settings`, never from whatever profile is loaded globally,
so a host repository's own hypothesis settings neither change the checks nor are changed by
them.
"""

from __future__ import annotations

import os
from enum import StrEnum
from typing import Any

from hypothesis import HealthCheck, settings

from arm_kinematics_gate.errors import ParameterError, listed

# The environment variable that picks the profile (the same name the hypothesis docs use).
PROFILE_VARIABLE = "HYPOTHESIS_PROFILE"


class Profile(StrEnum):
    """Hypothesis profiles of the checks."""

    DEV = "dev"
    CI = "ci"
    THOROUGH = "thorough"


DEFAULT_PROFILE = Profile.CI


def profile_settings(profile: Profile) -> settings:
    """The settings of one profile (without registering anything)."""
    if profile is Profile.DEV:
        return settings(max_examples=15, deadline=None)
    if profile is Profile.CI:
        return settings(parent=settings.get_profile("ci"), max_examples=100, print_blob=True)
    return settings(
        max_examples=2000,
        deadline=None,
        print_blob=True,
        suppress_health_check=[HealthCheck.too_slow],
    )


def register_profiles() -> None:
    """Register ``dev``, ``ci`` and ``thorough`` with hypothesis (``ci`` replaces the built-in)."""
    for profile in Profile:
        settings.register_profile(profile.value, profile_settings(profile))


def active_profile() -> Profile:
    """The profile named by ``HYPOTHESIS_PROFILE``, or ``ci``.

    Raises:
        ParameterError: the variable names no profile of the checks.
    """
    name = os.environ.get(PROFILE_VARIABLE, DEFAULT_PROFILE.value)
    try:
        return Profile(name)
    except ValueError:
        valid = listed(p.value for p in Profile)
        raise ParameterError(PROFILE_VARIABLE, name, f"the profiles are {valid}") from None


def check_settings(**overrides: Any) -> settings:
    """Settings for one check: the active profile's, with ``overrides`` (e.g. max_examples)."""
    return settings(profile_settings(active_profile()), **overrides)


def budget(*, dev: int, ci: int, thorough: int) -> int:
    """A count for the active profile.

    Of a sweep's targets, or of a property's examples where its cost calls for fewer than the
    profile's own max_examples.
    """
    return {Profile.DEV: dev, Profile.CI: ci, Profile.THOROUGH: thorough}[active_profile()]
