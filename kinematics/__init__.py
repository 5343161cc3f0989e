"""Kinematics verification for MuJoCo serial arms: spec extraction, three FKs, IK checks."""
