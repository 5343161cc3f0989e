"""IK over 50 FK-sampled targets from the zero seed: one round solves the whole set.

A round is the set rather than one target so that each round weighs easy and hard targets
alike and the IQR measures timing noise, not the spread between targets; the report divides
by 50 to give the time per target.
"""

from __future__ import annotations

import pytest

from arm_kinematics_gate.bench.schema import Group
from arm_kinematics_gate.bench.suite.cases import Bench, Kind, TargetSets, assert_ours_solves_all
from arm_kinematics_gate.ik import make_solver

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
    bench: Bench, sampled_targets: TargetSets, solver: str, row: str, kind: Kind
) -> None:
    """Each solver over the sampled set, judged by MuJoCo FK; ours solves all of it."""
    ik = make_solver(solver, bench.arm)
    results = bench.time_set(row, ik, sampled_targets[kind], rounds=None)
    assert_ours_solves_all(solver, results)
