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
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.result import IKResult, Judge, inside_limits
from arm_kinematics_gate.ik.target import MAX_DISTANCE, Target
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.transforms import rotation_angle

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
    hand, mujoco = arm.hand.forward(q), arm.mujoco.forward(q)
    position = np.linalg.norm(hand[:, :3, 3] - mujoco[:, :3, 3], axis=1)
    rotation = rotation_angle(hand[:, :3, :3], mujoco[:, :3, :3])
    return bool(position.max() <= FK_POSITION_M and rotation.max() <= FK_ROTATION_RAD)


@dataclass(frozen=True, eq=False)
class Verdicts:
    """The judgement of M candidate rows: (M,) errors [m, rad], within the limits, converged."""

    position_error: np.ndarray
    orientation_error: np.ndarray
    within_bounds: np.ndarray
    converged: np.ndarray


def judge_rows(
    judge: Judge[float],
    fk: BatchFK,
    q: np.ndarray,
    positions: np.ndarray,
    rotations: np.ndarray,
    exact: np.ndarray,
) -> Verdicts:
    """Row i of q (M, n) [rad] against pose i, by :class:`Judge`'s rule in array operations.

    Args:
        judge: the solver's judge (arm, tolerances).
        fk: the FK to judge with (``"hand"`` only once :func:`hand_fk_agrees`).
        q: (M, n) joint values [rad].
        positions: (M, 3) target positions [m].
        rotations: (M, 3, 3) target rotations.
        exact: (M,) False for a least-squares output or no output: never converged.
    """
    arm = judge.arm
    poses = arm.hand.forward(q) if fk == "hand" else arm.mujoco.forward(q)
    position_error, orientation_error = _errors(poses, positions, rotations)
    if fk == "hand":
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
