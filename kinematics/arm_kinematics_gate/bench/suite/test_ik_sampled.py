"""IK over 50 FK-sampled targets from the zero seed: one round solves the whole set.

A round is the set rather than one target so that each round weighs easy and hard targets
alike and the IQR measures timing noise, not the spread between targets; the report divides
by 50 to give the time per target.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import Group, ik_extra_info
from arm_kinematics_gate.bench.suite.cases import solve_all
from arm_kinematics_gate.ik import Target, make_solver

pytestmark = pytest.mark.benchmark(group=Group.IK_SAMPLED.value)

# The baselines are measured, not endorsed: from the zero seed ikpy and the chapter's DLS miss
# a few targets (limits, local minima). Their floor only catches a broken wrapper (a wrong
# joint convention solves next to nothing); ours must solve every target.
BASELINE_FLOOR = 0.5


@pytest.mark.parametrize(
    ("solver", "row", "kind", "min_success"),
    [
        ("ikpy", "ikpy", "position", BASELINE_FLOOR),
        ("dls-numeric", "dls-numeric", "position", BASELINE_FLOOR),
        ("dls-mujoco", "dls-mujoco", "position", BASELINE_FLOOR),
        ("ours", "ours", "position", 1.0),
        ("ikpy-pose", "ikpy-pose", "pose", BASELINE_FLOOR),
        ("ours", "ours-pose", "pose", 1.0),
    ],
)
def test_solver_on_sampled_targets(
    benchmark: BenchmarkFixture,
    arm: Arm,
    zero_seed: np.ndarray,
    sampled_targets: dict[Literal["position", "pose"], list[Target]],
    solver: str,
    row: str,
    kind: Literal["position", "pose"],
    min_success: float,
) -> None:
    """Each solver solves at least its floor of the sampled set (ours: all of it)."""
    ik = make_solver(solver, arm)
    targets = sampled_targets[kind]
    results = benchmark(solve_all, ik, targets, zero_seed)
    benchmark.extra_info.update(ik_extra_info(row, results))
    solved = sum(r.converged for r in results)
    assert solved >= min_success * len(targets), [r.position_error for r in results]
