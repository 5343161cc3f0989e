"""pinocchio's closed-loop inverse kinematics (CLIK), as its documentation writes it.

The loop of pinocchio's IK example (``examples/inverse-kinematics.py``): forward kinematics,
the frame's error and Jacobian (``computeFrameJacobian``, at the end effector), the velocity
``v = -J^T (J J^T + damp I)^-1 err``, ``q = pinocchio.integrate(model, q, v * DT)`` with
``DT = 1`` (the Gauss-Newton step: the example's 0.1 only slows the demo down), each iterate
clipped to ``model.lowerPositionLimit`` / ``upperPositionLimit``. Position targets use the
world-aligned Jacobian's linear rows and the world position error; pose targets the example's
body-frame ``log6`` error with ``Jlog6``.

The model is pinocchio's own (``buildModelFromMJCF`` of the arm's MJCF), reduced to the chain's
joints (``buildReducedModel``, the others locked neutral). pinocchio 4.1 drops the pose of a
jointless root body under ``<worldbody>``: that constant world transform is measured once
against MuJoCo and applied to the targets; anything else that differs refuses the model
(:class:`~arm_kinematics_gate.errors.PeerModelError`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import PeerModelError, ReaderMismatchError
from arm_kinematics_gate.ik.base import JudgedSolver, checked_seed, require_count, require_positive
from arm_kinematics_gate.ik.names import PeerName
from arm_kinematics_gate.ik.peers import import_peer
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.ik.target import Target
from arm_kinematics_gate.model.types import FrameKind
from arm_kinematics_gate.readers.pinocchio_reader import build_from_mjcf

# The documentation's damping of the J J^T solve (a regulariser, not a step-size control).
DAMPING = 1e-12
# Configurations at which pinocchio's model must reproduce MuJoCo's FK [m, rad] after the root
# transform: the composition of the same rigid transforms, so round-off (1e-12 is float
# round-off over a chain of about a metre).
_AGREEMENT = 1e-12
_AGREEMENT_SAMPLES = 4
_AGREEMENT_SEED = 11


class PinocchioSolver(JudgedSolver[float]):
    """pinocchio CLIK on pinocchio's own model of the arm, judged by MuJoCo FK.

    Args:
        arm: the arm (loaded from an MJCF file: pinocchio reads the file itself).
        tolerance: position tolerance [m] (default 1e-9, as ours).
        orientation_tolerance: orientation tolerance [rad] for pose targets (default 1e-9).
        max_iterations: iteration cap (the documentation's 1000).
        damping: damping of the ``J J^T`` solve (the documentation's 1e-12).
        step: the integration step DT (1: Gauss-Newton).

    Raises:
        SolverUnavailableError: pinocchio is not installed.
        PeerModelError: the arm has no MJCF file, or pinocchio's model of it disagrees with
            MuJoCo's beyond round-off.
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
        step: float = 1.0,
    ) -> None:
        name = PeerName.PINOCCHIO
        super().__init__(arm, name, tolerance, orientation_tolerance)
        require_positive(name, damping=damping, step=step)
        require_count(name, 1, max_iterations=max_iterations)
        self.max_iterations = max_iterations
        self.damping = damping
        self.step = step
        self._pin = pin = import_peer(name, "pinocchio")
        model = _chain_model(pin, arm)
        self._model, self._data = model, model.createData()
        is_site = arm.spec.end_effector_kind is FrameKind.SITE
        kind = pin.FrameType.OP_FRAME if is_site else pin.FrameType.BODY
        if not model.existFrame(arm.spec.end_effector, kind):
            raise PeerModelError(
                name, arm.mjcf, f"pinocchio's model has no frame {arm.spec.end_effector!r}"
            )
        self._frame = model.getFrameId(arm.spec.end_effector, kind)
        # Where each chain joint's coordinates sit in pinocchio's q: one value, or (cos, sin)
        # for a revolute joint without limits.
        joints = [model.joints[model.getJointId(j)] for j in arm.spec.joint_names]
        self._coords = [(joint.idx_q, joint.nq) for joint in joints]
        self._lower = model.lowerPositionLimit.copy()
        self._upper = model.upperPositionLimit.copy()
        self._eye = {3: damping * np.eye(3), 6: damping * np.eye(6)}
        self._neutral = np.array(pin.neutral(model))
        # Targets from MuJoCo's world into pinocchio's, once (not part of the CLIK loop).
        self._into = np.linalg.inv(self._root_transform())

    def _to_pinocchio(self, q: np.ndarray) -> np.ndarray:
        config = self._neutral.copy()
        for (index, count), value in zip(self._coords, q, strict=True):
            config[index : index + count] = (
                (value,) if count == 1 else (math.cos(value), math.sin(value))
            )
        return config

    def _from_pinocchio(self, config: np.ndarray) -> np.ndarray:
        return np.array(
            [
                config[i] if count == 1 else math.atan2(config[i + 1], config[i])
                for i, count in self._coords
            ]
        )

    def _placement(self, config: np.ndarray) -> Any:
        pin = self._pin
        pin.forwardKinematics(self._model, self._data, config)
        return pin.updateFramePlacement(self._model, self._data, self._frame)

    def _root_transform(self) -> np.ndarray:
        """(4, 4) MuJoCo's world from pinocchio's, checked constant on sampled configurations."""
        spec = self.arm.spec
        low, high = spec.finite_bounds()
        rng = np.random.default_rng(_AGREEMENT_SEED)
        samples = [np.clip(np.zeros(spec.n_joints), low, high)]
        samples += list(rng.uniform(low, high, size=(_AGREEMENT_SAMPLES, spec.n_joints)))
        poses = [
            (self.arm.mujoco.forward(q), self._placement(self._to_pinocchio(q)).homogeneous)
            for q in samples
        ]
        world = poses[0][0] @ np.linalg.inv(poses[0][1])
        for q, (mine, theirs) in zip(samples, poses, strict=True):
            gap = float(np.max(np.abs(world @ theirs - mine)))
            if gap > _AGREEMENT:
                raise PeerModelError(
                    self.name,
                    self.arm.mjcf,
                    f"pinocchio's end-effector pose differs from MuJoCo's by {gap:.1e} at "
                    f"q={q.tolist()} beyond a constant world transform",
                )
        return world

    def solve(self, target: Target | npt.ArrayLike, seed: npt.ArrayLike | None = None) -> IKResult:
        """Iterate CLIK from the seed (default: zero, clipped into the limits)."""
        goal = Target.parse(target)
        pin = self._pin
        model, data, frame = self._model, self._data, self._frame
        into = self._into
        position = into[:3, :3] @ goal.position + into[:3, 3]
        config = self._to_pinocchio(checked_seed(self.arm.spec, seed))
        wanted = None
        if goal.rotation is not None:
            wanted = pin.SE3(into[:3, :3] @ goal.rotation, position)
        eye = self._eye[3 if wanted is None else 6]
        iterations = 0
        while iterations < self.max_iterations:
            placement = self._placement(config)
            offset = placement.translation - position
            reached = math.sqrt(offset @ offset) <= self.tolerance
            if wanted is None:
                if reached:
                    break
                jac = pin.computeFrameJacobian(
                    model, data, config, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
                )[:3]
                error = offset
            else:
                to_goal = placement.actInv(wanted)
                error = pin.log(to_goal).vector
                if reached and math.sqrt(error[3:] @ error[3:]) <= self.orientation_tolerance:
                    break
                jac = pin.computeFrameJacobian(model, data, config, frame)
                jac = -pin.Jlog6(to_goal.inverse()) @ jac
            velocity = -jac.T @ np.linalg.solve(jac @ jac.T + eye, error)
            config = np.clip(
                pin.integrate(model, config, velocity * self.step), self._lower, self._upper
            )
            iterations += 1
        return self.judge.evaluate(goal, self._from_pinocchio(config), iterations=iterations)


def _chain_model(pin: Any, arm: Arm) -> Any:
    """pinocchio's model of the arm's MJCF, reduced to the chain's joints (the others neutral).

    Raises:
        PeerModelError: the arm has no MJCF file, pinocchio cannot read it, its model lacks
            a joint of the chain, or it cannot be reduced to the chain.
    """
    name = PeerName.PINOCCHIO
    if not arm.mjcf.is_file():
        raise PeerModelError(name, arm.mjcf, "pinocchio reads the MJCF file; there is none")
    try:
        full = build_from_mjcf(arm)
    except ReaderMismatchError as exc:  # its parser's failures, as the reader reports them
        raise PeerModelError(name, arm.mjcf, exc.problem) from None
    chain = set(arm.spec.joint_names)
    missing = [j for j in arm.spec.joint_names if not full.existJointName(j)]
    if missing:
        raise PeerModelError(name, arm.mjcf, f"pinocchio's model lacks joints {missing}")
    locked = [i for i in range(1, full.njoints) if full.names[i] not in chain]
    if not locked:
        return full
    try:
        return pin.buildReducedModel(full, locked, pin.neutral(full))
    except ValueError as exc:  # e.g. a name that is two frames of one type: its filter refuses
        reason = f"pinocchio cannot reduce its model to the chain ({exc})"
        raise PeerModelError(name, arm.mjcf, reason) from None
