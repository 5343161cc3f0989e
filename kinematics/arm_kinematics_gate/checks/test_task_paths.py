"""The wrist does not jump on the arm's own task paths and in its task regions."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.strategies import box_points
from arm_kinematics_gate.ik import SolverName, make_solver
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.model.task import TaskPath, TaskRegion
from arm_kinematics_gate.trajectory.path import joint_jumps, solve_path, straight_line
from arm_kinematics_gate.verify.junit import JUMP_PATH_PROPERTY, RecordFigure

# What a waypoint must be reached to: well inside any task tolerance, far above round-off.
WAYPOINT_TOLERANCE = 1e-6
# Random segments are at least this long [m] (shorter ones hold too few steps to jump).
MIN_SEGMENT = 0.05


def follow(arm: Arm, waypoints: np.ndarray) -> tuple[IKResult, ...]:
    """Solve a path: its first waypoint by ours from the default seed, the rest in continuity."""
    first = make_solver(SolverName.OURS, arm).solve(waypoints[0])
    rest = solve_path(make_solver(SolverName.OURS, arm, continuity=True), waypoints[1:], first.q)
    return (first, *rest)


def assert_no_jump(
    arm: Arm, waypoints: np.ndarray, results: tuple[IKResult, ...], max_step_deg: float
) -> None:
    """Assert every step moves the joints by under the bound and every waypoint is reached."""
    jumps = joint_jumps(arm.spec, [r.q for r in results])
    worst = int(np.argmax(jumps.norm_deg)) if jumps.norm_deg.size else 0
    assert jumps.max_norm_deg < max_step_deg, (
        f"step {worst} (waypoint {worst} -> {worst + 1}) moves the joints by "
        f"{jumps.max_norm_deg:.3g} deg (norm), over the bound {max_step_deg:g} deg"
    )
    for index, (result, point) in enumerate(zip(results, waypoints, strict=True)):
        error = float(np.linalg.norm(arm.mujoco.position(result.q) - point))
        assert error <= WAYPOINT_TOLERANCE, f"waypoint {index} missed by {error:.3g} m"
        assert result.converged, f"waypoint {index}: {result}"


def test_continuity_mode_keeps_every_step_of_the_task_paths_under_their_bound(
    arm: Arm, task_path: TaskPath, record_figure: RecordFigure
) -> None:
    """Along each task path, at its spacing, no step moves the joints past its max_step_deg."""
    waypoints = straight_line(task_path.start, task_path.end, task_path.spacing)
    results = follow(arm, waypoints)
    jumps = joint_jumps(arm.spec, [r.q for r in results])
    errors = [
        float(np.linalg.norm(arm.mujoco.position(r.q) - p))
        for r, p in zip(results, waypoints, strict=True)
    ]
    record_figure(f"path_{task_path.name}_max_joint_step_deg", jumps.max_joint_deg)
    record_figure(f"path_{task_path.name}_max_step_norm_deg", jumps.max_norm_deg)
    record_figure(f"path_{task_path.name}_worst_error_m", max(errors))
    # The joint values along the path, for the joint-angle plot of `kinematics verify`.
    record_figure(JUMP_PATH_PROPERTY, json.dumps([r.q.tolist() for r in results]))
    assert_no_jump(arm, waypoints, results, task_path.max_step_deg)


@check_settings(max_examples=budget(dev=5, ci=50, thorough=500))
@given(data=st.data())
def test_continuity_mode_keeps_random_segments_in_task_regions_smooth(
    arm: Arm, task_region: TaskRegion, data: st.DataObject
) -> None:
    """Any straight segment (>= 5 cm) in a task region: every step under its max_step_deg."""
    corner = box_points(np.array(task_region.lower), np.array(task_region.upper))
    # Both ends drawn in the box: long segments are as likely as short ones.
    start, end = data.draw(corner, label="start"), data.draw(corner, label="end")
    assume(float(np.linalg.norm(end - start)) >= MIN_SEGMENT)
    waypoints = straight_line(start, end, task_region.spacing)
    assert_no_jump(arm, waypoints, follow(arm, waypoints), task_region.max_step_deg)
