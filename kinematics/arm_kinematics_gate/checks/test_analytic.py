"""Closed-form IK (EAIK): complete, exact, honest, and the fourth oracle of the iterative IK.

For an arm with a known decomposition (a 7-joint arm with one joint locked: the last whose
lock leaves one), every configuration inside the limits is among the analytic solutions of
its own pose and every solution reaches that pose; every converged pose answer of the
iterative solvers is one of the analytic solutions; a pose out of reach has none. An arm
without a known decomposition skips these checks, the reason naming its kinematic family.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.solvers import (
    ANALYTIC_TOLERANCE,
    RECOVERY_RAD,
    SINGULAR_SIGMA,
    analytic_or_skip,
    free_sigma_min,
    suite_solver,
)
from arm_kinematics_gate.checks.strategies import positions_beyond, rotations
from arm_kinematics_gate.errors import NoDecompositionError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M
from arm_kinematics_gate.ik import AnalyticSolver, IKResult, SolverName, Target
from arm_kinematics_gate.ik.analytic import configuration_distance
from arm_kinematics_gate.ik.decomposition import lockable_joints
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.verify.junit import RecordFigure

# A converged iterative answer with pose error e lies within |e| / sigma_min(J) of an exact
# solution to first order; twice that (plus EAIK's own 1e-9) allows for the second order.
LINEARISATION_MARGIN = 2.0


@pytest.fixture(scope="module")
def analytic(arm: Arm) -> AnalyticSolver:
    """The arm's analytic solver, a 7-joint arm's last lockable joint held at mid-range.

    The checks skip, naming the kinematic family, when the arm has no known decomposition.
    """
    lockable = list(lockable_joints(arm.spec).items())
    return analytic_or_skip(arm, lock=dict(lockable[-1:]))


def test_every_configuration_is_among_the_solutions_of_its_pose_and_each_reaches_it(
    arm: Arm, analytic: AnalyticSolver, record_figure: RecordFigure
) -> None:
    """Completeness: the analytic set of FK(q) holds q; every member reaches FK(q) to 1e-9.

    A q nearer singular than SINGULAR_SIGMA that is not among them is counted, not missing.
    """
    count = budget(dev=20, ci=100, thorough=1000)
    missing: list[np.ndarray] = []
    singular = 0
    branches, within, solutions, worst_m, worst_rad = [], [], [], 0.0, 0.0
    for q in analytic.with_lock(uniform_configs(arm.spec, np.random.default_rng(2028), count)):
        found = analytic.solve_all(arm.mujoco.forward(q))
        members = [s for b in found.exact for s in b.solutions]
        for s in members:
            assert s.orientation_error is not None
            assert s.position_error <= ANALYTIC_TOLERANCE, f"{s.q!r} misses by {s.position_error} m"
            assert s.orientation_error <= ANALYTIC_TOLERANCE, f"{s.q!r}: {s.orientation_error} rad"
            assert s.converged == s.within_bounds, f"{s.q!r}: flag {s.converged}"
            worst_m, worst_rad = max(worst_m, s.position_error), max(worst_rad, s.orientation_error)
        nearest = min((configuration_distance(arm.spec, s.q, q) for s in members), default=np.inf)
        if nearest > RECOVERY_RAD and free_sigma_min(analytic, q) < SINGULAR_SIGMA:
            singular += 1
        elif nearest > RECOVERY_RAD:
            missing.append(q)
        branches.append(len(found.exact))
        within.append(sum(b.within_limits for b in found.exact))
        solutions.append(len(found.converged))
    record_figure("analytic_family", analytic.family)
    record_figure("analytic_poses", count)
    record_figure("analytic_found_rate", 1 - len(missing) / (count - singular))
    record_figure("analytic_singular_excluded", singular)
    record_figure("analytic_branches_per_pose", _spread(branches))
    record_figure("analytic_branches_within_limits_per_pose", _spread(within))
    record_figure("analytic_solutions_within_limits_per_pose", _spread(solutions))
    record_figure("analytic_worst_error_m", worst_m)
    record_figure("analytic_worst_error_rad", worst_rad)
    assert not missing, f"{len(missing)}/{count} configurations not found, e.g. q={missing[0]!r}"


def _spread(values: list[int]) -> str:
    return f"mean {np.mean(values):.2f}, min {min(values)}, max {max(values)}"


def locked_at(analytic: AnalyticSolver, q: np.ndarray) -> AnalyticSolver:
    """The solver with its locked joints held at their values in q (n,) instead."""
    spec = analytic.arm.spec
    index = [spec.joint_names.index(name) for name in analytic.lock]
    # A converged answer may sit on a limit up to the bounds slack; a lock may not.
    held = np.clip(q[index], spec.lower[index], spec.upper[index]).tolist()
    return AnalyticSolver(analytic.arm, lock=dict(zip(analytic.lock, held, strict=True)))


def assert_is_an_analytic_solution(arm: Arm, analytic: AnalyticSolver, answer: IKResult) -> float:
    """Assert a converged pose answer lies on an analytic solution; return its distance [rad].

    A 7-joint answer is compared with the solutions for its own value of the locked joint.
    """
    if analytic.lock:
        analytic = locked_at(analytic, answer.q)
    pose = arm.mujoco.forward(answer.q)
    sigma_min = free_sigma_min(analytic, answer.q)
    error = float(np.hypot(answer.position_error, answer.orientation_error or 0.0))
    bound = LINEARISATION_MARGIN * error / sigma_min + RECOVERY_RAD
    members = [s.q for b in analytic.solve_all(pose).exact for s in b.solutions]
    distance = float(np.min(configuration_distance(arm.spec, np.array(members), answer.q)))
    assert distance <= bound, f"{answer.solver} answer {answer.q!r} is {distance:.3g} rad off"
    return distance


@pytest.mark.parametrize(
    ("name", "counts"),
    [(SolverName.OURS, (5, 30, 500)), (SolverName.IKPY_POSE, (3, 10, 100))],
)
def test_every_converged_pose_answer_of_an_iterative_solver_is_an_analytic_solution(
    arm: Arm,
    analytic: AnalyticSolver,
    name: SolverName,
    counts: tuple[int, int, int],
    record_figure: RecordFigure,
) -> None:
    """The fourth oracle: a converged pose answer of ours or ikpy lies on an analytic branch."""
    count = budget(dev=counts[0], ci=counts[1], thorough=counts[2])
    solver = suite_solver(arm, name)
    converged, unjudged, worst = 0, 0, 0.0
    for q in uniform_configs(arm.spec, np.random.default_rng(2029), count):
        answer = solver.solve(arm.mujoco.forward(q))
        if not answer.converged:
            continue
        converged += 1
        try:
            worst = max(worst, assert_is_an_analytic_solution(arm, analytic, answer))
        except NoDecompositionError:
            unjudged += 1  # a 7-joint answer whose locked-joint value has no decomposition
    record_figure(f"analytic_oracle_answers[{name}]", converged)
    record_figure(f"analytic_oracle_unjudged[{name}]", unjudged)
    record_figure(f"analytic_oracle_worst_distance_rad[{name}]", worst)


@check_settings(max_examples=budget(dev=10, ci=50, thorough=1000))
@given(data=st.data())
def test_a_pose_out_of_reach_has_no_converged_solution(
    analytic: AnalyticSolver, workspace: tuple[np.ndarray, float], data: st.DataObject
) -> None:
    """Beyond the workspace sphere no branch converges, each error is at least the gap."""
    centre, radius = workspace
    position = data.draw(positions_beyond(centre, radius, (1e-3, 2.0)), label="position")
    target = Target(position, data.draw(rotations(), label="rotation"))
    gap = float(np.linalg.norm(position - centre)) - radius
    found = analytic.solve_all(target)
    assert not found.converged
    assert all(s.position_error >= gap - FK_POSITION_M for s in found.solutions)
    assert not analytic.solve(target).converged
