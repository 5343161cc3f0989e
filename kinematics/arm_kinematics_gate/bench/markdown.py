"""The Markdown benchmark report: machine header, one table per group, and the floors.

Everything is derived from one pytest-benchmark JSON run, so a report can be regenerated from
a saved run and two reports built from the same JSON are identical.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from arm_kinematics_gate.bench.comparable import kernel_medians, reference_spread
from arm_kinematics_gate.bench.results import BenchRow, BenchRun
from arm_kinematics_gate.bench.schema import (
    ANALYTIC_ROW,
    BATCHED_SUFFIX,
    EAIK_ROW,
    NUMERIC_PEERS,
    POSE_SUFFIX,
    REFERENCE_ROW,
    Group,
    group_title,
    is_closed_form,
    is_pose_row,
    target_of,
)
from arm_kinematics_gate.bench.text import (
    DASH,
    duration,
    factor,
    markdown_table,
    percent,
    scientific,
)

# The chapter's timing at the CX4's PICK (10 runs, ikpy 4.0.0): ikpy and DLS with mj_jacSite
# [s], and the DLS error [m] at its tolerance 1e-4.
CHAPTER_IKPY_S = 17.6e-3
CHAPTER_DLS_MUJOCO_S = 0.96e-3
CHAPTER_DLS_ERROR_M = 8.4e-5
# The floors of our solver at a task target, against ikpy's position-only IK, and its accuracy.
OURS_FLOOR = 50.0
OURS_GOAL = 150.0
OURS_ERROR_M = 1e-9
# The sets on which ours must be faster per target than every numeric peer.
PEER_SETS = (Group.IK_SAMPLED, Group.IK_BATCH)
# The analytic solver's floors at a task target (issue 9): pose IK at least this many times
# faster than ikpy's full-pose IK, and at most this many times the bare EAIK call it wraps.
ANALYTIC_FLOOR = 1000.0
ANALYTIC_OVERHEAD = 3.0
IKPY_POSE_ROW = REFERENCE_ROW + POSE_SUFFIX

_COLUMNS = (
    "row",
    "median",
    "IQR",
    "rounds",
    "ops/s",
    "error (worst)",
    "success",
    "tolerance",
    "speed-up vs ikpy",
    "time / MuJoCo FK",
)


class Verdict(StrEnum):
    """How a measured figure stands against its floor."""

    MET = "met"
    MISSED = "missed"
    NOT_MEASURED = "not measured"


@dataclass(frozen=True)
class Floor:
    """One floor of the issue, with what the run measured.

    Attributes:
        claim: what is claimed, with the measured figure.
        verdict: met, missed, or not measured.
    """

    claim: str
    verdict: Verdict


def report_order(rows: list[BenchRow]) -> list[BenchRow]:
    """A group's rows in report order.

    Position rows before pose rows, each with the field's numeric peers after this package's
    solvers, and the closed-form rows (analytic, the bare EAIK call) last; otherwise in run
    order.
    """

    def key(row: BenchRow) -> tuple[bool, bool, bool]:
        base = row.series.removesuffix(POSE_SUFFIX)
        return is_pose_row(row.row, row.series), is_closed_form(row.series), base in NUMERIC_PEERS

    return sorted(rows, key=key)


def speed_up(run: BenchRun, row: BenchRow) -> float | None:
    """How many times faster than its group's ikpy row (same run), or None."""
    ratio = run.per_reference(row)
    return None if ratio is None else 1.0 / ratio


def floors(run: BenchRun) -> list[Floor]:
    """The product's floors (and the chapter's DLS figure for comparison), judged on this run.

    At every task target: the chapter's DLS against ikpy, ours against ikpy and the
    numeric peers, and (targets with an orientation) the analytic solver against ikpy's
    full-pose IK and the bare EAIK call; on the sampled set and the batch: ours against the
    numeric peers, and ours solving every sampled target, position and pose.
    """
    targets = [(g, name) for g in run.groups() if (name := target_of(g)) is not None]
    absent = Floor("IK at the task targets (the arm has no task table)", Verdict.NOT_MEASURED)
    out = [] if targets else [absent]
    for group, name in targets:
        out += [_dls_floor(run, group, name), *_ours_floors(run, group, name)]
    for group, name in targets:
        out += _analytic_floors(run, group, name)
    for group in PEER_SETS:
        if (ours := run.find(group, "ours")) is not None:
            out += [_ahead_of(run, ours, p, f"per target in `{group}`") for p in NUMERIC_PEERS]
    out += pose_floors(run)
    return out + [_sampled_floor(run, row_name) for row_name in ("ours", "ours-pose")]


def _dls_floor(run: BenchRun, group: str, name: str) -> Floor:
    """At one task target: DLS with mj_jacSite against ikpy, beside the chapter's figure."""
    dls = run.find(group, "dls-mujoco")
    if dls is None or (speed := speed_up(run, dls)) is None:
        return Floor(f"DLS with mj_jacSite vs ikpy at {name!r}", Verdict.NOT_MEASURED)
    chapter = CHAPTER_IKPY_S / CHAPTER_DLS_MUJOCO_S
    return Floor(
        f"DLS with mj_jacSite vs ikpy at {name!r}: {factor(speed)} at "
        f"{scientific(dls.error_m, 'm')} (the chapter, at the CX4's PICK: "
        f"{chapter:.0f}x, {duration(CHAPTER_DLS_MUJOCO_S)} vs "
        f"{duration(CHAPTER_IKPY_S)}, at {scientific(CHAPTER_DLS_ERROR_M, 'm')})",
        Verdict.MET if speed > chapter else Verdict.MISSED,
    )


def _ours_floors(run: BenchRun, group: str, name: str) -> list[Floor]:
    """At one task target: ours against ikpy's position-only IK, then against each peer."""
    ours = run.find(group, "ours")
    if ours is None or (speed := speed_up(run, ours)) is None:
        return [Floor(f"ours vs ikpy position-only at {name!r}", Verdict.NOT_MEASURED)]
    accurate = ours.error_m is not None and ours.error_m <= OURS_ERROR_M
    goal = "goal met" if speed >= OURS_GOAL else f"goal {OURS_GOAL:.0f}x missed"
    against_ikpy = Floor(
        f"ours vs ikpy position-only at {name!r}: {factor(speed)} at "
        f"{scientific(ours.error_m, 'm')} (floor {OURS_FLOOR:.0f}x at <= "
        f"{scientific(OURS_ERROR_M, 'm')}; {goal})",
        Verdict.MET if accurate and speed >= OURS_FLOOR else Verdict.MISSED,
    )
    return [against_ikpy, *(_ahead_of(run, ours, p, f"at {name!r}") for p in NUMERIC_PEERS)]


def _sampled_floor(run: BenchRun, row_name: str) -> Floor:
    """A row of ours solving every sampled target."""
    row = run.find(Group.IK_SAMPLED, row_name)
    if row is None or row.success_rate is None:
        return Floor(f"{row_name} on the sampled targets", Verdict.NOT_MEASURED)
    return Floor(
        f"{row_name} on the {row.units} sampled targets: {percent(row.success_rate)} "
        f"solved to {scientific(row.tolerance_m, 'm')} (floor 100 %)",
        Verdict.MET if row.solved == row.units else Verdict.MISSED,
    )


def _ahead_of(run: BenchRun, ours: BenchRow, peer: str, where: str) -> Floor:
    """Ours faster than a peer's row of the same group, both solving every target."""
    theirs = run.find(ours.group, peer)
    if theirs is None:
        why = _absence(run, peer)
        return Floor(f"{ours.row} faster than {peer} {where}{why}", Verdict.NOT_MEASURED)
    ratio = theirs.median_s / ours.median_s
    solved = ours.solved == ours.units
    return Floor(
        f"{ours.row} faster than {peer} {where}: {duration(ours.median_s)} vs "
        f"{duration(theirs.median_s)} ({factor(ratio)}), ours solving "
        f"{percent(ours.success_rate)}, {peer} {percent(theirs.success_rate)}",
        Verdict.MET if ratio > 1.0 and solved else Verdict.MISSED,
    )


def _analytic_floors(run: BenchRun, group: str, name: str) -> list[Floor]:
    """At one task target: analytic vs ikpy's full-pose IK, and vs the bare EAIK call."""
    analytic = run.find(group, ANALYTIC_ROW)
    ikpy = f"analytic pose IK >= {ANALYTIC_FLOOR:.0f}x faster than ikpy's full-pose IK at {name!r}"
    bare = f"analytic pose IK within {ANALYTIC_OVERHEAD:.0f}x of the bare eaik call at {name!r}"
    if analytic is None:
        why = _absence(run, ANALYTIC_ROW)
        return [Floor(claim + why, Verdict.NOT_MEASURED) for claim in (ikpy, bare)]
    return [
        _against(run, analytic, IKPY_POSE_ROW, ikpy, ANALYTIC_FLOOR, faster=True),
        _against(run, analytic, EAIK_ROW, bare, ANALYTIC_OVERHEAD, faster=False),
    ]


def _against(
    run: BenchRun,
    row: BenchRow,
    other_row: str,
    claim: str,
    bound: float,
    *,
    faster: bool,
    solver: str = ANALYTIC_ROW,
) -> Floor:
    """``row``, solving every pose, ``bound`` times faster than ``other_row`` or within it."""
    other = run.find(row.group, other_row)
    if other is None:
        return Floor(claim + _absence(run, other_row), Verdict.NOT_MEASURED)
    if faster:
        ratio, times = other.median_s / row.median_s, ""
        within = ratio >= bound
    else:
        ratio, times = row.median_s / other.median_s, " its time"
        within = ratio <= bound
    return Floor(
        f"{claim}: {factor(ratio)}{times} ({duration(row.median_s)} vs "
        f"{duration(other.median_s)}), {solver} solving {percent(row.success_rate)} at "
        f"{scientific(row.error_m, 'm')}, {scientific(row.orientation_error_rad, 'rad')}",
        Verdict.MET if within and row.solved == row.units else Verdict.MISSED,
    )


def _absence(run: BenchRun, row: str) -> str:
    """Why a row is absent from the run: the reason its benchmarks were skipped, if any."""
    reasons = sorted({s.reason for s in run.skipped if f"-{row}-" in f"-{s.test.strip('[]')}-"})
    return f" ({'; '.join(reasons)})" if reasons else ""


def render_bench_report(run: BenchRun, *, json_name: str = "benchmark.json") -> str:
    """The whole report as Markdown.

    Args:
        run: the run.
        json_name: the JSON file the report is built from (named in the header).
    """
    parts = [_header(run, json_name), _machine(run)]
    parts += [_group(run, group) for group in run.groups()]
    if run.in_group(Group.IK_TOLERANCE):
        parts.append(_growth(run))
    if run.in_group(Group.IK_GROWTH):
        parts.append(batch_size_section(run))
    if run.skipped:
        parts.append(_skipped(run))
    parts.append(_floors(run))
    return "\n".join(parts)


def _header(run: BenchRun, json_name: str) -> str:
    t = run.timing
    timing = (
        f"at least {t.get('min_rounds', '?')} rounds and {t.get('max_time', '?')} s per "
        f"benchmark, rounds of at least {duration(float(t.get('min_time', 0)))}, "
        f"warm-up {'on' if t.get('warmup') else 'off'}, garbage collector "
        f"{'off' if t.get('disable_gc') else 'on'}, timer {t.get('timer', '?')}"
    )
    return (
        "# Benchmark report\n\n"
        f"Written by `kinematics bench` from `{json_name}` (pytest-benchmark "
        f"{run.pytest_benchmark}); run {run.datetime}, commit {run.commit}.\n\n"
        f"Timing: {timing}. Medians and IQRs are per unit of work (one solve, one target of "
        "a set, one configuration of a batch). Speed-ups divide the group's ikpy median by the "
        "row's; the last column divides the row's median by MuJoCo FK's, both from this run, "
        "so they compare across machines. Errors and success are judged by MuJoCo FK.\n"
    )


def _machine(run: BenchRun) -> str:
    m = run.machine
    cores = DASH if m.cores is None else str(m.cores)
    load, after = (
        DASH if x is None else f"{x:.2f}" for x in (m.load_average, m.load_average_after)
    )
    kernels = ", ".join(f"{k} {duration(t)}" for k, t in kernel_medians(run).items())
    spread = reference_spread(run)
    reference = DASH if spread is None else f"{kernels} (spread {100 * spread:.1f} %)"
    rows = [
        ["CPU", f"{m.cpu} ({cores} cores)"],
        ["system", m.system],
        ["Python", m.python],
        ["numpy", f"{m.version('numpy')} (BLAS: {m.blas})"],
        ["ikpy / mujoco / scipy", " / ".join(m.version(p) for p in ("ikpy", "mujoco", "scipy"))],
        ["peers: pin / mink / daqp", " / ".join(m.version(p) for p in ("pin", "mink", "daqp"))],
        ["load average at start (1 min)", load],
        # The rows that ``bench compare`` reads.
        ["load average at end (1 min)", after],
        ["CPU frequency scaling", m.frequency],
        ["reference kernels (median, IQR / median)", reference],
    ]
    return "## Machine\n\n" + markdown_table(["", ""], rows, numeric=False)


def _group(run: BenchRun, group: str) -> str:
    rows = run.in_group(group)
    title = group_title(group)
    units = {(r.unit, r.units) for r in rows if r.units > 1}
    note = "".join(
        f" One round of a `{unit}` row handles {count} {unit}s; its times are per {unit}."
        for unit, count in sorted(units)
    )
    if not any(r.row == REFERENCE_ROW for r in rows):
        note += " No ikpy row in this group: no speed-ups."
    table = markdown_table(_COLUMNS, [_cells(run, r) for r in report_order(rows)])
    intro = f"{note.strip()}\n\n" if note else ""
    return f"## {title} (`{group}`)\n\n{intro}{table}"


def _cells(run: BenchRun, row: BenchRow) -> list[str]:
    error = scientific(row.error_m, "m")
    if row.orientation_error_rad is not None:
        error += f", {scientific(row.orientation_error_rad, 'rad')}"
    if row.median_error_m is not None and row.units > 1:
        error += f" (median {scientific(row.median_error_m, 'm')})"
    success = (
        DASH
        if row.success_rate is None
        else f"{percent(row.success_rate)} ({row.solved}/{row.units})"
    )
    return [
        row.row,
        duration(row.median_s),
        duration(row.iqr_s),
        str(row.rounds),
        f"{row.ops:,.0f}",
        error,
        success,
        scientific(row.tolerance_m, "m"),
        factor(speed_up(run, row)),
        factor(run.per_control(row)),
    ]


def growth_table(run: BenchRun) -> tuple[list[float], dict[str, dict[float, BenchRow]]]:
    """The tolerance group's tolerances [m], loosest first, and solver -> tolerance -> row."""
    series: dict[str, dict[float, BenchRow]] = {}
    for row in run.in_group(Group.IK_TOLERANCE):
        if row.tolerance_m is not None:
            series.setdefault(row.series, {})[row.tolerance_m] = row
    tolerances = sorted({t for rows in series.values() for t in rows}, reverse=True)
    return tolerances, series


def _growth(run: BenchRun) -> str:
    tolerances, series = growth_table(run)
    header = ["solver", *(f"{t:.0e} m" for t in tolerances)]
    table = [
        [name, *(_growth_cell(rows.get(t)) for t in tolerances)] for name, rows in series.items()
    ]
    return (
        "## Time per target against the tolerance\n\n"
        "The sampled position targets solved to each tolerance (median time per target, and "
        "the share solved); the chart plots the same figures.\n\n" + markdown_table(header, table)
    )


def _growth_cell(row: BenchRow | None) -> str:
    """A tolerance table cell: time per target and share solved, or a dash."""
    return DASH if row is None else f"{duration(row.median_s)} ({percent(row.success_rate)})"


def _skipped(run: BenchRun) -> str:
    reasons: dict[str, list[str]] = {}
    for skip in run.skipped:
        reasons.setdefault(skip.reason, []).append(skip.test)
    lines = [
        f"- {reason} ({len(tests)} benchmark{'s' if len(tests) > 1 else ''}: "
        f"{', '.join(f'`{t}`' for t in tests)})"
        for reason, tests in reasons.items()
    ]
    return "## Not measured\n\nThese benchmarks were skipped, so their rows are absent:\n\n" + (
        "\n".join(lines) + "\n"
    )


def _floors(run: BenchRun) -> str:
    lines = [f"- {f.claim}: **{f.verdict.value}**" for f in floors(run)]
    return "## Floors\n\n" + "\n".join(lines) + "\n"


# Issue 21: the batched closed form within this many times the bare batched EAIK call on the
# batch, and its cost per pose flat within this factor from FLAT_FROM poses to the largest.
BATCHED_OVERHEAD = 2.0
FLAT_FACTOR = 1.5
FLAT_FROM = 1_000
ANALYTIC_BATCHED = ANALYTIC_ROW + BATCHED_SUFFIX


def pose_floors(run: BenchRun) -> list[Floor]:
    """The pose floors of issue 21, judged on this run.

    Ours-pose against each numeric peer's pose row, at every task target and on the sets
    where the group has that row; the batched closed form on the batch against ikpy's
    full-pose IK and the bare batched call; a flat cost per pose in the batch-size group.
    """
    out = []
    for group in [g for g in run.groups() if target_of(g) is not None] + list(PEER_SETS):
        name = target_of(group)
        where = f"at {name!r}" if name is not None else f"per pose in `{group}`"
        if (ours := run.find(group, "ours" + POSE_SUFFIX)) is not None:
            peers = [p + POSE_SUFFIX for p in NUMERIC_PEERS]
            out += [_ahead_of(run, ours, p, where) for p in peers if run.find(group, p) is not None]
    batched = run.find(Group.IK_BATCH, ANALYTIC_BATCHED)
    if batched is not None:
        where = f"per pose in `{Group.IK_BATCH}`"
        out += [
            _against(
                run,
                batched,
                IKPY_POSE_ROW,
                f"{ANALYTIC_BATCHED} >= {ANALYTIC_FLOOR:.0f}x faster than ikpy's full-pose IK "
                + where,
                ANALYTIC_FLOOR,
                faster=True,
            ),
            _against(
                run,
                batched,
                EAIK_ROW + BATCHED_SUFFIX,
                f"{ANALYTIC_BATCHED} within {BATCHED_OVERHEAD:.0f}x of eaik-batched {where}",
                BATCHED_OVERHEAD,
                faster=False,
                solver=ANALYTIC_BATCHED,
            ),
        ]
    return out + [_flat(series, rows) for series, rows in batch_sizes(run).items()]


def batch_sizes(run: BenchRun) -> dict[str, dict[int, BenchRow]]:
    """The batch-size group: series -> batch size -> row."""
    series: dict[str, dict[int, BenchRow]] = {}
    for row in run.in_group(Group.IK_GROWTH):
        series.setdefault(row.series, {})[row.units] = row
    return series


def _spread(rows: dict[int, BenchRow]) -> tuple[float, int, int] | None:
    """Largest over smallest median per pose from FLAT_FROM poses up, and that size range."""
    sizes = sorted(size for size in rows if size >= FLAT_FROM)
    if len(sizes) < 2:
        return None
    medians = [rows[size].median_s for size in sizes]
    return max(medians) / min(medians), sizes[0], sizes[-1]


def _flat(series: str, rows: dict[int, BenchRow]) -> Floor:
    """The series' cost per pose flat within FLAT_FACTOR from FLAT_FROM poses up.

    The analytic series must also solve every pose; the others' success is their column.
    """
    claim = f"{series}: cost per pose flat within {FLAT_FACTOR}x"
    spread = _spread(rows)
    if spread is None:
        return Floor(
            f"{claim} (fewer than two batches of {FLAT_FROM:,} poses or more)", Verdict.NOT_MEASURED
        )
    ratio, low, high = spread
    solved = all(r.solved == r.units for r in rows.values())
    return Floor(
        f"{claim} from {low:,} to {high:,} poses: largest / smallest {factor(ratio)}",
        Verdict.MET
        if ratio <= FLAT_FACTOR and (solved or not series.startswith(ANALYTIC_ROW))
        else Verdict.MISSED,
    )


def batch_size_section(run: BenchRun) -> str:
    """The batch-size table: median time per pose by size, the peak RSS at the largest."""
    series = batch_sizes(run)
    sizes = sorted({size for rows in series.values() for size in rows})
    table = [
        [
            name,
            *(DASH if (r := rows.get(size)) is None else duration(r.median_s) for size in sizes),
            _memory(rows[max(rows)]),
            DASH if (spread := _spread(rows)) is None else factor(spread[0]),
        ]
        for name, rows in series.items()
    ]
    header = [
        "row",
        *(f"{size:,}" for size in sizes),
        "peak RSS (largest)",
        f"spread >= {FLAT_FROM:,}",
    ]
    return (
        "## Time per pose against the batch size\n\n"
        "Median time per pose over batches of FK-sampled poses from the zero seed; the peak "
        "resident set size of the process over the largest batch's rounds, and its size when "
        f"they started; the spread is the largest over the smallest time per pose from "
        f"{FLAT_FROM:,} poses up (flat: <= {FLAT_FACTOR}x).\n\n" + markdown_table(header, table)
    )


def _memory(row: BenchRow) -> str:
    """The peak resident set size over a row's rounds, and the size they started from."""
    if row.peak_rss_mb is None:
        return DASH
    before = "" if row.rss_before_mb is None else f" (from {row.rss_before_mb:,.0f} MB)"
    return f"{row.peak_rss_mb:,.0f} MB{before}"
