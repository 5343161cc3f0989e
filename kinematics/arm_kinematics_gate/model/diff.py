"""Compare two kinematic specs and name every quantity that changed beyond a tolerance.

The gate's question is "did the kinematics change?", so the comparison is by meaning, not by
text: translations by distance, rotations by the angle between quaternions (``q`` and ``-q``
are the same frame), axes by the angle between them, ranges bound by bound. Frames are aligned
by name, so an inserted or removed body shows as such instead of shifting every later row.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arm_kinematics_gate.errors import ParameterError, SpecMismatchError
from arm_kinematics_gate.model.types import Frame, Joint, JointType, KinematicSpec
from arm_kinematics_gate.transforms import quat_angle, vector_angle


@dataclass(frozen=True)
class Tolerances:
    """Largest differences still counted as "unchanged".

    Defaults sit far above float round-off of a compiled model (1e-16) and far below any real
    edit (a 0.1 mm offset is 1e-4 m, a 0.1 degree rotation 1.7e-3 rad).

    Attributes:
        translation: body, site and joint-anchor positions [m].
        rotation: frame rotations and joint axis directions [rad].
        range: joint limits and references [rad or m].
    """

    translation: float = 1e-9
    rotation: float = 1e-9
    range: float = 1e-9

    def __post_init__(self) -> None:
        for name in ("translation", "rotation", "range"):
            value = getattr(self, name)
            if not value > 0:
                raise ParameterError(f"tolerance {name}", value, "must be > 0")


# The smallest kinematic edits the gate is proven to catch (tests/test_gate_metamorphic.py
# generates edits from these up on seven arms: each fails the gate, naming its element and
# quantity, while equivalent rewrites pass). With the default Tolerances (1e-9 m and rad):
# equivalent rewrites of an MJCF (another rotation form, degrees, a scaled axis) move compiled
# values by round-off only (9.2e-16 at most on seven arms), a millionth of the tolerance; MuJoCo's
# XML writer (savecompiled="true" by default) keeps 6 significant digits, so a value below 1 in
# magnitude (offsets, quaternion and axis components, most ranges) is saved to a step of 1e-6,
# the smallest edit such a file holds (a smaller one can be lost or made by saving again); and
# 1e-6 is 1000 times the tolerance, above it after any round-off. Edits between the tolerance
# and 1e-6 written at full precision are caught as well; one at or below it is no change.
EDIT_THRESHOLD_M = 1e-6
EDIT_THRESHOLD_RAD = 1e-6


@dataclass(frozen=True)
class Change:
    """One quantity that differs between the reviewed spec and the model.

    Attributes:
        where: the element, e.g. ``body 'link2'`` or ``joint 'j2' (body 'link2')``.
        quantity: what differs, e.g. ``translation``, ``axis``, ``range``.
        old: value in the reviewed spec (text).
        new: value in the model (text).
        size: size of the difference, or None for a structural change.
        tolerance: tolerance it was compared with, or None.
        unit: unit of ``size`` and ``tolerance``.
    """

    where: str
    quantity: str
    old: str
    new: str
    size: float | None = None
    tolerance: float | None = None
    unit: str = ""

    def __str__(self) -> str:
        text = f"{self.where} {self.quantity}: {self.old} -> {self.new}"
        if self.size is not None and self.tolerance is not None:
            text += (
                f" (differs by {self.size:.3g} {self.unit}, "
                f"tolerance {self.tolerance:g} {self.unit})"
            )
        return text


def diff_specs(
    reviewed: KinematicSpec, actual: KinematicSpec, tol: Tolerances | None = None
) -> tuple[Change, ...]:
    """Every kinematic difference between two specs.

    Args:
        reviewed: the committed, reviewed spec ("old").
        actual: the spec extracted from the MJCF now ("new").
        tol: tolerances; the defaults of :class:`Tolerances` when None.

    Returns:
        The changes, in chain order; empty when the kinematics agree.
    """
    if reviewed == actual:
        return ()  # the same chain, value for value (most commits of a history)
    tol = tol or Tolerances()
    changes: list[Change] = []
    if reviewed.model != actual.model:
        changes.append(Change("model", "name", repr(reviewed.model), repr(actual.model)))
    old_ee, new_ee = (f"{s.end_effector_kind} {s.end_effector!r}" for s in (reviewed, actual))
    if old_ee != new_ee:
        changes.append(Change("end effector", "name", old_ee, new_ee))
    old_names = [f.name for f in reviewed.frames]
    new_names = [f.name for f in actual.frames]
    matcher = difflib.SequenceMatcher(a=old_names, b=new_names, autojunk=False)
    for op, i1, i2, j1, j2 in matcher.get_opcodes():
        old_frames, new_frames = reviewed.frames[i1:i2], actual.frames[j1:j2]
        if op == "equal":
            for old, new in zip(old_frames, new_frames, strict=True):
                changes += _frame_changes(old, new, tol)
        else:
            changes.append(Change("chain", "frames", _names(old_frames), _names(new_frames)))
    return tuple(changes)


def check_same_arm(reviewed: KinematicSpec, actual: KinematicSpec, source: str | Path) -> None:
    """Refuse a reviewed spec that describes another arm than the MJCF, before any diff.

    A diff between two different arms would only list every frame; the user has passed the
    wrong file. "Another arm" means another MJCF model name, or no joint name in common.
    Edits of the same arm (even renaming some joints) are left to the diff.

    Raises:
        SpecMismatchError: naming both models and the spec file.
    """
    shared = set(reviewed.joint_names) & set(actual.joint_names)
    if reviewed.model != actual.model or not shared:
        raise SpecMismatchError(
            reviewed.model,
            actual.model,
            f"the spec {str(source)!r} is of another arm (its joints: "
            f"{', '.join(reviewed.joint_names)}; the MJCF's: {', '.join(actual.joint_names)})",
        )


def angle_unit_hint(reviewed: KinematicSpec, actual: KinematicSpec) -> str | None:
    """A hint when every hinge range changed by the degree/radian factor, else None.

    Losing ``<compiler angle="radian"/>`` makes MuJoCo read every angle as degrees; the diff
    then lists each range, and this names the likely cause.
    """
    pairs = [
        (old.range, new.range)
        for old, new in zip(reviewed.joints, actual.joints, strict=False)
        if old.type is JointType.HINGE and old.range and new.range and old.range != new.range
    ]
    if not pairs or len(pairs) != sum(j.type is JointType.HINGE for j in reviewed.joints):
        return None
    for factor, unit in ((np.pi / 180, "degrees"), (180 / np.pi, "radians")):
        # 1e-4 relative: MuJoCo's XML writer keeps 6 significant digits.
        if all(np.allclose(np.multiply(old, factor), new, rtol=1e-4) for old, new in pairs):
            return (
                f"hint: every hinge range changed by the factor {factor:.6g}: the MJCF's angles "
                f"are now read as {unit} (check <compiler angle=...>)"
            )
    return None


def format_diff(changes: Sequence[Change]) -> str:
    """The changes as text, one per line."""
    return "\n".join(f"- {c}" for c in changes)


def _frame_changes(old: Frame, new: Frame, tol: Tolerances) -> list[Change]:
    where = f"{old.kind} {old.name!r}"
    out: list[Change] = []
    if old.kind != new.kind:
        out.append(Change(where, "kind", str(old.kind), str(new.kind)))
    out += _vector(where, "translation", old.translation, new.translation, tol.translation)
    angle = float(quat_angle(old.rotation, new.rotation))
    rotation = "rotation (quaternion w x y z)"
    out += _sized(
        where, rotation, _fmt(old.rotation), _fmt(new.rotation), angle, tol.rotation, "rad"
    )
    old_joints = {j.name: j for j in old.joints}
    new_joints = {j.name: j for j in new.joints}
    if list(old_joints) != list(new_joints):
        out.append(Change(where, "joints", _names(old.joints), _names(new.joints)))
    for name in (n for n in old_joints if n in new_joints):
        out += _joint_changes(f"joint {name!r} ({where})", old_joints[name], new_joints[name], tol)
    return out


def _joint_changes(where: str, old: Joint, new: Joint, tol: Tolerances) -> list[Change]:
    out: list[Change] = []
    if old.type != new.type:
        out.append(Change(where, "type", str(old.type), str(new.type)))
    angle = float(vector_angle(old.axis, new.axis))
    out += _sized(where, "axis", _fmt(old.axis), _fmt(new.axis), angle, tol.rotation, "rad")
    out += _vector(where, "anchor", old.anchor, new.anchor, tol.translation)
    unit = "rad" if old.type is JointType.HINGE else "m"
    old_range, new_range = _fmt_range(old.range), _fmt_range(new.range)
    if (old.range is None) != (new.range is None):
        out.append(Change(where, "range", old_range, new_range))
    elif old.range is not None and new.range is not None:
        size = float(np.max(np.abs(np.subtract(old.range, new.range))))
        out += _sized(where, "range", old_range, new_range, size, tol.range, unit)
    size = abs(old.reference - new.reference)
    old_ref, new_ref = f"{old.reference:.10g}", f"{new.reference:.10g}"
    return out + _sized(where, "reference", old_ref, new_ref, size, tol.range, unit)


def _sized(
    where: str, quantity: str, old: str, new: str, size: float, tolerance: float, unit: str
) -> list[Change]:
    """The change of that size, if it is beyond the tolerance."""
    return [Change(where, quantity, old, new, size, tolerance, unit)] if size > tolerance else []


def _vector(
    where: str, quantity: str, old: Sequence[float], new: Sequence[float], tolerance: float
) -> list[Change]:
    size = float(np.linalg.norm(np.subtract(old, new)))
    if size <= tolerance:
        return []
    return [Change(where, quantity, _fmt(old), _fmt(new), size, tolerance, "m")]


def _fmt(values: Sequence[float]) -> str:
    return "[" + ", ".join(f"{v:.10g}" for v in values) + "]"


def _fmt_range(limits: tuple[float, float] | None) -> str:
    return "unlimited" if limits is None else _fmt(limits)


def _names(items: Sequence[Frame] | Sequence[Joint]) -> str:
    return ", ".join(repr(item.name) for item in items) or "(none)"
