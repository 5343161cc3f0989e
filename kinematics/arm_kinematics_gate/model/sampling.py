"""Joint values drawn inside an arm's ranges: the sampler of the checks, readers and benchmarks.

Hypothesis strategies over the same bounds are :mod:`arm_kinematics_gate.checks.strategies`.
"""

from __future__ import annotations

import math

import numpy as np

from arm_kinematics_gate.model.types import KinematicSpec

# Unlimited hinges are sampled over two turns (slides over +-1 m): every angle is covered and
# large values exercise argument reduction in sin/cos.
UNLIMITED_HINGE = 2 * math.pi


def sampling_bounds(spec: KinematicSpec) -> tuple[np.ndarray, np.ndarray]:
    """(n,) lower and upper sampling bounds: the joint ranges, finite stand-ins if unlimited."""
    return spec.finite_bounds(hinge=UNLIMITED_HINGE)


def uniform_configs(spec: KinematicSpec, rng: np.random.Generator, count: int) -> np.ndarray:
    """(count, n) joint vectors drawn uniformly inside the sampling bounds."""
    lower, upper = sampling_bounds(spec)
    return rng.uniform(lower, upper, size=(count, spec.n_joints))
