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
from arm_kinematics_gate.bench.suite.cases import assert_ours_solves_all, solve_all
from arm_kinematics_gate.ik import Target, make_solver

pytestmark = pytest.mark.benchmark(group=Group.IK_SAMPLED.value)


# The baselines are measured, not endorsed: from the zero seed ikpy and the chapter's DLS miss
# targets (limits, local minima), which their success column shows; ours must solve every one.
@pytest.mark.parametrize(
    ("solver", "row", "kind"),
    [
        ("ikpy", "ikpy", "position"),
        ("dls-numeric", "dls-numeric", "position"),
        ("dls-mujoco", "dls-mujoco", "position"),
        ("ours", "ours", "position"),
        ("ikpy-pose", "ikpy-pose", "pose"),
        ("ours", "ours-pose", "pose"),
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
) -> None:
    """Each solver over the sampled set, judged by MuJoCo FK; ours solves all of it."""
    ik = make_solver(solver, arm)
    targets = sampled_targets[kind]
    results = benchmark(solve_all, ik, targets, zero_seed)
    benchmark.extra_info.update(ik_extra_info(row, results))
    assert_ours_solves_all(solver, results)
