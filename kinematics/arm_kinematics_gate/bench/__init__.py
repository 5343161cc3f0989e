"""Benchmarks of the IK solvers and FK back ends: running, reporting, comparing runs.

The measurements themselves are the pytest-benchmark tests of
:mod:`~arm_kinematics_gate.bench.suite`; this package runs them
(:mod:`~arm_kinematics_gate.bench.runner`), reads pytest-benchmark's JSON
(:mod:`~arm_kinematics_gate.bench.results`), writes the report
(:mod:`~arm_kinematics_gate.bench.markdown`, :mod:`~arm_kinematics_gate.bench.chart`) and
compares two runs by machine-independent ratios (:mod:`~arm_kinematics_gate.bench.compare`).
"""
