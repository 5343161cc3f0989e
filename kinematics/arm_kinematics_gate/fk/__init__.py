"""Forward kinematics: one ``forward(q)`` interface, three independent implementations.

:class:`~arm_kinematics_gate.fk.hand.HandFK` (numpy products of homogeneous transforms),
:class:`~arm_kinematics_gate.fk.mujoco_fk.MujocoArm` (MuJoCo's ``mj_kinematics``) and
:class:`~arm_kinematics_gate.fk.ikpy_fk.IkpyArm` (an ikpy ``Chain``) all satisfy
:class:`ForwardKinematics`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt


class ForwardKinematics(Protocol):
    """End-effector pose of joint values."""

    def forward(self, q: npt.ArrayLike) -> np.ndarray:
        """End-effector pose in the world frame.

        Args:
            q: (n,) or (N, n) joint values [rad or m].

        Returns:
            (4, 4) or (N, 4, 4) homogeneous transforms [m].
        """
        ...
