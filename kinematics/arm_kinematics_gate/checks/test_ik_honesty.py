"""Solvers are honest: unreachable targets are never reported reached, errors are true ones."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.solvers import (
    FAST_SOLVERS,
    POSE_SOLVERS,
    SLOW_SOLVERS,
    suite_solver,
)
from arm_kinematics_gate.checks.strategies import joint_configs, positions_beyond, rotations
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.ik import SolverName, Target, make_solver
from arm_kinematics_gate.transforms import rotation_angle

# The reported errors are recomputed here with the hand FK, which agrees with MuJoCo's to
# FK_POSITION_M (and FK_ROTATION_RAD).


def check_unreachable(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """Draw a target beyond the workspace sphere and assert solver ``name`` owns up to it."""
    centre, radius = workspace
    position = data.draw(positions_beyond(centre, radius, (1e-3, 2.0)), label="position")
    rotation = data.draw(rotations(), label="rotation") if name in POSE_SOLVERS else None
    result = suite_solver(arm, name).solve(Target(position, rotation))
    gap = float(np.linalg.norm(position - centre)) - radius
    assert not result.converged
    assert result.position_error >= gap - FK_POSITION_M
    reached = arm.hand.forward(result.q)
    assert abs(result.position_error - np.linalg.norm(reached[:3, 3] - position)) <= FK_POSITION_M


@pytest.mark.parametrize("name", FAST_SOLVERS)
@check_settings()
@given(data=st.data())
def test_unreachable_targets_are_never_reported_reached(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """Beyond the workspace sphere: not converged, error >= distance to the sphere, and true."""
    check_unreachable(arm, workspace, name, data)


@pytest.mark.parametrize("name", SLOW_SOLVERS)
@check_settings(max_examples=budget(dev=5, ci=10, thorough=200))
@given(data=st.data())
def test_slow_solvers_never_report_an_unreachable_target_reached(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """ikpy clamps silently; judged by MuJoCo, its results are still never called converged."""
    check_unreachable(arm, workspace, name, data)


@check_settings()
@given(data=st.data())
def test_reported_errors_are_the_true_fk_errors(arm: Arm, data: st.DataObject) -> None:
    """Ours' position and orientation errors equal an independent hand-FK measurement."""
    q = data.draw(joint_configs(arm.spec), label="q")
    pose = arm.hand.forward(q)
    pose[:3, 3] += data.draw(st.floats(-0.05, 0.05), label="offset")  # maybe off the workspace
    # Restarts do not change how an error is reported; offset poses are often unreachable and
    # would spend the default 200 of them.
    result = make_solver(SolverName.OURS, arm, max_restarts=3).solve(pose)
    reached = arm.hand.forward(result.q)
    assert (
        abs(result.position_error - np.linalg.norm(reached[:3, 3] - pose[:3, 3])) <= FK_POSITION_M
    )
    assert result.orientation_error is not None
    assert (
        abs(result.orientation_error - rotation_angle(reached[:3, :3], pose[:3, :3]))
        <= FK_ROTATION_RAD
    )
