"""Shared IK test setup: solvers configured as the suite judges them, and matching targets."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import NoDecompositionError
from arm_kinematics_gate.ik import AnalyticSolver, Solver, SolverName, Target, make_solver
from arm_kinematics_gate.ik.result import BOUNDS_SLACK

POSE_SOLVERS = frozenset({SolverName.IKPY_POSE, SolverName.ANALYTIC})
# Solvers at 2-25 ms a solve (ikpy, and DLS differencing the Python hand FK): properties run
# them on fewer examples than the sub-millisecond MuJoCo-Jacobian solvers.
SLOW_SOLVERS = (
    SolverName.IKPY,
    SolverName.IKPY_POSE,
    SolverName.IKPY_REGULARIZED,
    SolverName.DLS_NUMERIC,
)
# Not the closed-form solver: it exists only for arms with a known decomposition, and
# test_analytic.py checks it there (and skips, naming the family, elsewhere).
FAST_SOLVERS = tuple(n for n in SolverName if n not in (*SLOW_SOLVERS, SolverName.ANALYTIC))

# The suite asks 1e-6 m of every solver and 1e-9 m (and 1e-9 rad) of ours and the analytic one.
SUITE_TOLERANCE = 1e-6
OURS_TOLERANCE = 1e-9
ANALYTIC_TOLERANCE = 1e-9
# The original configuration is found to this [rad]: EAIK recovers it to <= 3e-11 rad on the
# arms here (worst of 300 poses each); 1e-9 is the solver's own pose tolerance.
RECOVERY_RAD = 1e-9
# Within this of singular (sigma_min of the free joints' Jacobian) the solutions of a pose merge
# into a continuum of which EAIK returns representatives: a configuration there lies on it
# without being one (a wrist singularity: j4 + j6 fixed, EAIK gives one split). Away from it
# EAIK recovers q to about 6e-17 / sigma rad on the CX4 (4e-12 rad at 1e-5), far inside
# RECOVERY_RAD: a configuration nearer singular than this that is not recovered is counted as
# excluded (a figure of the check), never as missing.
SINGULAR_SIGMA = 1e-5


def suite_solver(arm: Arm, name: SolverName) -> Solver:
    """A solver configured as the suite judges it.

    The chapter's DLS stops at its own 1e-4 m tolerance, so it runs at the suite's 1e-6 m
    instead; every other solver keeps its defaults.
    """
    if name in (SolverName.DLS_NUMERIC, SolverName.DLS_MUJOCO):
        return make_solver(name, arm, tolerance=SUITE_TOLERANCE)
    return make_solver(name, arm)


def free_sigma_min(analytic: AnalyticSolver, q: npt.ArrayLike) -> float:
    """Smallest singular value of the Jacobian (6, free joints) at q (n,): m/rad and 1/1.

    The free joints are those the analytic solver solves for (every one but a locked joint).
    """
    arm = analytic.arm
    _, jac = arm.mujoco.jacobian(np.asarray(q, dtype=float))
    free = [i for i, name in enumerate(arm.spec.joint_names) if name not in analytic.lock]
    return float(np.linalg.svd(jac[:, free], compute_uv=False)[-1])


def analytic_or_skip(arm: Arm, **params: Any) -> AnalyticSolver:
    """The arm's analytic solver, or a skip of the calling check saying why there is none.

    The skip is for an arm without a known decomposition (a 7-joint arm without ``lock``, for
    one): the analytic solver does not exist there. Its reason is the refusal's message: the
    kinematic family, and the axes that just miss a pattern EAIK solves, if any.
    """
    try:
        return AnalyticSolver(arm, **params)
    except NoDecompositionError as exc:
        pytest.skip(str(exc))


def target_for(name: SolverName, position: npt.ArrayLike, rotation: npt.ArrayLike) -> Target:
    """The target a solver is given: pose solvers get the orientation too."""
    p = np.asarray(position, float)
    return Target(p, np.asarray(rotation, float)) if name in POSE_SOLVERS else Target(p)


def assert_within_limits(arm: Arm, q: np.ndarray) -> None:
    """Assert q (n,) is inside the joint ranges, up to the round-off slack of a clipped limit."""
    assert np.all(q >= arm.spec.lower - BOUNDS_SLACK), f"below a lower limit: {q!r}"
    assert np.all(q <= arm.spec.upper + BOUNDS_SLACK), f"above an upper limit: {q!r}"
