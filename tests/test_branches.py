"""Analytic branches on paths: a wrist flip is a switch, a wrist swing is not; holding one."""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.tolerances import assert_poses_agree
from arm_kinematics_gate.ik import AnalyticSolver, IKResult, Target
from arm_kinematics_gate.model.task import load_task
from arm_kinematics_gate.trajectory import cures
from arm_kinematics_gate.trajectory.branches import StepKind, hold_branch, label_branches
from arm_kinematics_gate.trajectory.path import joint_jumps
from tests.arms import CX4_TASK
from tests.chapter_figures import JUMP_PATH_POINTS

Q = np.array([0.3, -0.5, 0.7, 0.4, 0.6, 0.2])


def flipped(q: np.ndarray) -> np.ndarray:
    """The CX4's other wrist for the same pose: j4 + pi, -j5, j6 + pi (x-y-x wrist axes)."""
    return q + np.array([0.0, 0.0, 0.0, np.pi, -2 * q[4], np.pi])


def test_small_motions_stay_on_one_branch(arm: Arm) -> None:
    """Twenty 1-degree steps of every joint: every step is within one branch."""
    path = Q + np.radians(np.arange(20))[:, None] * np.ones(6)
    branches = label_branches(AnalyticSolver(arm), path)
    assert len(set(branches.labels)) == 1
    assert set(branches.steps) == {StepKind.WITHIN_BRANCH}


def test_a_wrist_flip_is_a_branch_switch_even_without_a_pose_change(arm: Arm) -> None:
    """The same pose twice, on the flipped wrist the second time: one switch, then back."""
    assert_poses_agree(arm.mujoco.forward(Q), arm.mujoco.forward(flipped(Q)), "flip")
    branches = label_branches(AnalyticSolver(arm), [Q, Q, flipped(Q), flipped(Q), Q])
    assert branches.steps == (
        StepKind.WITHIN_BRANCH,
        StepKind.BRANCH_SWITCH,
        StepKind.WITHIN_BRANCH,
        StepKind.BRANCH_SWITCH,
    )
    assert branches.switches == (1, 3)
    assert branches.labels[0] == branches.labels[-1] != branches.labels[2]


def test_a_wrist_singular_configuration_lies_on_no_branch(arm: Arm) -> None:
    """j5 = 0: EAIK loses the j4/j6 split, so the configuration is unlabelled, not a switch."""
    singular = Q.copy()
    singular[4] = 0.0
    branches = label_branches(AnalyticSolver(arm), [Q, singular, Q])
    assert branches.labels[1] is None
    assert branches.steps == (StepKind.UNLABELLED, StepKind.UNLABELLED)
    assert branches.switches == ()


def chapter_path() -> np.ndarray:
    """The CX4 task table's chapter path at the chapter's 5 points."""
    path = load_task(CX4_TASK).paths[0]
    start, end = np.array(path.start), np.array(path.end)
    return start + np.linspace(0.0, 1.0, JUMP_PATH_POINTS)[:, None] * (end - start)


@pytest.mark.parametrize(
    "label",
    ["ikpy full pose (orientation held)", "analytic, full pose (orientation held), branch held"],
)
def test_the_chapter_path_s_86_degree_full_pose_step_is_a_swing_on_one_branch(
    arm: Arm, label: str
) -> None:
    """Characterisation: near the wrist singularity j4 and j6 swing 78 and 86 degrees, no flip."""
    method = next(m for m in cures.methods() if m.label == label)
    path = [r.q for r in method.solve(arm, chapter_path())]
    assert joint_jumps(arm.spec, path).max_joint_deg > 80.0
    branches = label_branches(AnalyticSolver(arm), path)
    assert set(branches.steps) == {StepKind.WITHIN_BRANCH}
    assert np.min(np.abs(np.array(path)[:, 4])) < np.radians(5)  # j5 near 0: the singularity


def held_path(arm: Arm, start: np.ndarray, step: np.ndarray) -> list[IKResult]:
    """hold_branch on the poses of six configurations start + k step."""
    path = start + np.arange(6)[:, None] * step
    targets = [Target(p[:3, 3], p[:3, :3]) for p in arm.mujoco.forward(path)]
    return list(hold_branch(AnalyticSolver(arm), targets, start))


def test_a_held_branch_winds_a_joint_at_its_limit_back_a_whole_turn(arm: Arm) -> None:
    """j6 driven past its -540-degree limit: the branch continues one turn up, no switch."""
    start = np.array([0.3, -0.5, 0.7, 0.4, 0.6, -9.42])
    results = held_path(arm, start, np.array([0, 0, 0, 0, 0, -0.002]))
    assert all(r.converged for r in results)
    q = np.array([r.q for r in results])
    assert label_branches(AnalyticSolver(arm), q).switches == ()
    assert np.max(np.abs(np.diff(q[:, 5]))) > 2 * np.pi - 0.01  # the whole turn, once


def test_a_held_branch_that_leaves_the_limits_switches_where_it_must(arm: Arm) -> None:
    """j2 driven past its -155-degree limit (a range under a turn): the one switch is there."""
    start = np.array([-0.4, -2.70, 2.9, 0.1, -2.0, 0.2])
    results = held_path(arm, start, np.array([0, -0.002, 0, 0, 0, 0]))
    assert all(r.converged for r in results)
    # j2 = -2.700, -2.702, -2.704 are inside [-2.70526, ...]; -2.706 is not.
    assert label_branches(AnalyticSolver(arm), [r.q for r in results]).switches == (2,)
