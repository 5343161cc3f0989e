"""Development benchmarks (not shipped): where the microseconds of one LM iteration of ours go.

Run with ``pytest benchmarks --benchmark-enable -n0`` (the project's addopts disable timing and
start xdist workers, under which pytest-benchmark does not time). Each benchmark times one part
of an iteration at a mid-range CX4 configuration - MuJoCo's pose, its Jacobian, the damped step,
the limit pass, the task error - and the whole solve at PICK, for ours and pinocchio's CLIK
beside it, so a change to ours shows which part it moved. Ratios within one run are the
figures; the machine's load moves the microseconds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.suite.cases import bench_solver
from arm_kinematics_gate.ik import OurSolver, PeerName, Target, default_seed, make_solver
from arm_kinematics_gate.model.task import load_task
from tests.arms import CX4_EE, CX4_MJCF, CX4_TASK


@pytest.fixture(scope="module")
def arm() -> Arm:
    return Arm.load(CX4_MJCF, CX4_EE)


@pytest.fixture(scope="module")
def pick() -> Target:
    """The task table's PICK position."""
    return Target(np.array(load_task(CX4_TASK).target("pick").position))


@pytest.fixture(scope="module")
def ours(arm: Arm) -> OurSolver:
    solver = make_solver("ours", arm)
    assert isinstance(solver, OurSolver)
    return solver


def parts(solver: OurSolver, arm: Arm, goal: Target) -> dict[str, Callable[[], object]]:
    """One call of each part of an iteration, at a configuration inside every range."""
    q = (arm.spec.lower.clip(-1, 1) + arm.spec.upper.clip(-1, 1)) / 2 + 0.1
    state = solver._states[0]
    state.kinematics(q)
    state.jacobian_at_pose(angular=False)
    error, _, _ = solver._error(goal, state, None)
    jac = state.jacobian[:3]
    return {
        "kinematics": lambda: state.kinematics(q),
        "jacobian": lambda: state.jacobian_at_pose(angular=False),
        "step": lambda: solver._step(q, jac, error, 1e-6, None, None, 1.0),
        "limits": lambda: solver._within(q + 0.01),
        "error": lambda: solver._error(goal, state, None),
    }


@pytest.mark.parametrize("part", ["kinematics", "jacobian", "step", "limits", "error"])
def test_iteration_part(
    benchmark: BenchmarkFixture, arm: Arm, ours: OurSolver, pick: Target, part: str
) -> None:
    """One part of an LM iteration of ours."""
    benchmark.group = "ours-iteration"
    benchmark(parts(ours, arm, pick)[part])


@pytest.mark.parametrize("name", ["ours", *(p.value for p in PeerName)])
def test_solve_at_pick(benchmark: BenchmarkFixture, arm: Arm, pick: Target, name: str) -> None:
    """A whole PICK solve from the zero seed: ours beside the peers (skipped without [peers])."""
    benchmark.group = "pick-solve"
    solver = bench_solver(name, arm)
    result = benchmark(solver.solve, pick, default_seed(arm.spec))
    assert result.converged
