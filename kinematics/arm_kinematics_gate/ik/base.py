"""What every IK solver shares: the interface, its tolerances and judge, seeds, parameter checks."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, Generic, TypeAlias

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import SolverParameterError, TargetError
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.result import IKResult, Judge, Orientation
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import KinematicSpec


class JudgedSolver(ABC, Generic[Orientation]):
    """An IK solver: ``solve(target, seed) -> IKResult``; its arm, name, tolerances and judge.

    The tolerances are fixed when it is built; every path of a solver reads them from its
    :attr:`judge` (read-only), whose verdict decides each answer by MuJoCo's FK, never the
    solver's own test.

    Args:
        arm: the arm.
        name: the solver's name.
        tolerance: position tolerance [m].
        orientation_tolerance: orientation tolerance [rad], or None for a solver of position
            targets only.

    Raises:
        SolverParameterError: a tolerance that is not a finite number > 0.
    """

    def __init__(
        self, arm: Arm, name: AnyName, tolerance: float, orientation_tolerance: Orientation
    ) -> None:
        require_positive(name, tolerance=tolerance)
        if orientation_tolerance is not None:
            require_positive(name, orientation_tolerance=orientation_tolerance)
        self.arm = arm
        self.name = name
        self._judge = Judge(arm, name, tolerance, orientation_tolerance)

    @abstractmethod
    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Solve for a target.

        Args:
            target: a Target, a position (3,) [m] or a pose (4, 4).
            seed: (n,) starting joint values inside the limits; None for the default seed.
        """

    @property
    def judge(self) -> Judge[Orientation]:
        """The judge of the solver's answers: its arm, name and tolerances."""
        return self._judge

    @property
    def tolerance(self) -> float:
        """Position tolerance [m]."""
        return self._judge.tolerance

    @property
    def orientation_tolerance(self) -> Orientation:
        """Orientation tolerance [rad] for pose targets (None: the solver takes positions only)."""
        return self._judge.orientation_tolerance


# Any solver, of poses or of positions only.
Solver: TypeAlias = JudgedSolver[Any]


def default_seed(spec: KinematicSpec) -> np.ndarray:
    """(n,) the zero configuration, moved into the joint ranges where zero is outside them."""
    return np.clip(np.zeros(spec.n_joints), spec.lower, spec.upper)


def checked_seed(spec: KinematicSpec, seed: npt.ArrayLike | None) -> np.ndarray:
    """(n,) the seed validated against the chain (JointVectorError), or the default seed."""
    if seed is None:
        return default_seed(spec)
    return np.array(spec.check_q(seed, within_limits=True), dtype=float).reshape(spec.n_joints)


def required_rotation(solver: AnyName, target: Target) -> np.ndarray:
    """The target's rotation (3, 3), for a solver of poses; TargetError when it has none."""
    if target.rotation is None:
        raise TargetError(f"solver {solver.value!r} needs an orientation: give a (4, 4) pose")
    return target.rotation


def require_positive(solver: str, **values: float) -> None:
    """Raise SolverParameterError unless every value is a finite number > 0."""
    for name, value in values.items():
        if not (isinstance(value, int | float) and np.isfinite(value) and value > 0):
            raise SolverParameterError(solver, name, value, "must be a finite number > 0")


def require_count(solver: str, minimum: int, **values: int) -> None:
    """Raise SolverParameterError unless every value is an integer >= minimum."""
    for name, value in values.items():
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise SolverParameterError(solver, name, value, f"must be an integer >= {minimum}")
