"""The arm's own task targets and grids (its task table) are reached by every solver."""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.solvers import (
    OURS_TOLERANCE,
    POSE_SOLVERS,
    analytic_or_skip,
    assert_within_limits,
)
from arm_kinematics_gate.ik import Solver, SolverName, Target, make_solver
from arm_kinematics_gate.model.task import TaskGrid, TaskTable, TaskTarget
from arm_kinematics_gate.transforms import rotation_angle
from arm_kinematics_gate.verify.junit import RecordFigure

# Solvers that take position targets only: a pose target is given to them as its position.
POSITION_ONLY = frozenset(
    {SolverName.IKPY, SolverName.IKPY_REGULARIZED, SolverName.DLS_NUMERIC, SolverName.DLS_MUJOCO}
)


def task_solver(arm: Arm, name: SolverName, table: TaskTable) -> Solver:
    """A solver judged at the task table's tolerances (ours at its own 1e-9, if tighter)."""
    position, orientation = table.position_tolerance, table.orientation_tolerance
    if name is SolverName.OURS:
        position, orientation = min(position, OURS_TOLERANCE), min(orientation, OURS_TOLERANCE)
    if name in (SolverName.DLS_NUMERIC, SolverName.DLS_MUJOCO):
        return make_solver(name, arm, tolerance=position)
    if name is SolverName.ANALYTIC:
        # Only arms with a known decomposition have one (the others skip, naming the family).
        return analytic_or_skip(arm, tolerance=position, orientation_tolerance=orientation)
    return make_solver(name, arm, tolerance=position, orientation_tolerance=orientation)


def solver_target(
    name: SolverName, position: np.ndarray, rotation: np.ndarray | None, arm: Arm, reach: Solver
) -> Target:
    """The target solver ``name`` is given.

    Position-only solvers get the position; pose-only solvers get the orientation too, taken
    from a configuration ``reach`` finds when the task gives none; the others get the task's
    target as written.
    """
    if name in POSITION_ONLY:
        return Target(position)
    if name in POSE_SOLVERS and rotation is None:
        rotation = arm.mujoco.forward(reach.solve(position).q)[:3, :3]
    return Target(position, rotation)


@pytest.mark.parametrize("name", list(SolverName))
def test_task_targets_are_reached_inside_the_limits_by_every_solver(
    arm: Arm,
    task_table: TaskTable,
    task_target: TaskTarget,
    name: SolverName,
    record_figure: RecordFigure,
) -> None:
    """Every solver reaches each named target (with its orientation where it takes one)."""
    solver = task_solver(arm, name, task_table)
    position = np.array(task_target.position)
    rotation = None if task_target.rotation is None else np.array(task_target.rotation)
    target = solver_target(name, position, rotation, arm, make_solver(SolverName.OURS, arm))
    result = solver.solve(target)
    pose = arm.mujoco.forward(result.q)
    error = float(np.linalg.norm(pose[:3, 3] - position))
    record_figure("error_m", error)
    record_figure("iterations", result.iterations)
    assert error <= solver.tolerance, f"{name} at {task_target.name}: {error:.3g} m"
    if target.rotation is not None:
        angle = float(rotation_angle(pose[:3, :3], target.rotation))
        record_figure("orientation_error_rad", angle)
        assert angle <= task_table.orientation_tolerance, f"{name}: {angle:.3g} rad"
    assert_within_limits(arm, result.q)
    assert result.converged, result


@pytest.mark.parametrize("name", list(SolverName))
def test_task_grids_are_reached_by_every_solver(
    arm: Arm,
    task_table: TaskTable,
    task_grid: TaskGrid,
    name: SolverName,
    record_figure: RecordFigure,
) -> None:
    """Every point of each grid is reached within the grid's tolerance, by ours to 1e-9 m."""
    solver = task_solver(arm, name, task_table)
    reach = make_solver(SolverName.OURS, arm)
    errors = []
    for point in task_grid.points():
        result = solver.solve(solver_target(name, point, None, arm, reach))
        errors.append(float(np.linalg.norm(arm.mujoco.position(result.q) - point)))
        assert_within_limits(arm, result.q)
    record_figure(f"grid_median_error_m[{name}]", float(np.median(errors)))
    record_figure(f"grid_max_error_m[{name}]", max(errors))
    assert max(errors) <= task_grid.tolerance, f"{name}: errors {errors}"
    if name is SolverName.OURS:
        assert max(errors) <= OURS_TOLERANCE, f"ours: errors {errors}"
