"""The gate's verdict on an MJCF as text: what changed since the reviewed spec, and its effect.

One text for the shipped spec-gate check (a pytest failure) and ``kinematics spec --check``
(printed, exit 1): every change (reviewed -> MJCF) by
:func:`~arm_kinematics_gate.model.diff.diff_specs`, the angle-unit hint where it applies, how far
the change moves the TCP (:func:`~arm_kinematics_gate.model.effect.tcp_effect`), how to accept
an intended change, and how to see the change across git revisions (``kinematics diff --rev``,
``kinematics log``).
"""

from __future__ import annotations

from pathlib import Path

from arm_kinematics_gate.model.diff import Tolerances, angle_unit_hint, diff_specs, format_diff
from arm_kinematics_gate.model.effect import tcp_effect
from arm_kinematics_gate.model.types import KinematicSpec


def mismatch_report(
    reviewed: KinematicSpec,
    actual: KinematicSpec,
    *,
    spec_path: str | Path,
    mjcf: str | Path,
    tol: Tolerances | None = None,
) -> str | None:
    """The gate's verdict: None when the MJCF has the reviewed kinematics, else the text.

    Args:
        reviewed: the reviewed spec.
        actual: the spec extracted from the MJCF now.
        spec_path: the reviewed spec file, named in the text.
        mjcf: the MJCF file, named in the text.
        tol: tolerances; the defaults of :class:`~arm_kinematics_gate.model.diff.Tolerances`
            when None.
    """
    changes = diff_specs(reviewed, actual, tol)
    if not changes:
        return None
    hint = angle_unit_hint(reviewed, actual)
    return (
        f"{mjcf} no longer matches the reviewed spec {spec_path} "
        f"({len(changes)} change(s), reviewed -> MJCF):\n{format_diff(changes)}\n"
        + (f"{hint}\n" if hint else "")
        + f"{tcp_effect(reviewed, actual)}\n"
        + f"If the change is intended, regenerate the spec with\n"
        f"  kinematics init {mjcf} --ee {actual.end_effector} --force\n"
        f"and commit it after reviewing `git diff {spec_path}`.\n"
        "To see the change across git revisions (REV: HEAD for uncommitted edits, or the "
        "branch's base):\n"
        f"  kinematics diff --rev REV {spec_path}\n"
        f"  kinematics log {spec_path}    (the commits that changed the kinematics)"
    )
