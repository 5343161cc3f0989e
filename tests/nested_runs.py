"""Nested pytest runs of the shipped checks, as a user's ``pytest`` would run them.

The runs are in process (no interpreter start) and top-level: the ``nested_pytester`` fixture
(tests/conftest.py) clears xdist's worker variables, so a run started from inside an xdist
worker is not taken for one of its workers.
"""

from __future__ import annotations

import pytest

from tests.arms import ROOT

CHECKS = ROOT / "kinematics" / "arm_kinematics_gate" / "checks"


def run_shipped_check(pytester: pytest.Pytester, module: str, *args: str) -> pytest.RunResult:
    """Run one module of the shipped checks with this repository as rootdir.

    Args:
        pytester: a ``nested_pytester``.
        module: the check module's file name, e.g. ``"test_readers.py"``.
        *args: more pytest arguments (``--mjcf``, ``--spec``, ``-k``, ...).
    """
    return pytester.runpytest_inprocess(
        str(CHECKS / module), "-q", "-p", "no:cacheprovider", "--rootdir", str(ROOT), *args
    )
