"""Forward kinematics: one ``forward(q)`` interface, three independent implementations.

:class:`~arm_kinematics_gate.fk.hand.HandFK` (numpy products of homogeneous transforms),
:class:`~arm_kinematics_gate.fk.mujoco_fk.MujocoArm` (MuJoCo's ``mj_kinematics``) and
:class:`~arm_kinematics_gate.fk.ikpy_fk.IkpyArm` (an ikpy ``Chain``) each map ``q``, (n,) or
(N, n) joint values [rad or m], to the end-effector pose in the world frame, (4, 4) or
(N, 4, 4) homogeneous transforms [m].
"""
