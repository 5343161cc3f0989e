"""Two runs side by side, by figures that hold across machines, and the regressions between them.

A row's raw time says as much about the machine as about the code, so a row's figure is its
time (the 10th percentile of its rounds, :data:`ROW_PERCENTILE`) over the reference workload
timed just before and after it in the same process
(:mod:`arm_kinematics_gate.bench.reference`), and in a run of several passes
(:mod:`arm_kinematics_gate.bench.passes`) the median over the passes of that; a run made
without the reference falls back on its MuJoCo FK rounds. The change of a row is B's figure
over A's, minus one, with a 95 % bootstrap interval drawn from both runs' passes, rounds and
reference times. A row regressed when the
change is significant (the interval lies above zero) and larger than the threshold; a row
whose interval is wider than the threshold, and not a regression, is too noisy to judge.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from arm_kinematics_gate.bench.comparable import (
    comparability_warnings,
    describe_run,
    kernel_medians,
)
from arm_kinematics_gate.bench.reference import KERNEL_PERCENTILE, reference_time
from arm_kinematics_gate.bench.results import BenchRow, BenchRun
from arm_kinematics_gate.bench.schema import CONTROL_GROUP, CONTROL_ROW
from arm_kinematics_gate.bench.text import DASH, duration, markdown_table, ratio, signed_percent
from arm_kinematics_gate.errors import BenchmarkOptionError

DEFAULT_THRESHOLD_PERCENT = 25.0
# Bootstrap draws per row, and the generator's seed: the same runs always give the same intervals.
DRAWS = 2_000
BOOTSTRAP_SEED = 20_261_218
CONFIDENCE = 0.95
# A row's time is the 10th percentile of its rounds: interference from outside only adds time,
# and it often covers part of a row's rounds (run A of the published runs: ours-pose at PICK
# 340 us for its first third, 374 us after), so a low percentile is the row's own time where
# the median moves with the share of rounds disturbed. Same-commit runs A and B agree to within
# +1.0 % / -15 % by it (+1.9 % / -15 % by the median); the 10th, not the minimum, so that the
# bootstrap has a spread to draw from. A run saved without rounds has only its median.
ROW_PERCENTILE = 10.0


class Verdict(StrEnum):
    """What the comparison says of one row."""

    REGRESSED = "REGRESSED"
    FASTER = "faster"
    OK = "ok"
    TOO_NOISY = "too noisy to judge"
    NO_REFERENCE = "no reference to judge by"
    ONLY_A = "only in A"
    ONLY_B = "only in B"


@dataclass(frozen=True)
class RowComparison:
    """One row in both runs.

    Attributes:
        key: the row, ``group/row``.
        a, b: the row in run A and in run B, or None.
        figure_a, figure_b: A's and B's time over the reference next to it (median over
            passes), or None.
        change: figure_b / figure_a - 1 (+0.3 = 30 % slower), or None.
        interval: the 95 % bootstrap interval of the change, or None when a run kept no
            rounds of the row.
        verdict: the judgement.
    """

    key: str
    a: BenchRow | None
    b: BenchRow | None
    figure_a: float | None
    figure_b: float | None
    change: float | None
    interval: tuple[float, float] | None
    verdict: Verdict


@dataclass(frozen=True)
class Comparison:
    """Run B against run A.

    Attributes:
        a, b: the baseline run and the run under review.
        threshold: the smallest relative increase that can be a regression (0.25 = 25 %).
        rows: every row of either run, by group in report order, A's rows first.
        warnings: what makes the two runs less comparable (versions, load, missing data).
    """

    a: BenchRun
    b: BenchRun
    threshold: float
    rows: tuple[RowComparison, ...]
    warnings: tuple[str, ...] = ()

    @property
    def regressions(self) -> list[RowComparison]:
        """The rows that regressed."""
        return [r for r in self.rows if r.verdict is Verdict.REGRESSED]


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
        threshold_percent: smallest increase of a figure that is a regression [%], > 0.

    Raises:
        BenchmarkOptionError: bad threshold.
    """
    threshold = check_threshold(threshold_percent)
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    keys = dict.fromkeys(r.key for run in (a, b) for g in run.groups() for r in run.in_group(g))
    rows = tuple(_compare_row(key, a, b, threshold, rng) for key in keys)
    return Comparison(a, b, threshold, rows, tuple(comparability_warnings(a, b)))


def _compare_row(
    key: str, a: BenchRun, b: BenchRun, threshold: float, rng: np.random.Generator
) -> RowComparison:
    """The row ``key`` of both runs, judged."""
    row_a, row_b = (next((r for r in run.rows if r.key == key), None) for run in (a, b))
    fig_a = None if row_a is None else _figure(a, row_a, rng)
    fig_b = None if row_b is None else _figure(b, row_b, rng)
    values = (None if fig_a is None else fig_a[0], None if fig_b is None else fig_b[0])
    if row_a is None or row_b is None:
        only = Verdict.ONLY_B if row_a is None else Verdict.ONLY_A
        return RowComparison(key, row_a, row_b, *values, None, None, only)
    if fig_a is None or fig_b is None:
        # Neither a reference nor a MuJoCo FK row in a run: nothing to judge the row by.
        return RowComparison(key, row_a, row_b, *values, None, None, Verdict.NO_REFERENCE)
    change = fig_b[0] / fig_a[0] - 1.0
    interval = None
    if fig_a[1] is not None and fig_b[1] is not None:
        tail = 100 * (1 - CONFIDENCE) / 2
        low, high = np.percentile(fig_b[1] / fig_a[1] - 1.0, [tail, 100 - tail])
        interval = (float(low), float(high))
    verdict = judge(change, interval, threshold)
    return RowComparison(key, row_a, row_b, *values, change, interval, verdict)


def judge(change: float, interval: tuple[float, float] | None, threshold: float) -> Verdict:
    """The verdict on a row's change.

    Args:
        change: relative change of the figure (B / A - 1).
        interval: its 95 % interval, or None (no rounds kept: judged on the change alone).
        threshold: the smallest change that can be a regression (0.25 = 25 %).
    """
    low, high = (change, change) if interval is None else interval
    if low > 0 and change > threshold:
        return Verdict.REGRESSED
    if high < 0 and change < -threshold:
        return Verdict.FASTER
    if high - low > threshold:
        return Verdict.TOO_NOISY
    return Verdict.OK


def _figure(
    run: BenchRun, row: BenchRow, rng: np.random.Generator
) -> tuple[float, np.ndarray | None] | None:
    """A row's figure, and bootstrap draws of it (None when there is nothing to draw from).

    The figure is the median over the row's passes of each pass's time over the reference
    next to it in that pass. A draw resamples the passes, and within each the rounds and the
    reference times, so that the interval holds both the spread between processes and the
    rounds' own; a run of one pass is drawn from its rounds alone.
    """
    passes = row.passes()
    samples: list[Mapping[str, Sequence[float]]] = [reference for _, reference in passes]
    if not all(samples):
        control = run.find(CONTROL_GROUP, CONTROL_ROW)
        if control is None:
            return None
        # Without the reference, MuJoCo FK's rounds over the whole run stand in for it.
        samples = [{CONTROL_ROW: control.data or (control.median_s,)}] * len(passes)
    times = [_time(rounds, row.median_s) for rounds, _ in passes]
    value = float(np.median([t / reference_time(k) for t, k in zip(times, samples, strict=True)]))
    if len(passes) == 1 and (len(row.data) < 2 or any(len(s) < 2 for s in samples[0].values())):
        return value, None
    draws = np.array(
        [
            # A pass saved without its rounds is its time, constant.
            _draws(rounds or (t,), rng, ROW_PERCENTILE) / _reference_draws(k, rng)
            for (rounds, _), t, k in zip(passes, times, samples, strict=True)
        ]
    )
    picked = rng.integers(0, len(passes), (DRAWS, len(passes)))
    return value, np.median(draws[picked, np.arange(DRAWS)[:, None]], axis=1)


def _reference_draws(
    samples: Mapping[str, Sequence[float]], rng: np.random.Generator
) -> np.ndarray:
    """(DRAWS,) bootstrap draws of :func:`reference_time` of one pass's kernel times."""
    lows = [_draws(s, rng, KERNEL_PERCENTILE) for s in samples.values()]
    # The geometric mean over the kernels, as reference_time takes it.
    return np.exp(np.log(lows).mean(axis=0))


def row_time(row: BenchRow) -> float:
    """A row's time per unit [s]: the median over its passes of :func:`_time`."""
    return float(np.median([_time(rounds, row.median_s) for rounds, _ in row.passes()]))


def _time(rounds: Sequence[float], median_s: float) -> float:
    """A pass's time per unit [s]: its rounds' :data:`ROW_PERCENTILE`, the median without them."""
    if len(rounds) < 2:
        return float(rounds[0]) if rounds else median_s
    return float(np.percentile(rounds, ROW_PERCENTILE))


def _draws(values: Sequence[float], rng: np.random.Generator, q: float) -> np.ndarray:
    """(DRAWS,) q-th percentiles of bootstrap resamples of ``values`` (>= 1; one: itself)."""
    if len(values) < 2:
        return np.full(DRAWS, float(values[0]))
    x = np.asarray(values, dtype=float)
    return np.percentile(x[rng.integers(0, len(x), (DRAWS, len(x)))], q, axis=1)


def render_comparison(comparison: Comparison) -> str:
    """The comparison as Markdown: both machines, the reference, one table, and the verdict."""
    a, b = comparison.a, comparison.b
    header = ["row", "A time", "B time", "A / ref", "B / ref", "change", "95 % interval", "verdict"]
    table = [
        [
            row.key,
            DASH if row.a is None else duration(row_time(row.a)),
            DASH if row.b is None else duration(row_time(row.b)),
            ratio(row.figure_a),
            ratio(row.figure_b),
            signed_percent(row.change),
            DASH
            if row.interval is None
            else f"{signed_percent(row.interval[0])} to {signed_percent(row.interval[1])}",
            row.verdict.value,
        ]
        for row in comparison.rows
    ]
    limit = f"+{100 * comparison.threshold:g} %"
    summary = f"no row regressed past {limit}"
    if regressions := comparison.regressions:
        listed = "; ".join(f"{r.key} {signed_percent(r.change)}" for r in regressions)
        summary = f"{len(regressions)} row(s) regressed past {limit}: {listed}"
    if noisy := sum(r.verdict is Verdict.TOO_NOISY for r in comparison.rows):
        summary += f"; {noisy} row(s) too noisy to judge (interval wider than {limit[1:]})"
    warnings = "".join(f"- warning: {w}\n" for w in comparison.warnings)
    return (
        f"A: {describe_run(a)}\nB: {describe_run(b)}\n{_kernels_line(a, b)}\n"
        f"{warnings}\n"
        "A row's time is the 10th percentile of its rounds (its median when the run kept no "
        "rounds); its figure is that time over the reference workload timed next to it in the "
        "same process (/ ref), so it compares across machines, and the median of that over a "
        "run's passes; change = B / A - 1, with its 95 % bootstrap interval over both runs' "
        "passes and rounds. REGRESSED: the interval lies above zero "
        f"and the change exceeds {limit}.\n\n"
        f"{markdown_table(header, table)}\n{summary}\n"
    )


def _kernels_line(a: BenchRun, b: BenchRun) -> str:
    """The reference kernels' medians over each run, and how B's differ (the machines)."""
    ka, kb = kernel_medians(a), kernel_medians(b)
    parts = [
        f"{k} {duration(ka[k])} -> {duration(kb[k])} ({signed_percent(kb[k] / ka[k] - 1)})"
        for k in ka
        if k in kb
    ]
    if not parts:
        return "Reference kernels: not measured in both runs"
    return "Reference kernels, median over the run, A -> B: " + ", ".join(parts)
