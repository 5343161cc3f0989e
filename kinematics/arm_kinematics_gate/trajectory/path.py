"""Trajectories: straight Cartesian paths, solving them waypoint by waypoint, and jump measures."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.errors import ParameterError
from arm_kinematics_gate.ik.base import Solver
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import JointType, KinematicSpec


def straight_line(start: npt.ArrayLike, end: npt.ArrayLike, spacing: float) -> np.ndarray:
    """Evenly spaced waypoints from start to end, both included, at most ``spacing`` apart.

    Args:
        start: (3,) first point [m].
        end: (3,) last point [m].
        spacing: largest distance between neighbours [m], > 0.

    Returns:
        (m, 3) waypoints [m].
    """
    a, b = np.asarray(start, float), np.asarray(end, float)
    if not spacing > 0:
        raise ParameterError("spacing", spacing, "must be > 0 [m]")
    count = max(1, math.ceil(float(np.linalg.norm(b - a)) / spacing - 1e-9))
    return a + np.linspace(0.0, 1.0, count + 1)[:, None] * (b - a)


def solve_path(
    solver: Solver,
    targets: Sequence[Target] | npt.ArrayLike,
    seed: npt.ArrayLike | None = None,
) -> tuple[IKResult, ...]:
    """Solve waypoints in order, each seeded with the previous solution.

    Args:
        solver: any IK solver.
        targets: Targets or (m, 3) positions [m] (each row is what ``solver.solve`` takes).
        seed: (n,) seed of the first waypoint; None for the solver's default seed.
    """
    results: list[IKResult] = []
    current = seed
    for target in targets:  # type: ignore[union-attr]  # ArrayLike rows or Targets
        result = solver.solve(target, current)
        results.append(result)
        current = result.q
    return tuple(results)


@dataclass(frozen=True, eq=False)
class Jumps:
    """Joint motion between neighbouring waypoints, over the chain's hinges.

    Attributes:
        max_joint_deg: largest single-joint change of any step [deg] (0 without steps).
        norm_deg: (m-1,) Euclidean norm of each step's change (the chapter's measure) [deg].
    """

    max_joint_deg: float
    norm_deg: np.ndarray

    @property
    def max_norm_deg(self) -> float:
        """Largest step norm over the path [deg]."""
        return float(self.norm_deg.max(initial=0.0))


def joint_jumps(spec: KinematicSpec, q: npt.ArrayLike) -> Jumps:
    """Step-to-step joint changes along a path of configurations.

    Args:
        spec: the chain (only its hinge joints are measured, in degrees).
        q: (m, n) joint values along the path [rad or m].
    """
    arr = np.atleast_2d(spec.check_q(q))
    hinges = [i for i, j in enumerate(spec.joints) if j.type is JointType.HINGE]
    steps = np.degrees(np.diff(arr[:, hinges], axis=0))
    return Jumps(float(np.abs(steps).max(initial=0.0)), np.linalg.norm(steps, axis=1))
