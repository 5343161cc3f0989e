"""Benchmarks of the IK solvers and FK back ends: running them and reporting the results.

The measurements themselves are the pytest-benchmark tests in ``benchmarks/``; this package
runs them (:mod:`~kinematics.bench.runner`), reads pytest-benchmark's JSON
(:mod:`~kinematics.bench.results`) and writes the report (:mod:`~kinematics.bench.report`,
:mod:`~kinematics.bench.chart`).
"""
