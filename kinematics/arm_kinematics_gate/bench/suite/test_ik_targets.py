"""IK at each named target of the arm's task table, from the zero seed: timed, and checked.

One round is one solve; each target is a group of its own (``ik-target-<name>``). Position
solvers get the target's position; the pose solvers get its full pose when the task gives an
orientation.
"""

from __future__ import annotations

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import ik_extra_info, target_group
from arm_kinematics_gate.bench.suite.cases import bench_solver, task_pose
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
    benchmark: BenchmarkFixture,
    arm: Arm,
    zero_seed: np.ndarray,
    task_target: TaskTarget,
    solver: str,
    max_error_m: float,
) -> None:
    """Each position solver reaches the target within its error bound, judged by MuJoCo FK."""
    benchmark.group = target_group(task_target.name)
    ik = bench_solver(solver, arm)
    result = benchmark(ik.solve, Target(np.array(task_target.position)), zero_seed)
    benchmark.extra_info.update(ik_extra_info(solver, [result]))
    assert result.converged, result
    assert result.position_error <= max_error_m


@pytest.mark.parametrize(
    ("solver", "row", "max_error"),
    [("ikpy-pose", "ikpy-pose", 1e-6), ("ours", "ours-pose", 1e-9)],
)
def test_pose_solver_reaches_the_target_pose(
    benchmark: BenchmarkFixture,
    arm: Arm,
    zero_seed: np.ndarray,
    task_target: TaskTarget,
    solver: str,
    row: str,
    max_error: float,
) -> None:
    """Each pose solver reaches the target's pose, to max_error in m and rad."""
    target = task_pose(task_target)
    benchmark.group = target_group(task_target.name)
    ik = bench_solver(solver, arm)
    result = benchmark(ik.solve, target, zero_seed)
    benchmark.extra_info.update(ik_extra_info(row, [result]))
    assert result.converged, result
    assert result.position_error <= max_error
    assert result.orientation_error is not None
    assert result.orientation_error <= max_error
