"""Every solver's answer stays inside the joint ranges, whatever the target."""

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
    assert_within_limits,
    suite_solver,
)
from arm_kinematics_gate.checks.strategies import joint_configs, positions_beyond, rotations
from arm_kinematics_gate.ik import SolverName, Target, default_seed


def any_target(arm: Arm, workspace: tuple[np.ndarray, float]) -> st.SearchStrategy[np.ndarray]:
    """Reachable points, points near the workspace's edge, far outside it, and on the J1 axis."""
    centre, radius = workspace
    _, axes = arm.mujoco.joint_axes(default_seed(arm.spec))
    return st.one_of(
        joint_configs(arm.spec).map(lambda q: arm.mujoco.position(q)),
        positions_beyond(centre, radius, (-0.05, 0.05)),
        positions_beyond(centre, radius, (0.5, 5.0)),
        st.floats(-1.5 * radius, 1.5 * radius).map(lambda t: centre + t * axes[0]),
    )


def check_bounds(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """Draw any target, solve it with solver ``name`` and assert q is inside the ranges."""
    position = data.draw(any_target(arm, workspace), label="position")
    rotation = data.draw(rotations(), label="rotation") if name in POSE_SOLVERS else None
    result = suite_solver(arm, name).solve(Target(position, rotation))
    assert_within_limits(arm, result.q)
    assert result.within_bounds


@pytest.mark.parametrize("name", FAST_SOLVERS)
# Unreachable targets near the edge cost ours its 200 restarts (~0.15 s): fewer examples in ci.
@check_settings(max_examples=budget(dev=10, ci=50, thorough=1000))
@given(data=st.data())
def test_fast_solvers_stay_inside_the_limits_for_any_target(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """MuJoCo-Jacobian DLS and ours stay inside the ranges: reachable, edge, far, on-axis."""
    check_bounds(arm, workspace, name, data)


@pytest.mark.parametrize("name", SLOW_SOLVERS)
@check_settings(max_examples=budget(dev=5, ci=10, thorough=200))
@given(data=st.data())
def test_slow_solvers_stay_inside_the_limits_for_any_target(
    arm: Arm, workspace: tuple[np.ndarray, float], name: SolverName, data: st.DataObject
) -> None:
    """ikpy's solvers and the numeric DLS (fewer examples: 2-25 ms a solve) stay inside too."""
    check_bounds(arm, workspace, name, data)
