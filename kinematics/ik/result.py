"""The one result type of every IK solver, judged by MuJoCo's FK, never by the solver."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from kinematics.arm import Arm
from kinematics.ik.names import SolverName
from kinematics.ik.target import Target
from kinematics.transforms import rotation_angle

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
    solver: SolverName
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
    solver: SolverName,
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
        position_error = float(np.linalg.norm(arm.mujoco.position(q) - target.position))
    else:
        pose = arm.mujoco.forward(q)
        position_error = float(np.linalg.norm(pose[:3, 3] - target.position))
        orientation_error = float(rotation_angle(pose[:3, :3], target.rotation))
    spec = arm.spec
    within = bool(np.all(q >= spec.lower - BOUNDS_SLACK) and np.all(q <= spec.upper + BOUNDS_SLACK))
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
