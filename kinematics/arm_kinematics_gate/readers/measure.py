"""A reader measured against MuJoCo frame by frame: where the readings part, what and how far.

The comparison walks MuJoCo's chain from the base to the tip: at each body its joints, as lines
in space (direction, and distance of the reader's anchor from MuJoCo's axis line: whatever
either names its link frames), then the body's frame where the reader has one of that name, and
last the tip; the first element beyond the reader's tolerance is where the readings part. Joint
ranges are compared bound by bound. Poses that differ are explained, where they can be, by a
zero offset of the joint before the divergence, or by a constant base and tool transform
(``base @ reader(q) == mujoco(q) @ tool``) fitted to the joint lines and the tip. The report's
text is the failure message and the ``kinematics readers`` output, its JSON that command's
``--json``; its note (the reader's known limitations) comes from
:func:`~arm_kinematics_gate.readers.compare.compare`.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass
from enum import StrEnum
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from arm_kinematics_gate.model.types import Joint, JointType
from arm_kinematics_gate.readers.chain import Declared, Poses, Reading, Tolerance, xyz_rpy
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.text import (
    describe_transform,
    fmt_quat,
    fmt_range,
    fmt_vec,
    is_rotation,
)
from arm_kinematics_gate.transforms import homogeneous, pose_differences, vector_angle

# Differences listed in the text form (the JSON form has them all): the first is where the
# readings part, the rest mostly follow from it.
SHOWN = 4


class Quantity(StrEnum):
    """What differs between a reader and MuJoCo."""

    AXIS_SIGN = "axis sign"
    AXIS_DIRECTION = "axis direction"
    AXIS_POSITION = "axis position"
    TRANSLATION = "translation"
    ROTATION = "rotation"
    RANGE = "range"
    ZERO_OFFSET = "zero offset"


@dataclass(frozen=True)
class Difference:
    """One quantity in which the reader differs from MuJoCo, at its worst sample.

    Attributes:
        where: the element, e.g. ``joint 'j2' (body 'link2')``, ``body 'base'``, ``tip``.
        joints_before: the element's place in the chain: how many of its joints come before
            it (a joint's own index; every joint for the tip).
        quantity: what differs.
        mujoco: MuJoCo's value (text; world frame at the worst sample for poses).
        reader: the reader's value.
        size: the size of the difference (inf: limited against unlimited).
        unit: unit of ``size``.
        joint: the MuJoCo joint it concerns, if it is a joint's axis or range.
    """

    where: str
    joints_before: int
    quantity: Quantity
    mujoco: str
    reader: str
    size: float
    unit: str
    joint: str | None = None

    def __str__(self) -> str:
        size = (
            f"differs by {self.size:.3g} {self.unit}"
            if np.isfinite(self.size)
            else "limited against unlimited"
        )
        return f"{self.where} {self.quantity}: MuJoCo {self.mujoco}, reader {self.reader} ({size})"

    def to_json(self) -> dict[str, Any]:
        """The difference as JSON-ready fields (all but ``joints_before``; inf size: None)."""
        out = {k: v for k, v in asdict(self).items() if k != "joints_before"}
        size = self.size if np.isfinite(self.size) else None
        return {**out, "quantity": self.quantity.value, "size": size}


@dataclass(frozen=True)
class Fit:
    """The constant base and tool transforms that best explain a pose disagreement.

    ``base @ reader(q) == mujoco(q) @ tool`` for every sampled q, up to the residuals.

    Attributes:
        base: (4, 4) best base transform (pose of the reader's root in MuJoCo's world).
        tool: (4, 4) best tool transform (pose of the reader's tip in MuJoCo's end effector).
        position: largest position residual left after applying both [m].
        rotation: largest rotation residual left [rad].
        fits: whether the residuals are within the reader's tolerance.
    """

    base: np.ndarray
    tool: np.ndarray
    position: float
    rotation: float
    fits: bool

    def __str__(self) -> str:
        verdict = "fits" if self.fits else "does not fit"
        return (
            f"a constant base {describe_transform(self.base)} and tool "
            f"{describe_transform(self.tool)} {verdict} (leaves {self.position:.3g} m, "
            f"{self.rotation:.3g} rad)"
        )

    def to_json(self) -> dict[str, Any]:
        """The fit as JSON-ready fields (transforms as x y z roll pitch yaw [m, rad])."""
        return {
            "base_xyz_rpy": list(xyz_rpy(self.base)),
            "tool_xyz_rpy": list(xyz_rpy(self.tool)),
            "residual_position_m": self.position,
            "residual_rotation_rad": self.rotation,
            "fits": self.fits,
        }


@dataclass(frozen=True)
class ReaderReport:
    """One reader compared with MuJoCo over a sample of joint values.

    Attributes:
        reader: the reader's name.
        source: the file it read.
        tip: what is compared as the tip (MuJoCo's frame and the reader's).
        tolerance: the reader's tolerance.
        samples: number of configurations compared.
        worst_position: largest tip position difference, declared transforms applied [m].
        worst_rotation: largest tip rotation difference [rad].
        worst_q: (n,) the configuration of the worst position difference [rad or m].
        differences: every pose quantity beyond tolerance, base to tip (the first is where the
            readings part).
        ranges: joint ranges that differ.
        zero_offset: the zero offset that explains the poses, if one does.
        fit: the best constant base/tool transform, when the poses differ.
        note: the reader's own known limitation that explains the differences, if one does
            (then the disagreement is the reader's, not the file's).
    """

    reader: str
    source: str
    tip: str
    tolerance: Tolerance
    samples: int
    worst_position: float
    worst_rotation: float
    worst_q: np.ndarray
    differences: tuple[Difference, ...]
    ranges: tuple[Difference, ...]
    zero_offset: Difference | None = None
    fit: Fit | None = None
    note: str | None = None

    @property
    def agrees(self) -> bool:
        """Whether poses and ranges agree within the tolerance."""
        return not (self.differences or self.ranges)

    @property
    def first(self) -> Difference | None:
        """The first element, base to tip, where the reader and MuJoCo part."""
        return self.differences[0] if self.differences else None

    def text(self) -> str:
        """The comparison and its explanation as lines for a terminal or a failure message."""
        tol = self.tolerance
        verdict = "agrees with MuJoCo" if self.agrees else "DISAGREES with MuJoCo"
        lines = [
            f"{self.reader} ({self.source}): {verdict} on {self.samples} configurations",
            f"  tip {self.tip}: worst {self.worst_position:.3g} m, {self.worst_rotation:.3g} rad "
            f"(tolerance {tol.position:g} m, {tol.rotation:g} rad, ranges {tol.range:g})",
        ]
        if self.differences:
            lines.append(f"  first divergence: {self.differences[0]}")
            lines += [f"  then: {d}" for d in self.differences[1:SHOWN]]
            hidden = len(self.differences) - SHOWN
            if hidden > 0:
                lines.append(f"  and {hidden} more quantities down the chain to the tip")
            lines.append(f"  worst tip position difference at q = {fmt_vec(self.worst_q)}")
        lines += [f"  {d}" for d in self.ranges]
        if self.zero_offset is not None:
            lines.append(f"  explained by a {self.zero_offset}")
        if self.fit is not None:
            lines.append(f"  {self.fit}")
        if self.note:
            lines.append(f"  why: {self.note}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        """The report as JSON-ready fields."""
        return {
            "reader": self.reader,
            "source": self.source,
            "agrees": self.agrees,
            "tip": self.tip,
            "samples": self.samples,
            "tolerance": {
                "position_m": self.tolerance.position,
                "rotation_rad": self.tolerance.rotation,
                "range": self.tolerance.range,
                "reason": self.tolerance.reason,
            },
            "worst_position_m": self.worst_position,
            "worst_rotation_rad": self.worst_rotation,
            "worst_q": [float(v) for v in self.worst_q],
            "differences": [d.to_json() for d in self.differences],
            "ranges": [d.to_json() for d in self.ranges],
            "zero_offset": None if self.zero_offset is None else self.zero_offset.to_json(),
            "fit": None if self.fit is None else self.fit.to_json(),
            "note": self.note,
        }


def measure(reading: Reading, reference: MujocoReference, q: np.ndarray) -> ReaderReport:
    """Compare a reading with MuJoCo at joint values q, frame by frame.

    Args:
        reading: the reader's arm.
        reference: MuJoCo's poses of the same arm.
        q: (N, n) joint values [rad or m], inside the joint ranges.

    Returns:
        The report (``agrees`` tells the verdict), without a note.
    """
    batch = np.atleast_2d(reference.arm.spec.check_q(q))
    raw = reading.raw_poses(batch)
    seen = reading.declared.apply(raw)
    mj = reference.poses(batch, reading.frame_names, reading.tip_frame)
    dp, dr = pose_differences(seen.tip, mj.tip)
    differences = _walk(reading, reference, seen, mj)
    return ReaderReport(
        reader=str(reading.reader),
        source=str(reading.source),
        tip=f"(MuJoCo {reading.tip_frame!r}, reader {reading.tip_name!r})",
        tolerance=reading.tolerance,
        samples=batch.shape[0],
        worst_position=float(dp.max()),
        worst_rotation=float(dr.max()),
        worst_q=batch[int(np.argmax(dp))],
        differences=differences,
        ranges=_ranges(reading, reference),
        zero_offset=_zero_offset(reading, reference, batch, seen, mj, differences),
        fit=_fit(raw, mj, reading.tolerance) if differences else None,
    )


def _walk(
    reading: Reading, reference: MujocoReference, seen: Poses, mj: Poses
) -> tuple[Difference, ...]:
    """Every pose quantity beyond tolerance, in chain order (joints, then their body, then tip)."""
    tol = reading.tolerance
    out: list[Difference] = []
    column = 0
    for frame in reference.arm.spec.frames:
        for joint in frame.joints:
            where = f"joint {joint.name!r} (body {frame.name!r})"
            out += _axis(where, column, joint, seen, mj, tol)
            column += 1
        if frame.name in seen.frames:
            where = f"{frame.kind} {frame.name!r}"
            out += _pose(where, column, seen.frames[frame.name], mj.frames[frame.name], tol)
    out += _pose("tip", column, seen.tip, mj.tip, tol)
    return tuple(out)


def _line_gaps(
    u: np.ndarray, u_r: np.ndarray, anchor: np.ndarray, anchor_r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Angles [rad] and distances [m] (...,) of the reader's joint lines (..., 3) from MuJoCo's."""
    offset = anchor_r - anchor
    across = offset - np.sum(offset * u, axis=-1)[..., None] * u
    return vector_angle(u, u_r), np.linalg.norm(across, axis=-1)


def _axis(
    where: str, k: int, joint: Joint, seen: Poses, mj: Poses, tol: Tolerance
) -> list[Difference]:
    """Joint k's axis line, direction and (for a hinge) position, where beyond tolerance."""
    u, u_r = mj.axes[:, k], seen.axes[:, k]
    a, a_r = mj.anchors[:, k], seen.anchors[:, k]
    angle, distance = _line_gaps(u, u_r, a, a_r)
    out = []
    if (i := _worst(angle, tol.rotation)) is not None:
        flipped = bool(np.all(angle > np.pi - tol.rotation))
        quantity = Quantity.AXIS_SIGN if flipped else Quantity.AXIS_DIRECTION
        mujoco, reader, size = fmt_vec(u[i]), fmt_vec(u_r[i]), float(angle[i])
        out.append(Difference(where, k, quantity, mujoco, reader, size, "rad", joint.name))
    if joint.type is JointType.HINGE and (i := _worst(distance, tol.position)) is not None:
        mujoco, reader = f"through {fmt_vec(a[i])}", f"through {fmt_vec(a_r[i])}"
        quantity, size = Quantity.AXIS_POSITION, float(distance[i])
        out.append(Difference(where, k, quantity, mujoco, reader, size, "m", joint.name))
    return out


def _pose(where: str, k: int, seen: np.ndarray, mj: np.ndarray, tol: Tolerance) -> list[Difference]:
    """A frame's translation and rotation (k joints before it), where beyond tolerance."""
    distance, angle = pose_differences(seen, mj)
    out = []
    if (i := _worst(distance, tol.position)) is not None:
        mujoco, reader, size = fmt_vec(mj[i, :3, 3]), fmt_vec(seen[i, :3, 3]), float(distance[i])
        out.append(Difference(where, k, Quantity.TRANSLATION, mujoco, reader, size, "m"))
    if (i := _worst(angle, tol.rotation)) is not None:
        mujoco, reader, size = fmt_quat(mj[i]), fmt_quat(seen[i]), float(angle[i])
        out.append(Difference(where, k, Quantity.ROTATION, mujoco, reader, size, "rad"))
    return out


def _worst(sizes: np.ndarray, tolerance: float) -> int | None:
    """The sample of the largest size, if that is beyond tolerance (a NaN is not)."""
    i = int(np.argmax(sizes))
    return i if sizes[i] > tolerance else None


def _ranges(reading: Reading, reference: MujocoReference) -> tuple[Difference, ...]:
    """Every joint whose range the reader reads otherwise, bound by bound [rad or m]."""
    out = []
    spec = reference.arm.spec
    for k, joint in enumerate(spec.joints):
        mine = (spec.lower[k], spec.upper[k])
        theirs = (reading.lower[k], reading.upper[k])
        with np.errstate(invalid="ignore"):
            gaps = [0.0 if a == b else abs(a - b) for a, b in zip(mine, theirs, strict=True)]
        size = float(max(gaps))
        # A slide's range is in metres: at the position tolerance (the same size but declared).
        hinge = joint.type is JointType.HINGE
        if size > (reading.tolerance.range if hinge else reading.tolerance.position):
            unit = "rad" if hinge else "m"
            mujoco, reader = fmt_range(mine), fmt_range(theirs)
            where = f"joint {joint.name!r}"
            out.append(Difference(where, k, Quantity.RANGE, mujoco, reader, size, unit, joint.name))
    return tuple(out)


def _zero_offset(
    reading: Reading,
    reference: MujocoReference,
    q: np.ndarray,
    seen: Poses,
    mj: Poses,
    differences: tuple[Difference, ...],
) -> Difference | None:
    """A constant shift of the joint before the first difference that makes every pose agree."""
    if not differences or differences[0].joints_before == 0:
        return None
    k = differences[0].joints_before - 1
    joint = reference.arm.spec.joints[k]
    if not is_rotation(seen.tip[0, :3, :3]):
        return None  # a reader's matrix that is no rotation: no shift of q explains it
    if joint.type is JointType.HINGE:
        turn = Rotation.from_matrix(seen.tip[0, :3, :3] @ mj.tip[0, :3, :3].T).as_rotvec()
        delta = float(np.dot(turn, mj.axes[0, k]))
    else:
        delta = float(np.dot(seen.tip[0, :3, 3] - mj.tip[0, :3, 3], mj.axes[0, k]))
    shifted = q.copy()
    shifted[:, k] += delta
    moved = reference.poses(shifted, reading.frame_names, reading.tip_frame)
    if _walk(reading, reference, seen, moved):
        return None
    unit = "rad" if joint.type is JointType.HINGE else "m"
    where = f"joint {joint.name!r}"
    return Difference(where, k, Quantity.ZERO_OFFSET, "q", f"q + {delta:.12g}", abs(delta), unit)


def _fit(raw: Poses, mj: Poses, tol: Tolerance) -> Fit:
    """The base and tool transforms that best map the reader's raw poses onto MuJoCo's."""
    u_raw = raw.axes.reshape(-1, 3)
    u_mj = mj.axes.reshape(-1, 3)
    with warnings.catch_warnings():
        # Parallel axes (a planar arm) leave the turn about them free: any is as good a fit.
        warnings.filterwarnings("ignore", message="Optimal rotation is not uniquely")
        turn, _ = Rotation.align_vectors(u_mj, u_raw)
    rot = turn.as_matrix()
    # Translation: the reader's anchors, turned, must lie on MuJoCo's axis lines.
    projectors = np.eye(3) - u_mj[:, :, None] * u_mj[:, None, :]
    target = mj.anchors.reshape(-1, 3) - raw.anchors.reshape(-1, 3) @ rot.T
    lhs = projectors.sum(axis=0)
    rhs = np.einsum("kij,kj->i", projectors, target)
    shift = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
    base = homogeneous(rot, shift)
    tool = np.linalg.inv(mj.tip[0]) @ base @ raw.tip[0]
    seen = Declared(base=base, tool=tool).apply(raw)
    angle, distance = _line_gaps(mj.axes, seen.axes, mj.anchors, seen.anchors)
    tip_distance, tip_angle = pose_differences(seen.tip, mj.tip)
    position = max(float(np.max(distance)), float(np.max(tip_distance)))
    rotation = max(float(np.max(angle)), float(np.max(tip_angle)))
    fits = position <= tol.position and rotation <= tol.rotation
    return Fit(base, tool, position, rotation, fits)
