"""Batches of pose targets and their results as arrays: validated, judged, read row by row.

A batch of N poses is validated in a few numpy calls (building a
:class:`~arm_kinematics_gate.ik.target.Target` per pose costs more than its closed-form solve),
judged in FK passes over whole arrays and returned as one :class:`BatchResult` of (N, ...)
arrays; ``result[i]`` is row i as an :class:`~arm_kinematics_gate.ik.result.IKResult`.

The judge's FK is MuJoCo's (a Python loop over ``mj_kinematics``, about 5 us a pose) or the
vectorised hand FK (about 1.5 us a pose). The hand FK is used only once it has been shown equal
to MuJoCo's on the arm, to :data:`~arm_kinematics_gate.fk.tolerance.FK_POSITION_M` and
:data:`~arm_kinematics_gate.fk.tolerance.FK_ROTATION_RAD` (:func:`hand_fk_agrees`, the shipped
three-way FK check's comparison on a sample); a row whose error lies within that agreement of a
tolerance is judged again by MuJoCo, so that every verdict is MuJoCo's.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.result import IKResult, Judge, inside_limits
from arm_kinematics_gate.ik.target import MAX_DISTANCE, Target
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.transforms import pose_differences, rotation_angle

# The FK a batch is judged with.
BatchFK = Literal["hand", "mujoco"]
# Configurations on which the hand FK must equal MuJoCo's before it judges a batch, and the
# seed of their generator.
AGREEMENT_SAMPLES = 64
_AGREEMENT_SEED = 20_261_218
# A rotation is proper to this (Target's own test: R R^T = I elementwise, det R > 0).
_ORTHONORMAL = 1e-9


@dataclass(frozen=True, eq=False)
class BatchResult:
    """One result per pose of a batch, as arrays.

    Attributes:
        q: (N, n) joint values found [rad].
        converged: (N,) inside the limits, exact and within both tolerances.
        position_error: (N,) distance from q's FK position to the target [m].
        orientation_error: (N,) angle from q's FK orientation to the target's [rad].
        within_bounds: (N,) q is inside every joint range (up to 1e-9).
        least_squares: (N,) q is a least-squares approximation (never converged), or the
            seed where the pose had no output at all.
        solver: the solver's name.
        tolerance: position tolerance [m].
        orientation_tolerance: orientation tolerance [rad].
        judged_by: the FK the errors were computed with (``"hand"``: the hand FK shown equal
            to MuJoCo's on this arm, rows near a tolerance judged again by MuJoCo).
    """

    q: np.ndarray
    converged: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    within_bounds: np.ndarray
    least_squares: np.ndarray
    solver: AnyName
    tolerance: float
    orientation_tolerance: float
    judged_by: BatchFK

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def __getitem__(self, index: int) -> IKResult:
        """Row ``index`` as an IKResult (no iterations: a closed form)."""
        return IKResult(
            self.q[index],
            bool(self.converged[index]),
            float(self.position_error[index]),
            float(self.orientation_error[index]),
            0,
            self.solver,
            bool(self.within_bounds[index]),
            self.tolerance,
            self.orientation_tolerance,
        )

    def __iter__(self) -> Iterator[IKResult]:
        return (self[i] for i in range(len(self)))


@dataclass(frozen=True, eq=False)
class BatchSolutions:
    """Every analytic solution of every pose of a batch, as arrays of M solutions.

    Attributes:
        pose: (M,) the pose each solution solves (index into the batch), in batch order.
        branch: (M,) its branch among the pose's branches (exact ones first).
        least_squares: (M,) the branch is a least-squares approximation (never converged).
        q: (M, n) the solutions: each branch's in-range representatives [rad].
        verdicts: their judgement (errors, within the limits, converged), each (M,).
        judged_by: the FK that judged them.
    """

    pose: np.ndarray
    branch: np.ndarray
    least_squares: np.ndarray
    q: np.ndarray
    verdicts: Verdicts
    judged_by: BatchFK


def joined(parts: Sequence[BatchResult]) -> BatchResult:
    """The results of consecutive chunks of one batch (same solver and FK) as one."""
    if len(parts) == 1:
        return parts[0]
    fields = [
        "q",
        "least_squares",
        "converged",
        "position_error",
        "orientation_error",
        "within_bounds",
    ]
    arrays: dict[str, Any] = {f: np.concatenate([getattr(p, f) for p in parts]) for f in fields}
    return replace(parts[0], **arrays)


def batch_poses(targets: Sequence[Target] | npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Positions (N, 3) [m] and rotations (N, 3, 3) of a batch of pose targets.

    Args:
        targets: Targets with rotations, or (N, 4, 4) homogeneous poses [m], validated as
            :class:`Target` validates one (finite, within :data:`MAX_DISTANCE`, proper
            rotations), in whole-array operations.

    Raises:
        TargetError: a Target without rotation, a wrong shape, or the first bad row, by index.
    """
    goals = [t for t in targets if isinstance(t, Target)] if isinstance(targets, Sequence) else []
    if goals and len(goals) == len(targets):  # type: ignore[arg-type]  # a Sequence here
        missing = [i for i, t in enumerate(goals) if t.rotation is None]
        if missing:
            raise TargetError(f"pose {missing[0]} of the batch has no orientation")
        return np.array([t.position for t in goals]), np.array([t.rotation for t in goals])
    try:
        poses = np.asarray(targets, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TargetError(f"the batch is not numeric ({exc})") from None
    if poses.ndim != 3 or poses.shape[1:] != (4, 4):
        if poses.size == 0:
            return np.zeros((0, 3)), np.zeros((0, 3, 3))
        raise TargetError(f"a batch of poses has shape (N, 4, 4), not {poses.shape}")
    positions, rotations = poses[:, :3, 3], poses[:, :3, :3]
    gram = np.einsum("nij,nkj->nik", rotations, rotations) - np.eye(3)
    bad = (
        ~np.isfinite(poses).all(axis=(1, 2))
        | (np.abs(positions).max(axis=1, initial=0.0) > MAX_DISTANCE)
        | (np.abs(gram).max(axis=(1, 2), initial=0.0) > _ORTHONORMAL)
        | ~(np.linalg.det(rotations) > 0)
    )
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        Target(positions[row], rotations[row])  # raises the one-target message
        raise TargetError(f"pose {row} of the batch is not a pose")
    return positions.copy(), rotations.copy()


def hand_fk_agrees(arm: Arm) -> bool:
    """Whether the hand FK equals MuJoCo's on :data:`AGREEMENT_SAMPLES` uniform configurations.

    The comparison of the shipped check ``test_hand_fk_batch_agrees_with_mujoco...``, to the
    same tolerances, on a smaller sample (about 0.4 ms).
    """
    q = uniform_configs(arm.spec, np.random.default_rng(_AGREEMENT_SEED), AGREEMENT_SAMPLES)
    position, rotation = pose_differences(arm.hand.forward(q), arm.mujoco.forward(q))
    return bool(position.max() <= FK_POSITION_M and rotation.max() <= FK_ROTATION_RAD)


@dataclass(frozen=True, eq=False)
class Verdicts:
    """The judgement of M candidate rows: (M,) errors [m, rad], within the limits, converged."""

    position_error: np.ndarray
    orientation_error: np.ndarray
    within_bounds: np.ndarray
    converged: np.ndarray

    @classmethod
    def unjudged(cls, count: int) -> Verdicts:
        """(count,) rows not judged yet: NaN errors, neither inside the limits nor converged."""
        errors = np.full(count, np.nan), np.full(count, np.nan)
        return cls(*errors, np.zeros(count, bool), np.zeros(count, bool))

    def put(self, rows: np.ndarray, other: Verdicts, picked: Any = slice(None)) -> None:
        """Set ``rows`` (an index or a mask) of every array to ``other``'s rows ``picked``."""
        for name, values in vars(other).items():
            getattr(self, name)[rows] = values[picked]


@dataclass(frozen=True, eq=False)
class PoseBatch:
    """A batch's target poses and what judges the joint values proposed for them.

    Attributes:
        judge: the solver's judge (arm, tolerances).
        fk: the FK to judge with (``"hand"`` only once :func:`hand_fk_agrees`).
        positions: (N, 3) target positions [m].
        rotations: (N, 3, 3) target rotations.
    """

    judge: Judge[float]
    fk: BatchFK
    positions: np.ndarray
    rotations: np.ndarray

    def verdicts(self, q: np.ndarray, poses: np.ndarray, exact: np.ndarray) -> Verdicts:
        """Row i of q against pose ``poses[i]``, by :class:`Judge`'s rule in array operations.

        Args:
            q: (M, n) joint values [rad].
            poses: (M,) the pose of each row (an index into the batch), or an (N,) mask.
            exact: (M,) False for a least-squares output or no output: never converged.
        """
        judge, positions, rotations = self.judge, self.positions[poses], self.rotations[poses]
        arm = judge.arm
        hand = self.fk == "hand"
        position_error, orientation_error = _errors(
            arm.hand.forward(q) if hand else arm.mujoco.forward(q), positions, rotations
        )
        if hand:
            # Within the FKs' agreement of a tolerance the hand FK could flip MuJoCo's verdict.
            close = (np.abs(position_error - judge.tolerance) <= FK_POSITION_M) | (
                np.abs(orientation_error - judge.orientation_tolerance) <= FK_ROTATION_RAD
            )
            if close.any():
                again = _errors(arm.mujoco.forward(q[close]), positions[close], rotations[close])
                position_error[close], orientation_error[close] = again
        within = inside_limits(arm.spec, q)
        converged = (
            within
            & exact
            & (position_error <= judge.tolerance)
            & (orientation_error <= judge.orientation_tolerance)
        )
        return Verdicts(position_error, orientation_error, within, converged)


def _errors(
    poses: np.ndarray, positions: np.ndarray, rotations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(M,) distances [m] and angles [rad] from poses (M, 4, 4) to the targets."""
    offsets = poses[:, :3, 3] - positions
    return (
        np.sqrt(np.einsum("ij,ij->i", offsets, offsets)),
        rotation_angle(poses[:, :3, :3], rotations),
    )


def _firsts(owner: np.ndarray) -> np.ndarray:
    """(k,) whether each row of owner (k,) non-negative ints, grouped, is its group's first."""
    return np.diff(owner, prepend=-1) != 0


@dataclass(eq=False)
class Candidates:
    """A batch's candidate answers (k,), their verdicts, and the one chosen for each pose.

    Attributes:
        batch: the poses and their judge.
        q: (k, n) the candidates [rad].
        least_squares: (k,) whether each is a least-squares output.
        owner: (k,) the pose of each.
        verdicts: (k,) the candidates' verdicts (NaN errors until judged).
        chosen: (N,) each pose's chosen candidate, -1 until it has one.
    """

    batch: PoseBatch
    q: np.ndarray
    least_squares: np.ndarray
    owner: np.ndarray
    verdicts: Verdicts = field(init=False)
    chosen: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.verdicts = Verdicts.unjudged(self.q.shape[0])
        self.chosen = np.full(self.batch.positions.shape[0], -1)

    def choose(self, distance: np.ndarray, outside: np.ndarray) -> None:
        """Choose each pose's candidate in :meth:`AnalyticSolver.solve`'s order, judging few.

        Exact before least-squares, inside the limits before outside, nearest first: a pose
        takes its first converged candidate, else its best (inside the limits, then smaller
        errors, then earlier). Each pose's first candidate, usually converged, is found by a
        segmented minimum of one key (the class times a gap larger than every distance, plus
        the distance) and judged in one FK pass; the rest of the poses where it does not
        converge are ranked in one sort and judged rank by rank, one FK pass per rank.

        Args:
            distance: (k,) squared distances of the candidates to the seed [rad^2].
            outside: (k,) whether each is outside the limits.
        """
        owner, least_squares = self.owner, self.least_squares
        if not owner.size:
            return
        gap = float(distance.max()) + 1.0
        key = (2.0 * least_squares + outside) * gap + distance
        starts = np.flatnonzero(_firsts(owner))
        minimum = np.minimum.reduceat(key, starts)
        at_minimum = np.flatnonzero(key == np.repeat(minimum, np.diff(np.r_[starts, key.size])))
        pending = self._judge(at_minimum[_firsts(owner[at_minimum])])
        if pending.size:
            rows = np.flatnonzero(np.isin(owner, pending))
            keys = (distance[rows], outside[rows], least_squares[rows], owner[rows])
            self._judge_in_order(rows[np.lexsort(keys)])

    def _judge(self, rows: np.ndarray) -> np.ndarray:
        """Judge rows (m,) of distinct poses at once, choose the converged; the others' poses."""
        poses = self.owner[rows]
        verdicts = self.batch.verdicts(self.q[rows], poses, ~self.least_squares[rows])
        self.verdicts.put(rows, verdicts)
        self.chosen[poses[verdicts.converged]] = rows[verdicts.converged]
        return poses[~verdicts.converged]

    def _judge_in_order(self, order: np.ndarray) -> None:
        """Judge the candidates ``order`` (grouped by pose, ranked) rank by rank, then choose."""
        owner = self.owner[order]
        begins = np.flatnonzero(_firsts(owner))
        sizes = np.diff(np.r_[begins, owner.size])
        pending = np.arange(begins.size)  # indices into begins: the poses still open
        for rank in range(int(sizes.max(initial=0))):
            pending = pending[sizes[pending] > rank]
            open_poses = self._judge(order[begins[pending] + rank])
            pending = pending[np.isin(owner[begins[pending]], open_poses)]
            if not pending.size:
                break
        ranked = order[np.isin(owner, np.flatnonzero(self.chosen < 0))]
        v = self.verdicts
        keys = (v.orientation_error, v.position_error, ~v.within_bounds, self.owner)
        best = ranked[np.lexsort([key[ranked] for key in keys])]
        firsts = _firsts(self.owner[best])
        self.chosen[self.owner[best][firsts]] = best[firsts]

    def result(self, start: np.ndarray) -> BatchResult:
        """The chosen candidate of each pose, or the seed (n,) judged where it has none."""
        found = self.chosen >= 0
        rows = self.chosen[found]
        q = np.tile(start, (found.size, 1))
        q[found] = self.q[rows]
        flags = np.ones(found.size, bool)
        flags[found] = self.least_squares[rows]
        verdicts = Verdicts.unjudged(found.size)
        verdicts.put(found, self.verdicts, rows)
        if not found.all():  # EAIK gave no output: the seed, judged, never converged
            none = ~found
            verdicts.put(none, self.batch.verdicts(q[none], none, ~flags[none]))
        judge = self.batch.judge
        return BatchResult(
            q=q,
            least_squares=flags,
            solver=judge.solver,
            tolerance=judge.tolerance,
            orientation_tolerance=judge.orientation_tolerance,
            judged_by=self.batch.fk,
            **vars(verdicts),
        )
