"""Analytic branches along a path: the branch of each waypoint's solution, and each step's kind.

A branch is one family of solutions of the closed-form IK (:mod:`arm_kinematics_gate.ik.analytic`),
up to whole turns of its joints: shoulder left or right, elbow up or down, wrist flipped or
not, for the usual arm. Each waypoint's configuration q is an exact solution of its own pose
FK(q), so it lies on one branch of that pose. Along the path the branches of neighbouring
waypoints' poses are matched by least joint motion (an assignment problem), so one label names
one family all along; a step between solutions with different labels is a branch switch (a
wrist flip, an elbow change), any other step a motion within one branch.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

from arm_kinematics_gate.ik.analytic import AnalyticSolver, branch_distance
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target

# A configuration lies on a branch of its own pose when it is this close to it (largest joint
# difference modulo 2 pi): EAIK recovers a configuration from its pose to <= 3e-11 rad on the
# arms here, and distinct branches are radians apart away from singularities.
MATCH_RAD = 1e-6


class StepKind(StrEnum):
    """What one step of a path does."""

    WITHIN_BRANCH = "within branch"
    BRANCH_SWITCH = "branch switch"
    UNLABELLED = "unlabelled"  # a solution of the step lies on no branch (e.g. at a singularity)


@dataclass(frozen=True)
class BranchPath:
    """The analytic branch of every waypoint's solution along a path.

    Attributes:
        labels: per waypoint, the branch its solution lies on (0, 1, ... named at the first
            waypoint, later ones numbered on), or None when it lies on none: a singular
            configuration, whose branch the decomposition loses, or an arm configuration
            the analytic solutions do not contain.
    """

    labels: tuple[int | None, ...]

    @property
    def steps(self) -> tuple[StepKind, ...]:
        """The kind of each step k -> k + 1."""
        return tuple(
            StepKind.UNLABELLED
            if a is None or b is None
            else StepKind.WITHIN_BRANCH
            if a == b
            else StepKind.BRANCH_SWITCH
            for a, b in zip(self.labels, self.labels[1:], strict=False)
        )

    @property
    def switches(self) -> tuple[int, ...]:
        """Indices k of the steps k -> k + 1 that switch branch."""
        return tuple(k for k, kind in enumerate(self.steps) if kind is StepKind.BRANCH_SWITCH)


def label_branches(solver: AnalyticSolver, q: npt.ArrayLike) -> BranchPath:
    """Label each configuration of a path with its analytic branch.

    Args:
        solver: the arm's analytic solver (with the lock, for a 7-joint arm).
        q: (m, n) joint values along the path [rad].

    Raises:
        JointVectorError: q does not fit the chain.
    """
    path = np.atleast_2d(solver.arm.spec.check_q(q))
    labels: list[int | None] = []
    previous = np.empty((0, path.shape[1]))
    previous_labels: list[int] = []
    fresh = itertools.count()  # the next new label
    for pose, config in zip(solver.arm.mujoco.forward(path).reshape(-1, 4, 4), path, strict=True):
        q_branches, least_squares = solver.branches(pose)
        exact = q_branches[~least_squares]
        current: list[int | None] = [None] * exact.shape[0]
        if previous.shape[0] and exact.shape[0]:
            # The labels follow least joint motion from the previous waypoint's branches.
            rows, cols = linear_sum_assignment(branch_distance(previous[:, None], exact[None]))
            for row, col in zip(rows, cols, strict=True):
                current[col] = previous_labels[row]
        named = [next(fresh) if label is None else label for label in current]
        distance = branch_distance(exact, config)
        nearest = int(np.argmin(distance)) if exact.shape[0] else -1
        on_branch = nearest >= 0 and distance[nearest] <= MATCH_RAD
        labels.append(named[nearest] if on_branch else None)
        previous, previous_labels = exact, named
    return BranchPath(tuple(labels))


def hold_branch(
    solver: AnalyticSolver, targets: Sequence[Target], seed: npt.ArrayLike
) -> tuple[IKResult, ...]:
    """Solve a pose path on one analytic branch, as a robot controller holds its configuration.

    Each waypoint takes the branch nearest the previous solution modulo whole turns (the same
    branch, while it has a representative inside the limits) and, of that branch's converged
    turns, the one nearest the previous solution: a joint at its limit is wound back by a
    whole turn rather than the arm switching branch. Where the branch has left the limits the
    nearest branch that has not is taken, a switch :func:`label_branches` reports. A waypoint
    with no converged solution gets the solver's best, unconverged answer.

    Args:
        solver: the arm's analytic solver.
        targets: the path's poses.
        seed: (n,) the configuration the path starts from [rad].
    """
    previous = solver.arm.spec.check_q(seed).reshape(solver.arm.spec.n_joints)
    results: list[IKResult] = []
    for target in targets:
        found = solver.solve_all(target)
        reachable = [b for b in found.exact if any(s.converged for s in b.solutions)]
        if reachable:
            branch = min(reachable, key=lambda b: float(branch_distance(b.q, previous)))
            turns = [s for s in branch.solutions if s.converged]
            result = min(turns, key=lambda s: float(np.linalg.norm(s.q - previous)))
        else:
            result = solver.solve(target, previous)
        results.append(result)
        previous = result.q
    return tuple(results)
