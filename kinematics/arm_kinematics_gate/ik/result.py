"""The one result type of every IK solver, judged by MuJoCo's FK, never by the solver."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.transforms import rotation_angle

# Slack on joint limits: clipping and bounded optimisers land on the limit up to round-off.
BOUNDS_SLACK = 1e-9


@dataclass(frozen=True, eq=False)
class IKResult:
    """Outcome of one IK solve.

    Attributes:
        q: (n,) joint values found [rad or m].
        converged: the true FK error is within the tolerances and q is within the limits.
        position_error: distance from the FK position of q to the target [m] (MuJoCo FK).
        orientation_error: rotation angle between the FK and target orientations [rad], or
            None for position-only targets.
        iterations: solver iterations spent (over all restarts).
        solver: name of the solver.
        within_bounds: q is inside every joint range (up to 1e-9).
        tolerance: position tolerance [m] ``converged`` was decided with.
        orientation_tolerance: orientation tolerance [rad] for pose targets; None for
            position-only targets.
        restarts: random restarts used.
    """

    q: np.ndarray
    converged: bool
    position_error: float
    orientation_error: float | None
    iterations: int
    solver: AnyName
    within_bounds: bool
    tolerance: float
    orientation_tolerance: float | None
    restarts: int = 0

    def to_json_dict(self) -> dict[str, Any]:
        """The result as JSON-ready values (the CLI's ``--json`` fields)."""
        return {
            "q": [float(v) for v in self.q],
            "converged": self.converged,
            "error_m": self.position_error,
            "orientation_error_rad": self.orientation_error,
            "iterations": self.iterations,
            "restarts": self.restarts,
            "solver": self.solver.value,
            "within_bounds": self.within_bounds,
            "tolerance_m": self.tolerance,
        }


def evaluate(
    arm: Arm,
    target: Target,
    q: np.ndarray,
    *,
    solver: AnyName,
    iterations: int,
    tolerance: float,
    orientation_tolerance: float | None = None,
    restarts: int = 0,
) -> IKResult:
    """Judge joint values against a target with MuJoCo's FK.

    Args:
        arm: the arm.
        target: the target.
        q: (n,) joint values [rad or m] proposed by a solver.
        solver: solver name.
        iterations: iterations the solver spent.
        tolerance: position tolerance [m].
        orientation_tolerance: orientation tolerance [rad], required for pose targets.
        restarts: random restarts the solver used.
    """
    if target.rotation is not None and orientation_tolerance is None:
        raise TypeError("evaluate: a pose target needs an orientation_tolerance")
    q = np.array(q, dtype=float)
    orientation_error = None
    if target.rotation is None:
        offset = arm.mujoco.position(q) - target.position
    else:
        pose = arm.mujoco.forward(q)
        offset = pose[:3, 3] - target.position
        orientation_error = float(rotation_angle(pose[:3, :3], target.rotation))
    # sqrt(d . d) is np.linalg.norm's own formula, without its call overhead (closed-form
    # solvers spend most of a solve here).
    position_error = math.sqrt(float(offset @ offset))
    spec = arm.spec
    within = bool(np.all((q >= spec.lower - BOUNDS_SLACK) & (q <= spec.upper + BOUNDS_SLACK)))
    converged = (
        within
        and position_error <= tolerance
        and (
            orientation_error is None
            or (orientation_tolerance is not None and orientation_error <= orientation_tolerance)
        )
    )
    return IKResult(
        q=q,
        converged=converged,
        position_error=position_error,
        orientation_error=orientation_error,
        iterations=iterations,
        solver=solver,
        within_bounds=within,
        tolerance=tolerance,
        orientation_tolerance=None if target.rotation is None else orientation_tolerance,
        restarts=restarts,
    )


def evaluate_many(
    arm: Arm,
    targets: Sequence[Target],
    q: npt.ArrayLike,
    *,
    solver: AnyName,
    iterations: int,
    tolerance: float,
    orientation_tolerance: float | None = None,
) -> tuple[IKResult, ...]:
    """:func:`evaluate` of a batch: row i of q against ``targets[i]``, in one MuJoCo FK pass.

    The errors and verdicts of the whole batch are computed at once (a closed-form solver
    judges thousands of configurations a second); each result is the one :func:`evaluate`
    gives for its row.

    Args:
        arm: the arm.
        targets: N targets.
        q: (N, n) joint values [rad or m].
        solver: solver name.
        iterations: iterations the solver spent on each.
        tolerance: position tolerance [m].
        orientation_tolerance: orientation tolerance [rad], required when a target is a pose.
    """
    configurations = np.array(arm.spec.check_q(np.atleast_2d(q)), dtype=float)
    count = configurations.shape[0]
    if len(targets) != count:
        raise TargetError(f"{len(targets)} targets for {count} configurations")
    if count == 0:
        return ()
    poses = arm.mujoco.forward(configurations)
    offsets = poses[:, :3, 3] - np.array([t.position for t in targets])
    position_error = np.sqrt(np.einsum("ij,ij->i", offsets, offsets))
    posed = np.array([t.rotation is not None for t in targets])
    orientation_error = np.zeros(count)
    if posed.any():
        if orientation_tolerance is None:
            raise TypeError("evaluate_many: a pose target needs an orientation_tolerance")
        rotations = np.array([t.rotation for t in targets if t.rotation is not None])
        orientation_error[posed] = rotation_angle(poses[posed, :3, :3], rotations)
    spec = arm.spec
    within = np.all(
        (configurations >= spec.lower - BOUNDS_SLACK)
        & (configurations <= spec.upper + BOUNDS_SLACK),
        axis=1,
    )
    converged = within & (position_error <= tolerance)
    if posed.any():
        converged &= ~posed | (orientation_error <= (orientation_tolerance or 0.0))
    # Python values row by row from lists: indexing numpy arrays per field costs more.
    return tuple(
        IKResult(
            q=row,
            converged=ok,
            position_error=dp,
            orientation_error=dr if pose else None,
            iterations=iterations,
            solver=solver,
            within_bounds=inside,
            tolerance=tolerance,
            orientation_tolerance=orientation_tolerance if pose else None,
        )
        for row, ok, dp, dr, pose, inside in zip(
            configurations,
            converged.tolist(),
            position_error.tolist(),
            orientation_error.tolist(),
            posed.tolist(),
            within.tolist(),
            strict=True,
        )
    )
