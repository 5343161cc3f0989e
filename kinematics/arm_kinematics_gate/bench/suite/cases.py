"""The benchmarked cases: task targets, the sampled target set, the batch, FK batches."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, TypeVar

import numpy as np
import numpy.typing as npt
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import (
    ANALYTIC_ROW,
    BATCHED_SUFFIX,
    EAIK_ROW,
    ik_extra_info,
    target_group,
)
from arm_kinematics_gate.errors import NoDecompositionError, PeerModelError
from arm_kinematics_gate.ik import (
    AnalyticSolver,
    IKResult,
    PeerName,
    Solver,
    SolverName,
    Target,
    make_solver,
    solver_name,
)
from arm_kinematics_gate.ik.peers import peer_unavailable
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.task import TaskTarget

# The sampled set: joint vectors drawn uniformly in the joint ranges from this generator
# seed, mapped to targets by MuJoCo's FK, so every target is reachable.
SAMPLED_SEED = 20_240_804
SAMPLED_COUNT = 50

# The throughput batch: 1,000 more FK-sampled position targets, from another seed.
BATCH_SEED = 20_261_111
BATCH_COUNT = 1_000

# The tolerances of the growth table [m].
TOLERANCES = (1e-6, 1e-8, 1e-10, 1e-12)

# Targets per set when benchmarks are disabled (the default `pytest` smoke-runs every
# benchmark once): the batch and the peers' sets run on this many, so the smoke run checks
# each row's code path without paying for a thousand solves of a slow peer.
SMOKE_COUNT = 5

# Configurations of the batched hand FK (one call evaluates them all).
FK_SEED = 7
FK_BATCH = 1_000

Kind = Literal["position", "pose"]
KINDS: tuple[Kind, ...] = ("position", "pose")
# A target set of the sampled set or the batch, as position and as full-pose targets.
TargetSets = dict[Kind, list[Target]]
T = TypeVar("T")


def bench_solver(name: str, arm: Arm, **params: Any) -> Solver:
    """``make_solver``, or a skip saying why the solver cannot run on this arm.

    A peer's package may not be installed (the skip names the extra); the arm's chain may
    have no known analytic decomposition, or a peer's own reader cannot model it (the skip is
    the refusal's message: a finding about that peer, listed in the report).
    """
    key = solver_name(name)
    if isinstance(key, PeerName) and (reason := peer_unavailable(key)) is not None:
        pytest.skip(reason)
    try:
        return make_solver(key, arm, **params)
    except (NoDecompositionError, PeerModelError) as exc:
        pytest.skip(str(exc))


def fk_poses(arm: Arm, seed: int, count: int) -> np.ndarray:
    """(count, 4, 4) MuJoCo FK poses of joint vectors drawn uniformly in the ranges from seed."""
    return arm.mujoco.forward(uniform_configs(arm.spec, np.random.default_rng(seed), count))


def fk_targets(poses: np.ndarray, kind: Kind) -> list[Target]:
    """Targets at (m, 4, 4) poses [m]: their positions, or for ``pose`` the whole poses."""
    return [Target(p[:3, 3], p[:3, :3] if kind == "pose" else None) for p in poses]


def task_pose(task_target: TaskTarget) -> Target:
    """A task target's pose, or a skip when the target has no orientation."""
    if task_target.rotation is None:
        pytest.skip(f"target {task_target.name!r} has no orientation")
    return Target(np.array(task_target.position), np.array(task_target.rotation))


def best_output(solver: AnalyticSolver, target: Target, solution: Any) -> IKResult:
    """The best output of one bare EAIK call, judged by MuJoCo FK (outside any timing).

    A converged output if there is one (exact, inside the limits, within the tolerances),
    else the one nearest the pose. A call with no output at all fails the benchmark.

    Args:
        solver: the analytic solver whose ``robot`` made the call.
        target: the pose given to the call.
        solution: the call's return value (an ``EAIK.IKSolution``).
    """
    judged = solver.judge_outputs(target, solution)
    if not judged:
        pytest.fail(f"the bare EAIK call gave no output for the pose {target}")
    return min(
        judged,
        key=lambda r: (not r.converged, r.position_error, r.orientation_error or 0.0),
    )


def bench_pass(config: pytest.Config) -> tuple[int, int]:
    """This child run's pass of the benchmark run, and the run's number of passes.

    ``kinematics bench`` times the suite in several passes (:mod:`arm_kinematics_gate.bench.passes`)
    and gives each its ``--bench-pass=K/N`` (1-based); a run started by hand is one pass.

    Returns:
        (index from 0, count).
    """
    text = str(config.getoption("bench_pass"))
    index, _, count = text.partition("/")
    if not (index.isdigit() and count.isdigit() and 1 <= int(index) <= int(count)):
        raise pytest.UsageError(f"--bench-pass={text}: must be K/N with 1 <= K <= N")
    return int(index) - 1, int(count)


def timed_once_per_run(config: pytest.Config) -> None:
    """Skip a row that the run times in one round in every pass but the first.

    One round of such a row lasts 15-35 s (ikpy over the 1,000-target batch): timing it in
    each pass would add minutes to a run.
    """
    index, count = bench_pass(config)
    if index > 0:
        pytest.skip(f"one round per run: timed in pass 1 of {count}")


def solve_all(
    solver: Solver, targets: Sequence[Target], seed: npt.ArrayLike | None
) -> list[IKResult]:
    """Solve every target from the same seed: one benchmark round of a set."""
    return [solver.solve(target, seed) for target in targets]


@dataclass(frozen=True)
class Bench:
    """What one benchmark works with (the ``bench`` fixture).

    Attributes:
        benchmark: pytest-benchmark's fixture of the test.
        config: the run's configuration (rounds, passes).
        arm: the arm benchmarked.
        zero_seed: (n,) the chapter's zero seed, clipped into the joint ranges [rad].
    """

    benchmark: BenchmarkFixture
    config: pytest.Config
    arm: Arm
    zero_seed: np.ndarray

    def trimmed(self, targets: Sequence[T]) -> Sequence[T]:
        """The targets a set benchmark solves: the first :data:`SMOKE_COUNT` in an untimed run."""
        return targets[:SMOKE_COUNT] if self.benchmark.disabled else targets

    def set_rounds(self, *, share: int = 3) -> int:
        """Rounds of a benchmark that solves a whole set per round: the minimum rounds / ``share``.

        A set round lasts from a hundredth of a second (ours over 50 targets) to tens of seconds
        (ikpy over 1,000), so these benchmarks take a fixed count instead of filling
        pytest-benchmark's time budget; each round already averages over its set (the full run:
        10 rounds of the 50 sampled targets, 3 of the 1,000-target batch with ``share=10``).
        """
        return max(1, int(self.config.getoption("benchmark_min_rounds")) // share)

    def timed(self, function: Callable[..., T], args: tuple[Any, ...], rounds: int | None) -> T:
        """``function(*args)`` timed: ``rounds`` rounds of one call, None for pytest-benchmark's."""
        if rounds is None:
            return self.benchmark(function, *args)
        result: T = self.benchmark.pedantic(  # type: ignore[no-untyped-call]  # untyped upstream
            function, args, rounds=rounds
        )
        return result

    def time_set(
        self,
        row: str,
        solver: Solver,
        targets: Sequence[Target],
        rounds: int | None,
        *,
        series: str | None = None,
    ) -> list[IKResult]:
        """Time :func:`solve_all` from the zero seed, record the row's figures; the results."""
        results = self.timed(solve_all, (solver, targets, self.zero_seed), rounds)
        self.benchmark.extra_info.update(ik_extra_info(row, results, series=series))
        return results

    def solve_at(
        self, task_target: TaskTarget, row: str, solver: Solver, target: Target
    ) -> IKResult:
        """Time one solve of a task target's position or pose from the zero seed, in its group."""
        self.benchmark.group = target_group(task_target.name)
        result = self.benchmark(solver.solve, target, self.zero_seed)
        self.benchmark.extra_info.update(ik_extra_info(row, [result]))
        return result


def bare_calls(solver: AnalyticSolver, poses: Sequence[np.ndarray]) -> list[Any]:
    """The bare EAIK call on each (4, 4) pose: one benchmark round of a set."""
    calculate = solver.robot.calculate_IK
    return [calculate(pose) for pose in poses]


def closed_form_call(
    row: str, solver: AnalyticSolver, targets: Sequence[Target] | np.ndarray, seed: np.ndarray
) -> tuple[Callable[..., Any], tuple[Any, ...], Callable[[Any], list[IKResult]]]:
    """The timed call of a closed-form row on a set, its arguments, and its outputs judged.

    The rows are :mod:`~arm_kinematics_gate.bench.suite.test_ik_analytic`'s; the bare calls'
    poses are built, and every output judged, outside the timed call.

    Args:
        row: ``analytic``, ``eaik`` or either with the batched suffix.
        solver: the arm's analytic solver.
        targets: pose targets, or their (m, 4, 4) poses [m] (``solve_many``'s own input).
        seed: (n,) the seed of the analytic rows [rad].
    """
    series = row.removesuffix(BATCHED_SUFFIX)
    if series not in (ANALYTIC_ROW, EAIK_ROW):  # a typo must not time eaik's batched call
        raise ValueError(f"not a closed-form row: {row!r}")
    if row == ANALYTIC_ROW:
        return solve_all, (solver, targets, seed), list
    if series == ANALYTIC_ROW:
        return solver.solve_many, (targets, seed), list
    given = fk_targets(targets, "pose") if isinstance(targets, np.ndarray) else targets
    poses = [solver.eaik_pose(t) for t in given]

    def judged(outputs: Any) -> list[IKResult]:
        return [best_output(solver, t, o) for t, o in zip(given, outputs, strict=True)]

    if row == EAIK_ROW:
        return bare_calls, (solver, poses), judged
    return solver.robot.calculate_IK_batched, (poses, 1), judged


def check_closed_form(row: str, solver: AnalyticSolver, results: Sequence[IKResult]) -> None:
    """analytic solves every reachable pose; the bare call's best output reaches each pose.

    The bare call's outputs are exact (errors within the tolerances) but not chosen for the
    limits: whether the best one lies inside them is its success column, not a check.
    """
    if row.startswith(ANALYTIC_ROW):
        assert all(r.converged for r in results), [r for r in results if not r.converged]
    assert max(r.position_error for r in results) <= solver.tolerance
    assert max(r.orientation_error or 0.0 for r in results) <= solver.orientation_tolerance


def assert_ours_solves_all(solver: str, results: Sequence[IKResult]) -> None:
    """Ours must solve every target: its own floor.

    Any other solver's count is its success column in the report, never a failure: a peer or
    baseline that solves few targets of an arm is a finding about it.
    """
    if solver == SolverName.OURS:
        missed = [r.position_error for r in results if not r.converged]
        assert not missed, f"ours missed {len(missed)} of {len(results)} targets: {missed}"
