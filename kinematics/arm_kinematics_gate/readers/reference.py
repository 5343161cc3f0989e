"""MuJoCo's own poses of the chain: the reference every reader is compared with.

Joint axes and anchors are MuJoCo's ``xaxis`` / ``xanchor``, body frames ``xpos`` / ``xmat``,
site frames ``site_xpos`` / ``site_xmat``, all after ``mj_kinematics`` on a private ``MjData``
(the caller's simulation state is never touched).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.extract import element_id
from arm_kinematics_gate.model.types import FrameKind
from arm_kinematics_gate.readers.chain import Poses


class MujocoReference:
    """Batched MuJoCo poses of an arm's joints and of named frames on its chain.

    Args:
        arm: the arm (its compiled model and extracted spec).
    """

    def __init__(self, arm: Arm) -> None:
        self.arm = arm
        model = arm.model
        self._data = mujoco.MjData(model)
        joints = [element_id(model, mujoco.mjtObj.mjOBJ_JOINT, j.name) for j in arm.spec.joints]
        self._joint_ids = np.array(joints)
        self._qpos = np.array([int(model.jnt_qposadr[j]) for j in joints])
        self._kinds = {f.name: f.kind for f in arm.spec.frames}

    def poses(self, q: npt.ArrayLike, frames: Sequence[str], tip: str) -> Poses:
        """MuJoCo's poses at joint values q.

        Args:
            q: (N, n) joint values [rad or m].
            frames: names of bodies or sites on the chain whose poses to return.
            tip: the body or site whose pose is the tip.

        Returns:
            The poses; ``frames`` keeps the order given.
        """
        batch = np.atleast_2d(self.arm.spec.check_q(q))
        wanted: dict[str, tuple[bool, int]] = {}  # name -> (is a site, its id)
        for name in (*frames, tip):
            is_site = self._kinds[name] is FrameKind.SITE
            obj = mujoco.mjtObj.mjOBJ_SITE if is_site else mujoco.mjtObj.mjOBJ_BODY
            wanted[name] = (is_site, element_id(self.arm.model, obj, name))
        count, n = batch.shape
        axes = np.empty((count, n, 3))
        anchors = np.empty((count, n, 3))
        out = {name: np.tile(np.eye(4), (count, 1, 1)) for name in wanted}
        d = self._data
        for i, row in enumerate(batch):
            d.qpos[self._qpos] = row
            mujoco.mj_kinematics(self.arm.model, d)
            axes[i] = d.xaxis[self._joint_ids]
            anchors[i] = d.xanchor[self._joint_ids]
            for name, (is_site, obj) in wanted.items():
                pos, mat = (d.site_xpos, d.site_xmat) if is_site else (d.xpos, d.xmat)
                out[name][i, :3, :3] = mat[obj].reshape(3, 3)
                out[name][i, :3, 3] = pos[obj]
        return Poses(axes, anchors, {name: out[name] for name in frames}, out[tip])
