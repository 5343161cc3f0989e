"""Hand-written forward kinematics from a spec: products of homogeneous transforms.

This is the independent third opinion beside ikpy and MuJoCo, so it uses nothing but numpy:
``T = prod_frames( T_frame @ prod_joints( T_joint(q) ) )``, vectorised over a batch of
configurations. A hinge turns the body about its axis through the joint anchor ``a``
(``x -> R (x - a) + a``); a slide shifts it along the axis. Both act on ``q - reference``,
as MuJoCo does with ``qpos0``.

A joint's motion is written with its constant 4x4 generator G (``[[K, -K a], [0, 0]]``, K the
axis's cross-product matrix, for a hinge; ``[[0, axis], [0, 0]]`` for a slide):
``T_joint = I + sin(v) G + (1 - cos(v)) G^2`` (Rodrigues; ``G^3 = -G``) and ``I + v G``. So
``P @ T_joint = P + f(v) (P @ G) + g(v) (P @ G^2)``, and every product of the batch with a
constant matrix is one BLAS product of its stacked rows: for 1,000 configurations about 20 us,
against 150 us for 1,000 small products.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.model.types import Joint, JointType, KinematicSpec
from arm_kinematics_gate.transforms import homogeneous, quat_to_matrix


class HandFK:
    """Forward kinematics of one spec (the chain), with its fixed transforms computed once."""

    def __init__(self, spec: KinematicSpec) -> None:
        self.spec = spec
        self._fixed = [homogeneous(quat_to_matrix(f.rotation), f.translation) for f in spec.frames]
        self._generators = [[_generator(joint) for joint in f.joints] for f in spec.frames]

    def forward(self, q: npt.ArrayLike) -> np.ndarray:
        """World pose (4, 4) [m] of the end effector at q (n,) [rad or m]; (N, 4, 4) at (N, n).

        Raises:
            JointVectorError: wrong length or non-finite values.
        """
        arr = self.spec.check_q(q)
        batch = np.atleast_2d(arr)
        pose = np.broadcast_to(np.eye(4), (batch.shape[0], 4, 4))
        column = 0
        for frame, fixed, generators in zip(
            self.spec.frames, self._fixed, self._generators, strict=True
        ):
            pose = _times(pose, fixed)
            for joint, (first, second) in zip(frame.joints, generators, strict=True):
                value = batch[:, column] - joint.reference
                column += 1
                if joint.type is JointType.SLIDE:
                    pose = pose + value[:, None, None] * _times(pose, first)
                else:
                    sine, versine = np.sin(value), 1.0 - np.cos(value)
                    pose = (
                        pose
                        + sine[:, None, None] * _times(pose, first)
                        + versine[:, None, None] * _times(pose, second)
                    )
        return pose[0] if arr.ndim == 1 else pose


def _generator(joint: Joint) -> tuple[np.ndarray, np.ndarray]:
    """The joint's generator G (4, 4) and G @ G, in its body frame (see the module docstring)."""
    axis = np.asarray(joint.axis, dtype=float)
    generator = np.zeros((4, 4))
    if joint.type is JointType.SLIDE:
        generator[:3, 3] = axis
    else:
        skew = np.array(
            [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]]
        )
        generator[:3, :3] = skew
        generator[:3, 3] = -skew @ np.asarray(joint.anchor, dtype=float)
    return generator, generator @ generator


def _times(pose: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """(N, 4, 4) each pose times one (4, 4) matrix, as one product of the stacked rows."""
    return (pose.reshape(-1, 4) @ matrix).reshape(pose.shape)
