"""ikpy's own MJCF reader (``Chain.from_mjcf_file``) as an oracle, its links matched by name.

ikpy 4 parses the MJCF text itself: along the bodies named in ``base_elements`` it makes one
link per joint (named after it) or one fixed link per jointless body (named after the body). It
reads the arm here along the path MuJoCo's extractor found, at MuJoCo joint values: each joint's
axis line and each body frame (sites are not read: the tip is the end effector's body).

Known gaps it exposes (ikpy 4.2; found by :func:`ikpy_limitations` from ikpy's own parse, and
proven by :mod:`arm_kinematics_gate.readers.limits`):

- a joint's defaults come only from its own ``class`` or its own body's ``childclass`` (not an
  ancestor's), and only from that class's own ``<joint>`` (not its parents'): else its axis is
  ikpy's fallback ``0 1 0`` (MJCF's: ``0 0 1``) and it is unlimited; a range is kept only with
  ``limited="true"`` or none (MJCF's ``auto`` limits a joint that has one), converted from
  degrees only when written on the joint; ``type`` is read only from the joint;
- a joint axis is used as written, not normalised: its rotations are not rotations;
- every ``eulerseq`` letter turns about the moving axes (MJCF: upper case, the fixed axes);
- a ``zaxis`` within 1e-10 of -z (of +z) in the dot product is read as exactly 180 degrees about
  x (as no rotation), and between by ``arccos`` of it, which loses precision near either;
- a body inside a ``<frame>`` is not followed: the chain ends at the frame's body.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import ReaderMismatchError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType
from arm_kinematics_gate.readers.chain import Declared, ReaderName, Tolerance
from arm_kinematics_gate.readers.ikpy_links import LinkPoses, ikpy_chain
from arm_kinematics_gate.readers.limits import (
    FRAME_RULE,
    ZAXIS_RULE,
    Explanation,
    Fix,
    Limitation,
    authored_spec,
    eulerseq,
    explain_by_rewriting,
    moving_axes_euler,
    quat_matrix,
)
from arm_kinematics_gate.readers.text import fmt_vec
from arm_kinematics_gate.transforms import rotation_angle, vector_angle

TOLERANCE = Tolerance(
    position=FK_POSITION_M,
    rotation=FK_ROTATION_RAD,
    range=1e-12,
    reason="ikpy reads the same numbers from the same file as MuJoCo; what remains is the FK "
    "round-off of arm_kinematics_gate.fk.tolerance (RPY and axis-angle products, <= 6e-14 on "
    "these arms); ranges are the same decimal text parsed twice",
)


def read_chain(arm: Arm) -> Any:
    """ikpy's chain of the arm's MJCF, along the bodies of MuJoCo's chain.

    Raises:
        ReaderMismatchError: ikpy cannot parse the file at all.
    """
    bodies = [f.name for f in arm.spec.frames if f.kind is FrameKind.BODY]
    try:
        return ikpy_chain("from_mjcf_file", arm.mjcf, bodies)
    except (ValueError, KeyError, IndexError) as exc:
        problem = f"ikpy cannot parse it ({exc})"
        raise ReaderMismatchError(ReaderName.IKPY_MJCF, arm.mjcf, problem) from None


class IkpyMjcfReading(LinkPoses):
    """An arm as ikpy's MJCF reader reads it (see the module docstring).

    Args:
        arm: the arm; its MJCF file is read again by ikpy along ``arm.spec``'s bodies.
        source: the file's name in reports (default: its path).

    Raises:
        ReaderMismatchError: ikpy's chain lacks one of the arm's joints.
    """

    reader = ReaderName.IKPY_MJCF
    tolerance = TOLERANCE

    def __init__(self, arm: Arm, source: str | None = None) -> None:
        self.arm = arm
        self.source = str(arm.mjcf) if source is None else source
        self.declared = Declared()
        chain = read_chain(arm)
        names = [link.name for link in chain.links]
        self.joint_names = arm.spec.joint_names
        self.reader_joint_names = self.joint_names
        missing = [name for name in self.joint_names if name not in names]
        if missing:
            problem = f"no link for joint(s) {missing}"
            raise ReaderMismatchError(self.reader, self.source, problem, names)
        # A body's frame is its last joint's link, or the fixed link named after it.
        frame_links: dict[str, int] = {}
        for body in (f for f in arm.spec.frames if f.kind is FrameKind.BODY):
            if body.joints:
                frame_links[body.name] = names.index(body.joints[-1].name)
            elif body.name in names:
                frame_links[body.name] = names.index(body.name)
        self.frame_names = tuple(frame_links)
        self.tip_frame = self.tip_name = self.frame_names[-1]
        joint_links = [names.index(name) for name in self.joint_names]
        super().__init__(chain, joint_links, frame_links, frame_links[self.tip_frame])


def explain_ikpy(arm: Arm, q: np.ndarray) -> Explanation | None:
    """Why ikpy misreads or cannot read the arm, each reason proven by a rewrite (``limits``)."""
    return explain_by_rewriting(
        str(ReaderName.IKPY_MJCF), arm, q, ikpy_limitations, IkpyMjcfReading
    )


_FALLBACK_AXIS = (0.0, 1.0, 0.0)
_IKPY_TYPES = {JointType.HINGE: "revolute", JointType.SLIDE: "prismatic"}
# ikpy's behaviour behind each kind of joint difference (module docstring).
_AXIS = (
    "ikpy's axis [0, 1, 0] is its fallback when neither the joint nor the one class it looks "
    "in (the joint's class attribute or its own body's childclass, that class's own <joint>) "
    "writes an axis"
)
_UNLIMITED = (
    'ikpy keeps a range only with limited="true" or none, and only one written on the joint '
    "or its own class's <joint>"
)
_DEG = "ikpy converts from degrees only a range written on the joint, not one from a class"
_DEFAULTS_RULE = (
    "MJCF gives a joint what it does not write from its default class (inherited through "
    "parent classes, and from a childclass on any ancestor body), else MuJoCo's built-in "
    'defaults (axis 0 0 1); limited="auto" limits a joint that has a range; every angle is '
    "in the compiler's unit"
)


def ikpy_limitations(arm: Arm) -> list[Limitation]:
    """The elements of the arm's file that ikpy reads otherwise than MuJoCo, by known gaps.

    ikpy's own parse (its links' axes, ranges, types and rotations) is compared with MuJoCo's
    compiled model element by element; a difference is listed only when one of ikpy's known
    gaps accounts for it exactly (module docstring), with what each reads. Other differences
    are left out: the proof of :func:`~arm_kinematics_gate.readers.limits.explain_by_rewriting` then
    fails, and so does the check.
    """
    try:
        chain = read_chain(arm)
    except ReaderMismatchError:
        return []
    links = {link.name: link for link in chain.links}
    spec = authored_spec(arm.mjcf)
    out: list[Limitation] = []
    for frame in arm.spec.frames:
        if frame.kind is not FrameKind.BODY:
            continue
        names = [j.name for j in frame.joints] or [frame.name]
        if any(name not in links for name in names):
            if spec.body(frame.name).frame is not None:
                joints = arm.spec.joint_names
                lost = list(joints[joints.index(frame.joints[0].name) :]) if frame.joints else []
                reads = (
                    "ikpy follows only <body> children of a <body>, so its chain ends before "
                    f"body {frame.name!r}"
                    + (f" and has no link for joint(s) {lost}" if lost else "")
                )
                out.append(Limitation("body", frame.name, FRAME_RULE, reads, Fix.UNFRAME))
            break  # ikpy reads nothing past a body it lost
        out += _rotation(arm, spec, frame, links[names[0]])
        for joint in frame.joints:
            out += _joint(arm, spec, joint, links[joint.name])
    return out


# ikpy's rotation_matrix_to_rpy takes |R[2, 0]| >= 1 - 1e-10 for gimbal lock (ikpy 4.2).
_GIMBAL = 1e-10


def _rotation(arm: Arm, spec: mujoco.MjSpec, frame: Frame, link: Any) -> list[Limitation]:
    """ikpy's known gaps that account for its rotation of a body, where it is not MuJoCo's."""
    from ikpy.utils.geometry import rpy_matrix

    ikpy = np.asarray(rpy_matrix(*link.origin_orientation), dtype=float)
    mj = quat_matrix(arm.model.body(frame.name).quat)
    if rotation_angle(ikpy, mj) <= TOLERANCE.rotation:
        return []
    meant, out = _meant_rotation(spec, frame.name, mj)
    if rotation_angle(meant, ikpy) <= TOLERANCE.rotation:
        return out
    snapped = _gimbal_snap(frame.name, meant, ikpy)
    return [] if snapped is None else [*out, snapped]  # None: no known gap explains it


def _meant_rotation(
    spec: mujoco.MjSpec, name: str, mj: np.ndarray
) -> tuple[np.ndarray, list[Limitation]]:
    """The (3, 3) rotation ikpy converts a body's ``euler`` or ``zaxis`` to, and its gap, if any."""
    body = spec.body(name)
    if body.alt.type == mujoco.mjtOrientation.mjORIENTATION_EULER and not eulerseq(spec).islower():
        meant = moving_axes_euler(spec, body)
        turn = float(rotation_angle(meant, mj))
        return meant, [Limitation.moving_euler("ikpy", spec, "body", name, turn)]
    if body.alt.type != mujoco.mjtOrientation.mjORIENTATION_ZAXIS:
        return mj, []
    from ikpy.mjcf.utils import zaxis_to_rotation_matrix

    # ikpy's own conversion of the axis MuJoCo parsed from the file.
    meant = np.asarray(zaxis_to_rotation_matrix(np.asarray(body.alt.zaxis)), dtype=float)
    turn = float(rotation_angle(meant, mj))
    if turn <= TOLERANCE.rotation:
        return meant, []
    reads = (
        "ikpy turns z onto the zaxis by arccos of their dot product, and takes one within 1e-10 "
        f"of -z as exactly 180 degrees about x (of +z as no turn), reading a rotation {turn:.6g} "
        "rad away from MuJoCo's"
    )
    return meant, [Limitation("body", name, ZAXIS_RULE, reads, Fix.QUAT)]


def _gimbal_snap(name: str, meant: np.ndarray, ikpy: np.ndarray) -> Limitation | None:
    """ikpy's roll-pitch-yaw snap at gimbal lock, if it turns the (3, 3) ``meant`` into ``ikpy``."""
    from ikpy.mjcf.utils import rotation_matrix_to_rpy
    from ikpy.utils.geometry import rpy_matrix

    stored = np.asarray(rpy_matrix(*rotation_matrix_to_rpy(meant)), dtype=float)
    if abs(meant[2, 0]) < 1 - _GIMBAL or rotation_angle(stored, ikpy) > TOLERANCE.rotation:
        return None
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, ikpy.ravel())
    rule = "MJCF keeps a body's orientation as written (MuJoCo compiles it to a quaternion)"
    reads = (
        "ikpy stores it as roll-pitch-yaw and, with the pitch within 1.5e-5 rad of +-90 "
        "degrees (|R[2, 0]| >= 1 - 1e-10), sets the pitch to exactly +-90 degrees: it reads "
        f"the body turned {float(rotation_angle(meant, ikpy)):.3g} rad from that; no form "
        "of the file avoids it"
    )
    return Limitation("body", name, rule, reads, Fix.AS_READ, tuple(float(v) for v in quat))


def _joint(arm: Arm, spec: mujoco.MjSpec, joint: Joint, link: Any) -> list[Limitation]:
    """ikpy's known gaps that account for its reading of a joint, where it is not MuJoCo's."""
    name = joint.name
    mj = arm.model.joint(name)
    cls = spec.joint(name).classname.name or "main"
    written = np.asarray(link.rotation if link.rotation is not None else link.translation)
    # What differs at this joint, and ikpy's behaviour behind it (the same for every joint).
    found: list[tuple[str, str | None]] = []
    length = float(np.linalg.norm(written)) if written.ndim else 0.0
    axis = written / length if length > 0 else written
    if link.joint_type != _IKPY_TYPES[joint.type]:
        what = f"type: MuJoCo {joint.type.value} (class {cls!r}), ikpy {link.joint_type}"
        found.append((what, None))
    elif float(vector_angle(axis, mj.axis)) > TOLERANCE.rotation:
        if not np.array_equal(written, _FALLBACK_AXIS):
            return []
        found.append((f"axis: MuJoCo {fmt_vec(mj.axis)} (class {cls!r}), ikpy [0, 1, 0]", _AXIS))
    ranges = _range(spec, joint, (float(link.bounds[0]), float(link.bounds[1])), cls)
    if ranges is None:
        return []
    found += ranges
    out = []
    if found:
        reads = "; ".join(what for what, _ in found)
        how = tuple(dict.fromkeys(h for _, h in found if h is not None))
        out.append(Limitation("joint", name, _DEFAULTS_RULE, reads, Fix.EXPLICIT_JOINT, how=how))
    if abs(length - 1.0) > 1e-12 and not (found and found[0][0].startswith("type")):
        rule = "MJCF normalises a joint's axis (its length means nothing)"
        reads = (
            f"ikpy uses the axis as written, of length {length:.15g}, so what it turns the "
            f"links after it by is no rotation (scaled and sheared by {abs(length - 1):.2g})"
        )
        out.append(Limitation("joint", name, rule, reads, Fix.UNIT_AXIS))
    return out


def _range(
    spec: mujoco.MjSpec, joint: Joint, bounds: tuple[float, float], cls: str
) -> list[tuple[str, str | None]] | None:
    """The range difference ikpy's gaps account for, and the gap: [] none, None unexplained."""
    unlimited = all(math.isinf(b) for b in bounds)
    limits = joint.range
    if limits is None:
        return [] if unlimited else None
    if np.allclose(bounds, limits, rtol=0, atol=TOLERANCE.range):
        return []
    limited = ("false", "true", "auto")[int(spec.joint(joint.name).limited)]
    if unlimited:
        what = f"range: MuJoCo {fmt_vec(limits)} (limited {limited!r}, class {cls!r}), ikpy"
        return [(f"{what} unlimited", _UNLIMITED)]
    degrees = tuple(math.degrees(v) for v in limits)
    if spec.compiler.degree and np.allclose(bounds, degrees, rtol=1e-12, atol=0):
        return [
            (f"range: MuJoCo {fmt_vec(limits)} rad (class {cls!r}), ikpy {fmt_vec(bounds)}", _DEG)
        ]
    return None
