"""Shared hypothesis strategies and samplers of the checks: joints inside their ranges, targets.

This project's own tests draw from here too; nothing here depends on which arm is checked.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as npst

from arm_kinematics_gate.model.sampling import sampling_bounds
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.transforms import axis_angle_matrix


def joint_configs(spec: KinematicSpec) -> st.SearchStrategy[np.ndarray]:
    """(n,) joint vectors anywhere in the full joint ranges, the limits themselves included."""
    return box_points(*sampling_bounds(spec))


def unit_vectors() -> st.SearchStrategy[np.ndarray]:
    """(3,) unit vectors in every direction (z and azimuth: no rejected draws)."""
    return st.builds(
        lambda z, phi: np.array(
            [math.sqrt(1 - z * z) * math.cos(phi), math.sqrt(1 - z * z) * math.sin(phi), z]
        ),
        st.floats(-1.0, 1.0),
        st.floats(0.0, 2 * math.pi),
    )


def rotations() -> st.SearchStrategy[np.ndarray]:
    """(3, 3) rotation matrices: any axis, any angle in [0, pi]."""
    return st.builds(axis_angle_matrix, unit_vectors(), st.floats(0.0, math.pi))


def positions_beyond(
    centre: np.ndarray, radius: float, gap: tuple[float, float]
) -> st.SearchStrategy[np.ndarray]:
    """(3,) points at a distance radius + g from centre, g in gap [m] (negative: inside)."""
    return st.builds(
        lambda u, g: centre + (radius + g) * u, unit_vectors(), st.floats(gap[0], gap[1])
    )


def box_points(lower: np.ndarray, upper: np.ndarray) -> st.SearchStrategy[np.ndarray]:
    """(k,) points in the axis-aligned box [lower, upper] of (k,) corners, faces included."""
    unit = npst.arrays(np.float64, lower.shape, elements=st.floats(0.0, 1.0))
    # An affine map of [0, 1] keeps shrinking meaningful (towards the lower corner) and hits
    # both limits exactly; the clip removes the last-ulp overshoot of lower + 1 * span.
    return unit.map(lambda u: np.clip(lower + u * (upper - lower), lower, upper))
