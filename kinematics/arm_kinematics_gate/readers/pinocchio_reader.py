"""pinocchio's MJCF and URDF readers as oracles (the optional extra ``[readers]``: ``pin``).

pinocchio (``buildModelFromMJCF`` / ``buildModelFromUrdf``) is the control community's
rigid-body library; its parsers are independent of MuJoCo's compiler and of ikpy. Joints are
matched by name; a joint's axis is its motion subspace (its column of its local Jacobian), its
anchor the joint frame's origin; body, site and link frames are pinocchio's of those names.

Known gaps this oracle exposes (pinocchio 4.1; found by :func:`pinocchio_limitations`, where a
class is declared and which body comes first from the file's element structure, never a value
of it, and proven by :mod:`arm_kinematics_gate.readers.limits`):

- a jointless body directly under ``<worldbody>`` is placed at the origin, its ``pos`` and
  ``quat`` dropped: an arm whose root body is offset or turned (Menagerie's UR5e:
  ``quat="0 0 0 -1"``) is read shifted or turned as a whole;
- the children of a ``<frame>`` are dropped (the parse then fails, or lacks those bodies);
- every ``eulerseq`` letter turns about the moving axes (MJCF: upper case, the fixed axes);
- an ``axisangle`` axis is used as written, not normalised: the matrix is no rotation;
- a ``zaxis`` near -z loses precision: its matrix is no rotation (det 0.99999 for an axis
  7.3e-6 rad from -z);
- a joint's range is shifted by its default class's ``ref`` (MJCF: a range bounds qpos itself),
  converted from degrees by the class's joint type, not the joint's;
- only the first top-level ``<default>`` is read: a class of another (onshape-to-robot writes
  two) fails the parse where it is used (``IndexError: unordered_map::at``);
- only the first ``<body>`` of ``<worldbody>`` is read: an arm after another body (a table, the
  other arm of a bimanual scene) is not in the model.
"""

from __future__ import annotations

import importlib
import importlib.util
import xml.etree.ElementTree as ET
from types import ModuleType
from typing import Any

import mujoco
import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import ReaderMismatchError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.model.types import FrameKind, JointType
from arm_kinematics_gate.readers.chain import Declared, Poses, ReaderName, Tolerance
from arm_kinematics_gate.readers.limits import (
    FRAME_RULE,
    ZAXIS_RULE,
    Explanation,
    Fix,
    Limitation,
    authored_spec,
    element,
    eulerseq,
    explain_by_rewriting,
    moving_axes_euler,
    orientation,
    quat_matrix,
)
from arm_kinematics_gate.readers.measure import ReaderReport
from arm_kinematics_gate.readers.urdf import declared, match_joints, twin_tolerance, urdf_path
from arm_kinematics_gate.transforms import rotation_angle

MISSING = (
    "pinocchio is not installed: install the optional readers with "
    "pip install 'arm-kinematics-gate[readers]'"
)
MJCF_TOLERANCE = Tolerance(
    position=FK_POSITION_M,
    rotation=FK_ROTATION_RAD,
    range=1e-12,
    reason="pinocchio reads the same numbers from the same file as MuJoCo; what remains is "
    "the round-off of composing rigid transforms (arm_kinematics_gate.fk.tolerance: <= 6e-14 on "
    "these arms); ranges are the same decimal text parsed twice",
)
# A zaxis with 1 + cos(angle to z) below this: pinocchio's conversion loses precision as
# eps / (1 + cos), beyond 1e-12 (the ARX L5's link3 written as a zaxis: 2.7e-11, 1e-5 off).
_ZAXIS_HALF_TURN = 1e-4
# An axis length this close to 1 is round-off of a unit axis, not a length written.
_UNIT_ROUND_OFF = 4 * float(np.finfo(float).eps)
# pinocchio writes "no limit" as the largest double.
_UNLIMITED = 1e300


def pinocchio_available() -> bool:
    """Whether pinocchio can be imported (the ``pin`` package)."""
    try:
        return importlib.util.find_spec("pinocchio") is not None
    except (ImportError, ValueError):  # a module blocked with sys.modules[name] = None
        return False


def _pinocchio() -> ModuleType:
    """pinocchio, imported when first used (it is an optional extra)."""
    return importlib.import_module("pinocchio")


class PinocchioReading:
    """An arm as one of pinocchio's parsers reads it, matched to MuJoCo's chain by joint name.

    Its attributes are those of :class:`~arm_kinematics_gate.readers.chain.Reading`, and
    ``model``, pinocchio's model.

    Args:
        arm: the MuJoCo arm whose joints are matched; its MJCF is read by
            ``pinocchio.buildModelFromMJCF``, frames compared by name.
        source: the MJCF's name in reports (default: its path).
        twin: the URDF twin to read instead, by ``pinocchio.buildModelFromUrdf`` (the tip is
            the twin's tip link).

    Raises:
        UrdfError, ReaderMismatchError: pinocchio cannot read the file, it has no chain to the
            tip, or a joint is missing from the model or of another type.
    """

    def __init__(self, arm: Arm, source: str | None = None, twin: UrdfTwin | None = None) -> None:
        self.arm = arm
        self.joint_names = arm.spec.joint_names
        self.tip_frame = arm.spec.end_effector
        if twin is None:
            pin = _pinocchio()
            self.reader = ReaderName.PINOCCHIO_MJCF
            self.source = str(arm.mjcf) if source is None else source
            self.model = build_from_mjcf(arm)
            self.reader_joint_names = self.joint_names
            self.tip_name = self.tip_frame
            self.declared = Declared()
            self.tolerance = MJCF_TOLERANCE
            kinds = {FrameKind.BODY: pin.FrameType.BODY, FrameKind.SITE: pin.FrameType.OP_FRAME}
            self._frame_ids = {
                f.name: self.model.getFrameId(f.name, kinds[f.kind])
                for f in arm.spec.frames
                if self.model.existFrame(f.name, kinds[f.kind])
            }
            if self.tip_frame not in self._frame_ids:
                problem = f"no frame for the end effector {self.tip_frame!r}"
                frames = [f.name for f in self.model.frames]
                raise ReaderMismatchError(self.reader, arm.mjcf, problem, frames)
            self._tip_id = self._frame_ids[self.tip_frame]
        else:
            self.reader = ReaderName.PINOCCHIO_URDF
            self.source = str(twin.urdf)
            chain = urdf_path(twin.urdf, twin.tip)
            self.reader_joint_names = match_joints(arm, twin, chain, self.reader)
            pin = _pinocchio()  # after the twin's checks, which need no pinocchio
            self.model = pin.buildModelFromUrdf(str(twin.urdf))
            self.tip_name = twin.tip
            self.declared = declared(twin)
            self.tolerance = twin_tolerance(twin)
            self._frame_ids = {}
            self._tip_id = self.model.getFrameId(twin.tip, pin.FrameType.BODY)
        self.frame_names = tuple(self._frame_ids)
        self.data = self.model.createData()
        self._match_joints(pin)

    def _match_joints(self, pin: ModuleType) -> None:
        """Each arm joint's pinocchio joint, its local unit axis (motion subspace) and range."""
        model, reader, source = self.model, self.reader, self.source
        valid = [str(n) for n in model.names][1:]
        neutral = pin.neutral(model)
        self._joints: list[tuple[int, int, int]] = []
        axes, lower, upper = [], [], []
        for joint, name in zip(self.arm.spec.joints, self.reader_joint_names, strict=True):
            jid = model.getJointId(name)
            if jid >= model.njoints:
                raise ReaderMismatchError(reader, source, f"no joint {name!r}", valid)
            jm = model.joints[jid]
            local = pin.computeJointJacobian(model, self.data, neutral, jid)[:, jm.idx_v]
            part = local[3:] if joint.type is JointType.HINGE else local[:3]
            if jm.nv != 1 or np.linalg.norm(part) < 0.5:
                problem = f"joint {name!r} is not a {joint.type.value} joint"
                raise ReaderMismatchError(reader, source, problem, valid)
            axes.append(part / np.linalg.norm(part))
            self._joints.append((jid, int(jm.idx_q), int(jm.nq)))
            # A two-coordinate revolute joint (cos, sin) is pinocchio's unbounded joint.
            lo = model.lowerPositionLimit[jm.idx_q] if jm.nq == 1 else -np.inf
            hi = model.upperPositionLimit[jm.idx_q] if jm.nq == 1 else np.inf
            lower.append(-np.inf if lo <= -_UNLIMITED else float(lo))
            upper.append(np.inf if hi >= _UNLIMITED else float(hi))
        self._local_axes = np.array(axes)
        self.lower = np.array(lower)
        self.upper = np.array(upper)

    @classmethod
    def from_mjcf(cls, arm: Arm, source: str | None = None) -> PinocchioReading:
        """The arm's MJCF as pinocchio reads it (``source``: its name in reports)."""
        return cls(arm, source)

    def root_note(self, report: ReaderReport) -> str | None:
        """Why pinocchio's MJCF reading is off as a whole: the root body's pose it dropped."""
        root, first, fit = self.arm.spec.frames[0], report.first, report.fit
        if self.reader is not ReaderName.PINOCCHIO_MJCF or root.joints or report.ranges:
            return None
        if first is None or first.where != f"body {root.name!r}" or fit is None or not fit.fits:
            return None
        return (
            f"pinocchio's buildModelFromMJCF places a jointless body directly under <worldbody> "
            f"at the origin, dropping its pos and quat; MuJoCo places body {root.name!r} at pos "
            f"{list(root.translation)} quat {list(root.rotation)}, so every frame after it is "
            "moved by that constant transform"
        )

    def raw_poses(self, q: np.ndarray) -> Poses:
        """pinocchio's poses at MuJoCo joint values q (N, n), in its universe frame."""
        pin = _pinocchio()
        batch = np.atleast_2d(q)
        out = Poses.empty(batch.shape, self._frame_ids)
        config = pin.neutral(self.model)
        for i, row in enumerate(batch):
            for (_, idx_q, nq), value in zip(self._joints, row, strict=True):
                config[idx_q : idx_q + nq] = (value,) if nq == 1 else (np.cos(value), np.sin(value))
            pin.forwardKinematics(self.model, self.data, config)
            pin.updateFramePlacements(self.model, self.data)
            for k, (jid, _, _) in enumerate(self._joints):
                placement = self.data.oMi[jid]
                out.axes[i, k] = placement.rotation @ self._local_axes[k]
                out.anchors[i, k] = placement.translation
            for name, fid in self._frame_ids.items():
                out.frames[name][i] = self.data.oMf[fid].homogeneous
            out.tip[i] = self.data.oMf[self._tip_id].homogeneous
        return out


def build_from_mjcf(arm: Arm) -> Any:
    """``pinocchio.buildModelFromMJCF`` of the arm's file.

    Raises:
        ReaderMismatchError: pinocchio's parser fails on it (with pinocchio's message).
    """
    try:
        return _pinocchio().buildModelFromMJCF(str(arm.mjcf))
    except (RuntimeError, ValueError) as exc:
        problem = f"pinocchio cannot build a model ({exc})"
    except IndexError as exc:  # a C++ std::out_of_range: a name its parser did not record
        problem = f"pinocchio cannot build a model (IndexError: {exc})"
    raise ReaderMismatchError(ReaderName.PINOCCHIO_MJCF, arm.mjcf, problem)


def explain_pinocchio(arm: Arm, q: np.ndarray) -> Explanation | None:
    """Why pinocchio misreads or cannot read the arm's MJCF, proven by a rewrite; else None."""
    return explain_by_rewriting(
        str(ReaderName.PINOCCHIO_MJCF),
        arm,
        q,
        pinocchio_limitations,
        PinocchioReading.from_mjcf,
        PinocchioReading.root_note,
    )


def pinocchio_limitations(arm: Arm) -> list[Limitation]:
    """The elements of the arm's file that pinocchio's MJCF parser reads otherwise, by known gaps.

    Found from MuJoCo's parse of the file (frames, orientation forms, classes) and, where
    pinocchio builds a model, from what it read (the bodies it has, its joint limits).
    """
    try:
        model = build_from_mjcf(arm)
        failure = None
    except ReaderMismatchError as exc:
        model, failure = None, exc.problem
    spec = authored_spec(arm.mjcf)
    out: list[Limitation] = []
    for frame in arm.spec.frames:
        kind = frame.kind.value
        item = element(spec, kind, frame.name)
        if item.frame is not None and (model is None or not model.existFrame(frame.name)):
            reads = (
                f"pinocchio's model has no {kind} {frame.name!r}"
                if failure is None
                else f"pinocchio's parse fails: {failure}"
            )
            out.append(Limitation(kind, frame.name, FRAME_RULE, reads, Fix.UNFRAME))
        out += _orientation_limitations(spec, kind, frame.name, item)
    root, first = arm.spec.frames[0].name, spec.worldbody.first_body()
    if first is not None and first.name != root and (model is None or not model.existFrame(root)):
        rule = "MJCF's <worldbody> holds any number of bodies, each the root of a tree"
        reads = (
            f"pinocchio reads only its first <body>, {first.name!r}, and its subtree: this "
            "arm is not in its model"
        )
        out.append(Limitation("body", root, rule, reads, Fix.FIRST_BODY))
    if failure is not None and "IndexError" in failure:  # an unknown class name
        out += _default_block_limitations(arm, failure)
    if model is not None:
        out += _class_ref_limitations(spec, arm, model)
    return out


def _default_block_limitations(arm: Arm, failure: str) -> list[Limitation]:
    """The classes of a second or later top-level ``<default>``, which pinocchio never reads."""
    try:
        blocks = ET.parse(arm.mjcf).getroot().findall("default")
    except (ET.ParseError, OSError):
        return []
    how = (
        "pinocchio reads the classes of the first top-level <default> only, and its parse "
        f"fails where another's is used ({failure})",
    )
    return [
        Limitation(
            "class",
            cls,
            "MJCF reads every top-level <default>: each one's classes are the model's",
            f"declared in top-level <default> {k} of {len(blocks)}",
            Fix.ONE_DEFAULT,
            how=how,
        )
        for k, block in enumerate(blocks[1:], start=2)
        for cls in (d.get("class") for d in block.iter("default"))
        if cls
    ]


def _orientation_limitations(spec: Any, kind: str, name: str, item: Any) -> list[Limitation]:
    """pinocchio's gaps in the element's written orientation (euler, zaxis, axisangle)."""
    alt = item.alt
    if alt.type == mujoco.mjtOrientation.mjORIENTATION_EULER and not eulerseq(spec).islower():
        turn = float(
            rotation_angle(moving_axes_euler(spec, item), quat_matrix(orientation(spec, item)))
        )
        if turn > MJCF_TOLERANCE.rotation:
            return [Limitation.moving_euler("pinocchio", spec, kind, name, turn)]
    if alt.type == mujoco.mjtOrientation.mjORIENTATION_ZAXIS:
        axis = np.asarray(alt.zaxis, dtype=float)
        gap = 1.0 + float(axis[2] / np.linalg.norm(axis))  # 1 + cos of the angle to z
        if gap < _ZAXIS_HALF_TURN:
            reads = (
                f"pinocchio's conversion of a zaxis this near -z (1 + cos = {gap:.3g}) loses "
                "precision: the matrix it builds is no rotation to 1e-12"
            )
            return [Limitation(kind, name, ZAXIS_RULE, reads, Fix.QUAT)]
    if alt.type == mujoco.mjtOrientation.mjORIENTATION_AXISANGLE:
        values = np.asarray(alt.axisangle, dtype=float)
        length = float(np.linalg.norm(values[:3]))
        half_turns = values[3] * (np.pi / 180 if spec.compiler.degree else 1.0) / (2 * np.pi)
        # Any length off unit beyond round-off: 3.4e-13 already turns a Panda body 1.2e-12 rad
        # in the world frame, past the tolerance (whether it matters, the proof decides).
        if abs(length - 1.0) > _UNIT_ROUND_OFF and abs(half_turns - round(half_turns)) > 1e-12:
            rule = "MJCF normalises an axisangle axis (its length means nothing)"
            reads = (
                f"pinocchio uses the axis as written, of length {length:.6g}, and builds a "
                "matrix that is no rotation"
            )
            return [Limitation(kind, name, rule, reads, Fix.UNIT_AXISANGLE)]
    return []


def _class_ref_limitations(spec: Any, arm: Arm, model: Any) -> list[Limitation]:
    """The default classes whose ref pinocchio subtracts from their joints' ranges."""
    out: dict[str, Limitation] = {}  # one per class, at its first joint
    for joint in arm.spec.joints:
        cls = spec.joint(joint.name).classname
        # In the model's angle unit for a hinge, as the range MuJoCo compiled from it.
        unit = np.pi / 180 if spec.compiler.degree and joint.type is JointType.HINGE else 1.0
        written = float(cls.joint.ref)
        if joint.range is None or written == 0 or not model.existJointName(joint.name):
            continue
        idx = model.joints[model.getJointId(joint.name)].idx_q
        read = (float(model.lowerPositionLimit[idx]), float(model.upperPositionLimit[idx]))
        lo, hi = joint.range
        # The ref in radians, or as written: pinocchio converts a class's ref from degrees by
        # the class's own joint type, so not at all when the class says slide and the joint
        # hinge (measured on the UR5e with its angles in degrees).
        refs = [
            r
            for r in (written * unit, written)
            if np.allclose(read, (lo - r, hi - r), rtol=0, atol=MJCF_TOLERANCE.range)
        ]
        if not refs or cls.name in out:
            continue
        kind = "slide" if cls.joint.type == mujoco.mjtJoint.mjJNT_SLIDE else "hinge"
        unconverted = f" (not converted from degrees: the class's joint type is {kind})"
        rule = (
            "MJCF bounds qpos itself by range, and ref (the joint's own overriding its "
            "class's) is only the qpos of the model's reference configuration"
        )
        reads = (
            f"pinocchio subtracts the class's ref {refs[0]:g}"
            f"{unconverted if refs[0] != written * unit else ''} from the range of joint "
            f"{joint.name!r}: MuJoCo {list(joint.range)}, pinocchio {list(read)}"
        )
        out[cls.name] = Limitation("class", cls.name, rule, reads, Fix.CLASS_REF)
    return list(out.values())
