"""Benchmarks of the IK solvers and FK back ends.

The measurements themselves are the pytest-benchmark tests in ``benchmarks/``; this package
holds what they record (:mod:`~kinematics.bench.schema`, :mod:`~kinematics.bench.machine`).
"""
