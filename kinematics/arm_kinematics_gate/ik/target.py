"""IK targets: an end-effector position, optionally with an orientation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.errors import TargetError

# No arm reaches a kilometre; far beyond, squares of coordinates overflow in error norms.
MAX_DISTANCE = 1e3


@dataclass(frozen=True, eq=False)
class Target:
    """Where the end effector should go.

    Attributes:
        position: (3,) position in the world frame [m].
        rotation: (3, 3) orientation in the world frame, or None for a position-only target.
    """

    position: np.ndarray
    rotation: np.ndarray | None = None

    def __post_init__(self) -> None:
        p = _finite(self.position, (3,), "position")
        if np.max(np.abs(p)) > MAX_DISTANCE:
            raise TargetError(
                f"position {p.tolist()} is farther than {MAX_DISTANCE:g} m from the origin"
            )
        object.__setattr__(self, "position", p)
        if self.rotation is not None:
            r = _finite(self.rotation, (3, 3), "rotation")
            if not (np.allclose(r @ r.T, np.eye(3), atol=1e-9) and np.linalg.det(r) > 0):
                raise TargetError("rotation is not a proper rotation matrix (R R^T = I, det R = 1)")
            object.__setattr__(self, "rotation", r)

    @classmethod
    def parse(cls, value: Target | npt.ArrayLike) -> Target:
        """A Target from a Target, a position (3,) [m] or a homogeneous pose (4, 4).

        Raises:
            TargetError: any other shape, or non-finite values.
        """
        if isinstance(value, Target):
            return value
        arr = _numeric(value)
        if arr.shape == (4, 4):
            return cls(arr[:3, 3], arr[:3, :3])
        if arr.shape == (3,):
            return cls(arr)
        raise TargetError(f"shape {arr.shape}")


def _numeric(value: npt.ArrayLike) -> np.ndarray:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TargetError(f"not numeric ({exc})") from None


def _finite(value: npt.ArrayLike, shape: tuple[int, ...], what: str) -> np.ndarray:
    arr = _numeric(value)
    if arr.shape != shape:
        raise TargetError(f"{what} has shape {arr.shape}, expected {shape}")
    if not np.all(np.isfinite(arr)):
        raise TargetError(f"{what} has non-finite values {arr.tolist()}")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr
