"""Benchmarks of the IK solvers and FK back ends: running, reporting, comparing runs.

The measurements themselves are the pytest-benchmark tests in ``benchmarks/``; this package
runs them (:mod:`~kinematics.bench.runner`), reads pytest-benchmark's JSON
(:mod:`~kinematics.bench.results`), writes the report (:mod:`~kinematics.bench.report`,
:mod:`~kinematics.bench.chart`) and compares two runs by machine-independent ratios
(:mod:`~kinematics.bench.compare`).
"""
