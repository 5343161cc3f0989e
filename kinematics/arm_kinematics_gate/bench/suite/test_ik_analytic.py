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

from collections.abc import Sequence

import pytest

from arm_kinematics_gate.bench.schema import (
    ANALYTIC_ROW,
    BATCHED_SUFFIX,
    EAIK_ROW,
    Group,
    ik_extra_info,
    target_group,
)
from arm_kinematics_gate.bench.suite.cases import (
    Bench,
    TargetSets,
    best_output,
    check_closed_form,
    closed_form_call,
    task_pose,
)
from arm_kinematics_gate.checks.solvers import analytic_or_skip
from arm_kinematics_gate.ik import Target
from arm_kinematics_gate.model.task import TaskTarget

SET_ROWS = (ANALYTIC_ROW, ANALYTIC_ROW + BATCHED_SUFFIX, EAIK_ROW, EAIK_ROW + BATCHED_SUFFIX)


def time_closed_form_set(
    bench: Bench, row: str, targets: Sequence[Target], rounds: int | None
) -> None:
    """Time one closed-form row over pose targets (see :meth:`Bench.timed`), judge, check it."""
    solver = analytic_or_skip(bench.arm)
    function, args, judged = closed_form_call(row, solver, targets, bench.zero_seed)
    results = judged(bench.timed(function, args, rounds))
    bench.benchmark.extra_info.update(ik_extra_info(row, results))
    check_closed_form(row, solver, results)


@pytest.mark.parametrize("row", [ANALYTIC_ROW, EAIK_ROW])
def test_closed_form_at_the_task_target_pose(
    bench: Bench, task_target: TaskTarget, row: str
) -> None:
    """analytic solves the target's pose from the zero seed; the bare call's best reaches it."""
    target = task_pose(task_target)
    solver = analytic_or_skip(bench.arm)
    if row == ANALYTIC_ROW:
        result = bench.solve_at(task_target, row, solver, target)
    else:
        bench.benchmark.group = target_group(task_target.name)
        outputs = bench.benchmark(solver.robot.calculate_IK, solver.eaik_pose(target))
        result = best_output(solver, target, outputs)
        bench.benchmark.extra_info.update(ik_extra_info(row, [result]))
    check_closed_form(row, solver, [result])


@pytest.mark.parametrize("row", SET_ROWS)
def test_closed_form_on_sampled_poses(bench: Bench, sampled_targets: TargetSets, row: str) -> None:
    """Each closed-form row over the sampled poses: analytic solves all, judged by MuJoCo FK."""
    bench.benchmark.group = Group.IK_SAMPLED.value
    time_closed_form_set(bench, row, sampled_targets["pose"], rounds=None)


@pytest.mark.parametrize("row", SET_ROWS)
def test_closed_form_batch_throughput(bench: Bench, batch_targets: TargetSets, row: str) -> None:
    """Each closed-form row over the batch's 1,000 poses: analytic solves every one."""
    bench.benchmark.group = Group.IK_BATCH.value
    # A round lasts 5-50 ms: three a pass, so that no pass is one cold first round (one round
    # a pass read analytic-batched 11.9 us a pose where three had read 8.7 us).
    time_closed_form_set(bench, row, bench.trimmed(batch_targets["pose"]), bench.set_rounds())
