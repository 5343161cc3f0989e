"""The spec diff compares by meaning: same frames agree, each real change is named once."""

from __future__ import annotations

import dataclasses
import math

import pytest

from arm_kinematics_gate.errors import ParameterError, SpecMismatchError
from arm_kinematics_gate.model.diff import Tolerances, check_same_arm, diff_specs, format_diff
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec


def chain(*frames: Frame) -> KinematicSpec:
    return KinematicSpec(model="m", end_effector=frames[-1].name, frames=frames)


HINGE = Joint("j1", JointType.HINGE, (0.0, 0.0, 1.0), range=(-1.0, 1.0))
BASE = Frame("base", FrameKind.BODY, (0.0, 0.0, 0.1), joints=(HINGE,))
TIP = Frame("tip", FrameKind.SITE, (0.2, 0.0, 0.0))
SPEC = chain(BASE, TIP)


def with_base(**changes: object) -> KinematicSpec:
    return chain(dataclasses.replace(BASE, **changes), TIP)  # type: ignore[arg-type]


def with_joint(**changes: object) -> KinematicSpec:
    return with_base(joints=(dataclasses.replace(HINGE, **changes),))  # type: ignore[arg-type]


def test_a_spec_has_no_diff_with_itself() -> None:
    """Identical specs give no change."""
    assert diff_specs(SPEC, SPEC) == ()


def test_negated_quaternion_is_the_same_rotation() -> None:
    """Q and -q describe one frame: no change."""
    s = math.sqrt(0.5)
    a, b = with_base(rotation=(s, s, 0.0, 0.0)), with_base(rotation=(-s, -s, 0.0, 0.0))
    assert diff_specs(a, b) == ()


def test_changes_below_tolerance_are_ignored_and_above_are_reported() -> None:
    """A 1e-10 m shift is round-off; 1e-8 m is a change, with old, new and the tolerance."""
    assert diff_specs(SPEC, with_base(translation=(0.0, 0.0, 0.1 + 1e-10))) == ()
    (change,) = diff_specs(SPEC, with_base(translation=(0.0, 0.0, 0.1 + 1e-8)))
    assert str(change) == (
        "body 'base' translation: [0, 0, 0.1] -> [0, 0, 0.10000001] "
        "(differs by 1e-08 m, tolerance 1e-09 m)"
    )


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        (
            with_joint(axis=(0.0, 0.0, -1.0)),
            "joint 'j1' (body 'base') axis: [0, 0, 1] -> [0, 0, -1]",
        ),
        (with_joint(range=None), "joint 'j1' (body 'base') range: [-1, 1] -> unlimited"),
        (with_joint(range=(-1.0, 1.5)), "range: [-1, 1] -> [-1, 1.5] (differs by 0.5 rad"),
        (with_joint(type=JointType.SLIDE), "joint 'j1' (body 'base') type: hinge -> slide"),
        (with_joint(anchor=(0.0, 0.01, 0.0)), "anchor: [0, 0, 0] -> [0, 0.01, 0]"),
        (with_joint(reference=0.2), "joint 'j1' (body 'base') reference: 0 -> 0.2"),
        (with_joint(name="k1"), "body 'base' joints: 'j1' -> 'k1'"),
        (with_base(rotation=(0.0, 0.0, 0.0, 1.0)), "body 'base' rotation (quaternion w x y z)"),
        (
            chain(BASE, Frame("mid", FrameKind.BODY, (0.0, 0.0, 0.0)), TIP),
            "chain frames: (none) -> 'mid'",
        ),
        (
            chain(BASE, dataclasses.replace(TIP, name="tcp")),
            "end effector name: site 'tip' -> site 'tcp'",
        ),
    ],
)
def test_each_kind_of_change_is_named(spec: KinematicSpec, expected: str) -> None:
    """Axis, range, type, anchor, reference, renames, rotations and inserted frames are named."""
    message = format_diff(diff_specs(SPEC, spec))
    assert expected in message, message


def test_inserted_frame_does_not_misalign_later_frames() -> None:
    """A body inserted mid-chain is one change; frames after it still compare equal."""
    inserted = chain(BASE, Frame("mid", FrameKind.BODY, (0.0, 0.0, 0.0)), TIP)
    assert len(diff_specs(SPEC, inserted)) == 1


def test_tolerances_must_be_positive() -> None:
    """A zero or negative tolerance is refused at construction with a typed error."""
    with pytest.raises(ParameterError, match=r"tolerance translation=0\.0 is invalid, must be > 0"):
        Tolerances(translation=0.0)


def test_spec_of_another_arm_is_refused_before_any_diff() -> None:
    """Another model name, or no joint name in common, is another arm: a typed error."""
    two_joints = with_base(joints=(HINGE, dataclasses.replace(HINGE, name="j2")))
    check_same_arm(SPEC, two_joints, "arm.toml")  # an edit of the same arm: left to the diff
    with pytest.raises(SpecMismatchError, match="'other' does not fit MuJoCo model 'm': the spec"):
        check_same_arm(dataclasses.replace(SPEC, model="other"), SPEC, "arm.toml")
    with pytest.raises(SpecMismatchError, match=r"'arm.toml' is of another arm \(its joints: j1;"):
        check_same_arm(SPEC, with_joint(name="k1"), "arm.toml")
