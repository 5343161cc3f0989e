"""What an independent reader makes of an arm: its joints, ranges and poses, in MuJoCo's terms.

Every reader (ikpy's MJCF and URDF readers, pinocchio's) is wrapped as a :class:`Reading`:
the arm's joints matched to MuJoCo's by name, the ranges the reader found, and a batched
``raw_poses(q)`` that evaluates the reader's own forward kinematics at MuJoCo joint values.
The poses are convention-free where the reader's frames are not MuJoCo's (a URDF names other
link frames than the MJCF's bodies): each joint's axis as a line in space, and the tip. Where
the reader read the MJCF itself, its body and site frames are compared too, by name.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Protocol

import numpy as np
from scipy.spatial.transform import Rotation

from arm_kinematics_gate.errors import ParameterError
from arm_kinematics_gate.transforms import homogeneous


class ReaderName(StrEnum):
    """The independent readers of an arm (MuJoCo's compiler is the reference, not a reader)."""

    IKPY_MJCF = "ikpy-mjcf"
    PINOCCHIO_MJCF = "pinocchio-mjcf"
    IKPY_URDF = "ikpy-urdf"
    PINOCCHIO_URDF = "pinocchio-urdf"


@dataclass(frozen=True)
class Tolerance:
    """Largest differences from MuJoCo still counted as agreement, and why they are that size.

    Attributes:
        position: positions and distances between axis lines [m].
        rotation: frame rotations and axis directions [rad].
        range: hinge joint limits [rad] (a slide's are held to ``position``).
        reason: one sentence justifying the sizes.
    """

    position: float
    rotation: float
    range: float
    reason: str


@dataclass(frozen=True)
class Poses:
    """World poses of a chain at N configurations (MuJoCo's, or a reader's in MuJoCo's world).

    Attributes:
        axes: (N, n, 3) unit joint axes.
        anchors: (N, n, 3) a point on each joint axis [m].
        frames: body or site name -> (N, 4, 4) pose, for frames the reader shares with MuJoCo.
        tip: (N, 4, 4) pose of the tip (the reader's last frame) [m].
    """

    axes: np.ndarray
    anchors: np.ndarray
    frames: dict[str, np.ndarray]
    tip: np.ndarray

    @classmethod
    def empty(cls, shape: tuple[int, ...], frames: Iterable[str]) -> Poses:
        """Uninitialised poses of a batch of (N, n) joint values, to fill in place."""
        count = shape[0]
        return cls(
            axes=np.empty((*shape, 3)),
            anchors=np.empty((*shape, 3)),
            frames={name: np.empty((count, 4, 4)) for name in frames},
            tip=np.empty((count, 4, 4)),
        )


def transform_from_xyz_rpy(values: tuple[float, ...] | list[float]) -> np.ndarray:
    """(4, 4) transform of a URDF-style origin ``x y z roll pitch yaw`` [m, rad].

    Raises:
        ParameterError: not six finite numbers.
    """
    arr = np.asarray(values, dtype=float)
    if arr.shape != (6,) or not np.all(np.isfinite(arr)):
        raise ParameterError("origin (x y z roll pitch yaw)", list(values), "six finite numbers")
    # URDF's rpy: fixed axes, roll about x, then pitch about y, then yaw about z (scipy "xyz").
    return homogeneous(Rotation.from_euler("xyz", arr[3:]).as_matrix(), arr[:3])


def xyz_rpy(pose: np.ndarray) -> tuple[float, ...]:
    """The URDF-style ``x y z roll pitch yaw`` of a (4, 4) transform [m, rad]."""
    try:
        # A pitch of a quarter turn is gimbal lock: scipy warns, and its angles are still exact.
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Gimbal lock detected")
            rpy = Rotation.from_matrix(pose[:3, :3]).as_euler("xyz")
    except ValueError:  # no rotation (a misread axis can make one): no angles to give
        rpy = np.full(3, np.nan)
    return tuple(float(v) for v in (*pose[:3, 3], *rpy))


@dataclass(frozen=True)
class Declared:
    """Constant transforms the user declares between the reader's chain and MuJoCo's.

    ``base @ reader_tip(q) == mujoco_end_effector(q) @ tool`` for every q.

    Attributes:
        base: (4, 4) pose of the reader's root frame in MuJoCo's world.
        tool: (4, 4) pose of the reader's tip frame in MuJoCo's end-effector frame.
    """

    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    tool: np.ndarray = field(default_factory=lambda: np.eye(4))

    def apply(self, raw: Poses) -> Poses:
        """The reader's raw poses expressed in MuJoCo's world, tip in the end-effector frame."""
        b = self.base
        return Poses(
            axes=raw.axes @ b[:3, :3].T,
            anchors=raw.anchors @ b[:3, :3].T + b[:3, 3],
            frames={name: b @ pose for name, pose in raw.frames.items()},
            tip=b @ raw.tip @ np.linalg.inv(self.tool),
        )


class Reading(Protocol):
    """An arm as one independent reader reads it, matched to MuJoCo's chain.

    Attributes:
        reader: which reader.
        source: the file it read (the MJCF or the URDF twin), as reports name it.
        joint_names: MuJoCo's joint names, base to tip; the reader's joints in the same order.
        reader_joint_names: the reader's own names of those joints.
        lower: (n,) lower limits the reader found [rad or m] (-inf: unlimited).
        upper: (n,) upper limits the reader found [rad or m] (+inf: unlimited).
        tip_name: the reader's tip frame (its own name for it).
        tip_frame: the MuJoCo frame (body or site) the tip corresponds to.
        frame_names: MuJoCo body and site names whose poses the reader also gives.
        declared: the user's declared base and tool transforms.
        tolerance: this reader's tolerance, with its reason.
    """

    reader: ReaderName
    source: str
    joint_names: tuple[str, ...]
    reader_joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    tip_name: str
    tip_frame: str
    frame_names: tuple[str, ...]
    declared: Declared
    tolerance: Tolerance

    def raw_poses(self, q: np.ndarray) -> Poses:
        """The reader's poses at MuJoCo joint values q (N, n), in the reader's own root frame."""
        ...
