"""``kinematics diff`` and ``kinematics log`` as text, JSON fields and a pull-request comment.

Text and JSON name each change as the gate does (:class:`~arm_kinematics_gate.model.diff.Change`);
the markdown is a comment for a pull request or a CI job summary: one section per arm that
changed, a table of its changes (element, quantity, old -> new, difference), the TCP effect,
the ranges that moved and whether the reviewed spec was regenerated with the change, or one
line when nothing kinematic changed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict

from arm_kinematics_gate.model.arm_diff import ArmDiff
from arm_kinematics_gate.model.history import ArmHistory, LogEntry


def diff_text(diff: ArmDiff, *, named: bool = False) -> str:
    """One arm's change as text (lines ending in a newline).

    Args:
        diff: the change.
        named: start with the arm's name (a comparison of several arms).
    """
    head = f"{diff.name}: " if named else ""
    if diff.presence != "kept":
        return f"{head}arm {diff.presence}: {diff.new or diff.old}\n"
    sides = f"{diff.old} -> {diff.new}"
    if not diff.changes:
        return f"{head}no kinematic change: {sides} (looks and dynamics only, if any)\n"
    return f"{head}{len(diff.changes)} kinematic change(s) {sides}:\n" + diff.details()


def diff_fields(diff: ArmDiff) -> dict[str, object]:
    """One arm's change as JSON-ready fields (``diff OLD NEW --format json``)."""
    return {
        "old": diff.old or None,
        "new": diff.new or None,
        "changed": diff.changed,
        # Every field of the change but its tolerance.
        "changes": [{k: v for k, v in asdict(c).items() if k != "tolerance"} for c in diff.changes],
        "tcp_effect": None if diff.effect is None else diff.effect.to_json(),
        "tcp_effect_plot": diff.plot,
    }


def arm_fields(diff: ArmDiff) -> dict[str, object]:
    """One arm's change among several, as JSON-ready fields: its name, presence and review."""
    return {
        "arm": diff.name,
        "presence": diff.presence,
        **diff_fields(diff),
        "review": None if diff.review is None else asdict(diff.review),
    }


def diff_markdown(diffs: Sequence[ArmDiff], title: str) -> str:
    """Several arms' changes as a pull-request comment.

    Args:
        diffs: one per arm.
        title: what was compared, e.g. ``HEAD~1 (1a2b3c4d5e) -> the work tree``.
    """
    changed = [d for d in diffs if d.changed]
    same = ", ".join(f"`{d.name}`" for d in diffs if not d.changed)
    if not changed:
        return f"**Kinematics**, {title}: no kinematic change ({same or 'no arm'}).\n"
    summary = f"{len(changed)} of {len(diffs)} arm(s) changed"
    lines = [
        f"## Kinematics, {title}",
        "",
        summary + (f"; no kinematic change: {same}." if same else "."),
    ]
    for diff in changed:
        lines += ["", f"### `{diff.name}`", "", *_arm_markdown(diff)]
    return "\n".join(lines) + "\n"


def _arm_markdown(diff: ArmDiff) -> list[str]:
    if diff.presence != "kept":
        return [f"Arm {diff.presence}: `{diff.new or diff.old}`."]
    lines = [
        f"`{diff.old}` -> `{diff.new}`: {len(diff.changes)} kinematic change(s).",
        "",
        "| element | quantity | old -> new | difference |",
        "| --- | --- | --- | --- |",
    ]
    for c in diff.changes:
        size = "" if c.size is None else f"{c.size:.3g} {c.unit}"
        cells = (c.where, c.quantity, f"{c.old} -> {c.new}", size)
        # A | in a cell would end it.
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    if diff.hint:
        lines += ["", diff.hint]
    if diff.effect is not None:
        lines += ["", f"**TCP effect**: {diff.effect.headline()}."]
        if diff.effect.ranges:
            lines += ["", "Ranges that moved:", *(f"- {r}" for r in diff.effect.ranges)]
    if diff.plot:
        lines += ["", f"![TCP effect of `{diff.name}`, sampled]({diff.plot})"]
    review = diff.review
    if review is not None:
        lines += ["", f"**{review.verdict.capitalize()}**: `{review.spec}` {review.detail}."]
    return lines


def history_text(history: ArmHistory) -> str:
    """An arm's kinematic history: a summary line, then each kinematic commit, oldest first."""
    summary = (
        f"{history.arm}: {len(history.entries)} of {history.commits} commit(s) in "
        f"{history.rev_range} changed its kinematics; {len(history.touched)} more changed its "
        "model or spec without changing them"
    )
    if history.regenerated:
        summary += "; the spec was regenerated in " + ", ".join(
            c.short for c in history.regenerated
        )
    return summary + "\n" + "".join(_entry_text(e) for e in history.entries)


def _entry_text(entry: LogEntry) -> str:
    commit = entry.commit
    head = f"{commit.short} {commit.date} {commit.subject}\n"
    if entry.diff is None:
        return f"{head}  does not load: {entry.problem}\n"
    if entry.diff.presence != "kept":
        return f"{head}  arm {entry.diff.presence}: {entry.diff.new or entry.diff.old}\n"
    return head + entry.diff.details("  ")
