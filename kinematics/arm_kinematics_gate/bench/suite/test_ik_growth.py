"""Throughput and growth: 1,000 FK-sampled targets, time against tolerance and batch size.

The batch group solves 1,000 position targets per round from the zero seed (the pose rows:
the same configurations' poses); its time per target is a solver's throughput on a workload
larger than the sampled set, rare hard targets included. The tolerance group solves the
sampled position set at each tolerance of
:data:`~arm_kinematics_gate.bench.suite.cases.TOLERANCES` (1e-6 to 1e-12 m), one row per solver
and tolerance, for the report's growth table and chart. The batch-size group solves batches of
:data:`GROWTH_SIZES` FK-sampled poses with the batched closed form, the bare batched EAIK call
and ours (one solve per pose), and records the peak RSS of one call at the largest size. All
run a fixed number of rounds (:meth:`~arm_kinematics_gate.bench.suite.cases.Bench.set_rounds`);
disabled (the default ``pytest``), they check each row's code path on a few targets only.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from arm_kinematics_gate.bench.schema import (
    ANALYTIC_ROW,
    BATCHED_SUFFIX,
    EAIK_ROW,
    POSE_SUFFIX,
    Group,
    ik_extra_info,
    size_row,
    tolerance_row,
)
from arm_kinematics_gate.bench.suite.cases import (
    SMOKE_COUNT,
    TOLERANCES,
    Bench,
    Kind,
    TargetSets,
    assert_ours_solves_all,
    bench_pass,
    bench_solver,
    check_closed_form,
    closed_form_call,
    fk_poses,
    fk_targets,
    solve_all,
    timed_once_per_run,
)
from arm_kinematics_gate.checks.solvers import analytic_or_skip
from arm_kinematics_gate.ik import AnalyticSolver, IKResult, PeerName

PEERS = {s.value for s in PeerName}

# ikpy and the chapter's DLS are measured as baselines (the group's speed-ups divide ikpy's
# time), the peers beside them: how many targets each solves is the success column, never a
# failure; ours must solve the whole batch. Every answer of ours and the baselines stays inside
# the limits (they clip); a peer's counts as solved only inside them. (solver, row): the pose
# rows solve the same configurations' poses: ikpy's full-pose IK (the closed form's reference),
# ours and pinocchio's CLIK (mink's QP, about 28 ms a pose, is measured on the sampled poses
# only).
BATCH_ROWS = [
    *((solver, solver) for solver in ("ikpy", "dls-mujoco", "ours", "pinocchio", "mink")),
    ("ikpy-pose", "ikpy-pose"),
    ("ours", "ours-pose"),
    ("pinocchio", "pinocchio-pose"),
]
# The batch rows of 10 ms or more a target (a round lasts 10 s or more): a round a pass. The
# others (at most 1 ms a target) take three, so that one disturbed round does not decide a pass
# (ours' single round in one pass of a quiet run once took 1.7 times as long as in the others).
SLOW_BATCH_ROWS = {"mink", "pinocchio-pose"}
# At each tolerance: ours and the numeric peers, with the tolerance as their only parameter.
GROWTH_SOLVERS = ["ours", "pinocchio", "mink"]

# The batch-size group: sizes, the rows, the poses' generator seed, and the poses one
# benchmark solves at most over its rounds in a run (at least one round a pass): 3 rounds of
# the closed form at 1e5 poses (about 3 s), one a pass of ours (0.7-0.8 ms a pose: 70-80 s);
# the whole group takes about 5 minutes on the shared 2-core machine.
GROWTH_SIZES = (10, 100, 1_000, 10_000, 100_000)
GROWTH_ROWS = (ANALYTIC_ROW + BATCHED_SUFFIX, EAIK_ROW + BATCHED_SUFFIX, "ours-pose")
GROWTH_SEED = 20_261_218
GROWTH_BUDGET = {"ours-pose": 20_000}
CLOSED_FORM_BUDGET = 300_000
# Linux's per-process peak resident set size, and the file whose "5" resets it to the current
# size (since Linux 4.0): the peak of one benchmark, not of the run so far.
_STATUS = Path("/proc/self/status")
_CLEAR_REFS = Path("/proc/self/clear_refs")


@pytest.mark.parametrize(("solver", "row"), BATCH_ROWS, ids=[row for _, row in BATCH_ROWS])
def test_batch_throughput(bench: Bench, batch_targets: TargetSets, solver: str, row: str) -> None:
    """Each solver over the 1,000-target batch, inside the limits; ours solves every target."""
    bench.benchmark.group = Group.IK_BATCH.value
    ik = bench_solver(solver, bench.arm)
    kind: Kind = "pose" if row.endswith(POSE_SUFFIX) else "position"
    targets = bench.trimmed(batch_targets[kind])
    # ikpy takes about 25 ms a target, 9 ms a pose: one round of the batch is its measurement.
    if solver.startswith("ikpy"):
        timed_once_per_run(bench.config)
    share = 10 if row in SLOW_BATCH_ROWS else 3
    rounds = 1 if solver.startswith("ikpy") else bench.set_rounds(share=share)
    results = bench.time_set(row, ik, targets, rounds)
    assert all(r.within_bounds for r in results if r.converged or solver not in PEERS)
    assert_ours_solves_all(solver, results)


@pytest.mark.parametrize("tolerance", TOLERANCES, ids=lambda t: f"{t:.0e}")
@pytest.mark.parametrize("solver", GROWTH_SOLVERS)
def test_time_against_tolerance(
    bench: Bench, sampled_targets: TargetSets, solver: str, tolerance: float
) -> None:
    """Each solver over the sampled position set at the tolerance, every error within it."""
    bench.benchmark.group = Group.IK_TOLERANCE.value
    ik = bench_solver(solver, bench.arm, tolerance=tolerance)
    targets = bench.trimmed(sampled_targets["position"])
    row = tolerance_row(solver, tolerance)
    results = bench.time_set(row, ik, targets, bench.set_rounds(), series=solver)
    assert all(r.position_error <= tolerance for r in results if r.converged)
    assert_ours_solves_all(solver, results)


def peak_rss_mb() -> float | None:
    """The process's peak resident set size [MB] since the last reset, or None off Linux."""
    if sys.platform != "linux":
        return None
    for line in _STATUS.read_text(encoding="ascii").splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024  # kB
    return None


def reset_peak_rss() -> float | None:
    """Reset the peak RSS to the current RSS [MB], returned (None where it cannot be reset)."""
    try:
        _CLEAR_REFS.write_text("5", encoding="ascii")
    except OSError:
        return None
    return peak_rss_mb()


def growth_call(
    row: str, solver: AnalyticSolver, poses: np.ndarray, seed: np.ndarray
) -> tuple[Callable[..., Any], tuple[Any, ...], Callable[[Any], Sequence[IKResult]]]:
    """The timed call of a row on (m, 4, 4) poses, its arguments, and its answers judged."""
    if row != "ours-pose":
        return closed_form_call(row, solver, poses, seed)
    ours = bench_solver("ours", solver.arm)
    return solve_all, (ours, fk_targets(poses, "pose"), seed), list


@pytest.mark.parametrize("size", GROWTH_SIZES, ids=lambda size: f"{size}")
@pytest.mark.parametrize("row", GROWTH_ROWS)
def test_time_per_pose_against_the_batch_size(bench: Bench, row: str, size: int) -> None:
    """Each row over a batch of ``size`` poses; at the largest, the peak RSS of its rounds.

    The analytic row solves every pose, inside the limits, to 1e-9 m and 1e-9 rad; the bare
    call's best output reaches each pose (its success column is the limits'); ours' success
    is its column (it misses about 5 in 100,000 poses after its 200 restarts), every answer
    it calls converged within the tolerances and the limits.
    """
    bench.benchmark.group = Group.IK_GROWTH.value
    solver = analytic_or_skip(bench.arm)
    count = min(size, SMOKE_COUNT) if bench.benchmark.disabled else size
    poses = fk_poses(bench.arm, GROWTH_SEED, count)
    function, args, judged = growth_call(row, solver, poses, bench.zero_seed)
    # The budget is the run's, shared by its passes, at least a round a pass (timed once per
    # run, ours at 100,000 poses changed +21.5 % where its other rows changed +27 to +37 % when
    # ours was slowed 1.3x); small batches take up to ten times a set's rounds (a round of 10
    # poses lasts 0.1-8 ms: three rounds left their passes 20 % apart).
    budget = GROWTH_BUDGET.get(row, CLOSED_FORM_BUDGET)
    share = budget // size // bench_pass(bench.config)[1]
    rounds = max(1, min(10 * bench.set_rounds(), share))
    before = reset_peak_rss() if size == GROWTH_SIZES[-1] else None
    outputs = bench.timed(function, args, rounds)
    peak = None if before is None else peak_rss_mb()
    results = judged(outputs)
    extra = ik_extra_info(size_row(row, size), results, series=row)
    bench.benchmark.extra_info.update(extra, peak_rss_mb=peak, rss_before_mb=before)
    assert len(results) == count
    assert all(r.within_bounds for r in results if r.converged)
    # The closed form's answers must all reach the pose (the analytic row's all converge); ours'
    # only those it calls converged.
    check_closed_form(row, solver, [r for r in results if r.converged or row != "ours-pose"])
