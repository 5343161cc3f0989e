"""Two runs side by side, by figures that hold across machines, and the regressions between them.

A row's raw median says as much about the machine as about the code, so runs are compared by
two ratios measured within each run: the median over its group's ikpy median, and over MuJoCo
FK's median (a compiled-C control). A figure regressed when run B's value exceeds run A's by
more than the threshold (B is slower relative to the same reference).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from arm_kinematics_gate.bench.results import BenchRow, BenchRun
from arm_kinematics_gate.bench.text import DASH, duration, markdown_table, ratio, signed_percent
from arm_kinematics_gate.errors import BenchmarkOptionError

DEFAULT_THRESHOLD_PERCENT = 25.0


class Figure(StrEnum):
    """A machine-independent figure of a row."""

    PER_IKPY = "median / ikpy"
    PER_MUJOCO_FK = "median / MuJoCo FK"


@dataclass(frozen=True)
class FigureChange:
    """One figure of one row in both runs.

    Attributes:
        key: the row, ``group/row``.
        figure: which ratio.
        a: its value in run A, or None when A cannot compute it.
        b: its value in run B, or None.
    """

    key: str
    figure: Figure
    a: float | None
    b: float | None

    @property
    def change(self) -> float | None:
        """Relative change from A to B (+0.3 = 30 % slower relative to the reference)."""
        if self.a is None or self.b is None or self.a <= 0:
            return None
        return self.b / self.a - 1.0


@dataclass(frozen=True)
class RowComparison:
    """One row in both runs (None where a run lacks it)."""

    key: str
    a: BenchRow | None
    b: BenchRow | None
    figures: tuple[FigureChange, ...]


@dataclass(frozen=True)
class Comparison:
    """Run B against run A.

    Attributes:
        a: the baseline run.
        b: the run under review.
        threshold: the largest allowed relative increase of a figure (0.25 = 25 %).
        rows: every row of either run, by group in report order, A's rows first.
    """

    a: BenchRun
    b: BenchRun
    threshold: float
    rows: tuple[RowComparison, ...]

    @property
    def regressions(self) -> list[FigureChange]:
        """The figures that grew by more than the threshold."""
        return [
            f
            for row in self.rows
            for f in row.figures
            if f.change is not None and f.change > self.threshold
        ]


def check_threshold(percent: float) -> float:
    """The regression threshold as a fraction, from a percentage.

    Raises:
        BenchmarkOptionError: not a finite number > 0.
    """
    if isinstance(percent, bool) or not isinstance(percent, int | float):
        raise BenchmarkOptionError("--threshold", percent, "must be a percentage > 0")
    if not (math.isfinite(percent) and percent > 0):
        raise BenchmarkOptionError("--threshold", percent, "must be a finite percentage > 0")
    return percent / 100.0


def compare_runs(
    a: BenchRun, b: BenchRun, threshold_percent: float = DEFAULT_THRESHOLD_PERCENT
) -> Comparison:
    """Compare run B with run A.

    Args:
        a: the baseline.
        b: the run under review.
        threshold_percent: largest allowed increase of a figure [%], > 0.

    Raises:
        BenchmarkOptionError: bad threshold.
    """
    threshold = check_threshold(threshold_percent)
    keys = list(
        dict.fromkeys(r.key for run in (a, b) for g in run.groups() for r in run.in_group(g))
    )
    rows = []
    for key in keys:
        row_a = next((r for r in a.rows if r.key == key), None)
        row_b = next((r for r in b.rows if r.key == key), None)
        figures = tuple(
            FigureChange(key, figure, _figure(a, row_a, figure), _figure(b, row_b, figure))
            for figure in Figure
        )
        rows.append(RowComparison(key, row_a, row_b, figures))
    return Comparison(a, b, threshold, tuple(rows))


def _figure(run: BenchRun, row: BenchRow | None, figure: Figure) -> float | None:
    if row is None:
        return None
    return run.per_reference(row) if figure is Figure.PER_IKPY else run.per_control(row)


def render_comparison(comparison: Comparison) -> str:
    """The comparison as Markdown: both machines, one table, and the verdict."""
    a, b = comparison.a, comparison.b
    header = ["row", "A median", "B median"]
    for figure in Figure:
        header += [f"A {figure.value}", f"B {figure.value}", "change"]
    header.append("verdict")
    limit = comparison.threshold
    table = []
    for row in comparison.rows:
        cells = [
            row.key,
            DASH if row.a is None else duration(row.a.median_s),
            DASH if row.b is None else duration(row.b.median_s),
        ]
        for f in row.figures:
            cells += [ratio(f.a), ratio(f.b), signed_percent(f.change)]
        cells.append(_verdict(row, limit))
        table.append(cells)
    regressions = comparison.regressions
    if regressions:
        listed = "; ".join(
            f"{f.key} {f.figure.value} {signed_percent(f.change)}" for f in regressions
        )
        summary = f"{len(regressions)} figure(s) regressed past +{100 * limit:g} %: {listed}"
    else:
        summary = f"no figure regressed past +{100 * limit:g} %"
    return (
        f"A: {_describe(a)}\nB: {_describe(b)}\n\n"
        "Figures are ratios within one run (a row's median over its group's ikpy median, and "
        "over MuJoCo FK's), so they compare across machines; change = B / A - 1.\n\n"
        f"{markdown_table(header, table)}\n{summary}\n"
    )


def _verdict(row: RowComparison, limit: float) -> str:
    if row.a is None:
        return "only in B"
    if row.b is None:
        return "only in A"
    changes = [f.change for f in row.figures if f.change is not None]
    if any(c > limit for c in changes):
        return "REGRESSED"
    if changes and all(c < -limit for c in changes):
        return "faster"
    return "ok"


def _describe(run: BenchRun) -> str:
    m = run.machine
    versions = ", ".join(f"{p} {m.version(p)}" for p in ("numpy", "ikpy", "mujoco", "scipy"))
    cores = "?" if m.cores is None else str(m.cores)
    # Rows are timed one after another, so load from other processes during a run skews its
    # ratios; the load at the start is the one hint a reader gets.
    load = "?" if m.load_average is None else f"{m.load_average:.2f}"
    return (
        f"{run.source} ({run.datetime}, commit {run.commit}): {m.cpu}, {cores} cores, "
        f"{m.python}, BLAS {m.blas}, {versions}, load at start {load}"
    )
