"""The pytest-benchmark suite of ``kinematics bench``: IK and FK timing of any configured arm.

It ships in the package, so ``kinematics bench`` times a user's arm from a wheel install; a
plain ``pytest`` of a host repository never collects it.
"""
