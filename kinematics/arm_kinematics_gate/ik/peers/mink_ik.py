"""mink's differential IK, iterated to convergence as mink's examples do.

Each iteration is ``mink.solve_ik`` (a QP over the joint displacement for a
:class:`mink.FrameTask` on the end effector, orientation cost 0 for position targets, under
:class:`mink.ConfigurationLimit`, solved by DAQP, the backend mink installs), then
``Configuration.integrate_inplace``, until the end effector is within the tolerances (MuJoCo's
position, the task error's rotation part) or the iteration cap. mink works on the arm's MuJoCo
model: joints off the chain keep their ``qpos0`` (zero Jacobian columns: the QP never moves them).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.ik.base import JudgedSolver, checked_seed, require_count, require_positive
from arm_kinematics_gate.ik.names import PeerName
from arm_kinematics_gate.ik.peers import import_peer
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import FrameKind

# mink's Levenberg-Marquardt damping of the QP (its solve_ik default).
DAMPING = 1e-12
# The QP backend mink installs (qpsolvers[daqp]).
QP_SOLVER = "daqp"
# The integration step [s]. With configuration limits only, the QP's displacement does not
# depend on it (solve_ik divides by dt and integrate multiplies back).
_DT = 1.0


class MinkSolver(JudgedSolver[float]):
    """mink ``solve_ik`` with the joint limits, iterated to the tolerance; judged by MuJoCo FK.

    Args:
        arm: the arm.
        tolerance: position tolerance [m] (default 1e-9, as ours).
        orientation_tolerance: orientation tolerance [rad] for pose targets (default 1e-9).
        max_iterations: iteration cap.
        damping: the QP's damping (mink's default 1e-12).

    Raises:
        SolverUnavailableError: mink or its QP backend is not installed.
        SolverParameterError: a value out of range.
    """

    def __init__(
        self,
        arm: Arm,
        *,
        tolerance: float = 1e-9,
        orientation_tolerance: float = 1e-9,
        max_iterations: int = 1000,
        damping: float = DAMPING,
    ) -> None:
        name = PeerName.MINK
        super().__init__(arm, name, tolerance, orientation_tolerance)
        require_positive(name, damping=damping)
        require_count(name, 1, max_iterations=max_iterations)
        self.max_iterations = max_iterations
        self.damping = damping
        self._mink = mink = import_peer(name, "mink")
        import_peer(name, "daqp")
        model, spec = arm.model, arm.spec
        self._configuration = mink.Configuration(model)
        self._limits = [mink.ConfigurationLimit(model)]
        is_site = spec.end_effector_kind is FrameKind.SITE
        data = self._configuration.data
        ee = (model.site if is_site else model.body)(spec.end_effector).id
        self._position = (data.site_xpos if is_site else data.xpos)[ee]
        self._qpos = np.array([model.joint(j).qposadr[0] for j in spec.joint_names])
        # Position targets: no orientation cost; pose targets: both, as mink's examples weigh them.
        self._tasks = {
            posed: mink.FrameTask(
                frame_name=spec.end_effector,
                frame_type=spec.end_effector_kind.value,
                position_cost=1.0,
                orientation_cost=1.0 if posed else 0.0,
            )
            for posed in (False, True)
        }

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Iterate ``solve_ik`` from the seed (default: zero, clipped into the limits)."""
        goal = Target.parse(target)
        configuration = self._configuration
        full = self.arm.model.qpos0.copy()
        full[self._qpos] = checked_seed(self.arm.spec, seed)
        configuration.update(full)
        mink, task = self._mink, self._tasks[goal.rotation is not None]  # aimed per solve
        rotation = np.eye(3) if goal.rotation is None else goal.rotation
        task.set_target(
            mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), goal.position)
        )
        iterations = 0
        while True:
            offset = self._position - goal.position
            done = math.sqrt(offset @ offset) <= self.tolerance
            if done and goal.rotation is not None:
                angle = task.compute_error(configuration)[3:]
                done = math.sqrt(angle @ angle) <= self.orientation_tolerance
            if done or iterations >= self.max_iterations:
                break
            try:
                velocity = mink.solve_ik(
                    configuration, [task], _DT, QP_SOLVER, damping=self.damping, limits=self._limits
                )
            except mink.NoSolutionFound:
                break  # an infeasible QP ends the attempt; evaluate reports where it stopped
            configuration.integrate_inplace(velocity, _DT)
            iterations += 1
        return self.judge.evaluate(goal, configuration.q[self._qpos], iterations=iterations)
