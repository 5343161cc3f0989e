"""Equivalent rewrites and kinematic edits of an MJCF arm, made through ``mujoco.MjSpec``.

The metamorphic self-tests of the gate (tests/test_gate_metamorphic.py) draw them with the
hypothesis strategies here. Each rewrite or edit changes the arm's ``MjSpec`` relative to
whatever form the model is written in: an orientation is read back through MuJoCo's own
``MjSpec.resolve_orientation`` (whatever its representation, angle unit and Euler sequence),
a range or reference is shifted in the model's own angle unit, a default class is derived from
the element's own class. No XML text is written or read here: MuJoCo's XML writer saves the
edited spec itself (``spec.to_xml()`` of a spec from
:func:`arm_kinematics_gate.readers.limits.authored_spec`), with ``<compiler savecompiled="false"
savecanonical="false">``, which keeps the authored representation (frames, default classes,
units, ``euler``/``xyaxes``/...) and writes every float as its shortest exact text, so the
file reloads into the same spec. (Its default, savecompiled="true", writes 6 significant
digits: it would itself move the CX4's ranges by 3e-6 rad.)

Thresholds of the generated kinematic edits: :data:`EDIT_MIN` (1e-6 m or rad), stated and
derived beside the gate's tolerances in :mod:`arm_kinematics_gate.model.diff`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from itertools import product
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from arm_kinematics_gate.checks.strategies import unit_vectors
from arm_kinematics_gate.model.diff import EDIT_THRESHOLD_M, EDIT_THRESHOLD_RAD
from arm_kinematics_gate.model.types import FrameKind, KinematicSpec
from arm_kinematics_gate.readers.limits import eulerseq
from arm_kinematics_gate.transforms import quat_angle

EDIT_MIN = max(EDIT_THRESHOLD_M, EDIT_THRESHOLD_RAD)
# Largest generated edit: a tenth of a metre or radian (any larger is no subtler).
EDIT_MAX = 0.1

_QUAT = mujoco.mjtOrientation.mjORIENTATION_QUAT
_AXISANGLE = mujoco.mjtOrientation.mjORIENTATION_AXISANGLE
_XYAXES = mujoco.mjtOrientation.mjORIENTATION_XYAXES
_ZAXIS = mujoco.mjtOrientation.mjORIENTATION_ZAXIS
_EULER = mujoco.mjtOrientation.mjORIENTATION_EULER
_HINGE = mujoco.mjtJoint.mjJNT_HINGE
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE
_BALL = mujoco.mjtJoint.mjJNT_BALL

Oriented = Any  # MjsBody, MjsSite or MjsFrame: each has pos, quat and alt (pybind11, untyped)


@dataclass(frozen=True)
class GateArm:
    """An arm whose gate is put to the test.

    Attributes:
        name: test id.
        mjcf: its MJCF file.
        end_effector: site or body name.
        reference: the spec extracted from the unedited file (exact, unrounded).
    """

    name: str
    mjcf: Path
    end_effector: str
    reference: KinematicSpec

    @property
    def tip(self) -> tuple[str, str]:
        """Kind and name of the end effector (the TCP site, or a body)."""
        last = self.reference.frames[-1]
        return (last.kind.value, last.name)

    @property
    def elements(self) -> tuple[tuple[str, str], ...]:
        """Kind and name of every frame on the chain (bodies, then the TCP)."""
        return tuple((f.kind.value, f.name) for f in self.reference.frames)

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the chain's joints."""
        return self.reference.joint_names


# --- reading and writing orientations, whatever their form ---------------------------------


def angle_unit(spec: mujoco.MjSpec) -> float:
    """Model angle units per radian: 180/pi under angle="degree", else 1."""
    return 180 / math.pi if spec.compiler.degree else 1.0


def element(spec: mujoco.MjSpec, kind: str, name: str) -> Oriented:
    """The body or site of that name."""
    found = spec.site(name) if kind == FrameKind.SITE.value else spec.body(name)
    if found is None:
        raise LookupError(f"no {kind} {name!r} in the spec")
    return found


def outermost(item: Oriented) -> Oriented:
    """The outermost ``<frame>`` around an element, or the element itself."""
    while item.frame is not None:
        item = item.frame
    return item


def rotation_of(spec: mujoco.MjSpec, item: Oriented) -> np.ndarray:
    """(4,) unit quaternion of an element's frame as MuJoCo resolves it (any representation)."""
    if item.alt.type == _QUAT:
        q = np.array(item.quat, dtype=float)
        return q / np.linalg.norm(q)
    return _resolved(spec, item.alt)


def _resolved(spec: mujoco.MjSpec, alt: Any) -> np.ndarray:
    """(4,) unit quaternion of a non-quat orientation, resolved by MuJoCo."""
    q = np.array(
        mujoco.MjSpec.resolve_orientation(spec.compiler.degree, spec.compiler.eulerseq, alt)
    )
    return q / np.linalg.norm(q)


def set_quat(item: Oriented, q: np.ndarray) -> None:
    """Write an element's orientation as ``quat``."""
    item.alt.type = _QUAT
    item.quat = np.asarray(q, dtype=float)


def axis_quat(axis: np.ndarray, angle: float) -> np.ndarray:
    """(4,) quaternion of a rotation by ``angle`` [rad] about a unit ``axis``."""
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * np.asarray(axis))])


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(4,) quaternion product a * b (MuJoCo's)."""
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, np.asarray(a, float), np.asarray(b, float))
    return out


def product_order(seq: str) -> str:
    """The axes of an MJCF Euler sequence in the order of their rotation matrices' product.

    MuJoCo post-multiplies a lower-case (moving) axis and pre-multiplies an upper-case (fixed)
    one, so ``xYz`` is ``R_y R_x R_z``, an intrinsic ``YXZ`` in scipy's terms.
    """
    order: list[str] = []
    for axis in seq:
        if axis.islower():
            order.append(axis)
        else:
            order.insert(0, axis.lower())
    return "".join(order)


# Every MJCF Euler sequence that determines a rotation (no two equal axes side by side in the
# product): 6 ** 3 strings less the degenerate ones.
EULER_SEQUENCES = tuple(
    seq
    for seq in ("".join(c) for c in product("xyzXYZ", repeat=3))
    if all(a != b for a, b in zip(product_order(seq), product_order(seq)[1:], strict=False))
)


def euler_angles(q: np.ndarray, seq: str) -> np.ndarray:
    """(3,) Euler angles [rad] of quaternion ``q`` in MJCF sequence ``seq``, in its order."""
    order = product_order(seq)
    with warnings.catch_warnings():
        # At gimbal lock scipy sets one angle to zero (its warning says so); the three angles
        # still give the rotation, which is all a rewrite needs.
        warnings.filterwarnings("ignore", "Gimbal lock detected", UserWarning)
        in_order = Rotation.from_quat(q, scalar_first=True).as_euler(order.upper())
    # Rotation k of the sequence is the one about the axis at its place in the product.
    places = _places(seq)
    return np.array([in_order[places[k]] for k in range(3)])


def _places(seq: str) -> list[int]:
    """For each rotation of ``seq``, its index in the product order."""
    slots: list[int] = []
    for k, axis in enumerate(seq):
        if axis.islower():
            slots.append(k)
        else:
            slots.insert(0, k)
    return [slots.index(k) for k in range(3)]


def zaxis_rotation(z: np.ndarray) -> np.ndarray:
    """(4,) quaternion MuJoCo makes of ``zaxis``: the shortest turn from +z to it."""
    out = np.zeros(4)
    mujoco.mju_quatZ2Vec(out, np.asarray(z, float))
    return out


FORMS = ("quat", "axisangle", "euler", "xyaxes", "zaxis")


@dataclass(frozen=True)
class FormDraws:
    """Free parameters of writing a rotation in another form (each keeps the rotation).

    Attributes:
        scale: positive length given to a quaternion, axis or frame axis (MuJoCo normalises).
        negate: write the quaternion, or the axis-angle pair, with the other sign.
        turns: whole turns added to an axis-angle angle.
        shear: part of x added to the xyaxes y axis (MuJoCo orthogonalises y against x).
    """

    scale: float
    negate: bool
    turns: int
    shear: float


def write_rotation(
    spec: mujoco.MjSpec, item: Oriented, q: np.ndarray, form: str, d: FormDraws
) -> None:
    """Write rotation ``q`` on ``item`` as ``form`` (``zaxis`` only where it is that rotation)."""
    unit = angle_unit(spec)
    sign = -1.0 if d.negate else 1.0
    matrix = Rotation.from_quat(q, scalar_first=True).as_matrix()
    if form == "zaxis" and quat_angle(zaxis_rotation(matrix[:, 2]), q) > 1e-12:
        form = "xyaxes"  # zaxis holds only the shortest turn from +z; this is another one
    if form == "quat":
        set_quat(item, sign * d.scale * q)
        return
    if form == "axisangle":
        vector = q[1:]
        norm = float(np.linalg.norm(vector))
        axis = vector / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
        angle = 2 * math.atan2(norm, q[0]) + 2 * math.pi * d.turns
        item.alt.type = _AXISANGLE
        item.alt.axisangle = [*(sign * d.scale * axis), sign * angle * unit]
    elif form == "euler":
        item.alt.type = _EULER
        item.alt.euler = euler_angles(q, eulerseq(spec)) * unit
    elif form == "xyaxes":
        x, y = matrix[:, 0], matrix[:, 1]
        item.alt.type = _XYAXES
        item.alt.xyaxes = [*(d.scale * x), *(y + d.shear * x)]
    else:
        item.alt.type = _ZAXIS
        item.alt.zaxis = d.scale * matrix[:, 2]


# --- equivalent rewrites ---------------------------------------------------------------------

Apply = Callable[[mujoco.MjSpec], None]


@dataclass(frozen=True)
class Step:
    """One generated rewrite or edit of an arm's MjSpec.

    Attributes:
        label: what it does, for hypothesis's report of a failing example.
        apply: makes the change on a spec.
    """

    label: str
    apply: Apply

    def __repr__(self) -> str:
        return self.label


def negate_quaternion(kind: str, name: str, factor: float) -> Step:
    """The element's rotation written as a quaternion times ``factor`` (-1: negated)."""

    def apply(spec: mujoco.MjSpec) -> None:
        item = element(spec, kind, name)
        set_quat(item, factor * rotation_of(spec, item))

    return Step(f"{kind} {name!r} quat * {factor:g}", apply)


def rewrite_rotation(kind: str, name: str, outer: bool, form: str, draws: FormDraws) -> Step:
    """The rotation of the element (or of its outermost frame) written as ``form``."""

    def apply(spec: mujoco.MjSpec) -> None:
        item = element(spec, kind, name)
        item = outermost(item) if outer else item
        write_rotation(spec, item, rotation_of(spec, item), form, draws)

    where = f"outer frame of {kind} {name!r}" if outer else f"{kind} {name!r}"
    return Step(f"{where} as {form} {draws}", apply)


def every_orientation(spec: mujoco.MjSpec) -> list[Any]:
    """Every alternative orientation (MjsOrientation) of the model.

    Bodies and their inertial frames, frames, geoms, sites and cameras: whatever an angle
    unit or Euler sequence applies to.
    """
    found: list[Any] = []
    for body in spec.bodies:
        found += [body.alt, body.ialt]
        for items in (body.frames, body.geoms, body.sites, body.cameras):
            found += [item.alt for item in items]
    return found


def euler_sequence(seq: str) -> Step:
    """``<compiler eulerseq>`` set to ``seq``; every ``euler`` in the model re-expressed in it."""

    def apply(spec: mujoco.MjSpec) -> None:
        written = [alt for alt in every_orientation(spec) if alt.type == _EULER]
        rotations = [_resolved(spec, alt) for alt in written]
        spec.compiler.eulerseq = seq
        for alt, q in zip(written, rotations, strict=True):
            alt.euler = euler_angles(q, seq) * angle_unit(spec)

    return Step(f"eulerseq {seq}", apply)


def scale_axis(joint: str, factor: float) -> Step:
    """The joint's axis given the length ``factor`` > 0 (MuJoCo normalises it).

    Relative to the unit axis, not to its current length, so repeated scalings stay within
    [1e-2, 1e2] (MuJoCo refuses an axis shorter than its minimum).
    """

    def apply(spec: mujoco.MjSpec) -> None:
        axis = np.asarray(spec.joint(joint).axis, dtype=float)
        spec.joint(joint).axis = factor * axis / np.linalg.norm(axis)

    return Step(f"joint {joint!r} axis of length {factor:g}", apply)


def _angular(joint_type: Any) -> bool:
    return joint_type in (_HINGE, _BALL)


def toggle_degrees() -> Step:
    """``<compiler angle>`` switched (radian <-> degree), every angle converted with it.

    Angles are joint ranges, references and spring references of hinge and ball joints (in
    elements and default classes), and ``euler`` and ``axisangle`` angles.
    """

    def apply(spec: mujoco.MjSpec) -> None:
        factor = math.pi / 180 if spec.compiler.degree else 180 / math.pi
        joints = [*spec.joints, *(d.joint for d in _defaults(spec))]
        for joint in joints:
            if _angular(joint.type):
                joint.range = np.asarray(joint.range) * factor
                joint.ref *= factor
                joint.springref *= factor
        for alt in every_orientation(spec):
            if alt.type == _EULER:
                alt.euler = np.asarray(alt.euler) * factor
            elif alt.type == _AXISANGLE:
                values = np.asarray(alt.axisangle, dtype=float)
                alt.axisangle = [*values[:3], values[3] * factor]
        spec.compiler.degree = not spec.compiler.degree

    return Step("angle unit switched", apply)


def _defaults(spec: mujoco.MjSpec) -> list[Any]:
    """Every default class some element uses (MjSpec lists classes only through them)."""
    found = {spec.default.name: spec.default}
    for item in [*spec.joints, *spec.geoms, *spec.sites, *spec.cameras]:
        found.setdefault(item.classname.name, item.classname)
    for body in spec.bodies:
        if body.childclass:
            found.setdefault(body.childclass, spec.find_default(body.childclass))
    return list(found.values())


def wrap_in_frame(kind: str, name: str) -> Step:
    """The element put inside a new ``<frame>`` at zero offset (inside any frame it had)."""

    def apply(spec: mujoco.MjSpec) -> None:
        item = element(spec, kind, name)
        frame = item.parent.add_frame(item.frame) if item.frame else item.parent.add_frame()
        item.set_frame(frame)

    return Step(f"zero frame around {kind} {name!r}", apply)


JOINT_DEFAULTS = ("axis", "pos", "range", "ref", "type", "limited")


def into_default(joint: str, attr: str) -> Step:
    """The joint's ``attr`` moved into a new default class (a child of the joint's own class)."""

    def apply(spec: mujoco.MjSpec) -> None:
        item = spec.joint(joint)
        name = next(n for k in range(1000) if spec.find_default(n := f"moved{k}_{joint}") is None)
        cls = spec.add_default(name, item.classname)
        setattr(cls.joint, attr, _copy(getattr(item, attr)))
        item.classname = cls

    return Step(f"joint {joint!r} {attr} into a default class", apply)


def out_of_default(joint: str, attr: str) -> Step:
    """The ``attr`` of the joint's class changed (to MuJoCo's built-in default, or away from it).

    Every element keeps its own value, so those that took it from the class now write it.
    """

    def apply(spec: mujoco.MjSpec) -> None:
        cls = spec.joint(joint).classname
        builtin = getattr(mujoco.MjSpec().default.joint, attr)
        current = getattr(cls.joint, attr)
        setattr(cls.joint, attr, _other_value(attr, current, builtin))

    return Step(f"class of joint {joint!r}: {attr} out of the default", apply)


def _copy(value: Any) -> Any:
    return np.array(value) if isinstance(value, np.ndarray) else value


def _other_value(attr: str, current: Any, builtin: Any) -> Any:
    """A value of ``attr`` unlike ``current``: the built-in default, or else another one."""
    if not np.array_equal(np.asarray(current), np.asarray(builtin)):
        return _copy(builtin)
    return {
        "axis": np.array([0.6, 0.0, 0.8]),
        "pos": np.array([0.01, 0.02, 0.03]),
        "range": np.array([-0.5, 0.5]),
        "ref": 0.25,
        "type": _SLIDE,
        "limited": mujoco.mjtLimited.mjLIMITED_FALSE,
    }[attr]


# --- kinematic edits -------------------------------------------------------------------------


@dataclass(frozen=True)
class Edit:
    """A kinematic edit and what the gate must say about it.

    Attributes:
        change: the edit.
        where: the element the gate must name (as :func:`arm_kinematics_gate.model.diff.diff_specs`
            does, e.g. ``joint 'j2' (body 'link2')``).
        quantity: the quantity it must name (``translation``, ``rotation``, ``axis``,
            ``anchor``, ``range``, ``reference``, ``type``).
        size: the size of the change the gate must measure [m or rad], or None when the
            change is structural (a type, a joint made limited or unlimited).
    """

    change: Step
    where: str
    quantity: str
    size: float | None

    def __repr__(self) -> str:
        return f"{self.change.label} (expect {self.where} {self.quantity})"


def perpendicular(axis: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to ``axis``, taken from ``direction`` (any other if parallel)."""
    a = axis / np.linalg.norm(axis)
    v = direction - (direction @ a) * a
    if np.linalg.norm(v) < 1e-6:
        v = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    return v / np.linalg.norm(v)


def _frame_where(kind: str, name: str) -> str:
    return f"{kind} {name!r}"


class EditKinds:
    """Edit builders for one arm: each takes the drawn element, size and direction."""

    def __init__(self, arm: GateArm) -> None:
        self.owner = {j.name: f for f in arm.reference.frames for j in f.joints}

    def _joint_where(self, joint: str) -> str:
        frame = self.owner[joint]
        return f"joint {joint!r} ({frame.kind.value} {frame.name!r})"

    def translation(self, kind: str, name: str, size: float, u: np.ndarray) -> Edit:
        """The element moved ``size`` [m] along unit ``u`` (in its parent's frame)."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = element(spec, kind, name)
            item.pos = np.asarray(item.pos) + size * u

        label = f"{kind} {name!r} moved {size:g} m"
        return Edit(Step(label, apply), _frame_where(kind, name), "translation", size)

    def rotation(self, kind: str, name: str, size: float, u: np.ndarray) -> Edit:
        """The element turned ``size`` [rad] about unit ``u`` (in its own frame)."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = element(spec, kind, name)
            set_quat(item, quat_mul(rotation_of(spec, item), axis_quat(u, size)))

        label = f"{kind} {name!r} turned {size:g} rad"
        return Edit(Step(label, apply), _frame_where(kind, name), "rotation", size)

    def frame_offset(self, kind: str, name: str, size: float, u: np.ndarray, turn: bool) -> Edit:
        """A new ``<frame>`` around the element, moved ``size`` [m] or turned ``size`` [rad]."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = element(spec, kind, name)
            frame = item.parent.add_frame(item.frame) if item.frame else item.parent.add_frame()
            if turn:
                set_quat(frame, axis_quat(u, size))
            else:
                frame.pos = size * u
            item.set_frame(frame)

        quantity = "rotation" if turn else "translation"
        label = f"frame {'turned' if turn else 'moved'} {size:g} around {kind} {name!r}"
        return Edit(Step(label, apply), _frame_where(kind, name), quantity, size)

    def axis(self, joint: str, size: float, u: np.ndarray) -> Edit:
        """The joint's axis turned ``size`` [rad] towards ``u`` (its length kept)."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            a = np.asarray(item.axis, dtype=float)
            turn = Rotation.from_rotvec(size * perpendicular(a, u)).as_matrix()
            item.axis = turn @ a

        label = f"joint {joint!r} axis turned {size:g} rad"
        return Edit(Step(label, apply), self._joint_where(joint), "axis", size)

    def anchor(self, joint: str, size: float, u: np.ndarray) -> Edit:
        """The joint's anchor moved ``size`` [m] along unit ``u``."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            item.pos = np.asarray(item.pos) + size * u

        label = f"joint {joint!r} anchor moved {size:g} m"
        return Edit(Step(label, apply), self._joint_where(joint), "anchor", size)

    def _unit(self, spec: mujoco.MjSpec, item: Any) -> float:
        return angle_unit(spec) if _angular(item.type) else 1.0

    def range_end(self, joint: str, size: float, upper: bool, outward: bool) -> Edit:
        """One end of the joint's range moved ``size`` [rad or m], out or (if wide) in."""
        limits = self._owner_joint(joint).range
        assert limits is not None
        # Inward only where the range is wide enough to stay a range.
        outward = outward or limits[1] - limits[0] <= 2 * size
        step = size if upper == outward else -size

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            values = np.asarray(item.range, dtype=float)
            values[int(upper)] += step * self._unit(spec, item)
            item.range = values

        label = f"joint {joint!r} {'upper' if upper else 'lower'} limit {step:+g}"
        return Edit(Step(label, apply), self._joint_where(joint), "range", size)

    def limited(self, joint: str) -> Edit:
        """A limited joint made unlimited; an unlimited one limited to +-1 rad or m."""
        limited = self._owner_joint(joint).range is not None

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            if limited:
                item.limited = mujoco.mjtLimited.mjLIMITED_FALSE
            else:
                item.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                item.range = np.array([-1.0, 1.0]) * self._unit(spec, item)

        label = f"joint {joint!r} made {'unlimited' if limited else 'limited'}"
        return Edit(Step(label, apply), self._joint_where(joint), "range", None)

    def reference(self, joint: str, size: float, sign: float) -> Edit:
        """The joint's ``ref`` moved ``size`` [rad or m] either way."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            item.ref += sign * size * self._unit(spec, item)

        label = f"joint {joint!r} ref {sign * size:+g}"
        return Edit(Step(label, apply), self._joint_where(joint), "reference", size)

    def joint_type(self, joint: str) -> Edit:
        """A hinge made a slide, a slide a hinge."""

        def apply(spec: mujoco.MjSpec) -> None:
            item = spec.joint(joint)
            item.type = _SLIDE if item.type == _HINGE else _HINGE

        label = f"joint {joint!r} type switched"
        return Edit(Step(label, apply), self._joint_where(joint), "type", None)

    def _owner_joint(self, joint: str) -> Any:
        return next(j for j in self.owner[joint].joints if j.name == joint)


# --- strategies ------------------------------------------------------------------------------

REWRITE_KINDS = (
    "quaternion negation",
    "rotation form",
    "euler sequence",
    "axis scaling",
    "degrees",
    "zero frame",
    "into default",
    "out of default",
)

EDIT_KINDS = (
    "translation",
    "rotation",
    "anchor",
    "axis",
    "range end",
    "limited",
    "reference",
    "joint type",
    "frame offset",
    "tcp",
)


def sizes() -> st.SearchStrategy[float]:
    """Edit sizes [m or rad]: log-uniform in [EDIT_MIN, EDIT_MAX], the threshold itself often."""
    lo, hi = math.log10(EDIT_MIN), math.log10(EDIT_MAX)
    return st.just(EDIT_MIN) | st.floats(lo, hi).map(
        lambda e: min(max(10.0**e, EDIT_MIN), EDIT_MAX)
    )


def form_draws() -> st.SearchStrategy[FormDraws]:
    """Free parameters of a rotation form (lengths from 1e-2 to 1e2)."""
    return st.builds(
        FormDraws,
        scale=st.floats(-2, 2).map(lambda e: 10.0**e),
        negate=st.booleans(),
        turns=st.integers(-1, 1),
        shear=st.floats(-2, 2),
    )


def rewrite(arm: GateArm, kind: str) -> st.SearchStrategy[Step]:
    """One equivalent rewrite of ``kind`` on ``arm`` (its element and parameters drawn)."""
    elements = st.sampled_from(arm.elements)
    joints = st.sampled_from(arm.joints)
    if kind == "quaternion negation":
        factors = (
            st.just(-1.0)
            | st.floats(-2, 2).map(lambda e: 10.0**e)
            | st.floats(-2, 2).map(lambda e: -(10.0**e))
        )
        return st.builds(lambda e, f: negate_quaternion(*e, f), elements, factors)
    if kind == "rotation form":
        return st.builds(
            lambda e, outer, form, d: rewrite_rotation(*e, outer, form, d),
            elements,
            st.booleans(),
            st.sampled_from(FORMS),
            form_draws(),
        )
    if kind == "euler sequence":
        # Euler angles first (on a few elements), so the sequence has some to re-express.
        return st.builds(
            lambda e, d, seq: _then(rewrite_rotation(*e, False, "euler", d), euler_sequence(seq)),
            elements,
            form_draws(),
            st.sampled_from(EULER_SEQUENCES),
        )
    if kind == "axis scaling":
        return st.builds(scale_axis, joints, st.floats(-2, 2).map(lambda e: 10.0**e))
    if kind == "degrees":
        return st.just(toggle_degrees())
    if kind == "zero frame":
        return st.builds(lambda e: wrap_in_frame(*e), elements)
    if kind == "into default":
        return st.builds(into_default, joints, st.sampled_from(JOINT_DEFAULTS))
    if kind == "out of default":
        return st.builds(out_of_default, joints, st.sampled_from(JOINT_DEFAULTS))
    raise ValueError(f"unknown rewrite kind {kind!r}; valid: {', '.join(REWRITE_KINDS)}")


def _then(first: Step, second: Step) -> Step:
    def apply(spec: mujoco.MjSpec) -> None:
        first.apply(spec)
        second.apply(spec)

    return Step(f"{first.label}; {second.label}", apply)


def rewrites(
    arm: GateArm, *, min_size: int = 1, max_size: int = 5
) -> st.SearchStrategy[list[Step]]:
    """Several equivalent rewrites of any kinds, applied in order."""
    any_kind = st.sampled_from(REWRITE_KINDS).flatmap(lambda kind: rewrite(arm, kind))
    return st.lists(any_kind, min_size=min_size, max_size=max_size)


def edit(arm: GateArm, kind: str) -> st.SearchStrategy[Edit]:
    """One kinematic edit of ``kind`` on ``arm``, at least :data:`EDIT_MIN` in size."""
    kinds = EditKinds(arm)
    elements = st.sampled_from(arm.elements)
    joints = st.sampled_from(arm.joints)
    directions = unit_vectors()
    if kind == "translation":
        return st.builds(lambda e, s, u: kinds.translation(*e, s, u), elements, sizes(), directions)
    if kind == "rotation":
        return st.builds(lambda e, s, u: kinds.rotation(*e, s, u), elements, sizes(), directions)
    if kind == "tcp":
        tip = arm.tip
        return st.builds(
            lambda turn, s, u: (kinds.rotation if turn else kinds.translation)(*tip, s, u),
            st.booleans(),
            sizes(),
            directions,
        )
    if kind == "frame offset":
        return st.builds(
            lambda e, s, u, turn: kinds.frame_offset(*e, s, u, turn),
            elements,
            sizes(),
            directions,
            st.booleans(),
        )
    if kind == "anchor":
        return st.builds(kinds.anchor, joints, sizes(), directions)
    if kind == "axis":
        return st.builds(kinds.axis, joints, sizes(), directions)
    if kind == "range end":
        limited = [j.name for j in arm.reference.joints if j.range is not None]
        return st.builds(
            kinds.range_end, st.sampled_from(limited), sizes(), st.booleans(), st.booleans()
        )
    if kind == "limited":
        return st.builds(kinds.limited, joints)
    if kind == "reference":
        return st.builds(kinds.reference, joints, sizes(), st.sampled_from([-1.0, 1.0]))
    if kind == "joint type":
        return st.builds(kinds.joint_type, joints)
    raise ValueError(f"unknown edit kind {kind!r}; valid: {', '.join(EDIT_KINDS)}")
