"""IK results are accurate and honestly flagged: round trips and FK-sampled poses."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.solvers import (
    OURS_TOLERANCE,
    SUITE_TOLERANCE,
    assert_within_limits,
    target_for,
)
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.ik import SolverName, Target, make_solver
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.transforms import rotation_angle
from arm_kinematics_gate.verify.junit import RecordFigure


@pytest.mark.parametrize("kind", ["position", "pose"])
def test_round_trip_from_one_fixed_seed_always_succeeds_with_ours(
    arm: Arm, kind: Literal["position", "pose"], record_figure: RecordFigure
) -> None:
    """TRAC-IK style: q -> FK -> IK from the default seed succeeds for every sampled q."""
    count = budget(dev=50, ci=200, thorough=1000)
    solver = make_solver(SolverName.OURS, arm)
    failures, restarts = [], 0
    for q in uniform_configs(arm.spec, np.random.default_rng(2026), count):
        pose = arm.mujoco.forward(q)
        target = Target(pose[:3, 3], pose[:3, :3] if kind == "pose" else None)
        result = solver.solve(target)
        restarts += result.restarts
        if not (result.converged and result.position_error <= SUITE_TOLERANCE):
            failures.append(q)
    record_figure(f"round_trip_targets[{kind}]", count)
    record_figure(f"round_trip_success_rate[ours {kind}]", 1 - len(failures) / count)
    record_figure(f"round_trip_restarts[ours {kind}]", restarts)
    assert not failures, f"{len(failures)}/{count} round trips failed, e.g. q={failures[0]!r}"


@pytest.mark.parametrize("name", [SolverName.IKPY, SolverName.IKPY_POSE])
def test_ikpy_round_trip_rate_is_measured_and_its_flags_are_honest(
    arm: Arm, name: SolverName, record_figure: RecordFigure
) -> None:
    """ikpy's round-trip success is measured (not required); each converged flag is true."""
    count = budget(dev=10, ci=30, thorough=1000)
    solver = make_solver(name, arm)
    successes = 0
    for q in uniform_configs(arm.spec, np.random.default_rng(2027), count):
        pose = arm.mujoco.forward(q)
        result = solver.solve(target_for(name, pose[:3, 3], pose[:3, :3]))
        reached = float(np.linalg.norm(arm.hand.forward(result.q)[:3, 3] - pose[:3, 3]))
        # The flag must match an independent (hand FK) measurement of the error.
        assert result.converged == (
            reached <= SUITE_TOLERANCE
            and result.within_bounds
            and (result.orientation_error or 0.0) <= SUITE_TOLERANCE
        )
        successes += result.converged
    record_figure(f"round_trip_success_rate[{name}]", successes / count)
    record_figure(f"round_trip_targets[{name}]", count)


@check_settings()
@given(data=st.data())
def test_sampled_poses_are_reached_to_1e_9_by_ours(arm: Arm, data: st.DataObject) -> None:
    """For any FK-sampled pose, ours reaches it to <= 1e-9 m and <= 1e-9 rad."""
    q = data.draw(joint_configs(arm.spec), label="q")
    pose = arm.mujoco.forward(q)
    result = make_solver(SolverName.OURS, arm).solve(pose)
    reached = arm.mujoco.forward(result.q)
    assert np.linalg.norm(reached[:3, 3] - pose[:3, 3]) <= OURS_TOLERANCE
    assert rotation_angle(reached[:3, :3], pose[:3, :3]) <= OURS_TOLERANCE
    assert_within_limits(arm, result.q)
