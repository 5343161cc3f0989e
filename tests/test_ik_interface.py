"""The IK interface: solvers by name, validated parameters, targets and seeds."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.solvers import POSE_SOLVERS
from arm_kinematics_gate.errors import (
    JointVectorError,
    SolverParameterError,
    TargetError,
)
from arm_kinematics_gate.ik import SolverName, Target, default_seed, evaluate, make_solver
from arm_kinematics_gate.ik.result import evaluate_many
from arm_kinematics_gate.model.sampling import uniform_configs


def test_every_named_solver_is_built_and_names_itself(arm: Arm) -> None:
    """make_solver builds each SolverName, and results carry that name."""
    for name in SolverName:
        solver = make_solver(name, arm)
        assert solver.name is name
        pose = arm.mujoco.forward(default_seed(arm.spec))
        assert solver.solve(pose if name in POSE_SOLVERS else pose[:3, 3]).solver == name


@pytest.mark.parametrize(
    "name",
    [SolverName.DLS_MUJOCO, SolverName.DLS_NUMERIC, SolverName.IKPY, SolverName.IKPY_POSE],
)
def test_solvers_refuse_targets_they_cannot_judge(arm: Arm, name: SolverName) -> None:
    """Position-only DLS and ikpy refuse pose targets; ikpy's pose mode refuses positions."""
    pose = np.eye(4)
    pose[:3, 3] = arm.mujoco.position(default_seed(arm.spec))
    target = pose[:3, 3] if name is SolverName.IKPY_POSE else Target(pose[:3, 3], pose[:3, :3])
    with pytest.raises(TargetError):
        make_solver(name, arm).solve(target)


@pytest.mark.parametrize(
    "seed", [lambda n: np.zeros(n + 2), lambda n: np.full(n, np.nan), lambda n: np.full(n, 100.0)]
)
def test_bad_seeds_raise_joint_vector_error(arm: Arm, seed) -> None:  # type: ignore[no-untyped-def]
    """Full-length ikpy vectors, NaN and out-of-range seeds raise JointVectorError."""
    with pytest.raises(JointVectorError, match=arm.spec.joint_names[0]):
        make_solver(SolverName.OURS, arm).solve([0.3, 0.0, 0.3], seed=seed(arm.spec.n_joints))


def test_continuity_mode_works_with_unlimited_joints() -> None:
    """An unlimited hinge has no limit to avoid: continuity mode solves without warnings."""
    model = mujoco.MjModel.from_xml_string(
        """<mujoco><compiler angle="radian"/><worldbody>
             <body name="a" pos="0 0 0.1"><joint name="j1" axis="0 0 1" limited="false"/>
               <geom size=".05"/>
               <body name="b" pos="0.3 0 0"><joint name="j2" axis="0 1 0" range="-2 2"/>
                 <geom size=".05"/><site name="tip" pos="0.2 0 0"/></body></body>
           </worldbody></mujoco>"""
    )
    arm = Arm.from_model(model, "tip")
    target = arm.mujoco.position([0.7, 0.4])
    result = make_solver(SolverName.OURS, arm, continuity=True).solve(target, seed=[0.6, 0.3])
    assert result.converged


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"continuity": True, "max_restarts": 5}, "continuity mode never restarts"),
        ({"seed_gain": 0.3}, "applies to continuity mode only"),
        ({"limit_gain": 0.1}, "applies to continuity mode only"),
        ({"continuity": True, "seed_gain": 0.0}, "must be a finite number > 0"),
        ({"continuity": True, "seed_gain": 1.5}, "must be <= 1"),
        ({"continuity": True, "limit_gain": -0.1}, "must be >= 0"),
    ],
)
def test_conflicting_or_mode_less_parameters_of_ours_are_refused(
    arm: Arm, params: dict[str, object], message: str
) -> None:
    """No parameter of ours is silently ignored: mode-specific ones need their mode."""
    with pytest.raises(SolverParameterError, match=message):
        make_solver(SolverName.OURS, arm, **params)


def test_evaluate_many_judges_each_row_as_evaluate_does(arm: Arm) -> None:
    """The batch judge gives evaluate's result row by row: poses, positions, off-limit rows."""
    rng = np.random.default_rng(6)
    q = uniform_configs(arm.spec, rng, 12)
    q[0, 1] = arm.spec.upper[1] + 0.1  # outside the limits
    poses = arm.mujoco.forward(uniform_configs(arm.spec, rng, 12))
    targets = [Target(p[:3, 3], p[:3, :3] if i % 2 else None) for i, p in enumerate(poses)]
    options = {"solver": SolverName.OURS, "iterations": 0, "tolerance": 1e-9}
    batch = evaluate_many(arm, targets, q, orientation_tolerance=1e-9, **options)
    for row, target, judged in zip(q, targets, batch, strict=True):
        single = evaluate(arm, target, row, orientation_tolerance=1e-9, **options)
        np.testing.assert_array_equal(judged.q, single.q)
        assert (judged.converged, judged.within_bounds) == (single.converged, single.within_bounds)
        # The same sums in another order (einsum vs dot): equal to the last bits.
        assert judged.position_error == pytest.approx(single.position_error, rel=1e-15)
        if single.orientation_error is None:
            assert judged.orientation_error is None
        else:
            assert judged.orientation_error == pytest.approx(single.orientation_error, rel=1e-15)
