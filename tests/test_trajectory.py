"""Trajectories: straight paths keep their ends and spacing; position-only ikpy jumps (CX4).

That our continuity mode does not jump is a shipped check
(arm_kinematics_gate.checks.test_task_paths on the CX4's task table, and the conditioning-derived
region for every arm).
"""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.ik import SolverName, make_solver
from arm_kinematics_gate.model.task import load_task
from arm_kinematics_gate.trajectory.path import joint_jumps, solve_path, straight_line
from tests.arms import CX4_TASK
from tests.chapter_figures import IKPY_JUMPS_DEG, JUMP_PATH_POINTS

SPACING = 0.005  # 5 mm between waypoints


def chapter_path(points: int | None = None) -> np.ndarray:
    """The CX4 task table's chapter path, at its own spacing or with ``points`` waypoints."""
    path = load_task(CX4_TASK).paths[0]
    if points is None:
        return straight_line(path.start, path.end, path.spacing)
    length = float(np.linalg.norm(np.subtract(path.end, path.start)))
    return straight_line(path.start, path.end, length / (points - 1))


def test_straight_line_keeps_both_ends_and_the_spacing() -> None:
    """Waypoints start and end on the segment's ends and are at most the spacing apart."""
    task = load_task(CX4_TASK).paths[0]
    path = straight_line(task.start, task.end, SPACING)
    np.testing.assert_array_equal(path[[0, -1]], [task.start, task.end])
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert steps.max() <= SPACING + 1e-15
    assert len(straight_line(task.start, task.end, 0.045)) == JUMP_PATH_POINTS


def test_position_only_ikpy_jumps_as_the_chapter_found(
    arm: Arm, record_property: pytest.RecordProperty
) -> None:
    """Characterisation: seeded position-only ikpy jumps 10-14 degrees per 4.5 cm step."""
    results = solve_path(make_solver(SolverName.IKPY, arm), chapter_path(JUMP_PATH_POINTS))
    jumps = joint_jumps(arm.spec, [r.q for r in results])
    record_property(
        "chapter_path_ikpy_jump_norms_deg", [round(float(j), 2) for j in jumps.norm_deg]
    )
    assert jumps.max_norm_deg > 10.0
    np.testing.assert_allclose(jumps.norm_deg, IKPY_JUMPS_DEG, atol=0.05)
