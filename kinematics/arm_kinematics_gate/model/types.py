"""The kinematic spec of a serial arm: frames, joints and the chain they form.

A spec is the path from the world to the end effector as MuJoCo compiles it: one
:class:`Frame` per body on the path (its translation and rotation in the parent body's frame,
and the joints it carries), then the end-effector site's own frame when the end effector is a
site. Jointless bodies stay as their own frames so a diff can name them; the FK, ikpy and
MuJoCo back ends fold them into fixed transforms. Units are those of MuJoCo's compiled model:
metres and radians, whatever the MJCF file wrote. The reviewed TOML form is
:mod:`arm_kinematics_gate.model.spec_file`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.errors import JointVectorError, SpecFormatError

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


class JointType(StrEnum):
    """Joint types a serial chain can carry."""

    HINGE = "hinge"
    SLIDE = "slide"


class FrameKind(StrEnum):
    """What a frame on the path is in the MJCF."""

    BODY = "body"
    SITE = "site"


@dataclass(frozen=True)
class Joint:
    """One single-degree-of-freedom joint, in the frame of the body that carries it.

    Attributes:
        name: MJCF joint name.
        type: hinge (angle [rad]) or slide (displacement [m]).
        axis: (3,) unit axis in the body frame.
        anchor: (3,) point on the axis in the body frame [m] (MJCF ``pos``).
        range: (lower, upper) limits [rad or m], or None when the joint is unlimited.
        reference: joint value of the body's rest frame (MJCF ``ref``, MuJoCo ``qpos0``).
    """

    name: str
    type: JointType
    axis: Vec3
    anchor: Vec3 = (0.0, 0.0, 0.0)
    range: tuple[float, float] | None = None
    reference: float = 0.0


@dataclass(frozen=True)
class Frame:
    """A body or site on the path, placed in its parent body's frame.

    Attributes:
        name: MJCF body or site name.
        kind: body or site.
        translation: (3,) position in the parent frame [m].
        rotation: (4,) unit quaternion (w, x, y, z) of the frame in the parent frame.
        joints: joints the body carries, applied in order (empty for fixed frames and sites).
    """

    name: str
    kind: FrameKind
    translation: Vec3
    rotation: Quat = (1.0, 0.0, 0.0, 0.0)
    joints: tuple[Joint, ...] = ()


@dataclass(frozen=True)
class KinematicSpec:
    """A serial chain from the world to an end effector.

    Attributes:
        model: MJCF model name.
        end_effector: name of the end-effector site or body (the last frame).
        frames: frames from the world's child down to the end effector.
    """

    model: str
    end_effector: str
    frames: tuple[Frame, ...]
    joints: tuple[Joint, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.frames or self.frames[-1].name != self.end_effector:
            raise SpecFormatError(
                self.model, "end_effector", f"{self.end_effector!r} is not the last frame"
            )
        if self.frames[-1].kind is FrameKind.SITE and self.frames[-1].joints:
            raise SpecFormatError(self.model, "frames[-1]", "a site cannot carry joints")
        joints = tuple(j for f in self.frames for j in f.joints)
        names = [j.name for j in joints]
        duplicated = sorted({n for n in names if names.count(n) > 1})
        if duplicated:
            raise SpecFormatError(self.model, "joints", f"duplicated joint names {duplicated}")
        object.__setattr__(self, "joints", joints)

    @property
    def end_effector_kind(self) -> FrameKind:
        """Whether the end effector is a site or a body."""
        return self.frames[-1].kind

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the chain's joints, base to tip."""
        return tuple(j.name for j in self.joints)

    @property
    def n_joints(self) -> int:
        """Number of joints (degrees of freedom) of the chain."""
        return len(self.joints)

    @property
    def lower(self) -> np.ndarray:
        """(n,) lower joint limits [rad or m]; -inf for unlimited joints."""
        return np.array([-math.inf if j.range is None else j.range[0] for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        """(n,) upper joint limits [rad or m]; +inf for unlimited joints."""
        return np.array([math.inf if j.range is None else j.range[1] for j in self.joints])

    def finite_bounds(self, *, hinge: float = math.pi) -> tuple[np.ndarray, np.ndarray]:
        """(n,) lower and upper bounds to sample or draw from.

        Args:
            hinge: an unlimited hinge's stand-in bound either way [rad] (default: one half turn,
                so that the bounds span one turn); an unlimited slide's is 1 m.

        Returns:
            The joint ranges, the stand-ins for unlimited joints.
        """
        stand_in = np.array([hinge if j.type is JointType.HINGE else 1.0 for j in self.joints])
        lower = np.where(np.isfinite(self.lower), self.lower, -stand_in)
        upper = np.where(np.isfinite(self.upper), self.upper, stand_in)
        return lower, upper

    def check_q(self, q: npt.ArrayLike, *, within_limits: bool = False) -> np.ndarray:
        """Validate joint vectors for this chain.

        Args:
            q: (n,) or (N, n) joint values [rad or m].
            within_limits: also require every value inside its joint range.

        Returns:
            The joint values as a float array of the same shape.

        Raises:
            JointVectorError: wrong length, non-finite entries, or (when asked) out of range.
        """
        try:
            arr = np.asarray(q, dtype=float)
        except (TypeError, ValueError) as exc:
            raise JointVectorError(f"not numeric ({exc})", self.joint_names) from None
        n = self.n_joints
        if arr.ndim not in (1, 2) or arr.shape[-1] != n:
            raise JointVectorError(
                f"shape {arr.shape}, expected ({n},) or (N, {n}) - pass only the {n} joint "
                "values, not ikpy's full-length vector",
                self.joint_names,
            )
        bad = ~np.isfinite(arr)
        if bad.any():
            cols = sorted({int(c) for c in np.nonzero(bad)[-1]})
            raise JointVectorError(
                f"non-finite value for {', '.join(self.joint_names[c] for c in cols)}",
                self.joint_names,
            )
        if within_limits:
            outside = (arr < self.lower) | (arr > self.upper)
            if outside.any():
                cols = sorted({int(c) for c in np.nonzero(outside)[-1]})
                listed = ", ".join(
                    f"{self.joint_names[c]} not in [{self.lower[c]:.6g}, {self.upper[c]:.6g}]"
                    for c in cols
                )
                raise JointVectorError(f"outside the joint limits: {listed}", self.joint_names)
        return arr


def vec3(values: Iterable[float]) -> Vec3:
    """A 3-vector as a tuple of Python floats (from a sequence or a numpy array)."""
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def quat(values: Iterable[float]) -> Quat:
    """A quaternion (w, x, y, z) as a tuple of Python floats."""
    w, x, y, z = (float(v) for v in values)
    return (w, x, y, z)
