"""The pull-request comment of `kinematics diff`: its table cells, ranges and review lines."""

from __future__ import annotations

import dataclasses

from arm_kinematics_gate.model.arm_diff import Side, compare_arm
from arm_kinematics_gate.model.diff_report import diff_markdown
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec

HINGE = Joint("j|1", JointType.HINGE, (0.0, 0.0, 1.0), range=(-1.0, 1.0))
BASE = Frame("base", FrameKind.BODY, (0.0, 0.0, 0.1), joints=(HINGE,))
OLD = KinematicSpec("m", "tip", (BASE, Frame("tip", FrameKind.SITE, (0.2, 0.0, 0.0))))


def test_markdown_lists_the_ranges_that_moved_and_keeps_a_bar_inside_its_cell() -> None:
    """A grown range: its table row (the joint's `|` escaped), and a line under the effect."""
    grown = dataclasses.replace(BASE, joints=(dataclasses.replace(HINGE, range=(-1.0, 1.5)),))
    new = dataclasses.replace(OLD, frames=(grown, OLD.frames[1]))
    reviewed = Side("b.xml", new, new, "b.kinematics.toml")
    lines = diff_markdown([compare_arm("arm", Side("a.xml", OLD), reviewed)], "a -> b").splitlines()
    assert "| joint 'j\\|1' (body 'base') | range | [-1, 1] -> [-1, 1.5] | 0.5 rad |" in lines
    assert lines[lines.index("Ranges that moved:") + 1].startswith("- joint 'j|1' range grew:")
    assert lines[-1] == (
        "**Reviewed**: `b.kinematics.toml` was regenerated with the change (the gate passes)."
    )
