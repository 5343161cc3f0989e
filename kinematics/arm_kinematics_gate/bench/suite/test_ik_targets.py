"""IK at each named target of the arm's task table, from the zero seed: timed, and checked.

One round is one solve; each target is a group of its own (``ik-target-<name>``). Position
solvers get the target's position; the pose solvers get its full pose when the task gives an
orientation.
"""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.bench.suite.cases import (
    Bench,
    assert_ours_solves_all,
    bench_solver,
    task_pose,
)
from arm_kinematics_gate.ik import Target
from arm_kinematics_gate.model.task import TaskTarget


@pytest.mark.parametrize(
    ("solver", "max_error_m"),
    [
        ("ikpy", 1e-6),  # the chapter (at PICK): 3.4e-08 m
        ("dls-numeric", 1e-4),  # the chapter's tolerance; it stops at 8.4e-05 m at PICK
        ("dls-mujoco", 1e-4),
        ("ours", 1e-9),  # our solver's accuracy floor
    ],
)
def test_position_solver_reaches_the_target(
    bench: Bench, task_target: TaskTarget, solver: str, max_error_m: float
) -> None:
    """Ours reaches the target; any solver that says it did is within its bound (MuJoCo FK).

    A baseline that misses the user's target from the zero seed shows it in its success column.
    """
    target = Target(np.array(task_target.position))
    result = bench.solve_at(task_target, solver, bench_solver(solver, bench.arm), target)
    assert_ours_solves_all(solver, [result])
    assert not result.converged or result.position_error <= max_error_m


@pytest.mark.parametrize(
    ("solver", "row", "max_error"),
    [("ikpy-pose", "ikpy-pose", 1e-6), ("ours", "ours-pose", 1e-9)],
)
def test_pose_solver_reaches_the_target_pose(
    bench: Bench, task_target: TaskTarget, solver: str, row: str, max_error: float
) -> None:
    """Ours reaches the target's pose; a pose solver that says it did is within max_error."""
    target = task_pose(task_target)
    result = bench.solve_at(task_target, row, bench_solver(solver, bench.arm), target)
    assert_ours_solves_all(solver, [result])
    assert result.orientation_error is not None
    if result.converged:
        assert max(result.position_error, result.orientation_error) <= max_error
