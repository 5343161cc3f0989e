"""pytest-benchmark timing of the IK solvers and FK back ends (run by ``kinematics bench``)."""
