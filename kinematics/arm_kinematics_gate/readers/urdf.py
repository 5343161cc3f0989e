"""The URDF twin: its chain from the root link to the tip, and ikpy's URDF reader of it.

Only the tree is taken from the URDF text here (which joint joins which parent and child link,
and its type): URDF is a flat list with no defaults or units to resolve, and the path is what
ikpy's ``Chain.from_urdf_file`` needs as ``base_elements``. Every number (origins, axes,
limits) is read by the readers themselves, ikpy's and pinocchio's.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import ReaderMismatchError, UrdfError
from arm_kinematics_gate.model.diff import Tolerances
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.readers.chain import (
    Declared,
    ReaderName,
    Tolerance,
    transform_from_xyz_rpy,
)
from arm_kinematics_gate.readers.ikpy_links import LinkPoses, ikpy_chain

_GATE = Tolerances()
TOLERANCE = Tolerance(
    position=_GATE.translation,
    rotation=_GATE.rotation,
    range=_GATE.range,
    reason="the spec gate's own threshold of 'unchanged' "
    "(arm_kinematics_gate.model.diff.Tolerances): "
    "the twin is another text of the same arm, written by other tools to their own digits, "
    "so it must match only as closely as the gate requires of an unedited MJCF; 10 "
    "significant digits pass, a 0.1 mm or 0.1 degree edit is 1e5 times larger",
)
DECLARED = (
    "declared in the arm's spec (urdf_tolerance): what the twin's exporter keeps of the "
    "arm; a hinge's range to the radians, a slide's to the metres"
)
MOVABLE = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class UrdfPath:
    """The URDF chain from its root link to a tip link.

    Attributes:
        root: the root link.
        elements: link, joint, link, ... joint, tip: ikpy's ``base_elements``.
        movable: names of the revolute, continuous and prismatic joints on the path, in order.
    """

    root: str
    elements: tuple[str, ...]
    movable: tuple[str, ...]


def urdf_path(urdf: str | Path, tip: str) -> UrdfPath:
    """Find the chain from the URDF's root link to ``tip``.

    Raises:
        UrdfError: missing or unreadable file, not a URDF, unknown tip link (the message lists
            the links), or a tree with no single root.
    """
    path = Path(urdf)
    if not path.is_file():
        raise UrdfError(path, "no such file" if not path.exists() else "not a file")
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise UrdfError(path, f"cannot read it ({exc})") from None
    if root.tag != "robot":
        raise UrdfError(path, f"root element is <{root.tag}>, not <robot>")
    links = [link.get("name", "") for link in root.findall("link")]
    if tip not in links:
        raise UrdfError(path, f"no link {tip!r}", links)
    parent_of: dict[str, tuple[str, str, str]] = {}
    for joint in root.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            raise UrdfError(path, f"joint {joint.get('name')!r} lacks a parent or child")
        edge = (joint.get("name", ""), joint.get("type", ""), parent.get("link", ""))
        parent_of[child.get("link", "")] = edge
    elements = [tip]
    movable = []
    link = tip
    while link in parent_of:
        name, kind, link = parent_of[link]
        if link in elements:
            raise UrdfError(path, f"the joints form a loop through link {link!r}")
        elements += [name, link]
        if kind in MOVABLE:
            movable.append(name)
    return UrdfPath(root=link, elements=tuple(reversed(elements)), movable=tuple(reversed(movable)))


def twin_tolerance(twin: UrdfTwin) -> Tolerance:
    """The twin's declared tolerance (``urdf_tolerance``), else :data:`TOLERANCE`."""
    if twin.tolerance is None:
        return TOLERANCE
    metres, radians = twin.tolerance
    return Tolerance(position=metres, rotation=radians, range=radians, reason=DECLARED)


def declared(twin: UrdfTwin) -> Declared:
    """The twin's declared base and tool transforms (identity where it declares none)."""
    return Declared(
        base=np.eye(4) if twin.base is None else transform_from_xyz_rpy(twin.base),
        tool=np.eye(4) if twin.tool is None else transform_from_xyz_rpy(twin.tool),
    )


def match_joints(arm: Arm, twin: UrdfTwin, chain: UrdfPath, reader: ReaderName) -> tuple[str, ...]:
    """The URDF joint names of the arm's joints, base to tip (by name, or the declared mapping).

    Raises:
        ReaderMismatchError: an arm joint has no movable URDF joint on the path to the tip, or
            the path holds a movable joint the arm does not have.
    """
    names = tuple(twin.urdf_joint(j) for j in arm.spec.joint_names)
    between = f"between {chain.root!r} and {twin.tip!r}"
    pairs = zip(arm.spec.joint_names, names, strict=True)
    missing = [m for m, u in pairs if u not in chain.movable]
    if missing:
        problem = (
            f"MJCF joint(s) {', '.join(map(repr, missing))} have no movable URDF joint of that "
            f"name {between} (declare urdf_joints in the spec)"
        )
        raise ReaderMismatchError(reader, twin.urdf, problem, chain.movable)
    extra = [u for u in chain.movable if u not in names]
    if extra:
        joints = ", ".join(map(repr, extra))
        problem = f"URDF joint(s) {joints} {between} match no joint of the MJCF chain"
        raise ReaderMismatchError(reader, twin.urdf, problem, arm.spec.joint_names)
    return names


class IkpyUrdfReading(LinkPoses):
    """The URDF twin as ikpy's URDF reader (``Chain.from_urdf_file``) reads it.

    Its poses are in the URDF root link's frame.

    Args:
        arm: the arm whose joints the URDF's are matched to.
        twin: the URDF twin.

    Raises:
        UrdfError, ReaderMismatchError: see :func:`urdf_path` and :func:`match_joints`.
    """

    reader = ReaderName.IKPY_URDF
    frame_names: tuple[str, ...] = ()

    def __init__(self, arm: Arm, twin: UrdfTwin) -> None:
        self.source = str(twin.urdf)
        chain_path = urdf_path(twin.urdf, twin.tip)
        self.joint_names = arm.spec.joint_names
        self.reader_joint_names = match_joints(arm, twin, chain_path, self.reader)
        self.declared = declared(twin)
        self.tolerance = twin_tolerance(twin)
        self.tip_name = twin.tip
        self.tip_frame = arm.spec.end_effector
        # An exporter's axis on a fixed joint (onshape-to-robot's): URDF ignores it too. (No mask
        # quiets the fixed links: ikpy follows the tree past the tip, so none is sized before.)
        fixed_axis = ".*type: fixed, but has an 'axis'"
        chain = ikpy_chain("from_urdf_file", twin.urdf, chain_path.elements, fixed_axis)
        names = [link.name for link in chain.links]
        joint_links = [names.index(u) for u in self.reader_joint_names]
        super().__init__(chain, joint_links, {}, names.index(chain_path.elements[-2]))
