"""The benchmark report: per-unit times, same-run speed-ups, floors, machine header, chart."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.bench.chart import chart_png
from arm_kinematics_gate.bench.markdown import Floor, Verdict, floors, render_bench_report
from arm_kinematics_gate.bench.results import load_run, parse_run
from arm_kinematics_gate.bench.schema import fk_extra_info, ik_extra_info
from arm_kinematics_gate.errors import BenchmarkFileError
from arm_kinematics_gate.ik import IKResult, SolverName
from tests.bench_runs import TYPICAL, WITH_ANALYTIC, WITH_PEERS, slowed, synthetic_run

MISSING_PIN = "solver 'pinocchio' needs 'pin', which is not installed: pip install '...[peers]'"


def typical_report() -> str:
    return render_bench_report(parse_run(synthetic_run(TYPICAL), "typical.json"))


def table_row(report: str, section: str, row: str) -> list[str]:
    """The cells of a row in the table of the section whose heading contains ``section``."""
    body = report.split(section, 1)[1].split("\n## ", 1)[0]
    line = next(li for li in body.splitlines() if li.startswith(f"| {row} |"))
    return [cell.strip() for cell in line.strip("|").split("|")]


def test_set_rows_are_reported_per_target_with_speed_up_over_the_groups_ikpy_row() -> None:
    """A 50-target round of 10 ms is 200 µs per target, 100x the ikpy row's 20 ms."""
    cells = table_row(typical_report(), "(`ik-sampled`)", "ours")
    assert cells[1] == "200 µs"
    assert cells[2] == "20 µs"  # IQR, per target too
    assert cells[-2] == "100x"
    assert cells[-1] == "40x"  # 200 µs over MuJoCo FK's 5 µs


def test_batched_fk_is_reported_per_configuration() -> None:
    """1.5 ms for 1,000 configurations is 1.5 µs each: 20x ikpy's single-configuration FK."""
    cells = table_row(typical_report(), "(`fk`)", "hand-batched")
    assert cells[1] == "1.5 µs"
    assert cells[-2] == "20x"


def test_error_and_success_come_from_extra_info() -> None:
    """Worst error, median error, solved count and tolerance are shown as recorded."""
    cells = table_row(typical_report(), "(`ik-sampled`)", "ikpy")
    assert cells[5] == "2.0e-10 m (median 1.0e-13 m)"
    assert cells[6] == "96 % (48/50)"
    assert cells[7] == "1.0e-09 m"


def test_header_names_cpu_cores_python_numpy_blas_versions_load_and_reference() -> None:
    """The machine table carries what the timings depend on."""
    report = typical_report()
    for text in (
        "| CPU | Test CPU 9000 (8 cores) |",
        "| Python | CPython 3.11.7 |",
        "| numpy | 2.4.6 (BLAS: scipy-openblas 0.3.31) |",
        "| ikpy / mujoco / scipy | 4.2.1 / 4.0.1 / 1.17.1 |",
        "| load average at start (1 min) | 0.25 |",
        "| load average at end (1 min) | 0.50 |",
        "| CPU frequency scaling | governor performance, 3000 of 3000 MHz |",
        "| reference kernels (median, IQR / median) | mujoco 250 µs, numpy 250 µs, python 250 µs"
        " (spread 2.0 %) |",
        "commit 0123456789ab",
        "at least 30 rounds and 3.0 s per benchmark",
    ):
        assert text in report


@pytest.mark.parametrize(
    ("ours_slowdown", "verdict", "goal"),
    [
        (0.6, Verdict.MET, "goal met"),
        (1.0, Verdict.MET, "goal 150x missed"),
        (3.0, Verdict.MISSED, ""),
    ],
)
def test_ours_floor_is_50x_and_goal_150x_over_ikpy_at_a_task_target(
    ours_slowdown: float, verdict: Verdict, goal: str
) -> None:
    """Our solver at 167x meets floor and goal; at 100x only the floor; at 33x neither."""
    run = parse_run(slowed(synthetic_run(TYPICAL), ours_slowdown, only="ik-target-pick/ours"), "x")
    (ours,) = [f for f in floors(run) if f.claim.startswith("ours vs ikpy")]
    assert ours.verdict is verdict
    assert goal in ours.claim


def test_chapter_dls_floor_compares_with_its_18x() -> None:
    """dls-mujoco at 62.5x over ikpy beats the chapter's 18x (0.96 ms vs 17.6 ms)."""
    (dls,) = [f for f in floors(parse_run(synthetic_run(TYPICAL), "x")) if "DLS" in f.claim]
    assert dls.verdict is Verdict.MET
    assert "62.5x" in dls.claim
    assert "the chapter, at the CX4's PICK: 18x, 960 µs vs 17.6 ms" in dls.claim


def test_missing_rows_make_floors_not_measured_and_speed_ups_dashes() -> None:
    """A run without ikpy rows (e.g. bench -k fk) reports what it has and says what it lacks."""
    run = parse_run(synthetic_run({"fk/mujoco": (5e-6, 1, None)}), "x")
    report = render_bench_report(run)
    assert table_row(report, "(`fk`)", "mujoco")[-2] == "—"
    assert {f.verdict for f in floors(run)} == {Verdict.NOT_MEASURED}


def test_extra_info_written_by_benchmarks_reads_back() -> None:
    """ik_extra_info / fk_extra_info produce exactly what the reader parses."""
    results = [
        IKResult(np.zeros(6), True, e, None, 8, SolverName.OURS, True, 1e-9, None)
        for e in (1e-10, 3e-10)
    ]
    doc = synthetic_run({"ik-sampled/ours": (1e-3, 2, 2), "fk/hand": (1e-4, 1, None)})
    doc["benchmarks"][0]["extra_info"] = ik_extra_info("ours", results)
    doc["benchmarks"][1]["extra_info"] = fk_extra_info("hand", 1, 2e-16)
    ours, hand = parse_run(doc, "x").rows
    assert (ours.row, ours.unit, ours.units, ours.solved) == ("ours", "target", 2, 2)
    assert (ours.error_m, ours.median_error_m, ours.median_s) == (3e-10, 2e-10, 0.5e-3)
    assert (hand.row, hand.error_m, hand.success_rate) == ("hand", 2e-16, None)


def test_foreign_json_without_extra_info_reports_calls() -> None:
    """Benchmarks of another suite fall back to their test names, one call per unit."""
    doc = synthetic_run({"misc/x": (1e-3, 1, None)})
    doc["benchmarks"][0]["extra_info"] = {}
    del doc["machine_info"]["kinematics"]
    run = parse_run(doc, "x")
    assert (run.rows[0].row, run.rows[0].unit) == ("test_x", "call")
    assert run.machine.cpu == "from cpuinfo"
    assert "| test_x | 1 ms |" in render_bench_report(run)


@pytest.mark.parametrize(
    ("content", "problem"),
    [("{not json", "not readable as JSON"), ('{"machine_info": {}}', "not a pytest-benchmark")],
)
def test_unreadable_results_raise_benchmark_file_error(
    tmp_path: Path, content: str, problem: str
) -> None:
    """A file that is not pytest-benchmark JSON is a typed error naming the file."""
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(BenchmarkFileError, match=problem) as info:
        load_run(path)
    assert "bad.json" in str(info.value)


def test_chart_is_a_png_that_grows_with_the_rows(tmp_path: Path) -> None:
    """The chart is a PNG whose height follows the number of rows (one bar each)."""
    heights = []
    for rows in (1, 3):
        keys = list(TYPICAL)[:rows]
        data = chart_png(parse_run(synthetic_run({k: TYPICAL[k] for k in keys}), "x"))
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        heights.append(int.from_bytes(data[20:24], "big"))  # IHDR height
    assert heights[1] > heights[0]


def test_report_is_a_function_of_the_json(tmp_path: Path) -> None:
    """The same JSON gives the same report, whether read from a file or a document."""
    doc = synthetic_run(TYPICAL)
    path = tmp_path / "benchmark.json"
    path.write_text(json.dumps(doc))
    assert render_bench_report(load_run(path)) == render_bench_report(parse_run(doc, str(path)))


def peer_floors(run_doc: dict[str, object]) -> dict[str, Verdict]:
    """The floors of ours against the peers, by claim prefix up to the colon."""
    run = parse_run(run_doc, "x")
    return {
        f.claim.split(":")[0].split(" (")[0]: f.verdict
        for f in floors(run)
        if f.claim.startswith("ours faster than")
    }


def test_ours_is_judged_against_each_peer_at_the_targets_and_on_the_sets() -> None:
    """Faster than pinocchio and mink at PICK and per sampled target, solving all: met.

    The run has no batch group, so no floor is claimed there.
    """
    verdicts = peer_floors(synthetic_run(WITH_PEERS))
    assert verdicts == {
        "ours faster than pinocchio at 'pick'": Verdict.MET,
        "ours faster than mink at 'pick'": Verdict.MET,
        "ours faster than pinocchio per target in `ik-sampled`": Verdict.MET,
        "ours faster than mink per target in `ik-sampled`": Verdict.MET,
    }


def test_ours_slower_than_a_peer_is_a_missed_floor() -> None:
    """Ours at PICK 2x slower (0.5 ms) than pinocchio's 0.4 ms misses that floor only."""
    doc = slowed(synthetic_run(WITH_PEERS), 2.0, only="ik-target-pick/ours")
    verdicts = peer_floors(doc)
    assert verdicts["ours faster than pinocchio at 'pick'"] is Verdict.MISSED
    assert verdicts["ours faster than mink at 'pick'"] is Verdict.MET


def test_absent_peers_are_not_measured_and_the_report_says_why() -> None:
    """Without [peers] the floors name the skip reason and a section lists the skipped rows."""
    skipped = (("test_peer_at_the_task_target[cx4-pick-pinocchio-position]", MISSING_PIN),)
    run = parse_run(synthetic_run(TYPICAL, skipped=skipped), "x")
    (floor,) = [f for f in floors(run) if f.claim.startswith("ours faster than pinocchio at")]
    assert floor.verdict is Verdict.NOT_MEASURED
    assert MISSING_PIN in floor.claim
    report = render_bench_report(run)
    section = report.split("## Not measured", 1)[1].split("\n## ", 1)[0]
    assert f"- {MISSING_PIN} (1 benchmark: `{skipped[0][0]}`)" in section


def test_peer_rows_get_speed_ups_and_control_ratios_like_every_row() -> None:
    """pinocchio at PICK: 0.4 ms is 62.5x ikpy's 25 ms and 80x MuJoCo FK's 5 us."""
    report = render_bench_report(parse_run(synthetic_run(WITH_PEERS), "x"))
    cells = table_row(report, "(`ik-target-pick`)", "pinocchio")
    assert (cells[1], cells[-2], cells[-1]) == ("400 µs", "62.5x", "80x")


def test_tolerance_rows_are_tabulated_by_solver_and_tolerance() -> None:
    """One line per solver, one column per tolerance: time per target and share solved."""
    report = render_bench_report(parse_run(synthetic_run(WITH_PEERS), "x"))
    section = report.split("## Time per target against the tolerance", 1)[1]
    assert "| solver | 1e-06 m | 1e-12 m |" in section
    assert "| ours | 100 µs (100 %) | 160 µs (100 %) |" in section
    assert "| pinocchio | 200 µs (100 %) | 400 µs (98 %) |" in section


def test_chart_adds_a_growth_panel_for_the_tolerance_group() -> None:
    """With tolerance rows the chart grows by a log-log panel instead of their bars."""
    plain = chart_png(parse_run(synthetic_run(TYPICAL), "x"))
    growth = chart_png(parse_run(synthetic_run(WITH_PEERS), "x"))
    assert growth[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(growth[20:24], "big") > int.from_bytes(plain[20:24], "big")


def test_rows_are_listed_position_first_with_the_peers_after_ours() -> None:
    """Whatever order they ran in: ikpy, ..., ours, the peers, then the pose rows likewise."""
    keys = [k for k in WITH_PEERS if k.startswith("ik-target-pick/")]
    early_peers = {k: WITH_PEERS[k] for k in sorted(keys, key=lambda k: "pinocchio" not in k)}
    early_peers["ik-target-pick/pinocchio-pose"] = (0.5e-3, 1, 1)
    report = render_bench_report(parse_run(synthetic_run(early_peers), "x"))
    body = report.split("(`ik-target-pick`)", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1].strip() for line in body.splitlines() if line.startswith("| ")]
    assert rows[2:] == ["ikpy", "dls-mujoco", "ours", "pinocchio", "mink", "pinocchio-pose"]


def analytic_floors(run_doc: dict[str, object]) -> list[Floor]:
    return [f for f in floors(parse_run(run_doc, "x")) if f.claim.startswith("analytic")]


@pytest.mark.parametrize(
    ("slowdown", "verdicts"),
    [(0.5, (Verdict.MET, Verdict.MET)), (1.0, (Verdict.MET, Verdict.MISSED))],
)
def test_analytic_is_judged_against_ikpy_pose_and_the_bare_eaik_call_at_a_target(
    slowdown: float, verdicts: tuple[Verdict, Verdict]
) -> None:
    """25 us: 1,200x ikpy-pose's 30 ms, but 5x the bare call's 5 us; 12.5 us meets both."""
    doc = slowed(synthetic_run(WITH_ANALYTIC), slowdown, only="ik-target-pick/analytic")
    ikpy, bare = analytic_floors(doc)
    assert (ikpy.verdict, bare.verdict) == verdicts
    if slowdown == 1.0:
        assert "at 'pick': 1,200x (25 µs vs 30 ms), analytic solving 100 %" in ikpy.claim
        assert "within 3x of the bare eaik call at 'pick': 5x its time (25 µs vs 5 µs)" in (
            bare.claim
        )


def test_analytic_floors_without_the_rows_are_not_measured_and_say_why() -> None:
    """An arm without a decomposition: both floors name the skip reason."""
    reason = "no known analytic IK decomposition for arm 'x': kinematic family 6R-Unknown"
    skipped = (("test_closed_form_at_the_task_target_pose[x-pick-analytic]", reason),)
    run = synthetic_run(TYPICAL, skipped=skipped)
    assert [(f.verdict, reason in f.claim) for f in analytic_floors(run)] == [
        (Verdict.NOT_MEASURED, True),
        (Verdict.NOT_MEASURED, True),
    ]


def test_closed_form_rows_are_not_numeric_peers_and_are_listed_last() -> None:
    """analytic is faster than ours on the sampled set, yet no peer floor compares with it."""
    assert peer_floors(synthetic_run(WITH_ANALYTIC)) == peer_floors(synthetic_run(WITH_PEERS))
    report = render_bench_report(parse_run(synthetic_run(WITH_ANALYTIC), "x"))
    body = report.split("(`ik-sampled`)", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1].strip() for line in body.splitlines() if line.startswith("| ")]
    assert rows[-3:] == ["analytic", "analytic-batched", "eaik"]
    assert table_row(report, "(`ik-sampled`)", "analytic-batched")[1] == "10 µs"  # per pose
