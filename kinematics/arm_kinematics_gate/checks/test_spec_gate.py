"""The MJCF's kinematics equal the reviewed spec: the acceptance gate of the arm's repository."""

from __future__ import annotations

import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.gate import mismatch_report
from arm_kinematics_gate.model.spec_file import SpecFile


def test_mjcf_kinematics_match_the_reviewed_spec(arm: Arm, reviewed_spec_file: SpecFile) -> None:
    """Every frame, joint axis, range, tool and TCP offset of the MJCF equals the reviewed spec."""
    report = mismatch_report(
        reviewed_spec_file.spec, arm.spec, spec_path=reviewed_spec_file.path, mjcf=arm.mjcf
    )
    if report is not None:
        pytest.fail(report, pytrace=False)
