"""Throughput and growth: a batch of 1,000 FK-sampled targets, and time against the tolerance.

The batch group solves 1,000 position targets per round from the zero seed; its time per
target is a solver's throughput on a workload larger than the sampled set, rare hard targets
included. The tolerance group solves the sampled position set at each tolerance of
:data:`~arm_kinematics_gate.bench.suite.cases.TOLERANCES` (1e-6 to 1e-12 m), one row per solver and
tolerance, for the report's growth table and chart. Both run a fixed number of rounds
(:func:`~arm_kinematics_gate.bench.suite.cases.set_rounds`); disabled (the default ``pytest``), they
check each row's code path on a few targets only.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import Group, ik_extra_info, tolerance_row
from arm_kinematics_gate.bench.suite.cases import (
    TOLERANCES,
    assert_ours_solves_all,
    bench_solver,
    set_rounds,
    smoke_trimmed,
    solve_rounds,
)
from arm_kinematics_gate.ik import PeerName, Target

PEERS = {s.value for s in PeerName}

# ikpy and the chapter's DLS are measured as baselines (the group's speed-ups divide ikpy's
# time), the peers beside them: how many targets each solves is the success column, never a
# failure; ours must solve the whole batch. Every answer of ours and the baselines stays inside
# the limits (they clip); a peer's counts as solved only inside them.
BATCH_SOLVERS = ["ikpy", "dls-mujoco", "ours", "pinocchio", "mink"]
# At each tolerance: ours and the numeric peers, with the tolerance as their only parameter.
GROWTH_SOLVERS = ["ours", "pinocchio", "mink"]


@pytest.mark.parametrize("solver", BATCH_SOLVERS)
def test_batch_throughput(
    benchmark: BenchmarkFixture,
    pytestconfig: pytest.Config,
    arm: Arm,
    zero_seed: np.ndarray,
    batch_targets: list[Target],
    solver: str,
) -> None:
    """Each solver over the 1,000-target batch, inside the limits; ours solves every target."""
    benchmark.group = Group.IK_BATCH.value
    ik = bench_solver(solver, arm)
    targets = smoke_trimmed(benchmark, batch_targets)
    # ikpy takes about 25 ms a target: one round of the batch is its whole measurement.
    rounds = 1 if solver == "ikpy" else set_rounds(pytestconfig, share=10)
    results = solve_rounds(benchmark, rounds, ik, targets, zero_seed)
    benchmark.extra_info.update(ik_extra_info(solver, results))
    assert all(r.within_bounds for r in results if r.converged or solver not in PEERS)
    assert_ours_solves_all(solver, results)


@pytest.mark.parametrize("tolerance", TOLERANCES, ids=lambda t: f"{t:.0e}")
@pytest.mark.parametrize("solver", GROWTH_SOLVERS)
def test_time_against_tolerance(
    benchmark: BenchmarkFixture,
    pytestconfig: pytest.Config,
    arm: Arm,
    zero_seed: np.ndarray,
    sampled_targets: dict[Literal["position", "pose"], list[Target]],
    solver: str,
    tolerance: float,
) -> None:
    """Each solver over the sampled position set at the tolerance, every error within it."""
    benchmark.group = Group.IK_TOLERANCE.value
    ik = bench_solver(solver, arm, tolerance=tolerance)
    targets = smoke_trimmed(benchmark, sampled_targets["position"])
    results = solve_rounds(benchmark, set_rounds(pytestconfig), ik, targets, zero_seed)
    benchmark.extra_info.update(
        ik_extra_info(tolerance_row(solver, tolerance), results, series=solver)
    )
    assert all(r.position_error <= tolerance for r in results if r.converged)
    assert_ours_solves_all(solver, results)
