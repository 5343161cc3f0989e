"""pytest-benchmark's JSON read into rows, and the ratios that make runs comparable.

Times are per unit of work: a benchmarked call that solves 50 targets or evaluates 1,000
configurations is divided by that count (``extra_info["units"]``), so every row of a group compares
like with like. Two ratios are machine-independent: a row's median over its group's ikpy row
(:data:`~arm_kinematics_gate.bench.schema.REFERENCE_ROW`) and over MuJoCo's single-configuration FK
(the control), both measured in the same run. A row also keeps its rounds (when the run was
saved with them, as ``kinematics bench`` saves every run) and the reference workload timed next
to it (:mod:`arm_kinematics_gate.bench.reference`), from which ``bench compare`` judges.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from arm_kinematics_gate.bench.machine import MachineInfo, machine_from_json
from arm_kinematics_gate.bench.schema import (
    CONTROL_GROUP,
    CONTROL_ROW,
    REFERENCE_ROW,
    Group,
    target_of,
)
from arm_kinematics_gate.errors import BenchmarkFileError

# This suite's additions at the top level of pytest-benchmark's JSON, and the skipped list.
RUN_KEY = "kinematics"
SKIPPED_KEY = "skipped"
# The key of a row's ``extra_info`` holding the reference kernels' times next to it.
REFERENCE_KEY = "reference_s"
# A row's ``extra_info`` keys in a run of several passes (:mod:`.passes`): how many of its
# rounds, and of each kernel's reference times, each pass contributed, in order.
PASS_ROUNDS_KEY = "pass_rounds"
PASS_REFERENCE_KEY = "pass_reference"


@dataclass(frozen=True)
class BenchRow:
    """One benchmark of a run, per unit of work.

    Attributes:
        group: pytest-benchmark group (a :class:`~arm_kinematics_gate.bench.schema.Group`
            value for this suite's benchmarks).
        row: the row's name (solver or FK back end); the test name for foreign benchmarks.
        unit: what one unit of work is ("solve", "target", "configuration", "call").
        units: units per benchmarked call.
        median_s, iqr_s, q1_s, q3_s: median, interquartile range, first and third quartile
            of the time per unit [s].
        rounds: rounds measured.
        ops: units per second (pytest-benchmark's ops, 1 / mean, times units).
        error_m: worst position error [m] (IK: to the target by MuJoCo FK; FK: to MuJoCo's FK).
        median_error_m: median position error over the targets [m].
        orientation_error_rad: worst orientation error [rad] for pose targets.
        solved, tolerance_m: targets solved within the solver's position tolerance [m], or
            None (FK).
        joints: the arm's joint count (IK rows), or None.
        series: the solver a row belongs to (differs from ``row`` in the tolerance group).
        data: (rounds,) time per unit of each round [s], empty when the run kept no rounds.
        reference: kernel name -> times of the reference kernel just before and after the
            row [s] (whole kernel runs, not per unit); empty for runs made without it.
        pass_rounds, pass_reference: (passes,) rounds of ``data``, and times of each
            reference kernel, from each pass of a run of several (:mod:`.passes`); empty for
            a run of one.
        peak_rss_mb, rss_before_mb: the process's peak resident set size over the rounds
            and its size when they started [MB], where recorded (the largest batches).
    """

    group: str
    row: str
    unit: str
    units: int
    median_s: float
    iqr_s: float
    q1_s: float
    q3_s: float
    rounds: int
    ops: float
    error_m: float | None = None
    median_error_m: float | None = None
    orientation_error_rad: float | None = None
    solved: int | None = None
    tolerance_m: float | None = None
    joints: int | None = None
    series: str = ""
    data: tuple[float, ...] = ()
    reference: dict[str, tuple[float, ...]] = field(default_factory=dict)
    pass_rounds: tuple[int, ...] = ()
    pass_reference: tuple[int, ...] = ()
    peak_rss_mb: float | None = None
    rss_before_mb: float | None = None

    @property
    def key(self) -> str:
        """``group/row``: the row's identity across runs."""
        return f"{self.group}/{self.row}"

    def passes(self) -> list[tuple[tuple[float, ...], dict[str, tuple[float, ...]]]]:
        """Each pass's rounds [s] and reference kernel times [s]; one pass for a run of one."""
        if not self.pass_rounds:
            return [(self.data, self.reference)]
        rounds = _split(self.data, self.pass_rounds)
        if not self.pass_reference:
            return [(r, {}) for r in rounds]
        kernels = {k: _split(v, self.pass_reference) for k, v in self.reference.items()}
        return [(r, {k: v[i] for k, v in kernels.items()}) for i, r in enumerate(rounds)]

    @property
    def success_rate(self) -> float | None:
        """Fraction of targets solved, or None for rows without targets."""
        return None if self.solved is None else self.solved / self.units


@dataclass(frozen=True)
class Skipped:
    """A benchmark the run skipped.

    Attributes:
        test: the benchmark's test id (its parameters name the solver).
        reason: pytest's skip reason.
    """

    test: str
    reason: str


@dataclass(frozen=True)
class BenchRun:
    """One pytest-benchmark run.

    Attributes:
        source: where it was read from.
        datetime: when it ran (ISO 8601, UTC), as pytest-benchmark recorded it.
        commit: git commit id (12 digits), with "(dirty)" when the tree had changes.
        machine: the machine it ran on.
        timing: pytest-benchmark's timing options of the run (min_rounds, max_time, ...).
        pytest_benchmark: pytest-benchmark's version.
        rows: the benchmarks, in the order they ran.
        skipped: the benchmarks the run skipped, and why (e.g. a peer's extra not installed).
    """

    source: str
    datetime: str
    commit: str
    machine: MachineInfo
    timing: dict[str, Any]
    pytest_benchmark: str
    rows: tuple[BenchRow, ...]
    skipped: tuple[Skipped, ...] = ()

    def find(self, group: str, row: str) -> BenchRow | None:
        """The row of a group, or None when the run did not measure it."""
        return next((r for r in self.rows if r.group == group and r.row == row), None)

    def groups(self) -> list[str]:
        """The groups of the run: task targets in run order, the fixed ones, then any others."""
        present = list(dict.fromkeys(r.group for r in self.rows))
        targets = [g for g in present if target_of(g) is not None]
        known = [g.value for g in Group if g.value in present]
        return targets + known + [g for g in present if g not in known and g not in targets]

    def in_group(self, group: str) -> list[BenchRow]:
        """The rows of one group, in run order."""
        return [r for r in self.rows if r.group == group]

    def per_reference(self, row: BenchRow) -> float | None:
        """The row's median over its group's ikpy median (same run); None without ikpy."""
        reference = self.find(row.group, REFERENCE_ROW)
        return None if reference is None else row.median_s / reference.median_s

    def per_control(self, row: BenchRow) -> float | None:
        """The row's median over MuJoCo FK's median (same run); None without the control."""
        control = self.find(CONTROL_GROUP, CONTROL_ROW)
        return None if control is None else row.median_s / control.median_s


def load_run(path: str | Path) -> BenchRun:
    """Read a pytest-benchmark JSON file (``--benchmark-json`` or a saved run).

    Raises:
        BenchmarkFileError: missing, not JSON, or not pytest-benchmark's format.
    """
    source = Path(path)
    try:
        data = json.loads(source.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BenchmarkFileError(source, "no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise BenchmarkFileError(source, f"not readable as JSON ({exc})") from None
    return parse_run(data, str(source))


def parse_run(data: Any, source: str) -> BenchRun:
    """A run from pytest-benchmark's JSON document.

    Raises:
        BenchmarkFileError: a field pytest-benchmark always writes is missing or mistyped.
    """
    try:
        benchmarks = data["benchmarks"]
        rows = tuple(_row(b) for b in benchmarks)
        commit_info = data.get("commit_info") or {}
        commit = str(commit_info.get("id") or "unknown")[:12]
        if commit_info.get("dirty"):
            commit += " (dirty)"
        options = benchmarks[0].get("options", {}) if benchmarks else {}
        ours = data.get(RUN_KEY) or {}
        skipped = tuple(
            Skipped(str(s["test"]), str(s["reason"])) for s in ours.get(SKIPPED_KEY, ())
        )
        return BenchRun(
            source=source,
            datetime=str(data.get("datetime", "unknown")),
            commit=commit,
            machine=machine_from_json(data.get("machine_info") or {}),
            timing=dict(options),
            pytest_benchmark=str(data.get("version", "unknown")),
            rows=rows,
            skipped=skipped,
        )
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise BenchmarkFileError(
            source, f"not a pytest-benchmark JSON run ({type(exc).__name__}: {exc})"
        ) from None


def _row(bench: dict[str, Any]) -> BenchRow:
    stats = bench["stats"]
    extra: dict[str, Any] = bench.get("extra_info") or {}
    units = int(extra.get("units", 1))
    if units < 1:
        raise ValueError(f"{bench['name']}: units must be >= 1, got {units}")

    def optional(key: str) -> float | None:
        value = extra.get(key)
        return None if value is None else float(value)

    reference = extra.get(REFERENCE_KEY) or {}
    return BenchRow(
        group=str(bench.get("group") or "ungrouped"),
        row=str(extra.get("row", bench["name"])),
        unit=str(extra.get("unit", "call")),
        units=units,
        median_s=float(stats["median"]) / units,
        iqr_s=float(stats["iqr"]) / units,
        q1_s=float(stats["q1"]) / units,
        q3_s=float(stats["q3"]) / units,
        rounds=int(stats["rounds"]),
        ops=float(stats["ops"]) * units,
        error_m=optional("error_m"),
        median_error_m=optional("median_error_m"),
        orientation_error_rad=optional("orientation_error_rad"),
        solved=None if extra.get("solved") is None else int(extra["solved"]),
        tolerance_m=optional("tolerance_m"),
        joints=None if extra.get("joints") is None else int(extra["joints"]),
        series=str(extra.get("series") or extra.get("row", bench["name"])),
        data=tuple(float(t) / units for t in stats.get("data", ())),
        reference={str(k): tuple(float(t) for t in v) for k, v in reference.items()},
        pass_rounds=tuple(int(n) for n in extra.get(PASS_ROUNDS_KEY, ())),
        pass_reference=tuple(int(n) for n in extra.get(PASS_REFERENCE_KEY, ())),
        peak_rss_mb=optional("peak_rss_mb"),
        rss_before_mb=optional("rss_before_mb"),
    )


def _split(values: tuple[float, ...], counts: tuple[int, ...]) -> list[tuple[float, ...]]:
    """``values`` cut into consecutive pieces of ``counts`` values.

    Raises:
        ValueError: the counts do not add up to the values.
    """
    if sum(counts) != len(values):
        raise ValueError(f"passes of {sum(counts)} values for {len(values)}")
    ends = itertools.accumulate(counts)
    return [values[end - n : end] for n, end in zip(counts, ends, strict=True)]
