"""Property tests of the kinematics verification suite."""
