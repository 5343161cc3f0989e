"""The gate's verdict on an MJCF as text: what changed since the reviewed spec, and its effect.

One text for the shipped spec-gate check (a pytest failure) and ``kinematics spec --check``
(printed, exit 1): the arm's change, reviewed -> MJCF
(:func:`~arm_kinematics_gate.model.arm_diff.compare_arm`: every change, the angle-unit hint, the
TCP effect), how to accept an intended change, and how to see the change across git revisions
(``kinematics diff --rev``, ``kinematics log``).
"""

from __future__ import annotations

from pathlib import Path

from arm_kinematics_gate.model.arm_diff import Side, compare_arm
from arm_kinematics_gate.model.types import KinematicSpec


def mismatch_report(
    reviewed: KinematicSpec, actual: KinematicSpec, *, spec_path: str | Path, mjcf: str | Path
) -> str | None:
    """The gate's verdict: None when the MJCF has the reviewed kinematics, else the text.

    Args:
        reviewed: the reviewed spec.
        actual: the spec extracted from the MJCF now.
        spec_path: the reviewed spec file, named in the text.
        mjcf: the MJCF file, named in the text.
    """
    diff = compare_arm("", Side(str(spec_path), reviewed), Side(str(mjcf), actual))
    if not diff.changes:
        return None
    return (
        f"{mjcf} no longer matches the reviewed spec {spec_path} "
        f"({len(diff.changes)} change(s), reviewed -> MJCF):\n{diff.details()}"
        f"If the change is intended, regenerate the spec with\n"
        f"  kinematics init {mjcf} --ee {actual.end_effector} --force\n"
        f"and commit it after reviewing `git diff {spec_path}`.\n"
        "To see the change across git revisions (REV: HEAD for uncommitted edits, or the "
        "branch's base):\n"
        f"  kinematics diff --rev REV {spec_path}\n"
        f"  kinematics log {spec_path}    (the commits that changed the kinematics)"
    )
