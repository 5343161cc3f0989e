"""The field's numeric peers (pinocchio, mink) beside ours: the task targets and the sampled set.

The same targets, zero seed and tolerance (1e-9 m, 1e-9 rad) as ours; each answer is judged by
MuJoCo FK. The peers are measured, not endorsed: a target they miss, or an answer outside a
joint range (mink's QP meets the limits to its solver's tolerance, about 1e-7 rad, beyond the
1e-9 rad slack every solver is judged with), shows in the success column instead of failing the
run; but only answers inside the ranges count as solved, and every reported error must be the
true one. Without the extra ``[peers]`` these benchmarks skip, and
the report lists them with the reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import POSE_SUFFIX, Group
from arm_kinematics_gate.bench.suite.cases import (
    KINDS,
    Bench,
    Kind,
    TargetSets,
    bench_solver,
    task_pose,
)
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.ik import IKResult, PeerName, Target
from arm_kinematics_gate.model.task import TaskTarget

PEERS = [s.value for s in PeerName]


def check_honest(arm: Arm, targets: Sequence[Target], results: Sequence[IKResult]) -> None:
    """Solved answers are inside the limits; each reported error is the one the hand FK measures.

    The position error always; for pose targets the orientation error too.
    """
    assert all(r.within_bounds for r in results if r.converged)
    poses = arm.hand.forward(np.array([r.q for r in results]))
    wanted = np.array([t.position for t in targets])
    true = np.linalg.norm(poses[:, :3, 3] - wanted, axis=1)
    reported = np.array([r.position_error for r in results])
    assert np.max(np.abs(reported - true)) <= FK_POSITION_M
    if targets and targets[0].rotation is not None:  # a set is all poses or all positions
        # Compared as chords ||R - R_goal||_F = 2 sqrt(2) sin(angle / 2): round-off in the
        # matrices moves a chord by as much at every angle (the angle itself near pi by more).
        goal = np.array([t.rotation for t in targets])
        true_chord = np.linalg.norm(poses[:, :3, :3] - goal, axis=(1, 2))
        angles = np.array([r.orientation_error for r in results], dtype=float)
        reported_chord = 2 * np.sqrt(2) * np.sin(angles / 2)
        assert np.max(np.abs(reported_chord - true_chord)) <= FK_ROTATION_RAD


def row_name(solver: str, kind: Kind) -> str:
    """The report row: the solver's name, ``-pose`` for pose targets."""
    return solver if kind == "position" else solver + POSE_SUFFIX


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("solver", PEERS)
def test_peer_at_the_task_target(
    bench: Bench, task_target: TaskTarget, solver: str, kind: Kind
) -> None:
    """Each peer at the task target (its pose too, when it has one), honest about the result."""
    target = (
        Target(np.array(task_target.position)) if kind == "position" else task_pose(task_target)
    )
    ik = bench_solver(solver, bench.arm)
    result = bench.solve_at(task_target, row_name(solver, kind), ik, target)
    check_honest(bench.arm, [target], [result])


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("solver", PEERS)
def test_peer_on_sampled_targets(
    bench: Bench, sampled_targets: TargetSets, solver: str, kind: Kind
) -> None:
    """Each peer over the sampled set from the zero seed, honest about every answer."""
    bench.benchmark.group = Group.IK_SAMPLED.value
    ik = bench_solver(solver, bench.arm)
    targets = bench.trimmed(sampled_targets[kind])
    results = bench.time_set(row_name(solver, kind), ik, targets, bench.set_rounds())
    check_honest(bench.arm, targets, results)
