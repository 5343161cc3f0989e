"""How the readers' reports write numbers, rotations and transforms for people."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy.spatial.transform import Rotation

from arm_kinematics_gate.readers.chain import xyz_rpy


def fmt_vec(values: Iterable[float]) -> str:
    """Values as ``[a, b, ...]``, six significant digits (the readers' reports), no ``-0``."""
    return "[" + ", ".join(f"{float(v) + 0.0:.6g}" for v in values) + "]"


def fmt_range(limits: tuple[float, float]) -> str:
    """A joint range as ``[lower, upper]``, or ``unlimited`` [rad or m]."""
    if not np.isfinite(limits[0]) and not np.isfinite(limits[1]):
        return "unlimited"
    return fmt_vec(limits)


def is_rotation(matrix: np.ndarray) -> bool:
    """Whether a (3, 3) matrix is a rotation to 1e-9 (a misread axis can make one that is not)."""
    return bool(np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-9) and np.linalg.det(matrix) > 0)


def fmt_quat(pose: np.ndarray) -> str:
    """The rotation of a (4, 4) pose as ``quat (w x y z) [..]``, or the matrix if none."""
    matrix = pose[:3, :3]
    if not is_rotation(matrix):
        return f"no rotation (det {np.linalg.det(matrix):.6g}) {fmt_vec(matrix.ravel())}"
    x, y, z, w = Rotation.from_matrix(matrix).as_quat()
    return f"quat (w x y z) {fmt_vec((w, x, y, z))}"


def describe_transform(pose: np.ndarray) -> str:
    """A (4, 4) transform as ``xyz [..] rpy [..] (turn A rad about [..])`` [m, rad]."""
    if not is_rotation(pose[:3, :3]):  # a misread axis can shear it: no angles to give
        return f"xyz {fmt_vec(pose[:3, 3])}, {fmt_quat(pose)}"
    x, y, z, roll, pitch, yaw = xyz_rpy(pose)
    rotvec = Rotation.from_matrix(pose[:3, :3]).as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    about = f" about {fmt_vec(rotvec / angle)}" if angle > 0 else ""
    return (
        f"xyz {fmt_vec((x, y, z))} rpy {fmt_vec((roll, pitch, yaw))} (turn {angle:.6g} rad{about})"
    )
