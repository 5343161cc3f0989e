"""ikpy's IK behind the common interface: position-only, full pose, and regularised.

ikpy returns its answer without saying whether it reached the target (it clamps to the limits
and stops with centimetres of residual on unreachable targets), so every result is judged
afterwards by MuJoCo's FK (:class:`~arm_kinematics_gate.ik.result.Judge`).
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.ik.base import (
    JudgedSolver,
    checked_seed,
    require_positive,
    required_rotation,
)
from arm_kinematics_gate.ik.names import SolverName
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target


class IkpyMode(StrEnum):
    """What ikpy is asked to match."""

    POSITION = "position"
    POSE = "pose"  # ikpy's orientation_mode="all"


class IkpySolver(JudgedSolver[float]):
    """``Chain.inverse_kinematics`` from the n joint values of a seed.

    Args:
        arm: the arm.
        mode: position only, or position and full orientation.
        regularization: ikpy's ``regularization_parameter`` (pull toward the seed), or None.
        tolerance: position tolerance [m] results are judged with.
        orientation_tolerance: orientation tolerance [rad] for pose targets.
    """

    def __init__(
        self,
        arm: Arm,
        mode: IkpyMode = IkpyMode.POSITION,
        *,
        regularization: float | None = None,
        tolerance: float = 1e-6,
        orientation_tolerance: float = 1e-6,
    ) -> None:
        self.mode = IkpyMode(mode)
        plain = SolverName.IKPY if regularization is None else SolverName.IKPY_REGULARIZED
        name = SolverName.IKPY_POSE if self.mode is IkpyMode.POSE else plain
        super().__init__(arm, name, tolerance, orientation_tolerance)
        if regularization is not None:
            require_positive(name, regularization=regularization)
        self.regularization = regularization

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Solve with ikpy; ``iterations`` counts scipy's least-squares iterations."""
        goal = Target.parse(target)
        if self.mode is IkpyMode.POSE:
            required_rotation(self.name, goal)
        elif goal.rotation is not None:
            raise TargetError(
                f"solver {self.name.value!r} solves position targets only; "
                f"use {SolverName.IKPY_POSE.value!r} for a pose"
            )
        start = checked_seed(self.arm.spec, seed)
        iterations = [0]

        def count(intermediate_result: object) -> None:
            iterations[0] += 1

        kwargs: dict[str, Any] = {"optimizer_kwargs": {"callback": count}}
        if self.mode is IkpyMode.POSE:
            kwargs.update(target_orientation=goal.rotation, orientation_mode="all")
        if self.regularization is not None:
            kwargs["regularization_parameter"] = self.regularization
        full = self.arm.ikpy.chain.inverse_kinematics(
            target_position=goal.position, initial_position=self.arm.ikpy.to_full(start), **kwargs
        )
        return self.judge.evaluate(
            goal, np.asarray(self.arm.ikpy.from_full(full)), iterations=iterations[0]
        )
