"""The chapter's damped-least-squares IK, with a numeric or MuJoCo's analytic Jacobian.

Position only, fixed damping and step, joint limits by clipping - reproduced as the book wrote
it, so the benchmark compares against the same algorithm. Its results are judged by MuJoCo's
FK like every other solver's.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.ik.base import JudgedSolver, checked_seed, require_count, require_positive
from arm_kinematics_gate.ik.names import SolverName
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target


class JacobianSource(StrEnum):
    """Where the DLS Jacobian comes from."""

    NUMERIC = "numeric"  # forward differences of the hand FK, as in the chapter
    MUJOCO = "mujoco"  # mj_jacSite / mj_jacBody


class DLSSolver(JudgedSolver[None]):
    """Damped least squares: ``dq = step * J^T (J J^T + damping^2 I)^-1 e``, clipped to limits.

    Args:
        arm: the arm.
        jacobian: numeric (hand FK differences) or MuJoCo's analytic Jacobian.
        tolerance: stop when the position error is below this [m] (chapter: 1e-4).
        damping: damping factor lambda (chapter: 0.02).
        step: step scale alpha (chapter: 0.6).
        max_iterations: iteration cap (chapter: 300).
        difference_step: forward-difference step of the numeric Jacobian [rad or m].
    """

    def __init__(
        self,
        arm: Arm,
        jacobian: JacobianSource = JacobianSource.MUJOCO,
        *,
        tolerance: float = 1e-4,
        damping: float = 0.02,
        step: float = 0.6,
        max_iterations: int = 300,
        difference_step: float = 1e-6,
    ) -> None:
        self.jacobian = JacobianSource(jacobian)
        numeric = self.jacobian is JacobianSource.NUMERIC
        name = SolverName.DLS_NUMERIC if numeric else SolverName.DLS_MUJOCO
        super().__init__(arm, name, tolerance, None)
        require_positive(name, damping=damping, step=step, difference_step=difference_step)
        require_count(name, 1, max_iterations=max_iterations)
        self.damping = damping
        self.step = step
        self.max_iterations = max_iterations
        self.difference_step = difference_step

    def _position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.jacobian is JacobianSource.MUJOCO:
            pose, jac = self.arm.mujoco.jacobian(q)
            return pose[:3, 3], jac[:3]
        n = q.shape[0]
        probes = np.vstack([q, q + np.eye(n) * self.difference_step])
        points = self.arm.hand.forward(probes)[:, :3, 3]
        return points[0], (points[1:] - points[0]).T / self.difference_step

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Iterate DLS from the seed (default: zero, clipped into the limits)."""
        goal = Target.parse(target)
        if goal.rotation is not None:
            raise TargetError(f"solver {self.name.value!r} solves position targets only")
        spec = self.arm.spec
        q = checked_seed(spec, seed)
        eye = np.eye(3) * self.damping**2
        iterations = 0
        while iterations < self.max_iterations:
            position, jac = self._position_and_jacobian(q)
            error = goal.position - position
            if np.linalg.norm(error) < self.tolerance:
                break
            dq = jac.T @ np.linalg.solve(jac @ jac.T + eye, error)
            q = np.clip(q + self.step * dq, spec.lower, spec.upper)
            iterations += 1
        return self.judge.evaluate(goal, q, iterations=iterations)
