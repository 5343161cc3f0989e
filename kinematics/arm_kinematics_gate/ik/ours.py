"""This project's IK solver: accurate, inside the limits, honest, and continuous on paths.

Levenberg-Marquardt on MuJoCo's analytic Jacobian (``mj_jacSite``), for positions or poses:

- step ``dq = J^T (J J^T + lam I)^-1 e``; a step that does not reduce the error is rejected and
  ``lam`` grows tenfold, an accepted one shrinks it: Gauss-Newton near a solution (quadratic
  convergence to 1e-9 m), damped gradient descent near singularities;
- joint limits by projection with an active set: a joint on a limit whose gradient pushes
  outward is frozen for that step, so the other joints take over instead of the step being
  clipped away;
- bounded random restarts when an attempt stalls (a per-solve seeded generator: reproducible);
- a continuity mode for trajectories: no restarts (a restart would be a jump), and the task's
  null space pulls toward the seed, the previous waypoint's solution, and away from the limits.

Every result is judged by MuJoCo's FK (:class:`~arm_kinematics_gate.ik.result.Judge`), not by
the loop's own test.
"""

from __future__ import annotations

import math
import operator

import mujoco
import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import SolverParameterError
from arm_kinematics_gate.fk.mujoco_fk import Linearisation
from arm_kinematics_gate.ik.base import JudgedSolver, checked_seed, require_count, require_positive
from arm_kinematics_gate.ik.names import SolverName
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.workspace import outer_sphere
from arm_kinematics_gate.transforms import rotation_angle

# Damping range of the LM step [m^2]: tiny at the bottom so the last steps are Gauss-Newton.
_LAMBDA_MIN = 1e-12
_LAMBDA_MAX = 1e2
# Stalled: the accepted steps cut the squared error by under 1 % over 5 steps (a local minimum
# with residual, or a limit it cannot leave).
_STALL_WINDOW = 5
_STALL_GAIN = 1e-2
# Restart candidates per restart, and the length that weighs 1 rad of orientation error against
# position error when scoring them [m/rad].
_RESTART_BATCH = 64
_RESTART_METRE_PER_RAD = 0.1
# Largest joint step of an iteration [rad or m], keeping steps near singularities local. From
# the zero seed on 300 FK-sampled CX4 targets: positions take 9.0 iterations on average with
# 1 rad (3 restarts), 10.5 with 0.5 (6); poses 18.9 with 0.5 (53 restarts), 22.0 with 1 (80).
# Continuity mode keeps 0.5 rad: its steps follow a path.
_MAX_STEP = 0.5
_MAX_STEP_POSITION = 1.0
# Pose targets adapt it as a trust region: from _MAX_STEP, times _STEP_GROWTH per accepted step
# up to _MAX_STEP_POSE, _STEP_SHRINK times a rejected step. At the CX4's PICK and PLACE poses (a
# wrist near its singularity: the Gauss-Newton step is long and clamped, and growing lam alone
# leaves it its length) 11 and 14 iterations against 18 and 29 with the fixed 0.5 rad; on 300
# sampled poses 18.3 against 21.6. Position targets keep the fixed bound (26 at PLACE, not 14).
_MAX_STEP_POSE = 1.0
_STEP_GROWTH = 1.5
_STEP_SHRINK = 0.5


class OurSolver(JudgedSolver[float]):
    """Levenberg-Marquardt IK with limits, restarts and a null-space continuity mode.

    Args:
        arm: the arm.
        tolerance: position tolerance [m] (default 1e-9).
        orientation_tolerance: orientation tolerance [rad] for pose targets (default 1e-9).
        max_iterations: iterations per attempt.
        max_restarts: random restarts after a stalled attempt (default 200); continuity mode
            never restarts (a restart would be a jump) and refuses a positive value.
        continuity: trajectory mode - no restarts, null-space pull toward the seed.
        seed_gain: continuity mode only: fraction in (0, 1] of the distance to the seed pulled
            back per iteration in the null space (default 0.5).
        limit_gain: continuity mode only: gain >= 0 of the null-space push away from the joint
            limits (default 0.05; 0 turns it off).
        restart_seed: seed of the generator that draws restart configurations.

    Raises:
        SolverParameterError: a value out of range, or a continuity-mode parameter given
            without ``continuity=True`` (or restarts with it).
    """

    def __init__(
        self,
        arm: Arm,
        *,
        tolerance: float = 1e-9,
        orientation_tolerance: float = 1e-9,
        max_iterations: int = 100,
        max_restarts: int | None = None,
        continuity: bool = False,
        seed_gain: float | None = None,
        limit_gain: float | None = None,
        restart_seed: int = 0,
    ) -> None:
        super().__init__(arm, SolverName.OURS, tolerance, orientation_tolerance)
        require_count(self.name, 1, max_iterations=max_iterations)
        require_count(self.name, 0, restart_seed=restart_seed)
        self.max_iterations = max_iterations
        self.continuity = continuity
        self.max_restarts, self.seed_gain, self.limit_gain = _mode(
            continuity, max_restarts, seed_gain, limit_gain
        )
        self.restart_seed = restart_seed
        spec = arm.spec
        self._lower, self._upper = spec.lower, spec.upper
        self._centre, self._radius = outer_sphere(spec)
        self._draw_lower, self._draw_upper = spec.finite_bounds()
        self._limited = np.isfinite(spec.lower) & np.isfinite(spec.upper)
        self._mid = (self._draw_lower + self._draw_upper) / 2
        self._half = (self._draw_upper - self._draw_lower) / 2
        # The loop's own stopping test, on squared errors (the verdict is judge's).
        self._tolerance2 = self.tolerance**2
        self._orientation2 = self.orientation_tolerance**2
        self._states = (arm.mujoco.linearisation(), arm.mujoco.linearisation())
        # Per task size: J J^T + lam I (factored in place), its flat view, the solve's x, flat I.
        self._buffers = {
            rows: (d := np.zeros((rows, rows)), d.reshape(-1), np.zeros(rows), np.eye(rows).ravel())
            for rows in (3, 6)
        }
        self._lower_list, self._upper_list = spec.lower.tolist(), spec.upper.tolist()
        self._gradient = np.zeros(spec.n_joints)  # J^T e of a step with joints on limits

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Solve from the seed; restart from random configurations while attempts stall."""
        goal = Target.parse(target)
        start = checked_seed(self.arm.spec, seed)
        wanted = None
        if goal.rotation is not None:
            wanted = np.empty(4)
            mujoco.mju_mat2Quat(wanted, goal.rotation.ravel())
        rng: np.random.Generator | None = None  # made on the first restart: most solves need none
        # Beyond the workspace's outer sphere no configuration can do better: do not restart.
        offset = goal.position - self._centre
        reachable = math.sqrt(offset.dot(offset)) <= self._radius + self.tolerance
        restart_limit = self.max_restarts if reachable else 0
        best_q, best_cost, iterations, restarts = start, np.inf, 0, 0
        q0 = start
        while True:
            q, cost, used, done = self._attempt(goal, q0, anchor=start, wanted=wanted)
            iterations += used
            if cost < best_cost:
                best_q, best_cost = q, cost
            if done or restarts >= restart_limit:
                break
            restarts += 1
            rng = rng or np.random.default_rng(self.restart_seed)
            q0 = self._restart_point(goal, rng)
        return self.judge.evaluate(goal, best_q, iterations=iterations, restarts=restarts)

    def _restart_point(self, goal: Target, rng: np.random.Generator) -> np.ndarray:
        """The best (n,) by task error of a batch of draws inside the limits.

        In half the draws each joint sits on one of its limits with probability 1/4: poses
        reached with joints on their limits have tiny basins that uniform draws almost never
        land in. Scoring by MuJoCo's FK (about 3 us a draw; the hand FK's numpy batch costs 12)
        starts the next attempt near the target instead of anywhere in joint space.
        """
        shape = (_RESTART_BATCH, self._draw_lower.shape[0])
        candidates = rng.uniform(self._draw_lower, self._draw_upper, size=shape)
        corner = rng.random(shape)
        corner[: _RESTART_BATCH // 2] = 0.5  # the uniform half
        candidates = np.where(corner < 0.125, self._draw_lower, candidates)
        candidates = np.where(corner > 0.875, self._draw_upper, candidates)
        positions, rotations = np.empty((_RESTART_BATCH, 3)), np.empty((_RESTART_BATCH, 9))
        state = self._states[0]
        for i, candidate in enumerate(candidates):
            state.kinematics(candidate)
            positions[i], rotations[i] = state.position, state.rotation
        score = np.linalg.norm(positions - goal.position, axis=1)
        if goal.rotation is not None:
            angles = rotation_angle(rotations.reshape(-1, 3, 3), goal.rotation)
            score = score + _RESTART_METRE_PER_RAD * angles
        return candidates[int(np.argmin(score))]

    def _error(
        self, goal: Target, state: Linearisation, wanted: np.ndarray | None
    ) -> tuple[np.ndarray, float, bool]:
        """World task error (3,) or (6,) [m, rad] at state, its square, converged (wanted: (4,))."""
        if wanted is None:
            dp = goal.position - state.position
            squared = float(dp.dot(dp))
            return dp, squared, squared <= self._tolerance2
        error = np.empty(6)
        np.subtract(goal.position, state.position, out=error[:3])
        current, local = np.empty(4), np.empty(3)
        mujoco.mju_mat2Quat(current, state.rotation)
        mujoco.mju_subQuat(local, wanted, current)
        mujoco.mju_mulMatVec3(error[3:], state.rotation, local)  # local -> world frame
        dp, dr = error[:3], error[3:]
        linear, angular = float(dp.dot(dp)), float(dr.dot(dr))
        done = linear <= self._tolerance2 and angular <= self._orientation2
        return error, linear + angular, done

    def _within(self, q: np.ndarray) -> tuple[np.ndarray, list[int] | None]:
        """q (n,) clipped into the limits, and per joint -1 (on its lower), +1 (upper) or 0.

        None instead of the sides when no joint is on a limit. The joints on a limit after
        clipping are those at or beyond it before: one pass over plain floats decides both (for
        a handful of joints cheaper than numpy's per-call overhead).
        """
        values = q.tolist()
        lower, upper = self._lower_list, self._upper_list
        if all(map(operator.lt, lower, values)) and all(map(operator.lt, values, upper)):
            return q, None
        sides = [
            -1 if v <= lo else 1 if v >= hi else 0
            for v, lo, hi in zip(values, lower, upper, strict=True)
        ]
        return np.minimum(np.maximum(q, self._lower), self._upper), sides

    def _attempt(
        self, goal: Target, q0: np.ndarray, *, anchor: np.ndarray, wanted: np.ndarray | None
    ) -> tuple[np.ndarray, float, int, bool]:
        """One LM descent from q0 (n,): q, its squared error, iterations, converged.

        Two linearisations take turns (the accepted configuration's and the candidate's): a
        rejected step costs no recomputation, an accepted one no copy.
        """
        angular = wanted is not None
        rows = 6 if angular else 3
        current, trial = self._states
        q, at_limit = self._within(q0.copy())
        current.kinematics(q)
        error, cost, done = self._error(goal, current, wanted)
        if not done:
            current.jacobian_at_pose(angular=angular)
        lam = 1e-3 * cost + _LAMBDA_MIN
        max_step = _MAX_STEP if angular or self.continuity else _MAX_STEP_POSITION
        adaptive = angular and not self.continuity  # the bound is a trust region
        secondary = self.continuity
        history = [cost]
        for used in range(1, self.max_iterations + 1):
            if done:
                return q, cost, used - 1, True
            if (
                len(history) > _STALL_WINDOW
                and cost > (1 - _STALL_GAIN) * history[-_STALL_WINDOW - 1]
            ):
                return q, cost, used - 1, False
            jac = current.jacobian[:rows]
            dq = self._step(q, jac, error, lam, anchor if secondary else None, at_limit, max_step)
            candidate, candidate_at_limit = self._within(q + dq)
            trial.kinematics(candidate)
            error_c, cost_c, done_c = self._error(goal, trial, wanted)
            if cost_c < cost or done_c:
                if not done_c:  # a rejected or final step needs no Jacobian
                    trial.jacobian_at_pose(angular=angular)
                q, error, cost, done = candidate, error_c, cost_c, done_c
                at_limit = candidate_at_limit
                current, trial = trial, current
                lam = max(lam * 0.1, _LAMBDA_MIN)
                if adaptive:
                    max_step = min(max_step * _STEP_GROWTH, _MAX_STEP_POSE)
                secondary = self.continuity
                history.append(cost)
            elif secondary:
                # The null-space motion is not damped with the task step; near convergence its
                # second-order effect exceeds the remaining error, so retry without it first.
                secondary = False
            else:
                lam *= 10.0
                if adaptive:
                    max_step = _STEP_SHRINK * max(map(abs, dq.tolist()))
                if lam > _LAMBDA_MAX:
                    return q, cost, used, False
        return q, cost, self.max_iterations, done

    def _step(
        self,
        q: np.ndarray,
        jac: np.ndarray,
        error: np.ndarray,
        lam: float,
        anchor: np.ndarray | None,
        at_limit: list[int] | None,
        max_step: float,
    ) -> np.ndarray:
        """Damped least-squares step (n,) from q with frozen limit joints, at most max_step.

        jac (rows, n) is not modified; error (rows,); lam [m^2]; at_limit as ``_within`` gives.
        With an ``anchor`` (n,) (continuity mode) the step also moves in the task's null space,
        toward the anchor and away from the joint limits.
        """
        frozen: list[int] = []
        if at_limit is not None:  # freeze the joints on a limit that J^T e pushes outward
            mujoco.mju_mulMatTVec(self._gradient, jac, error)  # without numpy's overhead
            gradient = self._gradient.tolist()
            frozen = [
                i
                for i, (side, g) in enumerate(zip(at_limit, gradient, strict=True))
                if (side < 0 and g < 0) or (side > 0 and g >= 0)
            ]
        if frozen:
            jac = jac.copy()  # a frozen joint's column adds nothing
            for i in frozen:  # by column: a list index costs 3 us
                jac[:, i] = 0.0
        secondary = None
        if anchor is not None:
            secondary = self.seed_gain * (anchor - q) + self.limit_gain * self.repulsion(q)
            secondary[frozen] = 0.0
            error = error - jac @ secondary
        # dq = J^T (J J^T + lam I)^-1 e with MuJoCo's dense routines on preallocated buffers:
        # for 3x3 and 6x6 systems numpy's per-call overhead is most of an iteration.
        rows = jac.shape[0]
        damped, flat, x, eye = self._buffers[rows]
        mujoco.mju_mulMatMatT(damped, jac, jac)
        mujoco.mju_addToScl(flat, eye, lam)  # + lam I
        mujoco.mju_cholFactor(damped, 0.0)  # the damping keeps it positive definite
        mujoco.mju_cholSolve(x, damped, error)
        dq = np.empty(q.shape[0])
        mujoco.mju_mulMatTVec(dq, jac, x)
        if secondary is not None:
            # Task step plus the secondary motion projected on the (damped) task null space.
            dq += secondary
        peak = max(map(abs, dq.tolist()))
        if peak > max_step:
            dq *= max_step / peak
        return dq

    def repulsion(self, q: np.ndarray) -> np.ndarray:
        """(n,) push from the joint limits: ``-u^3 / half`` with u = (q - centre) / half-range.

        Flat in the middle of a range and strongest (1 / half-range) at its ends; zero for
        unlimited joints. Continuity mode moves ``limit_gain`` times its null-space part per
        iteration (public for the jump region, which bounds that motion per waypoint).
        """
        u = np.where(self._limited, (q - self._mid) / self._half, 0.0)
        return -(u**3) / self._half


def _mode(
    continuity: bool, max_restarts: int | None, seed_gain: float | None, limit_gain: float | None
) -> tuple[int, float, float]:
    """The mode's (max_restarts, seed_gain, limit_gain), validated, defaults filled in."""
    name = SolverName.OURS
    if not continuity:
        for parameter, value in (("seed_gain", seed_gain), ("limit_gain", limit_gain)):
            if value is not None:
                raise SolverParameterError(
                    name, parameter, value, "applies to continuity mode only"
                )
        restarts = 200 if max_restarts is None else max_restarts
        require_count(name, 0, max_restarts=restarts)
        return restarts, 0.0, 0.0
    if max_restarts:
        raise SolverParameterError(
            name, "max_restarts", max_restarts, "continuity mode never restarts"
        )
    seed_gain = 0.5 if seed_gain is None else seed_gain
    limit_gain = 0.05 if limit_gain is None else limit_gain
    require_positive(name, seed_gain=seed_gain)
    if seed_gain > 1:
        raise SolverParameterError(name, "seed_gain", seed_gain, "must be <= 1")
    if not (np.isfinite(limit_gain) and limit_gain >= 0):
        raise SolverParameterError(name, "limit_gain", limit_gain, "must be >= 0")
    return 0, seed_gain, limit_gain
