"""The analytic solver: EAIK's decomposition of the spec, every branch, turns, locks, refusals.

Its completeness, exactness and oracle checks on the configured arm are shipped checks
(arm_kinematics_gate.checks.test_analytic); these are the solver's own properties on the CX4, the
Menagerie arms and tiny inline arms.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.solvers import RECOVERY_RAD, SINGULAR_SIGMA, free_sigma_min
from arm_kinematics_gate.checks.tolerances import assert_poses_agree
from arm_kinematics_gate.errors import (
    JointVectorError,
    NoDecompositionError,
    SolverParameterError,
    TargetError,
)
from arm_kinematics_gate.ik import AnalyticSolver, SolverName, Target, evaluate, make_solver
from arm_kinematics_gate.ik.analytic import (
    BATCH_CHUNK,
    DUPLICATE_RAD,
    TWO_PI,
    branch_distance,
    configuration_distance,
)
from arm_kinematics_gate.ik.batch import hand_fk_agrees
from arm_kinematics_gate.ik.decomposition import lockable_joints
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.task import load_task
from tests.arms import ARX_L5, CX4_TASK, OTHER_ARMS, MenagerieArm
from tests.model_edits import edited, shift_body

# Found configurations and solutions agree with the originals to the solver's 1e-9 (EAIK's
# own recovery error is <= 3e-11 rad on these arms).
FOUND_RAD = 1e-9


@pytest.fixture(scope="module")
def panda() -> Arm:
    """The Menagerie Panda (7 joints) with its attachment site, loaded once."""
    return Arm.load(OTHER_ARMS[1].mjcf, OTHER_ARMS[1].end_effector)


def wrist_arm(joints: tuple[str, ...] = ("",) * 6) -> Arm:
    """A 6R arm with a spherical wrist (the CX4's family); ``joints`` are extra attributes."""
    j = [f'name="j{i + 1}" {extra}' for i, extra in enumerate(joints)]
    model = mujoco.MjModel.from_xml_string(f"""
        <mujoco><compiler angle="radian"/><worldbody>
          <body name="l1" pos="0 0 0.3"><joint {j[0]} axis="0 0 1"/><geom size=".03"/>
          <body name="l2"><joint {j[1]} axis="0 1 0"/><geom size=".03"/>
          <body name="l3" pos="0 0 0.4"><joint {j[2]} axis="0 1 0"/><geom size=".03"/>
          <body name="l4" pos="0.35 0 0"><joint {j[3]} axis="1 0 0"/><geom size=".03"/>
          <body name="l5"><joint {j[4]} axis="0 1 0"/><geom size=".03"/>
          <body name="l6"><joint {j[5]} axis="1 0 0"/><geom size=".03"/>
            <site name="tip" pos="0.1 0 0.02"/>
          </body></body></body></body></body></body>
        </worldbody></mujoco>""")
    return Arm.from_model(model, "tip")


def assert_found(solver: AnalyticSolver, q: np.ndarray) -> None:
    """Assert FK(q)'s exact solutions hold q and that every one of them reaches FK(q)."""
    found = solver.solve_all(solver.arm.mujoco.forward(q))
    members = [s for b in found.exact for s in b.solutions]
    assert all(s.position_error <= FOUND_RAD for s in members)
    assert all((s.orientation_error or 0.0) <= FOUND_RAD for s in members)
    distance = min(configuration_distance(solver.arm.spec, s.q, q) for s in members)
    assert distance <= FOUND_RAD, f"q={q!r} is {distance:.3g} rad from every solution"


@pytest.mark.parametrize(
    "case",
    [c for c in OTHER_ARMS if "panda" not in c.mjcf.name and c is not ARX_L5],
    ids=lambda c: c.id,
)
def test_the_decomposition_is_the_arm_s_own_kinematics(case: MenagerieArm) -> None:
    """EAIK's FK of the axes read from the spec equals MuJoCo's FK to round-off (6R arms)."""
    arm = Arm.load(case.mjcf, case.end_effector)
    solver = AnalyticSolver(arm)
    for q in uniform_configs(arm.spec, np.random.default_rng(1), 5):
        reference = np.array([j.reference for j in arm.spec.joints])
        theta = solver.axis_signs * (q - reference)
        assert_poses_agree(solver.robot.fwdkin(theta), arm.mujoco.forward(q), case.id)


def test_the_panda_with_a_locked_joint_keeps_it_at_its_value(panda: Arm) -> None:
    """joint7 locked at 0.3: every solution holds 0.3 exactly, and the originals are found."""
    arm = panda
    solver = AnalyticSolver(arm, lock={"joint7": 0.3})
    q = solver.with_lock(uniform_configs(arm.spec, np.random.default_rng(2), 20))
    assert np.all(q[:, 6] == 0.3)
    for row in q:
        assert all(s.q[6] == 0.3 for s in solver.solve_all(arm.mujoco.forward(row)).solutions)
        assert_found(solver, row)


def test_joint_references_shift_the_solutions_by_the_reference() -> None:
    """With MJCF ``ref`` on every joint the originals are found, and q = theta + ref."""
    refs = (0.3, -0.2, 0.5, 0.1, 0.4, -0.6)
    shifted = AnalyticSolver(wrist_arm(tuple(f'ref="{r}"' for r in refs)))
    plain = AnalyticSolver(wrist_arm())
    for q in uniform_configs(shifted.arm.spec, np.random.default_rng(3), 20):
        assert_found(shifted, q)
        # MuJoCo moves a joint by q - ref: the same pose is q - ref on the plain arm.
        pose = shifted.arm.mujoco.forward(q)
        assert_poses_agree(pose, plain.arm.mujoco.forward(q - np.array(refs)), "ref")
        ours, theirs = shifted.branches(pose)[0], plain.branches(pose)[0]
        assert len(ours) == len(theirs)
        for row in ours:
            assert np.min(branch_distance(theirs + np.array(refs), row)) <= FOUND_RAD


def test_unlimited_joints_are_wrapped_to_one_value() -> None:
    """An unlimited hinge's solutions sit in [-pi, pi), one per branch; originals found mod 2 pi."""
    solver = AnalyticSolver(wrist_arm(('limited="false"',) * 6))
    for q in uniform_configs(solver.arm.spec, np.random.default_rng(4), 20):  # over +-2 pi
        assert_found(solver, q)
        found = solver.solve_all(solver.arm.mujoco.forward(q))
        for branch in found.branches:
            (solution,) = branch.solutions
            assert np.all((solution.q >= -math.pi) & (solution.q < math.pi))


def test_every_in_range_turn_of_a_joint_is_a_solution() -> None:
    """A +-2 pi joint holds each branch twice and a +-3 pi one three times: all are listed."""
    ranges = ("-1 1", "-2 2", "-2 2", "-9.42477 9.42477", "-2 2", "-6.28318 6.28318")
    solver = AnalyticSolver(wrist_arm(tuple(f'range="{r}"' for r in ranges)))
    pose = solver.arm.mujoco.forward([0.2, 0.3, -0.4, 0.5, 0.6, 0.7])
    for branch in solver.solve_all(pose).exact:
        if not branch.within_limits:
            assert len(branch.solutions) == 1
            continue
        q = np.array([s.q for s in branch.solutions])
        turns = np.rint((q - branch.q) / TWO_PI)
        assert np.all(turns[:, [0, 1, 2, 4]] == 0)
        assert set(turns[:, 3]) == {-1, 0, 1}
        assert set(turns[:, 5]) in ({-1, 0}, {0, 1})
        assert len(q) == 6  # every combination, once
        assert all(s.converged for s in branch.solutions)


def test_a_branch_outside_the_limits_is_reported_once_and_not_converged(arm: Arm) -> None:
    """At the CX4's zero pose two branches need j2 > 1.17 rad: one result each, flagged."""
    found = AnalyticSolver(arm).solve_all(arm.mujoco.forward(np.zeros(6)))
    outside = [b for b in found.exact if not b.within_limits]
    assert len(outside) == 2
    for branch in outside:
        (solution,) = branch.solutions
        assert not solution.within_bounds
        assert not solution.converged
        assert solution.position_error <= FOUND_RAD  # it reaches the pose, outside the range


def test_least_squares_outputs_are_never_converged_even_when_exact(arm: Arm) -> None:
    """The CX4's zero pose is wrist-singular: EAIK returns q = 0 as a least-squares output."""
    found = AnalyticSolver(arm).solve_all(arm.mujoco.forward(np.zeros(6)))
    (output,) = [b for b in found.branches if b.least_squares]
    assert np.max(np.abs(output.q)) <= 1e-7  # q = 0 (q5 = +-1.5e-8 from the square root)
    assert all(s.position_error <= FOUND_RAD for s in output.solutions)
    assert not any(s.converged for s in output.solutions)


def test_outputs_a_singularity_splits_are_one_branch(arm: Arm) -> None:
    """At q5 = 0 EAIK returns q5 = +-1.49e-8 as two outputs: they are one branch."""
    solver = AnalyticSolver(arm)
    pose = arm.mujoco.forward([0.3, -0.5, 0.0, 0.4, 0.0, 0.2])
    outputs = solver.configurations(pose)[0]
    branches = solver.branches(pose)[0]
    assert len(branches) < len(outputs)
    for i, row in enumerate(branches):
        others = np.delete(branches, i, axis=0)
        assert np.min(branch_distance(others, row)) > DUPLICATE_RAD
    for row in outputs:
        assert np.min(branch_distance(branches, row)) <= DUPLICATE_RAD


@pytest.mark.parametrize(("q5", "recovered"), [(1e-8, False), (1e-4, True)])
def test_only_configurations_nearer_singular_than_the_check_excludes_are_not_recovered(
    arm: Arm, q5: float, recovered: bool
) -> None:
    """At a wrist singularity EAIK gives a representative, not q; sigma says which case it is."""
    solver = AnalyticSolver(arm)
    q = np.array([0.3, -0.5, 0.8, 0.7, q5, 0.4])
    members = np.array(
        [s.q for b in solver.solve_all(arm.mujoco.forward(q)).exact for s in b.solutions]
    )
    nearest = float(np.min(configuration_distance(arm.spec, members, q)))
    assert (nearest <= RECOVERY_RAD) is recovered
    assert (free_sigma_min(solver, q) < SINGULAR_SIGMA) is not recovered


def test_solve_returns_the_solution_nearest_the_seed_and_solve_many_agrees(arm: Arm) -> None:
    """Seeded with q, solve(FK(q)) returns q; solve_many gives solve's answer pose by pose."""
    solver = AnalyticSolver(arm)
    q = uniform_configs(arm.spec, np.random.default_rng(5), 30)
    targets = [Target(p[:3, 3], p[:3, :3]) for p in arm.mujoco.forward(q)]
    for row, target in zip(q, targets, strict=True):
        result = solver.solve(target, seed=row)
        assert result.converged
        assert np.max(np.abs(result.q - row)) <= FOUND_RAD
    for single, batch in zip(
        [solver.solve(t) for t in targets], solver.solve_many(targets), strict=True
    ):
        np.testing.assert_array_equal(single.q, batch.q)
        assert single.converged == batch.converged


def test_a_batch_judged_by_the_hand_fk_has_mujoco_s_answers_and_verdicts(
    arm: Arm, panda: Arm
) -> None:
    """Poses as an array or as Targets, hand or MuJoCo FK: the same q and verdicts.

    The hand FK's errors are MuJoCo's to the FKs' agreement (1e-12 m, 1e-12 rad: round-off);
    a pose with no exact solution (out of reach) is answered, not converged, with the same
    smallest error.
    """
    rng = np.random.default_rng(23)
    for chain, lock in ((arm, None), (panda, {"joint7": 0.3})):
        solver = AnalyticSolver(chain, lock=lock)
        q = solver.with_lock(uniform_configs(chain.spec, rng, 40))
        poses = chain.mujoco.forward(q)
        poses[-1, :3, 3] = [2.0, 0.0, 0.5]  # out of reach
        targets = [Target(p[:3, 3], p[:3, :3]) for p in poses]
        by_hand, by_mujoco = solver.solve_many(poses), solver.solve_many(targets, fk="mujoco")
        assert (by_hand.judged_by, by_mujoco.judged_by) == ("hand", "mujoco")
        # Unreached, the best least-squares outputs can tie to round-off: either is the answer.
        np.testing.assert_array_equal(by_hand.q[:-1], by_mujoco.q[:-1])
        for field in ("converged", "within_bounds", "least_squares"):
            np.testing.assert_array_equal(getattr(by_hand, field), getattr(by_mujoco, field))
        assert by_hand.converged[:-1].all()
        assert not by_hand.converged[-1]
        np.testing.assert_allclose(by_hand.position_error, by_mujoco.position_error, atol=1e-12)
        np.testing.assert_allclose(
            by_hand.orientation_error, by_mujoco.orientation_error, atol=1e-12
        )
        assert [r.q.tolist() for r in by_hand] == by_hand.q.tolist()


def test_every_solution_of_a_batch_is_solve_all_s_pose_by_pose(arm: Arm, panda: Arm) -> None:
    """solve_all_many lists solve_all's solutions of each pose, in its order, same verdicts.

    The batch holds an unreachable pose (least-squares outputs only) and two wrist-singular
    ones (duplicate outputs, kept once; at q = 0 an exact least-squares one).
    """
    rng = np.random.default_rng(31)
    for chain, lock in ((arm, None), (panda, {"joint7": 0.3})):
        solver = AnalyticSolver(chain, lock=lock)
        q = solver.with_lock(uniform_configs(chain.spec, rng, 20))
        if lock is None:
            q = np.vstack([q, [[0.3, -0.5, 0.0, 0.4, 0.0, 0.2], [0.0] * 6]])
        poses = chain.mujoco.forward(q)
        poses[0, :3, 3] = [2.0, 0.0, 0.5]
        every = solver.solve_all_many(poses)
        assert every.judged_by == "hand"
        for i, pose in enumerate(poses):
            alone = solver.solve_all(pose)
            rows = every.pose == i
            listed = [(b.index, b.least_squares, s) for b in alone.branches for s in b.solutions]
            assert every.branch[rows].tolist() == [index for index, _, _ in listed]
            assert every.least_squares[rows].tolist() == [ls for _, ls, _ in listed]
            np.testing.assert_array_equal(every.q[rows], [s.q for _, _, s in listed])
            assert every.verdicts.converged[rows].tolist() == [s.converged for _, _, s in listed]
            errors = [s.position_error for _, _, s in listed]
            np.testing.assert_allclose(every.verdicts.position_error[rows], errors, atol=1e-12)


def test_a_batch_of_several_chunks_gives_solve_s_answer_at_the_chunk_edges(arm: Arm) -> None:
    """2,100 poses are three chunks: the poses at their edges are solve's answers, in order."""
    solver = AnalyticSolver(arm)
    poses = arm.mujoco.forward(uniform_configs(arm.spec, np.random.default_rng(6), 2_100))
    batch = solver.solve_many(poses)
    assert len(batch) == 2_100
    assert batch.converged.all()
    for row in (0, BATCH_CHUNK - 1, BATCH_CHUNK, 2 * BATCH_CHUNK, 2_099):
        np.testing.assert_array_equal(batch.q[row], solver.solve(poses[row]).q)


def test_a_batch_is_judged_by_mujoco_where_the_hand_fk_is_not_shown_equal(
    arm: Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without the hand FK's agreement with MuJoCo the batch says it was judged by MuJoCo."""
    monkeypatch.setattr("arm_kinematics_gate.ik.analytic.hand_fk_agrees", lambda arm: False)
    poses = arm.mujoco.forward(uniform_configs(arm.spec, np.random.default_rng(4), 3))
    solver = AnalyticSolver(arm)
    assert solver.solve_many(poses).judged_by == "mujoco"
    assert solver.solve_all_many(poses).judged_by == "mujoco"
    assert hand_fk_agrees(arm)


def test_a_batch_of_no_pose_or_a_bad_pose_is_answered_or_refused_by_row(arm: Arm) -> None:
    """An empty batch is an empty result; a bad row raises TargetError naming its index."""
    solver = AnalyticSolver(arm)
    assert len(solver.solve_many(np.zeros((0, 4, 4)))) == 0
    poses = arm.mujoco.forward(uniform_configs(arm.spec, np.random.default_rng(2), 3))
    poses[1, :3, :3] *= 1.01
    with pytest.raises(TargetError, match="rotation is not a proper rotation"):
        solver.solve_many(poses)
    with pytest.raises(TargetError, match=r"\(N, 4, 4\)"):
        solver.solve_many(np.zeros((3, 3)))
    with pytest.raises(TargetError, match="pose 0 of the batch has no orientation"):
        solver.solve_many([Target(np.zeros(3))])


def assert_solve_is_the_full_order(
    solver: AnalyticSolver, targets: list[Target], seeds: list[np.ndarray | None]
) -> None:
    """Assert solve's fast path gives solve_many's answer, with evaluate's judgement.

    solve_many ranks every candidate and judges by MuJoCo FK in numpy; solve's own judgement
    sums the same squares in MuJoCo's C, so its errors agree to a few ulp (rel 1e-14).
    """
    for target in targets:
        for seed in seeds:
            fast = solver.solve(target, seed)
            (full,) = solver.solve_many([target], seed, fk="mujoco")
            np.testing.assert_array_equal(fast.q, full.q)
            judged = evaluate(
                solver.arm,
                target,
                fast.q,
                solver=solver.name,
                iterations=0,
                tolerance=solver.tolerance,
                orientation_tolerance=solver.orientation_tolerance,
            )
            for reference in (full, judged):
                assert (fast.converged, fast.within_bounds) == (
                    reference.converged,
                    reference.within_bounds,
                )
                assert math.isclose(fast.position_error, reference.position_error, rel_tol=1e-14)
                assert math.isclose(
                    fast.orientation_error or 0.0,
                    reference.orientation_error or 0.0,
                    rel_tol=1e-14,
                )


@pytest.mark.parametrize("tolerance", [1e-9, 1e-15])
def test_solve_from_any_seed_is_the_full_order_s_answer_judged_as_evaluate_does(
    arm: Arm, panda: Arm, tolerance: float
) -> None:
    """Random seeds, a singular and an unreachable pose, a locked Panda: solve = solve_many.

    At 1e-15 m and rad some first candidates miss the tolerance, so the full order decides.
    """
    rng = np.random.default_rng(11)
    for chain, lock in ((arm, None), (panda, {"joint7": 0.3})):
        solver = AnalyticSolver(
            chain, tolerance=tolerance, orientation_tolerance=tolerance, lock=lock
        )
        q = solver.with_lock(uniform_configs(chain.spec, rng, 12))
        poses = chain.mujoco.forward(q)
        targets = [Target(p[:3, 3], p[:3, :3]) for p in poses]
        targets.append(Target(np.array([2.0, 0.0, 0.5]), np.eye(3)))  # out of reach
        if lock is None:  # wrist-singular: duplicate outputs; at q = 0 an exact least-squares one
            for singular in chain.mujoco.forward([[0.3, -0.5, 0.0, 0.4, 0.0, 0.2], [0.0] * 6]):
                targets.append(Target(singular[:3, 3], singular[:3, :3]))
        seeds = [None, *solver.with_lock(uniform_configs(chain.spec, rng, 4))]
        assert_solve_is_the_full_order(solver, targets, seeds)


def test_solve_at_the_task_targets_from_the_zero_seed_is_the_full_order_s_answer(arm: Arm) -> None:
    """PLACE's nearest output is outside j2's range and a turn could take j3 (to 3.37 rad) in."""
    task = load_task(CX4_TASK)
    targets = [Target(np.array(t.position), np.array(t.rotation)) for t in task.targets]
    assert_solve_is_the_full_order(AnalyticSolver(arm), targets, [np.zeros(6)])


@pytest.mark.parametrize(
    ("seed", "unlimited"),
    [
        (np.zeros(7), False),
        (np.full(6, np.nan), False),
        (np.full(6, 100.0), False),
        (np.full(6, np.inf), True),
    ],
    ids=["wrong length", "NaN", "out of range", "inf on unlimited joints"],
)
def test_bad_seeds_raise_joint_vector_error(arm: Arm, seed: np.ndarray, unlimited: bool) -> None:
    """A seed must be n finite values inside the limits, whatever the joints' ranges."""
    solver = AnalyticSolver(wrist_arm(('limited="false"',) * 6) if unlimited else arm)
    pose = solver.arm.mujoco.forward(np.full(6, 0.2))
    with pytest.raises(JointVectorError):
        solver.solve(pose, seed)


def test_a_seed_as_a_list_or_integers_is_the_float_seed(arm: Arm) -> None:
    """Seeds that are not float arrays are converted: the same answer as the float seed."""
    solver = AnalyticSolver(arm)
    pose = arm.mujoco.forward([0.3, -0.5, 0.7, 0.4, 0.6, 0.2])
    expected = solver.solve(pose, np.array([1.0, -1.0, 1.0, 0.0, 1.0, 0.0])).q
    for seed in ([1, -1, 1, 0, 1, 0], np.array([1, -1, 1, 0, 1, 0])):
        np.testing.assert_array_equal(solver.solve(pose, seed).q, expected)


def test_solve_picks_an_in_range_turn_near_the_seed(arm: Arm) -> None:
    """j6 spans +-3 pi: seeded near 2 pi, the answer's j6 is the turn near 2 pi."""
    solver = AnalyticSolver(arm)
    q = np.array([0.3, -0.5, 0.7, 0.4, 0.6, 0.2])
    seed = q + np.array([0, 0, 0, 0, 0, TWO_PI - 0.1])
    result = solver.solve(arm.mujoco.forward(q), seed=seed)
    assert result.converged
    assert abs(result.q[5] - (0.2 + TWO_PI)) <= FOUND_RAD


def test_an_unreachable_pose_is_not_converged_and_says_how_far(arm: Arm) -> None:
    """2 m away: EAIK's least-squares outputs are judged, the best one returned unconverged."""
    target = Target(np.array([2.0, 0.0, 0.5]), np.eye(3))
    result = AnalyticSolver(arm).solve(target)
    assert not result.converged
    assert result.position_error > 1.0


def test_position_targets_are_refused(arm: Arm) -> None:
    """A pose needs an orientation: a position alone is a TargetError."""
    with pytest.raises(TargetError, match="needs an orientation"):
        make_solver(SolverName.ANALYTIC, arm).solve([-0.18, -0.3, 0.02])


SLIDE_ARM = """<mujoco><worldbody>
  <body name="a"><joint name="s1" type="slide" axis="0 0 1"/><geom size=".05"/>
  <body name="b" pos="0 0 .2"><joint name="h2" axis="0 1 0"/><geom size=".05"/>
  <site name="tip" pos=".2 0 0"/></body></body></worldbody></mujoco>"""


def cx4_with_its_wrist_moved() -> Arm:
    # link6 1 mm off j4's axis: j4, j5 and j6 no longer meet in one point.
    return Arm.from_model(edited(shift_body("link6", (0, 0, 0.001))).compile(), "end_effector")


@pytest.mark.parametrize(
    ("make", "lock", "message"),
    [
        (
            lambda _: cx4_with_its_wrist_moved(),
            None,
            "kinematic family 6R-Unknown Kinematic Class; use an",
        ),
        (
            # j6's axis (x) 10 um above j5's (y): the common normal is z, 1e-5 m long.
            lambda _: Arm.from_model(
                edited(shift_body("link6", (0, 0, 1e-5))).compile(), "end_effector"
            ),
            None,
            "tests are exact to round-off .*: the axes of j5 and j6 pass 1e-05 m apart",
        ),
        (
            lambda _: Arm.from_model(mujoco.MjModel.from_xml_string(SLIDE_ARM), "tip"),
            None,
            r"2-joint chain with slide joints \(s1\); the decomposition solves revolute",
        ),
        (
            lambda panda: panda,
            None,
            r"7R, 7 free joints; lock 1 joint\(s\): lock=\{NAME: VALUE\}, or kinematics ik "
            r"--lock NAME=VALUE \(locking one of joint4, joint5, joint6, joint7 leaves a known "
            r"decomposition\)",
        ),
        (
            lambda panda: panda,
            {"joint1": 0.0},
            "6R-Unknown Kinematic Class with joint1 locked; use an iterative solver such as "
            "'ours' \\(locking one of joint4",
        ),
        (lambda _: wrist_arm(), {"j6": 0.0}, "6R with j6 locked, 5 free joints; a pose needs six"),
    ],
    ids=[
        "6R without a decomposition",
        "wrist 10 um apart",
        "slide joint",
        "7R unlocked",
        "7R badly locked",
        "5 free",
    ],
)
def test_arms_without_a_known_decomposition_are_refused_naming_the_family(
    panda: Arm, make: Callable[[Arm], Arm], lock: dict[str, float] | None, message: str
) -> None:
    """NoDecompositionError says no known decomposition exists and names the family found."""
    with pytest.raises(NoDecompositionError, match="no known analytic IK decomposition") as info:
        AnalyticSolver(make(panda), lock=lock)
    assert info.match(message)


def test_a_real_arm_a_rounding_away_from_a_decomposition_is_refused_naming_the_miss() -> None:
    """The ARX L5's rounded 180-degree turn tilts joint3 off joint2: the refusal says by how much.

    Its file writes link3's rotation as the quaternion (-3.67321e-06, -1, 0, 0): a turn of
    pi + 2 asin(3.67321e-06) about x, so joint3's axis (y) is 2 asin(3.67321e-06) = 7.3e-06
    rad from parallel to joint2's, where EAIK's test of parallel axes is exact to 1e-13.
    """
    tilt = 2 * math.asin(3.67321e-06)
    with pytest.raises(NoDecompositionError, match="6R-Unknown Kinematic Class") as info:
        AnalyticSolver(Arm.load(ARX_L5.mjcf, ARX_L5.end_effector))
    assert info.match(f"joint2 and joint3 are {tilt:.2g} rad from parallel")
    assert info.match(f"joint2 and joint4 are {tilt:.2g} rad from parallel")
    assert info.match("use an iterative solver such as 'ours'$")


def test_the_arx_l5_with_its_turns_written_exactly_has_a_decomposition() -> None:
    """With the two rounded 180-degree turns exact, the ARX L5 solves in closed form, completely.

    The exact turn of link3 about x points joint3's and joint4's axes (y) and joint5's (z)
    opposite to joint2's and joint1's: EAIK is given them reversed, or its three-parallel
    solver misses every pose.
    """
    spec = mujoco.MjSpec.from_file(str(ARX_L5.mjcf))
    for body in ("link3", "link6"):
        spec.body(body).quat = [0.0, 1.0, 0.0, 0.0]
    solver = AnalyticSolver(Arm.from_model(spec.compile(), ARX_L5.end_effector))
    assert solver.family == "6R-THREE_INNER_PARALLEL"
    assert solver.axis_signs.tolist() == [1, 1, -1, -1, -1, 1]
    for q in uniform_configs(solver.arm.spec, np.random.default_rng(4), 20):
        assert_found(solver, q)


@pytest.mark.parametrize(
    ("lock", "message"),
    [
        ({"joint8": 0.0}, "'joint8' is not a joint of the chain \\(joints: joint1, joint2"),
        ({"joint7": 3.0}, "'joint7' = 3 is outside its range \\[-2.8973, 2.8973\\]"),
        ({"joint7": float("nan")}, "'joint7' needs a finite value"),
        ([("joint7", 0.0)], "must map joint names to values"),
    ],
)
def test_bad_locks_are_solver_parameter_errors(panda: Arm, lock: object, message: str) -> None:
    """A lock must name a chain joint and hold it at a finite value inside its range."""
    with pytest.raises(SolverParameterError, match=message):
        AnalyticSolver(panda, lock=lock)  # type: ignore[arg-type]


def test_the_lockable_joints_of_the_panda_are_its_last_four(panda: Arm) -> None:
    """Locking joint1-3 leaves no known family; joint4-7 each leave one (at mid-range)."""
    assert list(lockable_joints(panda.spec)) == ["joint4", "joint5", "joint6", "joint7"]
