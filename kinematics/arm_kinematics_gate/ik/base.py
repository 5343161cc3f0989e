"""What every IK solver shares: the interface, seeds, and parameter checks."""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.errors import SolverParameterError
from arm_kinematics_gate.ik.names import AnyName
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import KinematicSpec


class Solver(Protocol):
    """An IK solver: ``solve(target, seed) -> IKResult``.

    Attributes:
        name: the solver's name.
        tolerance: position tolerance [m] its results are judged with.
    """

    tolerance: float

    @property
    def name(self) -> AnyName:
        """The solver's name (a :class:`SolverName`, or a :class:`PeerName` for a peer)."""
        ...

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Solve for a target.

        Args:
            target: a Target, a position (3,) [m] or a pose (4, 4).
            seed: (n,) starting joint values inside the limits; None for the default seed.
        """
        ...


def default_seed(spec: KinematicSpec) -> np.ndarray:
    """(n,) the zero configuration, moved into the joint ranges where zero is outside them."""
    return np.clip(np.zeros(spec.n_joints), spec.lower, spec.upper)


def checked_seed(spec: KinematicSpec, seed: npt.ArrayLike | None) -> np.ndarray:
    """(n,) the seed validated against the chain (JointVectorError), or the default seed."""
    if seed is None:
        return default_seed(spec)
    return np.array(spec.check_q(seed, within_limits=True), dtype=float).reshape(spec.n_joints)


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
