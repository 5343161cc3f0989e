"""Trajectories do not make the joints jump: the jump limit on the arm's own region.

Every arm gets this check, with or without a task table: the region is the table's first
``[[region]]`` when it declares one, else a box chosen from the arm's own conditioning
(:func:`arm_kinematics_gate.trajectory.region.find_jump_region`; for a planar arm, a square in
its plane), and the per-step bound follows from it. On a straight segment solved every
``spacing`` metres, the minimum-norm step moves the joints by at most ``spacing / sigma_min``
(``sigma_min`` the smallest nonzero singular value of the position Jacobian over the region);
the bound adds a 10 % margin for second-order effects and for the solver's null-space push
away from the joint limits. A step above it is a jump: the solver left the branch it was
following. An arm where no region qualifies skips, saying how near the best came and how to
declare one.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.strategies import box_points
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import (
    KinematicsError,
    NoStraightSegmentsError,
    RegionNotFoundError,
)
from arm_kinematics_gate.ik import SolverName, make_solver
from arm_kinematics_gate.model.task import TaskRegion, TaskTable, task_path_for
from arm_kinematics_gate.trajectory.path import joint_jumps, solve_path, straight_line
from arm_kinematics_gate.trajectory.region import JumpRegion, RegionSearch, find_jump_region
from arm_kinematics_gate.verify.junit import REGION_PATH_PROPERTY, RecordFigure

# Segments are 5 cm long at least (shorter ones on a box too small for that: half its edge).
SHORTEST_SEGMENT_M = 0.05
# Every waypoint reached to this (MuJoCo FK); the solver's own tolerance is 1e-9 m.
WAYPOINT_TOLERANCE_M = 1e-6


@pytest.fixture(scope="session")
def declared_region(task_table: TaskTable | None) -> TaskRegion | None:
    """The first [[region]] of the arm's task table, which the check uses instead of searching."""
    return task_table.regions[0] if task_table is not None and task_table.regions else None


def _region(arm: Arm, declared: TaskRegion | None) -> JumpRegion | KinematicsError:
    """The declared region on its best home, or a region found; or why there is none."""
    try:
        if declared is None:
            return find_jump_region(arm)
        search = RegionSearch(spacing=declared.spacing)
        return find_jump_region(arm, search, box=(declared.lower, declared.upper))
    except KinematicsError as exc:
        return exc


@pytest.fixture(scope="session")
def jump_region(arm: Arm, arm_config: ArmConfig, declared_region: TaskRegion | None) -> JumpRegion:
    """The arm's jump region, once per arm.

    None found is a skip saying how to declare one, bad input a failure; both are raised
    here, not in an ``except``, so that pytest prints the reason once.
    """
    found = _region(arm, declared_region)
    if isinstance(found, JumpRegion):
        return found
    if not isinstance(found, RegionNotFoundError):
        pytest.fail(str(found), pytrace=False)
    if isinstance(found, NoStraightSegmentsError):
        pytest.skip(f"{found}; the check does not apply to this arm")
    table = (
        task_path_for(arm_config.spec)
        if arm_config.spec
        else "the task table beside the arm's reviewed spec, <arm>.task.toml"
    )
    if declared_region is None:
        pytest.skip(
            f"{found}. To check it in a box of your own, declare a [[region]] (name, lower, "
            f"upper) in {table} (docs/task-table.md): the check then uses it instead of searching"
        )
    pytest.skip(
        f"{found}. That box is the [[region]] {declared_region.name!r} of {table}: move or "
        "shrink it to where the arm solves it clear of its limits"
    )


@dataclass
class JumpTally:
    """What the examples of one run of the property measured, over all its examples.

    Attributes:
        segments: segments solved.
        worst_step_deg: the largest step of any segment (norm over the hinges) [deg].
        worst_error_m: the farthest any waypoint was missed (MuJoCo FK) [m].
        worst_path: (m, n) joint values along the segment of the largest step [rad or m].
    """

    segments: int = 0
    worst_step_deg: float = 0.0
    worst_error_m: float = 0.0
    worst_path: list[list[float]] = field(default_factory=list)


@pytest.fixture
def jump_tally(
    jump_region: JumpRegion, declared_region: TaskRegion | None, record_figure: RecordFigure
) -> Iterator[JumpTally]:
    """A tally the examples add to; the region, its bound and the tally become figures."""
    tally = JumpTally()
    yield tally
    declared = declared_region
    source = "the arm's conditioning" if declared is None else f"[[region]] {declared.name!r}"
    record_figure("jump_region_from", source)
    record_figure("jump_region_box_m", jump_region.box)
    record_figure(
        "jump_region_home_deg", [round(float(v), 2) for v in np.degrees(jump_region.home)]
    )
    record_figure("jump_region_sigma_min_m_per_rad", jump_region.sigma_min)
    record_figure("jump_first_order_step_deg", jump_region.first_order_deg)
    record_figure("jump_null_space_push_deg", math.degrees(jump_region.push))
    record_figure("jump_step_bound_deg", jump_region.bound_deg)
    record_figure("jump_segments", tally.segments)
    record_figure("jump_worst_step_deg", tally.worst_step_deg)
    record_figure("jump_worst_waypoint_error_m", tally.worst_error_m)
    if tally.worst_path:
        # For verify's jump plot of an arm without a task path.
        record_figure(REGION_PATH_PROPERTY, json.dumps(tally.worst_path))


# The tally is function-scoped on purpose: it gathers every example of one run.
@check_settings(
    max_examples=budget(dev=10, ci=25, thorough=500),
    suppress_health_check=[
        *check_settings().suppress_health_check,
        HealthCheck.function_scoped_fixture,
    ],
)
@given(data=st.data())
def test_straight_segments_in_the_arms_own_region_never_jump(
    arm: Arm, jump_region: JumpRegion, jump_tally: JumpTally, data: st.DataObject
) -> None:
    """Random segments in the arm's own region: steps under its conditioning bound, TCP 1e-6 m."""
    region = jump_region
    start = data.draw(box_points(region.lower, region.upper), label="start")
    end = data.draw(box_points(region.lower, region.upper), label="end")
    # A planar tool's box is flat: its edges in the plane bound the segments.
    shortest = min(SHORTEST_SEGMENT_M, float(region.size[region.size > 0].min()) / 2)
    assume(float(np.linalg.norm(end - start)) >= shortest)
    path = straight_line(start, end, region.spacing)
    # Seeded from home, each waypoint from the previous solution: the path stays on its branch.
    solver = make_solver(SolverName.OURS, arm, continuity=True)
    results = solve_path(solver, path, region.home)
    steps = joint_jumps(arm.spec, [r.q for r in results]).norm_deg
    errors = [
        float(np.linalg.norm(arm.mujoco.position(r.q) - p))
        for r, p in zip(results, path, strict=True)
    ]
    jump_tally.segments += 1
    if float(steps.max()) >= jump_tally.worst_step_deg:
        jump_tally.worst_step_deg = float(steps.max())
        jump_tally.worst_path = [r.q.tolist() for r in results]
    jump_tally.worst_error_m = max(jump_tally.worst_error_m, max(errors))
    worst = int(np.argmax(steps))
    assert steps[worst] < region.bound_deg, (
        f"a jump: step {worst + 1} of {len(steps)} moves the hinges {steps[worst]:.3f} deg "
        f"(norm), over the bound {region.bound_deg:.3f} deg. Where the bound comes from: "
        f"{region.statement}"
    )
    far = int(np.argmax(errors))
    assert errors[far] <= WAYPOINT_TOLERANCE_M, (
        f"waypoint {far} of {len(path)} missed by {errors[far]:.3g} m (MuJoCo FK), over "
        f"{WAYPOINT_TOLERANCE_M:g} m"
    )
