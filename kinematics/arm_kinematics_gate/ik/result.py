"""Every IK solver's one result type and one verdict: by MuJoCo's FK, never the solver's test."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.transforms import rotation_angle

# Slack on joint limits: clipping and bounded optimisers land on the limit up to round-off.
BOUNDS_SLACK = 1e-9
# An orientation tolerance: a float, or None for a solver of position targets only.
Orientation = TypeVar("Orientation", bound=float | None)


@dataclass(frozen=True, eq=False)
class IKResult:
    """Outcome of one IK solve.

    Attributes:
        q: (n,) joint values found [rad or m].
        converged: q is within the limits, an exact answer (a least-squares approximation
            never is), and its true FK errors are within the tolerances.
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


@dataclass(frozen=True, eq=False)
class Judge(Generic[Orientation]):
    """A solver's arm, name and tolerances, and the one verdict of its every answer and path.

    Attributes:
        arm: the arm.
        solver: the solver's name.
        tolerance: position tolerance [m].
        orientation_tolerance: orientation tolerance [rad] for pose targets; None for a
            solver of position targets only.
    """

    arm: Arm
    solver: AnyName
    tolerance: float
    orientation_tolerance: Orientation

    def verdict(
        self,
        q: np.ndarray,
        position_error: float,
        orientation_error: float | None,
        *,
        within: bool,
        iterations: int = 0,
        restarts: int = 0,
        exact: bool = True,
    ) -> IKResult:
        """The result of q (n,) [rad or m] from its true errors [m, rad; None: a position target].

        Converged: ``within`` the limits (up to :data:`BOUNDS_SLACK`), ``exact`` (False for a
        least-squares output) and within both tolerances.
        """
        orientation_tolerance = self.orientation_tolerance
        if orientation_error is None:
            oriented = True
        elif orientation_tolerance is None:
            raise TypeError("a pose target needs an orientation_tolerance")
        else:
            oriented = orientation_error <= orientation_tolerance
        # The fields in their order: keywords cost a quarter of the construction, which every
        # judgement pays.
        return IKResult(
            q,
            within and exact and position_error <= self.tolerance and oriented,
            position_error,
            orientation_error,
            iterations,
            self.solver,
            within,
            self.tolerance,
            None if orientation_error is None else orientation_tolerance,
            restarts,
        )

    def evaluate(
        self,
        target: Target,
        q: np.ndarray,
        *,
        iterations: int,
        restarts: int = 0,
        exact: bool = True,
    ) -> IKResult:
        """The verdict on joint values proposed for a target, by MuJoCo's FK.

        Args:
            target: the target.
            q: (n,) joint values [rad or m].
            iterations: iterations the solver spent.
            restarts: random restarts the solver used.
            exact: False for an approximation, never converged.
        """
        q = np.array(q, dtype=float)
        orientation_error = None
        if target.rotation is None:
            offset = self.arm.mujoco.position(q) - target.position
        else:
            pose = self.arm.mujoco.forward(q)
            offset = pose[:3, 3] - target.position
            orientation_error = float(rotation_angle(pose[:3, :3], target.rotation))
        # sqrt(d . d) is np.linalg.norm's own formula, without its call overhead (closed-form
        # solvers spend most of a solve here).
        distance = math.sqrt(float(offset @ offset))
        within = bool(inside_limits(self.arm.spec, q))
        return self.verdict(
            q,
            distance,
            orientation_error,
            within=within,
            iterations=iterations,
            restarts=restarts,
            exact=exact,
        )

    def evaluate_many(
        self,
        targets: Sequence[Target],
        q: npt.ArrayLike,
        *,
        iterations: int = 0,
        exact: npt.ArrayLike = True,
    ) -> tuple[IKResult, ...]:
        """:meth:`evaluate` of row i of q against ``targets[i]``, in one MuJoCo FK pass.

        Args:
            targets: N targets.
            q: (N, n) joint values [rad or m].
            iterations: iterations the solver spent on each.
            exact: (N,) or one flag: False for an approximation, never converged.
        """
        spec = self.arm.spec
        configurations = np.array(spec.check_q(np.atleast_2d(q)), dtype=float)
        count = configurations.shape[0]
        if len(targets) != count:
            raise TargetError(f"{len(targets)} targets for {count} configurations")
        if count == 0:
            return ()
        poses = self.arm.mujoco.forward(configurations)
        offsets = poses[:, :3, 3] - np.array([t.position for t in targets])
        position_error = np.sqrt(np.einsum("ij,ij->i", offsets, offsets))
        posed = np.array([t.rotation is not None for t in targets])
        orientation_error = np.zeros(count)
        if posed.any():
            rotations = np.array([t.rotation for t in targets if t.rotation is not None])
            orientation_error[posed] = rotation_angle(poses[posed, :3, :3], rotations)
        # Python values row by row from lists: indexing numpy arrays per field costs more.
        rows = zip(
            configurations,
            position_error.tolist(),
            orientation_error.tolist(),
            posed.tolist(),
            inside_limits(spec, configurations).tolist(),
            np.broadcast_to(np.asarray(exact, dtype=bool), (count,)).tolist(),
            strict=True,
        )
        return tuple(
            self.verdict(
                row, dp, dr if pose else None, within=inside, iterations=iterations, exact=ok
            )
            for row, dp, dr, pose, inside, ok in rows
        )


def inside_limits(spec: KinematicSpec, q: np.ndarray) -> np.ndarray:
    """(...,) whether each configuration of q (..., n) is inside every joint range (with slack)."""
    return np.all((q >= spec.lower - BOUNDS_SLACK) & (q <= spec.upper + BOUNDS_SLACK), axis=-1)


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
    """Judge joint values q (n,) against a target: :meth:`Judge.evaluate` of these arguments."""
    judge = Judge(arm, solver, tolerance, orientation_tolerance)
    return judge.evaluate(target, q, iterations=iterations, restarts=restarts)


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
    """Judge row i of q (N, n) against ``targets[i]``: :meth:`Judge.evaluate_many`."""
    judge = Judge(arm, solver, tolerance, orientation_tolerance)
    return judge.evaluate_many(targets, q, iterations=iterations)
