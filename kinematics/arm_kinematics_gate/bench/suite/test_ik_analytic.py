"""Closed-form pose IK in every pose group: ``analytic`` and the bare EAIK call it wraps.

The ``analytic`` row times :meth:`~arm_kinematics_gate.ik.analytic.AnalyticSolver.solve` (the
converged solution nearest the zero seed, judged by MuJoCo FK); on a set, ``analytic-batched`` times
one ``solve_many`` call for the whole set, reported per pose. Beside them, ``eaik`` times the bare
call ``solve`` makes, ``robot.calculate_IK(pose)`` (``eaik-batched``:
``robot.calculate_IK_batched(poses, 1)``), on the pose exactly as ``solve`` gives it to EAIK, built
outside the timed call (``eaik_pose``). The bare call chooses no turn and consults neither the
limits nor the seed: its error and success columns are those of the best of its outputs, judged by
MuJoCo FK after the timed part (:func:`~arm_kinematics_gate.bench.suite.cases.best_output`). On an
arm without a known decomposition these benchmarks skip, and the report says why.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Literal

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import (
    ANALYTIC_ROW,
    BATCHED_SUFFIX,
    EAIK_ROW,
    Group,
    ik_extra_info,
    target_group,
)
from arm_kinematics_gate.bench.suite.cases import (
    best_output,
    set_rounds,
    smoke_trimmed,
    solve_all,
    task_pose,
)
from arm_kinematics_gate.checks.solvers import analytic_or_skip
from arm_kinematics_gate.ik import AnalyticSolver, IKResult, Target
from arm_kinematics_gate.model.task import TaskTarget

SET_ROWS = (ANALYTIC_ROW, ANALYTIC_ROW + BATCHED_SUFFIX, EAIK_ROW, EAIK_ROW + BATCHED_SUFFIX)


def bare_calls(solver: AnalyticSolver, poses: Sequence[np.ndarray]) -> list[Any]:
    """The bare EAIK call on each pose: one benchmark round of a set."""
    calculate = solver.robot.calculate_IK
    return [calculate(pose) for pose in poses]


def timed_set(
    benchmark: BenchmarkFixture,
    row: str,
    solver: AnalyticSolver,
    targets: Sequence[Target],
    seed: np.ndarray,
    rounds: int | None,
) -> list[IKResult]:
    """Time one closed-form row over a set; each target's result, judged by MuJoCo FK.

    Args:
        benchmark: the fixture.
        row: one of :data:`SET_ROWS`.
        solver: the arm's analytic solver.
        targets: pose targets.
        seed: (n,) the seed of the analytic rows [rad].
        rounds: rounds to time (one call each), or None for pytest-benchmark's own count.
    """
    poses = [solver.eaik_pose(t) for t in targets]  # the bare rows' input, not timed
    calls: dict[str, tuple[Callable[..., Any], tuple[Any, ...]]] = {
        ANALYTIC_ROW: (solve_all, (solver, targets, seed)),
        ANALYTIC_ROW + BATCHED_SUFFIX: (solver.solve_many, (targets, seed)),
        EAIK_ROW: (bare_calls, (solver, poses)),
        EAIK_ROW + BATCHED_SUFFIX: (solver.robot.calculate_IK_batched, (poses, 1)),
    }
    function, args = calls[row]
    if rounds is None:
        outputs = benchmark(function, *args)
    else:
        outputs = benchmark.pedantic(  # type: ignore[no-untyped-call]  # untyped upstream
            function, args, rounds=rounds
        )
    if row.startswith(ANALYTIC_ROW):
        return list(outputs)
    return [best_output(solver, t, o) for t, o in zip(targets, outputs, strict=True)]


def check_closed_form(row: str, solver: AnalyticSolver, results: Sequence[IKResult]) -> None:
    """analytic solves every reachable pose; the bare call's best output reaches each pose.

    The bare call's outputs are exact (errors within the tolerances) but not chosen for the
    limits: whether the best one lies inside them is its success column, not a check.
    """
    if row.startswith(ANALYTIC_ROW):
        assert all(r.converged for r in results), [r for r in results if not r.converged]
    assert max(r.position_error for r in results) <= solver.tolerance
    assert max(r.orientation_error or 0.0 for r in results) <= solver.orientation_tolerance


@pytest.mark.parametrize("row", [ANALYTIC_ROW, EAIK_ROW])
def test_closed_form_at_the_task_target_pose(
    benchmark: BenchmarkFixture,
    arm: Arm,
    zero_seed: np.ndarray,
    task_target: TaskTarget,
    row: str,
) -> None:
    """analytic solves the target's pose from the zero seed; the bare call's best reaches it."""
    target = task_pose(task_target)
    benchmark.group = target_group(task_target.name)
    solver = analytic_or_skip(arm)
    if row == ANALYTIC_ROW:
        result = benchmark(solver.solve, target, zero_seed)
    else:
        pose = solver.eaik_pose(target)
        result = best_output(solver, target, benchmark(solver.robot.calculate_IK, pose))
    benchmark.extra_info.update(ik_extra_info(row, [result]))
    check_closed_form(row, solver, [result])


@pytest.mark.parametrize("row", SET_ROWS)
def test_closed_form_on_sampled_poses(
    benchmark: BenchmarkFixture,
    arm: Arm,
    zero_seed: np.ndarray,
    sampled_targets: dict[Literal["position", "pose"], list[Target]],
    row: str,
) -> None:
    """Each closed-form row over the sampled poses: analytic solves all, judged by MuJoCo FK."""
    benchmark.group = Group.IK_SAMPLED.value
    solver = analytic_or_skip(arm)
    targets = sampled_targets["pose"]
    results = timed_set(benchmark, row, solver, targets, zero_seed, rounds=None)
    benchmark.extra_info.update(ik_extra_info(row, results))
    check_closed_form(row, solver, results)


@pytest.mark.parametrize("row", SET_ROWS)
def test_closed_form_batch_throughput(
    benchmark: BenchmarkFixture,
    pytestconfig: pytest.Config,
    arm: Arm,
    zero_seed: np.ndarray,
    batch_pose_targets: list[Target],
    row: str,
) -> None:
    """Each closed-form row over the batch's 1,000 poses: analytic solves every one."""
    benchmark.group = Group.IK_BATCH.value
    solver = analytic_or_skip(arm)
    targets = smoke_trimmed(benchmark, batch_pose_targets)
    # A round lasts 5-50 ms: three a pass, so that no pass is one cold first round (one round
    # a pass read analytic-batched 11.9 us a pose where three had read 8.7 us).
    rounds = set_rounds(pytestconfig)
    results = timed_set(benchmark, row, solver, targets, zero_seed, rounds)
    benchmark.extra_info.update(ik_extra_info(row, results))
    check_closed_form(row, solver, results)
