"""The benchmark chart: median time per unit of work on a log axis, one panel per group.

Below the bar panels, when the run measured the tolerance group, a log-log panel plots each
solver's time per target against the tolerance (the report's growth table).

Drawn with matplotlib's object API on an Agg canvas: no pyplot, no global backend switch, so
importing or calling this changes nothing for other matplotlib users in the process.
"""

from __future__ import annotations

import io
from typing import Any

from arm_kinematics_gate.bench.markdown import growth_table, report_order, speed_up
from arm_kinematics_gate.bench.results import BenchRun
from arm_kinematics_gate.bench.schema import NUMERIC_PEERS, POSE_SUFFIX, Group, group_title
from arm_kinematics_gate.bench.text import duration, factor

_ROW_HEIGHT_IN = 0.42
_PANEL_PAD_IN = 0.9
_WIDTH_IN = 10.0
_GROWTH_HEIGHT_IN = 3.2
# Bars by family: ours, the field's numeric peers, everything else (baselines, FK back ends).
_OURS_COLOUR, _PEER_COLOUR, _OTHER_COLOUR = "#e45756", "#f2a93b", "#4c78a8"


def chart_png(run: BenchRun) -> bytes:
    """The chart of a run, as PNG bytes (the caller writes them atomically).

    Args:
        run: the run (at least one row).
    """
    # matplotlib is imported when a chart is drawn, not when this module is imported.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    growth = bool(run.in_group(Group.IK_TOLERANCE))
    # The tolerance group is drawn as lines against the tolerance, not as bars.
    groups = [g for g in run.groups() if run.in_group(g) and g != Group.IK_TOLERANCE]
    heights = [len(run.in_group(g)) * _ROW_HEIGHT_IN + _PANEL_PAD_IN for g in groups]
    panels = heights + ([_GROWTH_HEIGHT_IN] if growth else [])
    figure = Figure(figsize=(_WIDTH_IN, sum(panels)), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(len(panels), 1, height_ratios=panels, squeeze=False)[:, 0]
    bars = axes[: len(groups)]
    for ax in bars[1:]:
        ax.sharex(bars[0])
    for ax, group in zip(bars, groups, strict=True):
        rows = report_order(run.in_group(group))
        ys = list(range(len(rows)))[::-1]
        medians = [r.median_s for r in rows]
        spread = [
            [max(r.median_s - r.q1_s, 0.0) for r in rows],
            [max(r.q3_s - r.median_s, 0.0) for r in rows],
        ]
        colours = [_colour(r.series) for r in rows]
        ax.barh(ys, medians, xerr=spread, color=colours, ecolor="#333333", capsize=3)
        ax.set_yticks(ys, [f"{r.row} (per {r.unit})" for r in rows])
        ax.set_xscale("log")
        ax.set_title(group_title(group), loc="left", fontsize=10)
        for y, r in zip(ys, rows, strict=True):
            faster = speed_up(run, r)
            label = duration(r.median_s) + ("" if faster is None else f"  ({factor(faster)})")
            ax.annotate(
                label,
                (r.q3_s, y),
                xytext=(6, 0),
                textcoords="offset points",
                va="center",
                fontsize=8,
            )
        ax.grid(axis="x", which="both", alpha=0.3)
        ax.margins(x=0.25)
    if groups:
        bars[-1].set_xlabel(
            "median time per unit of work [s], log scale (whiskers: IQR; in brackets: "
            "speed-up vs ikpy; red: ours, orange: the field's numeric peers)"
        )
    if growth:
        _growth_panel(axes[-1], run)
    figure.suptitle(f"IK and FK benchmarks - {run.machine.cpu}, {run.datetime[:19]}", fontsize=11)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110)
    return buffer.getvalue()


def _colour(series: str) -> str:
    base = series.removesuffix(POSE_SUFFIX)
    if base == "ours":
        return _OURS_COLOUR
    return _PEER_COLOUR if base in NUMERIC_PEERS else _OTHER_COLOUR


def _growth_panel(ax: Any, run: BenchRun) -> None:
    """Each solver's median time per target against the tolerance, log-log."""
    tolerances, series = growth_table(run)
    for name, rows in series.items():
        points = [(t, rows[t].median_s) for t in tolerances if t in rows]
        ax.plot(*zip(*points, strict=True), marker="o", label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.invert_xaxis()  # tighter to the right
    ax.set_xlabel("position tolerance [m], log scale")
    ax.set_ylabel("median time per target [s]")
    ax.set_title(group_title(Group.IK_TOLERANCE), loc="left", fontsize=10)
    ax.grid(which="both", alpha=0.3)
    ax.legend(fontsize=8)
