"""Rigid-transform arithmetic in plain numpy (no MuJoCo, ikpy or scipy).

Quaternions are ``(w, x, y, z)`` like MuJoCo's. Every function accepts leading batch
dimensions. Angle measures are written to stay accurate near zero (``atan2`` of sine and
cosine parts, never ``arccos`` of a dot product, which loses half the digits there).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


def quat_to_matrix(quat: npt.ArrayLike) -> np.ndarray:
    """Rotation matrix (..., 3, 3) of a quaternion.

    Args:
        quat: (..., 4) quaternion (w, x, y, z); normalised here.
    """
    w, x, y, z = np.moveaxis(_unit(quat), -1, 0)
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def axis_angle_matrix(axis: npt.ArrayLike, angle: npt.ArrayLike) -> np.ndarray:
    """Rotations (..., 3, 3) about a unit axis (Rodrigues), batched over angles.

    Args:
        axis: (3,) unit rotation axis.
        angle: (...,) rotation angles [rad].
    """
    a = np.asarray(axis, dtype=float)
    theta = np.asarray(angle, dtype=float)[..., None, None]
    skew = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.cos(theta) * np.eye(3) + np.sin(theta) * skew + (1 - np.cos(theta)) * np.outer(a, a)


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation (3, 3) ``Rz(yaw) Ry(pitch) Rx(roll)``: about the fixed x, y, z (URDF's rpy).

    Args:
        roll: angle about x [rad].
        pitch: angle about y [rad].
        yaw: angle about z [rad].
    """
    return (
        axis_angle_matrix((0.0, 0.0, 1.0), yaw)
        @ axis_angle_matrix((0.0, 1.0, 0.0), pitch)
        @ axis_angle_matrix((1.0, 0.0, 0.0), roll)
    )


def homogeneous(rotation: npt.ArrayLike, translation: npt.ArrayLike) -> np.ndarray:
    """Homogeneous transform (..., 4, 4) from a rotation and a translation.

    Args:
        rotation: (..., 3, 3) rotation matrix.
        translation: (..., 3) translation [m].
    """
    r, t = np.asarray(rotation, dtype=float), np.asarray(translation, dtype=float)
    shape = np.broadcast_shapes(r.shape[:-2], t.shape[:-1])
    out = np.zeros((*shape, 4, 4))
    out[..., :3, :3] = r
    out[..., :3, 3] = t
    out[..., 3, 3] = 1.0
    return out


def rotation_angle(r_a: npt.ArrayLike, r_b: npt.ArrayLike) -> np.ndarray:
    """Angle (...,) [rad] in [0, pi] of the relative rotation between two rotation matrices.

    Uses ``||R_a - R_b||_F = 2 sqrt(2) sin(angle / 2)``, exact for proper rotations and
    accurate to round-off for tiny angles.

    Args:
        r_a: (..., 3, 3) rotation matrix.
        r_b: (..., 3, 3) rotation matrix.
    """
    diff = np.asarray(r_a, float) - np.asarray(r_b, float)
    # The Frobenius norm by einsum: a third of np.linalg.norm's cost on one 3x3 matrix, which
    # every IK result's judgement pays.
    chord = np.sqrt(np.einsum("...ij,...ij->...", diff, diff)) / (2 * np.sqrt(2))
    return 2 * np.arcsin(np.minimum(chord, 1.0))


def pose_differences(a: npt.ArrayLike, b: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """How far apart two sets of poses are, pose by pose.

    Args:
        a: (..., 4, 4) homogeneous poses.
        b: (..., 4, 4) poses of the same configurations from another FK or chain.

    Returns:
        (...,) distance between the positions [m] and (...,) angle between the rotations [rad].
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    distance = np.linalg.norm(a[..., :3, 3] - b[..., :3, 3], axis=-1)
    return distance, rotation_angle(a[..., :3, :3], b[..., :3, :3])


def quat_angle(q_a: npt.ArrayLike, q_b: npt.ArrayLike) -> np.ndarray:
    """Angle (...,) [rad] in [0, pi] of the rotation taking ``q_a`` to ``q_b`` (q, -q agree).

    Args:
        q_a: (..., 4) quaternion (w, x, y, z).
        q_b: (..., 4) quaternion (w, x, y, z).
    """
    a, b = _unit(q_a), _unit(q_b)
    # Relative quaternion conj(a) * b: scalar part and vector part.
    w = np.sum(a * b, axis=-1)
    v = a[..., :1] * b[..., 1:] - b[..., :1] * a[..., 1:] - np.cross(a[..., 1:], b[..., 1:])
    return 2 * np.arctan2(np.linalg.norm(v, axis=-1), np.abs(w))


def vector_angle(u: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
    """Angle (...,) [rad] in [0, pi] between two non-zero vectors.

    Args:
        u: (..., 3) vector.
        v: (..., 3) vector.
    """
    a, b = np.asarray(u, float), np.asarray(v, float)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def _unit(quat: npt.ArrayLike) -> np.ndarray:
    """Quaternions (..., 4) normalised."""
    q = np.asarray(quat, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)
