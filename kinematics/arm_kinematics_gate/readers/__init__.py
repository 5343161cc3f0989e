"""Independent readers of the arm's files compared with MuJoCo, and what a disagreement means.

MuJoCo's compiler is the reference reading of the MJCF; the readers here are oracles that read the
same arm another way: ikpy's own MJCF reader, pinocchio's MJCF reader (optional extra
``[readers]``), and the arm's URDF twin through ikpy's and pinocchio's URDF readers. Each is matched
to MuJoCo's chain by joint name (:mod:`~arm_kinematics_gate.readers.chain`), evaluated at the same
joint values, compared frame by frame and explained (:mod:`~arm_kinematics_gate.readers.compare`),
so a disagreement names the first joint or body that differs, what differs and by how much, the
constant base or tool transform that would explain it, and the reader's known limitation if any.
"""
