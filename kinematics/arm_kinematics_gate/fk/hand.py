"""Hand-written forward kinematics from a spec: products of homogeneous transforms.

This is the independent third opinion beside ikpy and MuJoCo, so it uses nothing but numpy:
``T = prod_frames( T_frame @ prod_joints( T_joint(q) ) )``, vectorised over a batch of
configurations. A hinge turns the body about its axis through the joint anchor ``a``
(``x -> R (x - a) + a``); a slide shifts it along the axis. Both act on ``q - reference``,
as MuJoCo does with ``qpos0``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.transforms import axis_angle_matrix, homogeneous, quat_to_matrix


class HandFK:
    """Forward kinematics of one spec (the chain), with its fixed transforms computed once."""

    def __init__(self, spec: KinematicSpec) -> None:
        self.spec = spec
        self._fixed = [homogeneous(quat_to_matrix(f.rotation), f.translation) for f in spec.frames]

    def forward(self, q: npt.ArrayLike) -> np.ndarray:
        """World pose (4, 4) [m] of the end effector at q (n,) [rad or m]; (N, 4, 4) at (N, n).

        Raises:
            JointVectorError: wrong length or non-finite values.
        """
        arr = self.spec.check_q(q)
        batch = np.atleast_2d(arr)
        pose = np.broadcast_to(np.eye(4), (batch.shape[0], 4, 4))
        column = 0
        for frame, fixed in zip(self.spec.frames, self._fixed, strict=True):
            pose = pose @ fixed
            for joint in frame.joints:
                pose = pose @ _joint_transform(
                    joint.type, joint.axis, joint.anchor, batch[:, column] - joint.reference
                )
                column += 1
        return pose[0] if arr.ndim == 1 else pose


def _joint_transform(
    kind: JointType, axis: npt.ArrayLike, anchor: npt.ArrayLike, value: np.ndarray
) -> np.ndarray:
    """(N, 4, 4) motion of a joint by ``value`` (N,) [rad or m] in its body frame."""
    a = np.asarray(axis, dtype=float)
    if kind is JointType.SLIDE:
        return homogeneous(np.eye(3), value[:, None] * a)
    rot = axis_angle_matrix(a, value)
    p = np.asarray(anchor, dtype=float)
    return homogeneous(rot, p - rot @ p)
