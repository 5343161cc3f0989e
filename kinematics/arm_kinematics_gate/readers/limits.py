"""Known limitations of the independent readers: found, explained, and proven by a rewrite.

A reader that misreads (or cannot read) a valid MJCF is the reader's fault, not the arm's: the
gate says so (an xfail with the explanation), never errors and never passes in silence. Each
:class:`Limitation` names the element, the MJCF rule the reader breaks, and what it reads
instead. It is proven, not assumed (:func:`explain_by_rewriting`): the elements are rewritten
(:class:`Fix`) into an equivalent MJCF (its chain equal to the original's to round-off) that the
reader reads right, and the disagreement counts as explained only if the reader then agrees with
MuJoCo; whatever the rewrite does not cure stays a disagreement, and the check fails on it.

The rewrites are MjSpec edits saved by MuJoCo's own XML writer at full precision
(``savecompiled="false"``). MjSpec cannot take an element out of a ``<frame>``: its pose is
composed with the frame's through MjSpec, and the element is moved in the written text.
"""

from __future__ import annotations

import math
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any, TypeVar

import mujoco
import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.model.diff import Tolerances, diff_specs
from arm_kinematics_gate.model.extract import extract_spec
from arm_kinematics_gate.model.types import FrameKind
from arm_kinematics_gate.readers.chain import Reading
from arm_kinematics_gate.readers.measure import ReaderReport, measure
from arm_kinematics_gate.readers.reference import MujocoReference

# A rewrite may move no compiled value by more than round-off (the suite's FK tolerance).
EQUIVALENT = Tolerances(translation=FK_POSITION_M, rotation=FK_ROTATION_RAD, range=FK_POSITION_M)
_QUAT = mujoco.mjtOrientation.mjORIENTATION_QUAT
_HINGE = mujoco.mjtJoint.mjJNT_HINGE
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE
FRAME_RULE = (
    "MJCF places a <frame>'s children in the enclosing body, offset by the frame's pos and "
    "orientation"
)
ZAXIS_RULE = "MJCF's zaxis is the minimal rotation that turns z onto it, to round-off"


class Fix(StrEnum):
    """The equivalent rewrite that puts an element in a form the reader reads right."""

    UNFRAME = "taken out of its <frame>, the frame's pose composed into its own"
    EXPLICIT_JOINT = "written with its own axis, range, limited, type and pos"
    UNIT_AXIS = "written with a unit axis"
    QUAT = "orientation written as quat"
    UNIT_AXISANGLE = "written with a unit axisangle axis"
    CLASS_REF = "its default class's ref set to 0 (every joint keeps its own)"
    # No edit: MuJoCo's writer writes every class in one <default>, and every rewrite is its text.
    ONE_DEFAULT = "written in the one top-level <default> MuJoCo's writer writes"
    FIRST_BODY = "moved to be the first <body> of <worldbody>"
    # Not a rewrite of the file: no MJCF form avoids it. MuJoCo's model is given the value
    # the reader reads (Limitation.value) for the comparison of the proof.
    AS_READ = "given to MuJoCo as the reader reads it (no form of the file avoids it)"


@dataclass(frozen=True)
class Limitation:
    """One element of the file a reader misreads, and how.

    Attributes:
        kind: ``body``, ``site`` or ``joint`` (or ``class`` for a default class).
        name: the element's name.
        rule: the MJCF rule the reader breaks.
        reads: what MuJoCo reads and what the reader reads instead.
        fix: the rewrite that puts the element in a form the reader reads right.
        value: for :attr:`Fix.AS_READ`, the body's quaternion (w, x, y, z) as the reader
            reads it.
        how: what the reader does instead of the rule, behind ``reads`` (the same for every
            element it misreads so: stated once for them all).
    """

    kind: str
    name: str
    rule: str
    reads: str
    fix: Fix
    value: tuple[float, ...] | None = None
    how: tuple[str, ...] = ()

    @property
    def element(self) -> str:
        """``joint 'j1'``."""
        return f"{self.kind} {self.name!r}"

    def __str__(self) -> str:
        return "; ".join((f"{self.element}: {self.rule}", *self.how, self.reads))

    @classmethod
    def moving_euler(
        cls, reader: str, spec: mujoco.MjSpec, kind: str, name: str, turn: float
    ) -> Limitation:
        """An ``euler`` the reader turns about the moving axes for every letter of ``eulerseq``.

        ``turn`` is how far the rotation it reads is from MuJoCo's [rad].
        """
        rule = (
            f"MJCF's eulerseq {eulerseq(spec)!r} turns about the moving axes for a lower-case "
            "letter and about the fixed axes for an upper-case one"
        )
        reads = f"it reads a rotation {turn:.6g} rad away from MuJoCo's"
        how = (f"{reader} turns about the moving axes for every letter",)
        return cls(kind, name, rule, reads, Fix.QUAT, how=how)


Detect = Callable[[Arm], list[Limitation]]
_R = TypeVar("_R", bound=Reading)
_K = TypeVar("_K")


@dataclass(frozen=True)
class Explanation:
    """A reader's disagreement explained by its known limitations, and the proof.

    Attributes:
        reader: the reader's name.
        limitations: the elements it misreads, and how.
        after: the reader on the rewritten file (the proof) compared with MuJoCo.
        rest: the residual limitation no rewrite removes, if one explains ``after``.
    """

    reader: str
    limitations: tuple[Limitation, ...]
    after: ReaderReport
    rest: str | None = None

    @property
    def fixes(self) -> frozenset[Fix]:
        """The rewrites the proof made."""
        return frozenset(f.fix for f in self.limitations)

    def text(self) -> str:
        """Each rule the reader breaks once, then every element it misreads so; the proof."""
        after, reader = self.after, self.reader
        fixes = "; ".join(
            ", ".join(f.element for f in same) + (" each " if len(same) > 1 else " ") + fix.value
            for fix, same in _grouped(self.limitations, lambda f: f.fix).items()
        )
        lines = [f"{reader} misreads {len(self.limitations)} element(s) of this valid MJCF:"]
        for rule, same in _grouped(self.limitations, lambda f: f.rule).items():
            if len(same) == 1:
                lines.append(f"    - {same[0]}")
                continue
            how = dict.fromkeys(h for f in same for h in f.how)
            lines.append(f"    - {'; '.join((rule, *how))}; so it misreads:")
            lines += [f"      - {f.element}: {f.reads}" for f in same]
        verdict = (
            f"agrees with MuJoCo on {after.samples} configurations (worst "
            f"{after.worst_position:.2g} m, {after.worst_rotation:.2g} rad)"
            if after.agrees
            else f"differs from MuJoCo only as follows: {self.rest}"
        )
        lines.append(
            f"  proof: the same arm rewritten so that {reader} reads these elements right "
            f"({fixes}; its chain equal to this one's to {EQUIVALENT.translation:g}) is read "
            f"by {reader}, which then {verdict}"
        )
        return "\n".join(lines)


def _grouped(
    limitations: Iterable[Limitation], key: Callable[[Limitation], _K]
) -> dict[_K, list[Limitation]]:
    """The limitations grouped by ``key``, groups and members in their first order."""
    out: dict[_K, list[Limitation]] = {}
    for item in limitations:
        out.setdefault(key(item), []).append(item)
    return out


def explain_by_rewriting(
    reader: str,
    arm: Arm,
    q: np.ndarray,
    detect: Detect,
    read: Callable[[Arm], _R],
    residual: Callable[[_R, ReaderReport], str | None] | None = None,
) -> Explanation | None:
    """The known limitations that explain a reader's disagreement with MuJoCo, proven; or None.

    Args:
        reader: the reader's name, for the text.
        arm: the arm as MuJoCo reads it.
        q: (N, n) joint values to compare the rewritten arm at [rad or m].
        detect: the reader's known limitations present in an arm's file.
        read: the reader's reading of an arm's file (raises KinematicsError if it cannot).
        residual: a limitation no rewrite removes (pinocchio's root body), judged on the
            rewritten arm's report: its explanation, or None.

    Returns:
        The explanation, or None when no known limitation is present or the rewrite does not
        make the reader agree (the disagreement is then unexplained).
    """
    found = detect(arm)
    if not found:
        return None
    # Rounds of "rewrite, read again, look again": a rewrite can expose elements the reader
    # could not reach before (ikpy stops at a body in a <frame>: each round unframes one of
    # nested frames). A round that does not end adds a limitation of another element, so one
    # round per element of the chain is enough.
    rounds = len(arm.spec.frames) + arm.spec.n_joints + 1
    with tempfile.TemporaryDirectory(prefix="kinematics-readers-") as folder:
        for _ in range(rounds):
            candidate = rewritten(arm, found, Path(folder))
            if candidate is None:
                return None
            seen = {(f.kind, f.name, f.fix) for f in found}
            final = detect(candidate)
            more = [f for f in final if (f.kind, f.name, f.fix) not in seen]
            if more:
                found = [*found, *more]
                continue
            try:
                reading = read(candidate)
            except KinematicsError:
                return None
            # Values the reader reads of the file it read last (the rewrites change them).
            reference = as_read(candidate, [f for f in final if f.fix is Fix.AS_READ])
            if reference is None:
                return None
            report = measure(reading, MujocoReference(reference), q)
            rest = None if report.agrees or residual is None else residual(reading, report)
            if not report.agrees and rest is None:
                return None
            return Explanation(reader, tuple(found), report, rest)
    return None


def authored_spec(mjcf: str | Path) -> mujoco.MjSpec:
    """The file's MjSpec, set to be saved as authored and at full precision.

    ``savecompiled="false"`` keeps the authored representation (frames, default classes, units,
    euler/xyaxes...) and writes every float as its shortest exact text; MuJoCo's default writes
    6 significant digits. Mesh and texture folders are made absolute, so a copy saved elsewhere
    still finds them.
    """
    path = Path(mjcf)
    spec = mujoco.MjSpec.from_file(str(path))
    spec.compiler.savecompiled = False
    spec.compiler.savecanonical = False
    for attr in ("meshdir", "texturedir"):
        folder = getattr(spec.compiler, attr)
        if folder and not Path(folder).is_absolute():
            setattr(spec.compiler, attr, str((path.parent / folder).resolve()))
    return spec


def element(spec: mujoco.MjSpec, kind: str, name: str) -> Any:
    """The body or site of that name in ``spec`` (MjsBody / MjsSite), or None."""
    return spec.site(name) if kind == FrameKind.SITE.value else spec.body(name)


def orientation(spec: mujoco.MjSpec, item: Any) -> np.ndarray:
    """(4,) unit quaternion of a body, site or frame as MuJoCo resolves it (any form)."""
    if item.alt.type == _QUAT:
        q = np.array(item.quat, dtype=float)
    else:
        c = spec.compiler
        q = np.array(mujoco.MjSpec.resolve_orientation(c.degree, c.eulerseq, item.alt))
    return q / np.linalg.norm(q)


def eulerseq(spec: mujoco.MjSpec) -> str:
    """The model's Euler sequence, e.g. ``xyz``."""
    seq = spec.compiler.eulerseq
    return "".join(seq[i] for i in range(len(seq)))


def moving_axes_euler(spec: mujoco.MjSpec, item: Any) -> np.ndarray:
    """(3, 3) rotation of an element's ``euler`` with every letter a turn about moving axes.

    What ikpy and pinocchio make of it: the product of the three elementary rotations in the
    written order, whatever the letters' case.
    """
    unit = math.pi / 180 if spec.compiler.degree else 1.0
    out = np.eye(3)
    for axis, angle in zip(eulerseq(spec).lower(), np.asarray(item.alt.euler) * unit, strict=True):
        q = np.zeros(4)
        mujoco.mju_axisAngle2Quat(q, np.eye(3)["xyz".index(axis)], float(angle))
        out = out @ quat_matrix(q)
    return out


def quat_matrix(q: Iterable[float]) -> np.ndarray:
    """(3, 3) rotation matrix of a (w, x, y, z) quaternion (MuJoCo's)."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(list(q), dtype=float))
    return mat.reshape(3, 3)


def rewritten(arm: Arm, found: Sequence[Limitation], folder: Path) -> Arm | None:
    """The arm's file with every limitation's element rewritten, saved in ``folder``.

    Returns:
        The rewritten arm, or None when the rewrite is not an equivalent MJCF (it does not
        compile, or its chain differs from the original's by more than round-off).
    """
    spec = authored_spec(arm.mjcf)
    for item in found:
        if item.fix is Fix.UNFRAME:
            _compose_frames(spec, element(spec, item.kind, item.name))
        elif item.fix is Fix.EXPLICIT_JOINT:
            _explicit_joint(spec, arm, item.name)
        elif item.fix is Fix.UNIT_AXIS:
            joint = spec.joint(item.name)
            joint.axis = np.asarray(joint.axis) / np.linalg.norm(joint.axis)
        elif item.fix is Fix.QUAT:
            target = element(spec, item.kind, item.name)
            target.quat = orientation(spec, target)
            target.alt.type = _QUAT
        elif item.fix is Fix.UNIT_AXISANGLE:
            alt = element(spec, item.kind, item.name).alt
            values = np.asarray(alt.axisangle, dtype=float)
            alt.axisangle = [*(values[:3] / np.linalg.norm(values[:3])), values[3]]
        elif item.fix is Fix.CLASS_REF:
            spec.find_default(item.name).joint.ref = 0.0
    text = spec.to_xml()
    unframe = [(f.kind, f.name) for f in found if f.fix is Fix.UNFRAME]
    first = [f.name for f in found if f.fix is Fix.FIRST_BODY]
    if unframe or first:
        text = _moved(text, unframe, first)
    path = folder / f"rewritten-{len(list(folder.iterdir()))}-{Path(arm.mjcf).name}"
    path.write_text(text, encoding="utf-8")
    try:
        candidate = Arm.load(path, f"{arm.spec.end_effector_kind}:{arm.spec.end_effector}")
    except KinematicsError:
        return None
    return None if diff_specs(arm.spec, candidate.spec, EQUIVALENT) else candidate


def as_read(arm: Arm, found: Sequence[Limitation]) -> Arm | None:
    """The arm with each body's rotation as the reader reads it (MuJoCo's model of it).

    Returns:
        The arm (compiled from its own file's MjSpec, not saved), or None when anything
        but those bodies' rotations changed.
    """
    if not found:
        return arm
    spec = authored_spec(arm.mjcf)
    for item in found:
        body = spec.body(item.name)
        body.quat = np.asarray(item.value, dtype=float)
        body.alt.type = _QUAT
    model = spec.compile()
    last = arm.spec.frames[-1]
    emulated = Arm(arm.mjcf, model, extract_spec(model, f"{last.kind.value}:{last.name}"))
    changed = {c.where for c in diff_specs(arm.spec, emulated.spec, EQUIVALENT)}
    return emulated if changed <= {f"body {f.name!r}" for f in found} else None


def _compose_frames(spec: mujoco.MjSpec, item: Any) -> None:
    """Give the element the pose it has in its enclosing body, frames composed (MjSpec)."""
    pos = np.asarray(item.pos, dtype=float)
    quat = orientation(spec, item)
    frame = item.frame
    while frame is not None:
        turn = orientation(spec, frame)
        pos = np.asarray(frame.pos, dtype=float) + quat_matrix(turn) @ pos
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, turn, quat)
        quat = out
        frame = frame.frame
    item.pos = pos
    item.quat = quat
    item.alt.type = _QUAT


def _moved(text: str, unframe: Sequence[tuple[str, str]], first: Sequence[str]) -> str:
    """MuJoCo's text with ``unframe`` moved out of their frames, ``first`` before other bodies."""
    root = ET.fromstring(text)
    parents = {child: parent for parent in root.iter() for child in parent}
    for tag, name in unframe:
        node = next(e for e in root.iter(tag) if e.get("name") == name)
        frame = outer = parents[node]
        while parents[outer].tag == "frame":
            outer = parents[outer]
        body = parents[outer]
        frame.remove(node)
        body.insert(list(body).index(outer), node)
        parents[node] = body
    for name in first:
        world = root.find("worldbody")
        assert world is not None  # MuJoCo's writer always writes one
        body = next(b for b in world.findall("body") if b.get("name") == name)
        world.remove(body)
        world.insert(next(i for i, e in enumerate(world) if e.tag == "body"), body)
    return ET.tostring(root, encoding="unicode")


def _explicit_joint(spec: mujoco.MjSpec, arm: Arm, name: str) -> None:
    """Make MuJoCo's writer write the joint's own axis, range, limited, type and pos.

    The writer leaves out what the joint's class gives it: a new child class of the joint's own
    holding other values makes it write them all (``limited="auto"``: what MuJoCo makes of it).
    """
    limited = (mujoco.mjtLimited.mjLIMITED_FALSE, mujoco.mjtLimited.mjLIMITED_TRUE)
    joint = spec.joint(name)
    if joint.limited == mujoco.mjtLimited.mjLIMITED_AUTO:
        joint.limited = limited[bool(arm.model.joint(name).limited[0])]
    count = 0
    while spec.find_default(cls_name := f"explicit{count}_{name}") is not None:
        count += 1
    cls = spec.add_default(cls_name, joint.classname)
    cls.joint.axis = -np.asarray(joint.axis, dtype=float)
    cls.joint.range = np.asarray(joint.range, dtype=float) + 1.0
    cls.joint.limited = limited[joint.limited != limited[1]]
    cls.joint.type = _SLIDE if joint.type == _HINGE else _HINGE
    cls.joint.pos = np.asarray(joint.pos, dtype=float) + 1.0
    joint.classname = cls
