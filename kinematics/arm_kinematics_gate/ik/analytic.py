"""Closed-form IK by subproblem decomposition (EAIK): every solution of a pose, in microseconds.

EAIK (Ostermeier, Kuelz, Althoff, "Automatic Geometric Decomposition for Analytical Inverse
Kinematics", IEEE RA-L 10(10), 2025) remodels a revolute chain from its joint axes and, when
the axes intersect or are parallel in one of the known patterns (a spherical wrist, three
parallel axes, ...), solves a pose by pre-solved geometric subproblems: every branch at once.

The decomposition is built from the extracted spec: each joint's axis and anchor in the world
frame at the reference configuration (every joint at its ``ref``, where the spec's frames are
the bodies' rest frames) and the end effector's pose there. EAIK measures its angles from that
configuration, so ``q = theta + reference``.

What the solver adds to EAIK's raw output:

- every in-range representative ``q + 2 pi k`` of a branch is a solution (a +-2 pi joint holds
  each branch twice); unlimited joints are wrapped to one value, in [-pi, pi); a branch with no
  representative inside the limits is reported once, outside them;
- least-squares outputs (EAIK's nearest approximation where a subproblem has no exact solution)
  are kept, flagged, and never reported converged;
- outputs within 1e-6 rad of each other are one branch (a singularity's square root splits one
  configuration into two about 1.5e-8 rad apart);
- every solution is judged by MuJoCo FK (:class:`~arm_kinematics_gate.ik.result.Judge`).

7-joint arms are solved with a joint locked (``lock={"joint7": 0.0}``). Arms with slide joints,
a number of free joints other than six, or no known decomposition are refused with
:class:`~arm_kinematics_gate.errors.NoDecompositionError`, which names the kinematic family found
(:mod:`arm_kinematics_gate.ik.decomposition` builds the chain EAIK solves, or says why it cannot).
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import SolverParameterError
from arm_kinematics_gate.ik.base import JudgedSolver, checked_seed, default_seed, required_rotation
from arm_kinematics_gate.ik.batch import (
    BatchFK,
    BatchResult,
    BatchSolutions,
    Candidates,
    PoseBatch,
    batch_poses,
    hand_fk_agrees,
    joined,
)
from arm_kinematics_gate.ik.decomposition import decompose
from arm_kinematics_gate.ik.names import SolverName
from arm_kinematics_gate.ik.result import BOUNDS_SLACK, IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.transforms import homogeneous

TWO_PI = 2 * math.pi
# ||R_a - R_b||_F = 2 sqrt(2) sin(angle / 2) (transforms.rotation_angle).
_CHORD_PER_SIN = 2 * math.sqrt(2)
# A joint moved a turn further from the seed than its nearest turn is at least pi from it; a
# shade under pi^2 allows for the round-off of the squared steps.
_TURN_SQUARED = math.pi**2 - 1e-9
# Outputs closer than this (largest joint difference, modulo 2 pi) are one branch: at a
# singular pose a subproblem's square root splits one configuration into two about
# sqrt(eps) = 1.5e-8 rad apart (q5 = +-1.49e-8 at the CX4's wrist singularity); distinct
# branches away from singularities are radians apart.
DUPLICATE_RAD = 1e-6
# solve_many solves a larger batch in chunks of this many poses: the cost per pose is least
# there, while larger arrays (a 100,000-pose batch's are tens of MB) leave the caches.
BATCH_CHUNK = 1_000


@dataclass(frozen=True, eq=False)
class Branch:
    """One branch of a pose: a solution up to whole turns of its joints.

    Attributes:
        index: position in :attr:`PoseSolutions.branches` (exact branches first).
        q: (n,) the branch's configuration, every unlocked hinge in [-pi, pi) [rad].
        least_squares: EAIK's approximation where no exact solution exists (never converged).
        solutions: every in-range representative of the branch, judged by MuJoCo FK; when
            none is in range, the configuration ``q`` alone, outside the limits.
    """

    index: int
    q: np.ndarray
    least_squares: bool
    solutions: tuple[IKResult, ...]

    @property
    def within_limits(self) -> bool:
        """Whether a representative of the branch lies inside every joint range."""
        return any(s.within_bounds for s in self.solutions)


@dataclass(frozen=True, eq=False)
class PoseSolutions:
    """Every analytic solution of one pose.

    Attributes:
        target: the pose.
        family: EAIK's kinematic family of the arm.
        branches: exact branches, then least-squares outputs.
    """

    target: Target
    family: str
    branches: tuple[Branch, ...]

    @property
    def exact(self) -> tuple[Branch, ...]:
        """The branches that are exact solutions (not least-squares outputs)."""
        return tuple(b for b in self.branches if not b.least_squares)

    @property
    def solutions(self) -> tuple[IKResult, ...]:
        """Every solution of every branch, in branch order."""
        return tuple(s for b in self.branches for s in b.solutions)

    @property
    def converged(self) -> tuple[IKResult, ...]:
        """The solutions that reach the pose within the tolerances, inside the limits."""
        return tuple(s for s in self.solutions if s.converged)

    def to_json_dict(self) -> dict[str, Any]:
        """JSON-ready values: counts, and a ``solutions`` list (each with its branch)."""
        exact = self.exact
        return {
            "family": self.family,
            "branches": len(exact),
            "branches_within_limits": sum(b.within_limits for b in exact),
            "least_squares_outputs": len(self.branches) - len(exact),
            "solutions": [
                {**s.to_json_dict(), "branch": b.index, "least_squares": b.least_squares}
                for b in self.branches
                for s in b.solutions
            ],
        }


def wrap(angles: npt.ArrayLike) -> np.ndarray:
    """Angles moved by whole turns into [-pi, pi) [rad]."""
    return np.remainder(np.asarray(angles, float) + math.pi, TWO_PI) - math.pi


def branch_distance(a: npt.ArrayLike, b: npt.ArrayLike) -> np.ndarray:
    """Largest joint difference of configurations modulo whole turns [rad] (broadcasts)."""
    return np.max(np.abs(wrap(np.asarray(a, float) - np.asarray(b, float))), axis=-1)


def configuration_distance(spec: KinematicSpec, a: npt.ArrayLike, b: npt.ArrayLike) -> np.ndarray:
    """Largest joint difference of configurations [rad], unlimited hinges modulo whole turns.

    A limited joint's q and q + 2 pi are two solutions; an unlimited joint's are wrapped to one.

    Args:
        spec: the chain.
        a: (..., n) joint values [rad].
        b: (..., n) joint values [rad] (broadcasts against a).
    """
    diff = np.asarray(a, float) - np.asarray(b, float)
    unlimited = ~(np.isfinite(spec.lower) & np.isfinite(spec.upper))
    return np.max(np.abs(np.where(unlimited, wrap(diff), diff)), axis=-1)


class AnalyticSolver(JudgedSolver[float]):
    """Closed-form pose IK (EAIK) with every branch, judged by MuJoCo FK.

    ``solve`` returns the converged solution nearest the seed (one MuJoCo judgement in the
    usual case), ``solve_all`` every solution of every branch. A solver reuses its own
    buffers and ``MjData``: one solver per thread.

    Args:
        arm: the arm (revolute joints only; six free joints after ``lock``).
        tolerance: position tolerance [m] (default 1e-9).
        orientation_tolerance: orientation tolerance [rad] (default 1e-9).
        lock: joints held at a value [rad], by name: one joint of a 7-joint arm.

    Attributes:
        robot: the EAIK robot (``robot.calculate_IK(pose)`` is the bare call this wraps).
        axis_signs: (n,) +1, or -1 for a joint whose axis EAIK is given reversed
            (:class:`~arm_kinematics_gate.ik.decomposition.Decomposition`): EAIK's angle of
            joint i is ``axis_signs[i] * (q[i] - reference[i])``.
        family: EAIK's kinematic family of the (locked) chain.

    Raises:
        SolverParameterError: a tolerance <= 0, or a lock naming no joint of the chain or
            holding one outside its range.
        NoDecompositionError: slide joints, a number of free joints other than six, or a
            chain of no known family.
    """

    def __init__(
        self,
        arm: Arm,
        *,
        tolerance: float = 1e-9,
        orientation_tolerance: float = 1e-9,
        lock: Mapping[str, float] | None = None,
    ) -> None:
        super().__init__(arm, SolverName.ANALYTIC, tolerance, orientation_tolerance)
        spec = arm.spec
        self.lock = _checked_lock(spec, lock)
        decomposition = decompose(spec, self.lock)
        self.robot = decomposition.robot
        self.axis_signs = decomposition.signs
        self.family: str = self.robot.get_kinematic_family()
        # None when EAIK is given every axis as it is (the usual arm: no cost on the fast path).
        self._signs = None if np.all(self.axis_signs > 0) else self.axis_signs
        self._locked = [spec.joint_names.index(name) for name in self.lock]
        self._locked_values = np.array(list(self.lock.values()), dtype=float)
        self._reference = np.array([j.reference for j in spec.joints])
        self._reference_pi = self._reference + math.pi
        self._lower, self._upper = spec.lower - BOUNDS_SLACK, spec.upper + BOUNDS_SLACK
        self._seed = default_seed(spec)
        # The fast path's: the limits and a seed's bounds as plain floats (cheaper than numpy
        # for six), the largest float for an unlimited joint's (so that +-inf fails as NaN
        # does); its own MjData and buffers for the judgement and for the pose EAIK copies.
        self._bounds = (self._lower.tolist(), self._upper.tolist())
        self._seed_bounds = (np.nan_to_num(spec.lower).tolist(), np.nan_to_num(spec.upper).tolist())
        self._fk = arm.mujoco.linearisation()
        self._difference = np.zeros(9)
        self._pose = np.eye(4)
        self._hand_fk: bool | None = None  # whether the hand FK may judge batches, once known

    def with_lock(self, q: npt.ArrayLike) -> np.ndarray:
        """q (n,) or (N, n) [rad] with the locked joints set to their values (a copy)."""
        return self._held(np.array(q, dtype=float))

    def _held(self, q: np.ndarray) -> np.ndarray:
        """q (..., n) [rad] with the locked joints set exactly to their values, in place."""
        if self._locked:
            q[..., self._locked] = self._locked_values
        return q

    def eaik_pose(self, target: Target) -> np.ndarray:
        """(4, 4) the pose EAIK is given for a target: the target in the world frame [m]."""
        return homogeneous(required_rotation(self.name, target), target.position)

    def configurations(self, target: Target | npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """EAIK's finite outputs for a pose as joint values, unjudged and unwrapped.

        Args:
            target: a pose: a Target with a rotation or a (4, 4) matrix [m].

        Returns:
            (k, n) joint values [rad] (locked joints at their value), (k,) least-squares flags.
        """
        return self._joint_values(self.robot.calculate_IK(self.eaik_pose(Target.parse(target))))

    def judge_outputs(self, target: Target, solution: Any) -> tuple[IKResult, ...]:
        """Every output of one bare EAIK call, as it is, judged by MuJoCo FK.

        The bare call ``robot.calculate_IK(eaik_pose(target))`` chooses no turn and consults
        no limit or seed: an output outside the limits, or a least-squares one, is unconverged.

        Args:
            target: the pose the call solved.
            solution: its return value (an ``EAIK.IKSolution``).

        Returns:
            One result per finite output, in EAIK's order.
        """
        q, least_squares = self._joint_values(solution)
        return self.judge.evaluate_many([target] * len(q), q, exact=~least_squares)

    def branches(self, target: Target | npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The distinct branches of a pose, unjudged: exact ones first, hinges in [-pi, pi).

        Returns:
            (b, n) one configuration per branch [rad] and (b,) least-squares flags.
        """
        q, least_squares = self.configurations(target)
        order = np.argsort(least_squares, kind="stable")
        canonical = self._held(wrap(q[order]))
        kept: list[int] = []
        for i in range(canonical.shape[0]):
            if not kept or np.min(branch_distance(canonical[kept], canonical[i])) > DUPLICATE_RAD:
                kept.append(i)
        return canonical[kept], least_squares[order][kept]

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """The converged solution nearest the seed; else the best one, not converged.

        The candidates, each output's representative nearest the seed, are judged by MuJoCo
        FK until one converges (usually the first): exact ones inside the limits first,
        nearest first. Else the one with the smallest errors inside the limits (or anywhere).

        Args:
            target: a pose: a Target with a rotation or a (4, 4) matrix [m].
            seed: (n,) joint values inside the limits the solution should be near; None for
                the default seed.
        """
        goal = Target.parse(target)
        start = self._start(seed)
        # EAIK copies the pose: the buffer is reused (eaik_pose's values).
        self._pose[:3, :3] = required_rotation(self.name, goal)
        self._pose[:3, 3] = goal.position
        solution = self.robot.calculate_IK(self._pose)
        theta, least_squares = self._signed(solution.Q), solution.is_LS
        if theta.ndim == 2 and theta.shape[0] and least_squares.shape == theta.shape[:1]:
            result = self._first_inside(goal, theta, least_squares, start)
            if result is not None:
                return result
        theta, least_squares = _finite(*self._outputs(theta, least_squares))
        near, distance, outside = self._nearest(theta, start)
        # Exact before least-squares, inside the limits before outside, nearest first.
        order = np.lexsort((distance, outside, least_squares))
        return self._first_converged(goal, near, least_squares, order, start)

    def solve_many(
        self,
        targets: Sequence[Target] | npt.ArrayLike,
        seed: npt.ArrayLike | None = None,
        *,
        fk: BatchFK = "hand",
    ) -> BatchResult:
        """:meth:`solve` for a batch of poses: batched EAIK calls, then array operations only.

        One EAIK call per :data:`BATCH_CHUNK` poses, ranked as :meth:`solve` ranks them
        (:meth:`~arm_kinematics_gate.ik.batch.Candidates.choose`); the only Python loop over
        poses reads EAIK's outputs.

        Args:
            targets: Targets with rotations, or (N, 4, 4) poses [m].
            seed: (n,) joint values every solution should be near; None for the default seed.
            fk: the FK that judges: ``"hand"`` (the vectorised hand FK once shown equal to
                MuJoCo's on the arm, else MuJoCo's) or ``"mujoco"``; ``judged_by`` says which.

        Returns:
            One row per pose, in order; :meth:`solve`'s answer to each.
        """
        positions, rotations = batch_poses(targets)
        start, fk = self._start(seed), self._batch_fk(fk)
        parts = []
        for i in range(0, max(positions.shape[0], 1), BATCH_CHUNK):
            chunk = slice(i, i + BATCH_CHUNK)
            batch = PoseBatch(self.judge, fk, positions[chunk], rotations[chunk])
            theta, least_squares, owner = self._batch_outputs(batch)
            near, distance, outside = self._nearest(theta, start)
            candidates = Candidates(batch, near, least_squares, owner)
            candidates.choose(distance, outside)
            parts.append(candidates.result(start))
        return joined(parts)

    def _batch_fk(self, fk: BatchFK) -> BatchFK:
        """The FK asked for, MuJoCo's where the hand FK is not shown equal (once per solver)."""
        if fk == "hand" and self._hand_fk is None:
            self._hand_fk = hand_fk_agrees(self.arm)
        return "mujoco" if fk == "hand" and not self._hand_fk else fk

    def _batch_outputs(self, batch: PoseBatch) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One batched EAIK call: finite outputs (k, n) in the joints' senses [rad], flags, poses.

        The least-squares flags and the pose of each output, each (k,), grouped by pose.
        """
        n = self._reference.shape[0]
        if not batch.positions.shape[0]:
            return np.zeros((0, n)), np.zeros(0, bool), np.zeros(0, int)
        poses = homogeneous(batch.rotations, batch.positions)
        solutions = self.robot.calculate_IK_batched(poses, 1)
        flags = [solution.is_LS for solution in solutions]
        angles = [solution.Q for solution in solutions]
        try:  # each a (k, n) array: one concatenation (a reshape each costs 0.3 us a pose)
            stacked = np.concatenate(angles)
        except ValueError:  # some (0,) or flat
            stacked = np.concatenate([a.reshape(-1, n) for a in angles])
        owner = np.repeat(np.arange(len(flags)), np.fromiter(map(len, flags), int, len(flags)))
        theta, least_squares = self._outputs(self._signed(stacked), np.concatenate(flags))
        return _finite(theta, least_squares, owner)  # type: ignore[return-value]  # three arrays

    def solve_all(self, target: Target | npt.ArrayLike) -> PoseSolutions:
        """Every solution of a pose: each branch's in-range representatives, judged.

        Args:
            target: a pose: a Target with a rotation or a (4, 4) matrix [m].
        """
        goal = Target.parse(target)
        q, least_squares = self.branches(goal)
        if not len(q):
            return PoseSolutions(goal, self.family, ())
        # Every branch's representatives in one MuJoCo pass, split back by branch.
        rows, stacked = self._representatives(q)
        judged = self.judge.evaluate_many(
            [goal] * len(stacked), stacked, exact=~least_squares[rows]
        )
        bounds = np.searchsorted(rows, np.arange(len(q) + 1))
        branches = tuple(
            Branch(i, row, bool(ls), judged[bounds[i] : bounds[i + 1]])
            for i, (row, ls) in enumerate(zip(q, least_squares, strict=True))
        )
        return PoseSolutions(goal, self.family, branches)

    def solve_all_many(
        self, targets: Sequence[Target] | npt.ArrayLike, *, fk: BatchFK = "hand"
    ) -> BatchSolutions:
        """:meth:`solve_all` for a batch of poses: one EAIK call, then array operations only.

        The solutions of :meth:`solve_all`, in its order, judged in one FK pass; the loops run
        over the ranks of a pose's outputs and over the joints, never over poses or branches.

        Args:
            targets: Targets with rotations, or (N, 4, 4) poses [m].
            fk: the FK that judges, as for :meth:`solve_many`.
        """
        positions, rotations = batch_poses(targets)  # bad targets refused before FK checks
        batch = PoseBatch(self.judge, self._batch_fk(fk), positions, rotations)
        theta, least_squares, owner = self._batch_outputs(batch)
        q = self._held(wrap(theta + self._reference))  # theta already in the joints' senses
        order = np.lexsort((least_squares, owner))  # exact first within each pose (stable)
        q, least_squares, owner = q[order], least_squares[order], owner[order]
        kept = _distinct(q, owner)
        q, least_squares, owner = q[kept], least_squares[kept], owner[kept]
        branch = np.arange(owner.size) - np.searchsorted(owner, owner)
        rows, solutions = self._representatives(q)
        verdicts = batch.verdicts(solutions, owner[rows], ~least_squares[rows])
        return BatchSolutions(
            owner[rows], branch[rows], least_squares[rows], solutions, verdicts, batch.fk
        )

    def _representatives(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every in-range ``q + 2 pi k`` of each branch q (b, n) [rad]: their branches (m,), (m, n).

        In ``itertools.product``'s order of the joints' turns (one for locked and unlimited
        joints); a branch with a joint no turn brings into range is itself, once.
        """
        limited = np.isfinite(self._lower) & np.isfinite(self._upper)
        limited[self._locked] = False
        lower = np.where(limited, self._lower, 0.0)
        upper = np.where(limited, self._upper, 0.0)
        first = np.where(limited, np.ceil((lower - q) / TWO_PI), 0.0)
        counts = np.where(limited, np.floor((upper - q) / TWO_PI) - first + 1, 1).astype(int)
        alone = (counts <= 0).any(axis=1)
        counts[alone] = 1
        first[alone] = 0.0
        widest = counts.max(axis=0, initial=1)
        offsets = np.array(list(itertools.product(*(range(w) for w in widest))), dtype=int)
        valid = (offsets[None, :, :] < counts[:, None, :]).all(axis=2)  # (b, combinations)
        rows, combination = np.nonzero(valid)
        turns = first[rows] + offsets[combination]
        return rows, q[rows] + TWO_PI * turns

    def _outputs(self, theta: npt.ArrayLike, is_ls: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """EAIK's angles as a (k, n) array [rad], and its least-squares flags as (k,)."""
        n = self._reference.shape[0]
        return np.asarray(theta, dtype=float).reshape(-1, n), np.asarray(is_ls, bool).reshape(-1)

    def _joint_values(self, solution: Any) -> tuple[np.ndarray, np.ndarray]:
        """An EAIK solution's finite outputs as joint values (k, n) [rad], their flags (k,)."""
        angles, least_squares = self._outputs(solution.Q, solution.is_LS)
        # Locked joints exactly at their values, not theta + ref to round-off.
        q = self._held(self._signed(angles) + self._reference)
        return _finite(q, least_squares)  # type: ignore[return-value]  # two arrays

    def _signed(self, theta: np.ndarray) -> np.ndarray:
        """EAIK's angles (k, n) [rad] in the joints' own senses (reversed axes negated)."""
        return theta if self._signs is None else theta * self._signs

    def _turns(self, theta: np.ndarray, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """EAIK's outputs theta (k, n) moved by whole turns to within pi of the seed (n,) [rad].

        Returns the steps ``wrap(theta + reference - start)`` and ``start + step``, each (k, n).
        """
        step = theta + (self._reference_pi - start)
        # np.remainder's value bit for bit within two turns of zero, at a third of its cost on
        # a batch's 50,000 numbers (a single pose pays about 1 us for the extra numpy calls),
        # but for a step of exactly pi: where x lies a float below a multiple of 2 pi, x / 2 pi
        # rounds up and the step is -pi - 4e-16 instead of +pi, the other representative as
        # near the seed (a masked fix of that tie cost a single solve 10 us).
        turns = step / TWO_PI
        np.floor(turns, out=turns)
        turns *= TWO_PI
        step -= turns
        step -= math.pi
        near = self._held(step + start)  # locked joints exactly, not moved by round-off
        return (near - start if self._locked else step), near

    def _moved(
        self, step: np.ndarray, near: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """:meth:`_turns`'s joints outside their range moved a turn towards it, in place.

        Returns near, step and (k,) whether each is still outside the limits (None: none moved).
        """
        upper, lower = self._upper, self._lower
        above, below = near > upper, near < lower
        if not (above.any() or below.any()):
            return near, step, None
        turn = np.subtract(below, above, dtype=float)
        turn *= TWO_PI
        near += turn
        step += turn
        return near, step, np.logical_or.reduce((near > upper) | (near < lower), axis=1)

    def _nearest(
        self, theta: np.ndarray, start: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each output's representative (k, n) [rad] nearest the seed (n,), or a turn in range.

        Returns them, their squared distances to the seed [rad^2] and outside flags, each (k,).
        """
        near, step, outside = self._moved(*self._turns(theta, start))
        if outside is None:
            outside = np.zeros(near.shape[0], dtype=bool)
        return near, np.square(step).sum(axis=1), outside

    def _first_inside(
        self, goal: Target, theta: np.ndarray, least_squares: np.ndarray, start: np.ndarray
    ) -> IKResult | None:
        """:meth:`solve`'s first candidate for outputs theta (k, n), judged, if it converges.

        That is the nearest exact output inside the limits: an output :meth:`_moved` moves
        has a joint at least pi from the seed, so an unmoved one nearer than pi comes first.
        The usual case takes four numpy calls and a pass over one row in plain floats. None
        (no exact output inside the limits, or the first unconverged) leaves the full order.
        """
        step, near = self._turns(theta, start)
        distance = np.square(step).sum(axis=1)  # as _nearest sums them: the same ties
        first = int(distance.argmin())  # NaN sorts first: then the general case below
        if (
            least_squares[first]
            or not _within(near[first], self._bounds)
            or not distance[first] < _TURN_SQUARED
        ):
            inside = np.logical_and.reduce((near <= self._upper) & (near >= self._lower), axis=1)
            candidate = np.greater(inside, least_squares)  # inside and exact, in one call
            key = np.where(candidate, distance, math.inf)
            first = int(key.argmin())
            if not key[first] < _TURN_SQUARED:
                near, step, outside = self._moved(step, near)
                if outside is not None:  # some joints moved: rank again
                    candidate = np.greater(~outside, least_squares)
                    key = np.where(candidate, np.square(step).sum(axis=1), math.inf)
                    first = int(key.argmin())
                if not key[first] < math.inf:
                    return None
        result = self._judge_inside(goal, near[first])
        return result if result.converged else None

    def _start(self, seed: npt.ArrayLike | None) -> np.ndarray:
        """The seed checked as :func:`checked_seed` does; a float (n,) array in range as is.

        That is one pass over plain floats (NaN and +-inf fail); anything else is converted.
        """
        if seed is None:
            return self._seed
        if (
            type(seed) is np.ndarray
            and seed.dtype == np.float64
            and seed.shape == self._reference.shape
            and _within(seed, self._seed_bounds)
        ):
            return seed
        return checked_seed(self.arm.spec, seed)

    def _judge_inside(self, goal: Target, q: np.ndarray, exact: bool = True) -> IKResult:
        """:meth:`Judge.evaluate` of q (n,) [rad] inside the limits, on the solver's MjData.

        The same FK, formulas (to round-off: MuJoCo's C sums the squares) and verdict for a
        finite q found inside the bounds, without ``evaluate``'s numpy overhead and checks.
        """
        fk, rotation = self._fk, goal.rotation
        assert rotation is not None  # the caller's pose target
        fk.kinematics(q)
        difference = self._difference
        mujoco.mju_sub(difference, fk.rotation, rotation.ravel())
        chord = mujoco.mju_norm(difference) / _CHORD_PER_SIN
        position_error = mujoco.mju_dist3(fk.position, goal.position)
        orientation_error = 2 * math.asin(min(chord, 1.0))
        return self._judge.verdict(q, position_error, orientation_error, within=True, exact=exact)

    def _first_converged(
        self,
        goal: Target,
        near: np.ndarray,
        least_squares: np.ndarray,
        order: np.ndarray,
        start: np.ndarray,
    ) -> IKResult:
        """Judge ``near[order]`` in turn until one converges; else the best (``_rank``) one.

        A least-squares candidate never converges; with none at all the seed is judged.
        """
        judged: list[IKResult] = []
        for i in order:
            q, exact = near[i], not least_squares[i]
            result = (
                self._judge_inside(goal, q, exact)
                if _within(q, self._bounds)
                else self.judge.evaluate(goal, q, iterations=0, exact=exact)
            )
            if result.converged:
                return result
            judged.append(result)
        if not judged:
            return self.judge.evaluate(goal, start, iterations=0, exact=False)
        return min(judged, key=_rank)  # the first of the best


def _within(q: np.ndarray, bounds: tuple[list[float], list[float]]) -> bool:
    """Whether q (n,) lies inside (lower, upper), in plain floats (cheaper than numpy's calls)."""
    values = q.tolist()
    lower, upper = bounds
    return all(map(operator.le, lower, values)) and all(map(operator.le, values, upper))


def _finite(q: np.ndarray, *columns: np.ndarray) -> tuple[np.ndarray, ...]:
    """The rows of q (k, n) and of each (k,) column where q is finite (EAIK does not promise)."""
    finite = np.isfinite(q).all(axis=1)
    if finite.all():
        return (q, *columns)
    return (q[finite], *(c[finite] for c in columns))


def _rank(result: IKResult) -> tuple[bool, float, float]:
    """Sort key of unconverged results: inside the limits first, then the smaller errors."""
    return (not result.within_bounds, result.position_error, result.orientation_error or 0.0)


def _checked_lock(spec: KinematicSpec, lock: Mapping[str, float] | None) -> dict[str, float]:
    """The locked joints in chain order, each validated against the chain."""
    if lock is None:
        return {}
    if not isinstance(lock, Mapping):
        raise SolverParameterError(
            SolverName.ANALYTIC, "lock", lock, "must map joint names to values"
        )
    joints = {joint.name: joint for joint in spec.joints}
    for name, value in lock.items():
        joint = joints.get(name)
        if joint is None:
            reason = f"is not a joint of the chain (joints: {', '.join(joints)})"
        elif (
            isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value)
        ):
            reason = "needs a finite value [rad]"
        elif joint.range is not None and not joint.range[0] <= value <= joint.range[1]:
            reason = f"= {value:g} is outside its range [{joint.range[0]:g}, {joint.range[1]:g}]"
        else:
            continue
        raise SolverParameterError(SolverName.ANALYTIC, "lock", dict(lock), f"{name!r} {reason}")
    return {name: float(lock[name]) for name in joints if name in lock}


def _distinct(q: np.ndarray, owner: np.ndarray) -> np.ndarray:
    """(k,) whether each output of q (k, n), grouped by pose, is a branch of its own.

    :meth:`AnalyticSolver.branches`' rule (no earlier kept output of its pose within
    :data:`DUPLICATE_RAD`), decided rank by rank over the whole batch.
    """
    if not owner.size:
        return np.zeros(0, dtype=bool)
    begins = np.searchsorted(owner, owner)  # each output's pose's first row
    rank = np.arange(owner.size) - begins
    kept = np.zeros(owner.size, dtype=bool)
    for position in range(int(rank.max()) + 1):
        rows = np.flatnonzero(rank == position)
        duplicate = np.zeros(rows.size, dtype=bool)
        for earlier in range(position):
            other = begins[rows] + earlier
            near = branch_distance(q[rows], q[other]) <= DUPLICATE_RAD
            duplicate |= kept[other] & near
        kept[rows] = ~duplicate
    return kept
