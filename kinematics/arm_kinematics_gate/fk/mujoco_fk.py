"""MuJoCo adapter: end-effector pose and Jacobian of a spec's chain, computed by MuJoCo.

The adapter owns a private ``MjData``, so a caller's simulation state is never touched. Joints
are found by name and addressed through ``jnt_qposadr`` / ``jnt_dofadr``, so models whose
``qpos`` also holds gripper fingers or free objects work. Joints off the chain stay at
``qpos0``.
"""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.errors import SpecMismatchError, listed
from arm_kinematics_gate.model.extract import (
    element_id,
    element_name,
    model_name,
    resolve_end_effector,
)
from arm_kinematics_gate.model.types import FrameKind, Joint, JointType, KinematicSpec

_MJ_TYPES = {
    JointType.HINGE: mujoco.mjtJoint.mjJNT_HINGE,
    JointType.SLIDE: mujoco.mjtJoint.mjJNT_SLIDE,
}


class MujocoArm:
    """MuJoCo forward kinematics and Jacobian at a spec's end effector.

    Args:
        model: compiled model holding the chain.
        spec: the chain (joint names and end effector must exist in ``model``).

    Raises:
        SpecMismatchError: a spec joint is missing from the model or has another type.
        UnknownEndEffectorError: the spec's end effector is not in the model.
    """

    def __init__(self, model: mujoco.MjModel, spec: KinematicSpec) -> None:
        self.model, self.spec = model, spec
        ids = [_joint_id(model, spec, joint) for joint in spec.joints]
        self._joint_ids = np.array(ids)
        self._qpos: np.ndarray | slice = _as_slice([int(model.jnt_qposadr[j]) for j in ids])
        self._dofs: np.ndarray | slice = _as_slice([int(model.jnt_dofadr[j]) for j in ids])
        kind, self._ee = resolve_end_effector(
            model, f"{spec.end_effector_kind}:{spec.end_effector}"
        )
        self._is_site = kind is FrameKind.SITE
        # This arm's own evaluator: every public method sets q on it and reads it back.
        self._lin = self.linearisation()

    def _at(self, q: npt.ArrayLike) -> None:
        """Set the evaluator to one configuration q (n,) [rad or m], validated here."""
        self._lin.kinematics(self.spec.check_q(q).reshape(self.spec.n_joints))

    def _pose(self, out: np.ndarray | None = None) -> np.ndarray:
        """The end-effector pose of the last configuration set, into ``out`` (4, 4) if given."""
        if out is None:
            out = np.eye(4)  # its last row stays (0, 0, 0, 1)
        out[:3, :3] = self._lin.rotation.reshape(3, 3)
        out[:3, 3] = self._lin.position
        return out

    def forward(self, q: npt.ArrayLike) -> np.ndarray:
        """World pose (4, 4) [m] of the end effector at q (n,) [rad or m]; (N, 4, 4) at (N, n)."""
        arr = self.spec.check_q(q)
        if arr.ndim == 1:  # one configuration: no batch to allocate and loop over
            self._lin.kinematics(arr)
            return self._pose()
        poses = np.tile(np.eye(4), (arr.shape[0], 1, 1))
        for i, row in enumerate(arr):
            self._lin.kinematics(row)
            self._pose(poses[i])
        return poses

    def position(self, q: npt.ArrayLike) -> np.ndarray:
        """(3,) end-effector position [m] for one configuration q (n,)."""
        self._at(q)
        return self._lin.position.copy()

    def jacobian(self, q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Pose and geometric Jacobian at the end effector (``mj_jacSite`` / ``mj_jacBody``).

        Args:
            q: (n,) joint values [rad or m].

        Returns:
            The (4, 4) pose and the (6, n) Jacobian: rows 0-2 linear velocity [m/unit],
            rows 3-5 angular velocity [rad/unit], both in the world frame.
        """
        self._at(q)
        self._lin.jacobian_at_pose(angular=True)
        return self._pose(), self._lin.jacobian.copy()

    def linearisation(self) -> Linearisation:
        """A new in-place evaluator of this end effector's pose and Jacobian (own ``MjData``)."""
        return Linearisation(self.model, self._qpos, self._dofs, self._ee, self._is_site)

    def joint_axes(self, q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Joint anchors and axes in the world frame (MuJoCo's ``xanchor`` / ``xaxis``).

        Args:
            q: (n,) joint values [rad or m].

        Returns:
            (n, 3) anchor points [m] and (n, 3) unit axes.
        """
        self._at(q)
        data, ids = self._lin.data, self._joint_ids
        return data.xanchor[ids].copy(), data.xaxis[ids].copy()


class Linearisation:
    """End-effector pose and Jacobian computed in place, for the inner loops of solvers.

    :meth:`MujocoArm.jacobian` returns fresh arrays, which costs more than MuJoCo's own work
    for a six-joint arm; this evaluator owns its ``MjData`` and buffers and overwrites them on
    every call: callers copy what they keep. Build it with :meth:`MujocoArm.linearisation`.

    Attributes:
        data: the evaluator's own ``MjData``, at the configuration of the last
            :meth:`kinematics`.
        position: (3,) end-effector position [m], a view into the ``MjData``.
        rotation: (9,) end-effector rotation matrix, row-major, a view into the ``MjData``.
        jacobian: (6, n) rows 0-2 linear [m/unit], rows 3-5 angular [rad/unit], world frame,
            at the configuration of the last :meth:`kinematics`; rows 3-5 are only written by
            ``jacobian_at_pose(angular=True)``.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        qpos: np.ndarray | slice,
        dofs: np.ndarray | slice,
        ee: int,
        is_site: bool,
    ) -> None:
        self._model, self._qpos, self._ee = model, qpos, ee
        self.data = data = mujoco.MjData(model)
        self.position = (data.site_xpos if is_site else data.xpos)[ee]
        self.rotation = (data.site_xmat if is_site else data.xmat)[ee]
        self._jac = mujoco.mj_jacSite if is_site else mujoco.mj_jacBody
        self._dofs = np.arange(model.nv)[dofs]
        self.jacobian = np.zeros((6, len(self._dofs)))
        # MuJoCo writes (3, nv) blocks: straight into the buffer when the chain's dofs are all
        # of them (the usual bare arm), else into a full-width one gathered after each update.
        direct = isinstance(dofs, slice) and range(model.nv)[dofs] == range(model.nv)
        self._full = None if direct else np.zeros((6, model.nv))
        out = self.jacobian if self._full is None else self._full
        self._linear, self._angular = out[:3], out[3:]  # MuJoCo's jacp and jacr blocks

    def kinematics(self, q: np.ndarray) -> None:
        """Set the chain to q (n,) [rad or m], already validated by the caller; update the pose."""
        self.data.qpos[self._qpos] = q
        mujoco.mj_kinematics(self._model, self.data)

    def jacobian_at_pose(self, *, angular: bool) -> None:
        """Compute the Jacobian at the configuration of the last :meth:`kinematics`.

        Args:
            angular: also compute the angular rows (pose targets).
        """
        model, data = self._model, self.data
        mujoco.mj_comPos(model, data)
        self._jac(model, data, self._linear, self._angular if angular else None, self._ee)
        if self._full is not None:
            np.take(self._full, self._dofs, axis=1, out=self.jacobian)


def _joint_id(model: mujoco.MjModel, spec: KinematicSpec, joint: Joint) -> int:
    """The model's id of a spec joint.

    Raises:
        SpecMismatchError: the model has no joint of that name, or one of another type.
    """
    jid = element_id(model, mujoco.mjtObj.mjOBJ_JOINT, joint.name)
    if jid < 0:
        valid = listed(element_name(model, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(model.njnt))
        problem = f"joint {joint.name!r} is not in the model (its joints: {valid})"
    elif model.jnt_type[jid] != _MJ_TYPES[joint.type]:
        problem = f"joint {joint.name!r} is a {joint.type.value} in the spec but not in the model"
    else:
        return jid
    raise SpecMismatchError(spec.model, model_name(model), problem)


def _as_slice(indices: list[int]) -> np.ndarray | slice:
    """A slice for consecutive indices (the usual arm: cheaper to index), else an index array."""
    if indices and indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return np.array(indices)
