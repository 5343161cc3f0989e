"""One arm's kinematic change between two revisions of its files, and whether it was reviewed.

:func:`compare_arm` puts together what ``kinematics diff`` and ``kinematics log`` say of an
arm: every change (:func:`~arm_kinematics_gate.model.diff.diff_specs`), its TCP effect
(:func:`~arm_kinematics_gate.model.effect.tcp_effect`), the angle-unit hint, and, for an arm
gated by a reviewed spec, whether the spec was regenerated along with the change (an intended,
reviewed change) or the gate now fails. An arm present on one side only is added or removed.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

from arm_kinematics_gate.model.diff import Change, angle_unit_hint, diff_specs, format_diff
from arm_kinematics_gate.model.effect import TcpEffect, tcp_effect
from arm_kinematics_gate.model.types import KinematicSpec

Presence = Literal["kept", "added", "removed"]


@dataclass(frozen=True)
class Review:
    """What the reviewed spec says of a change of the MJCF's kinematics.

    Attributes:
        spec: the reviewed spec file, as text names it.
        regenerated: the spec's kinematics changed between the two revisions too.
        gate_passes: the MJCF after has the kinematics of the spec after.
    """

    spec: str
    regenerated: bool
    gate_passes: bool

    @property
    def verdict(self) -> str:
        """``reviewed`` when the gate passes after the change, else ``not reviewed``."""
        return "reviewed" if self.gate_passes else "not reviewed"

    @property
    def detail(self) -> str:
        """What became of the spec, after its name."""
        return {
            (True, True): "was regenerated with the change (the gate passes)",
            (True, False): "has these kinematics already (the gate passes)",
            (False, True): "was regenerated but does not match the MJCF (the gate fails)",
            (False, False): "was not regenerated with the change (the gate fails)",
        }[self.gate_passes, self.regenerated]

    def __str__(self) -> str:
        return f"{self.verdict}: {self.spec} {self.detail}"


@dataclass(frozen=True)
class ArmDiff:
    """What changed in one arm's kinematics between two revisions.

    Attributes:
        name: the arm's short name.
        old: the arm's MJCF (or spec) before, as text names it; "" when the arm was absent.
        new: after; "" when the arm is gone.
        changes: every kinematic change, old -> new (none for an added or removed arm).
        effect: the changes' TCP effect, None without changes.
        hint: the angle-unit hint, when every hinge range changed by the degree factor.
        review: what the arm's reviewed spec says of it, None for an arm without one.
        kinematics: (before, after) when something kinematic changed on a kept arm, for a
            plot of the TCP effect; else None.
        plot: where ``diff --plot`` wrote the plot of the TCP effect, else None.
    """

    name: str
    old: str
    new: str
    changes: tuple[Change, ...] = ()
    effect: TcpEffect | None = None
    hint: str | None = None
    review: Review | None = None
    kinematics: tuple[KinematicSpec, KinematicSpec] | None = None
    plot: str | None = None

    @property
    def presence(self) -> Presence:
        """Whether the arm is on both sides, or was added or removed."""
        return "added" if not self.old else "removed" if not self.new else "kept"

    @property
    def changed(self) -> bool:
        """Whether anything kinematic changed: a change, or the arm appearing or going."""
        return bool(self.changes) or self.presence != "kept"

    def details(self, indent: str = "") -> str:
        """The changes, the hint, the TCP effect, the plot and the review, a line each."""
        plot = self.plot and f"TCP effect plot: {self.plot}"
        lines = [format_diff(self.changes), self.hint, str(self.effect), plot]
        if self.review is not None:
            lines.append(str(self.review))
        return "".join(f"{indent}{line}\n" for text in lines if text for line in text.splitlines())


@dataclass(frozen=True)
class Side:
    """One arm on one side of a comparison.

    Attributes:
        label: its MJCF (or spec) as text names it.
        spec: its kinematics (the MJCF's, or a spec file's).
        reviewed: its reviewed spec's kinematics, when a spec gates it.
        reviewed_label: that spec file as text names it.
        model: a digest of its whole compiled model (looks and dynamics too), "" when unknown.
    """

    label: str
    spec: KinematicSpec
    reviewed: KinematicSpec | None = None
    reviewed_label: str = ""
    model: str = ""


def compare_arm(name: str, old: Side | None, new: Side | None) -> ArmDiff:
    """The kinematic change of arm ``name`` from ``old`` to ``new`` (None: absent there)."""
    if old is None or new is None:
        return ArmDiff(name, "" if old is None else old.label, "" if new is None else new.label)
    changes = diff_specs(old.spec, new.spec)
    review = None
    if new.reviewed is not None:
        passes = not diff_specs(new.reviewed, new.spec)
        review = Review(new.reviewed_label, regenerated(old, new), passes)
    diff = ArmDiff(name, old.label, new.label, review=review)
    if not changes:
        return diff
    kinematics = (old.spec, new.spec)
    effect, hint = tcp_effect(*kinematics), angle_unit_hint(*kinematics)
    return replace(diff, changes=changes, effect=effect, hint=hint, kinematics=kinematics)


def regenerated(old: Side, new: Side) -> bool:
    """Whether the reviewed spec's kinematics changed from ``old`` to ``new`` (it is ``new``'s)."""
    if new.reviewed is None:
        return False
    return old.reviewed is None or bool(diff_specs(old.reviewed, new.reviewed))
