"""Time against the number of joints: one table from the benchmark runs of several arms.

``kinematics bench`` times one arm per run; ``kinematics bench joints RUN...`` puts the runs
of arms with different joint counts side by side (the CX4's six joints and the Menagerie
Panda's seven, say): per solver, the median time per target of the throughput batch (the
sampled set for runs without one), the share solved, and the same time over that run's
MuJoCo FK median, the figure that holds across machines and loads.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from arm_kinematics_gate.bench.results import BenchRow, BenchRun
from arm_kinematics_gate.bench.schema import Group
from arm_kinematics_gate.bench.text import DASH, duration, factor, markdown_table, percent

# The group each run is read from, first found.
_GROUPS = (Group.IK_BATCH, Group.IK_SAMPLED)


@dataclass(frozen=True)
class ArmColumn:
    """One run's figures.

    Attributes:
        run: the run.
        group: the group read (the batch, else the sampled set).
        joints: the arm's joint count, as its IK rows record it.
        rows: solver row -> its row in that group.
    """

    run: BenchRun
    group: str
    joints: int
    rows: dict[str, BenchRow]


def arm_column(run: BenchRun) -> ArmColumn | None:
    """The figures of a run, or None when it has neither group (e.g. ``bench -k fk``)."""
    for group in _GROUPS:
        rows = run.in_group(group)
        joints = {r.joints for r in rows if r.joints is not None}
        if rows and len(joints) == 1:
            return ArmColumn(run, group.value, joints.pop(), {r.row: r for r in rows})
    return None


def render_joints(runs: Sequence[BenchRun]) -> str:
    """The table as Markdown: a column per run (fewest joints first), a line per solver."""
    found = [(run, arm_column(run)) for run in runs]
    columns = sorted((c for _, c in found if c is not None), key=lambda c: c.joints)
    skipped = [run.source for run, c in found if c is None]
    solvers = list(dict.fromkeys(name for c in columns for name in c.rows))
    header = ["solver"] + [f"{c.joints} joints: {c.run.source} (`{c.group}`)" for c in columns]
    table = [[name] + [_cell(c, name) for c in columns] for name in solvers]
    note = (
        f"\nRuns without an IK batch or sampled set (left out): {', '.join(skipped)}\n"
        if skipped
        else ""
    )
    return (
        "# Time per target against the number of joints\n\n"
        "Median time per target, share solved, and that time over the run's MuJoCo FK "
        "median (machine-independent); each column from its own run.\n\n"
        f"{markdown_table(header, table)}{note}"
    )


def _cell(column: ArmColumn, name: str) -> str:
    row = column.rows.get(name)
    if row is None:
        return DASH
    control = column.run.per_control(row)
    return f"{duration(row.median_s)} ({percent(row.success_rate)}; {factor(control)} FK)"
