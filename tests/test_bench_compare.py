"""``kinematics bench compare``: saved runs side by side, regressions judged from the rounds.

A row's figure is its time over the reference workload timed next to it; a regression is a
change whose bootstrap interval lies above zero and which exceeds the threshold.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from arm_kinematics_gate.bench.compare import Verdict, check_threshold, compare_runs, judge
from arm_kinematics_gate.bench.passes import merge_passes
from arm_kinematics_gate.bench.results import load_run, parse_run
from arm_kinematics_gate.bench.storage import resolve_run
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import BenchmarkOptionError, BenchmarkRunError
from tests.bench_runs import MACHINE, TYPICAL, WITH_PEERS, save, slowed, synthetic_run


def compare(tmp_path: Path, *args: str) -> int:
    return main(["bench", "compare", *args, "--output-dir", str(tmp_path)])


def cells(out: str, key: str) -> list[str]:
    """The cells of a row of the printed table, by its key."""
    (line,) = [x for x in out.splitlines() if x.startswith(f"| {key} |")]
    return [c.strip() for c in line.strip("|").split("|")]


def interval(cell: str) -> tuple[float, float]:
    """An interval cell ("-1.2 % to +3.4 %") as fractions."""
    low, high = cell.split(" to ")
    return float(low.removesuffix(" %")) / 100, float(high.removesuffix(" %")) / 100


@pytest.fixture
def storage(tmp_path: Path) -> Path:
    """A reports/benchmarks folder holding two equal runs, 0001_base and 0002_again."""
    folder = tmp_path / "benchmarks"
    save(folder, "0001_base", synthetic_run(TYPICAL))
    save(folder, "0002_again", synthetic_run(TYPICAL))
    return folder


def test_two_saved_runs_of_the_same_figures_compare_clean(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Two saved runs, named by number and by name, print side by side and exit 0."""
    assert compare(tmp_path, "1", "again") == 0
    out = capsys.readouterr().out
    assert "0001_base.json" in out.splitlines()[0]
    assert "0002_again.json" in out.splitlines()[1]
    row = cells(out, "ik-target-pick/ours")
    # Its 10th percentile, 240 us (rounds 250 us +- 5 %), over the reference next to it: the
    # 10th percentile of kernel times 250 us +- 2 %, 246 us.
    assert row[:6] == ["ik-target-pick/ours", "240 µs", "240 µs", "0.976", "0.976", "+0.0 %"]
    low, high = interval(row[6])
    assert low < 0 < high < 0.25
    assert row[7] == "ok"
    assert "no row regressed past +25 %" in out
    assert "warning" not in out


@pytest.mark.parametrize(
    "args",
    [
        ["bench", "compare", "base", "again", "--output-dir", "{dir}"],
        ["bench", "--output-dir", "{dir}", "compare", "base", "again"],
    ],
)
def test_output_dir_may_be_given_before_or_after_compare(
    tmp_path: Path, storage: Path, args: list[str]
) -> None:
    """`bench --output-dir D compare` and `bench compare --output-dir D` read the same storage."""
    assert main([a.format(dir=tmp_path) for a in args]) == 0


def test_doctored_slower_run_is_flagged_and_exits_1(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A copy of a run with ours 40 % slower at PICK is a regression of that row alone."""
    doctored = slowed(synthetic_run(TYPICAL), 1.4, only="ik-target-pick/ours")
    save(storage, "0003_slower", doctored)
    assert compare(tmp_path, "base", "slower") == 1
    out = capsys.readouterr().out
    row = cells(out, "ik-target-pick/ours")
    assert row[:6] == ["ik-target-pick/ours", "240 µs", "336 µs", "0.976", "1.37", "+40.0 %"]
    assert 0.25 < interval(row[6])[0] < 0.4 < interval(row[6])[1]
    assert row[7] == "REGRESSED"
    assert "1 row(s) regressed past +25 %: ik-target-pick/ours +40.0 %" in out
    assert out.count("| REGRESSED |") == 1


def test_doctored_json_file_is_compared_by_path(tmp_path: Path) -> None:
    """Runs can be JSON paths anywhere, e.g. benchmark.json against an edited copy."""
    a = save(tmp_path, "a", synthetic_run(TYPICAL), machine="x")
    b = save(tmp_path, "b", slowed(synthetic_run(TYPICAL), 2.0, only="fk/mujoco"), machine="x")
    # Each row is over the reference next to it, not over another row: only MuJoCo FK regressed.
    comparison = compare_runs(load_run(a), load_run(b))
    assert [r.key for r in comparison.regressions] == ["fk/mujoco"]
    assert compare(tmp_path, str(a), str(b)) == 1


def test_a_uniformly_slower_machine_is_not_a_regression(tmp_path: Path, storage: Path) -> None:
    """Every median and the reference three times longer (another machine): no change at all."""
    save(storage, "0003_slow_machine", slowed(synthetic_run(TYPICAL, cpu="Old CPU"), 3.0))
    assert compare(tmp_path, "base", "slow_machine") == 0


@pytest.mark.parametrize(("threshold", "status"), [("25", 0), ("10", 1)])
def test_threshold_is_settable(tmp_path: Path, storage: Path, threshold: str, status: int) -> None:
    """A 20 % slowdown passes the default 25 % and fails --threshold 10."""
    save(storage, "0003_20pc", slowed(synthetic_run(TYPICAL), 1.2, only="ik-sampled/ours"))
    assert compare(tmp_path, "base", "20pc", "--threshold", threshold) == status


def test_rows_in_one_run_only_are_listed_not_flagged(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A row that B lacks (or adds) is shown as such and does not fail the comparison."""
    fewer = synthetic_run({k: v for k, v in TYPICAL.items() if k != "ik-target-pick/dls-mujoco"})
    save(storage, "0003_fewer", fewer)
    assert compare(tmp_path, "base", "fewer") == 0
    assert "| ik-target-pick/dls-mujoco | 384 µs | — |" in capsys.readouterr().out


def test_unknown_run_exits_2_listing_the_saved_runs(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An unknown run name is one error line that lists every saved run."""
    assert compare(tmp_path, "base", "nope") == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line == (
        "kinematics: error: benchmark run 'nope': not saved in "
        f"{str(storage)!r}; saved runs: '{MACHINE}/0001_base', '{MACHINE}/0002_again'"
    )


def test_a_name_saved_twice_is_ambiguous_but_its_numbers_are_not(storage: Path) -> None:
    """pytest-benchmark numbers a reused name anew; the name alone then needs the number."""
    save(storage, "0003_base", synthetic_run(TYPICAL))
    with pytest.raises(BenchmarkRunError, match="several saved runs match") as info:
        resolve_run("base", storage)
    assert info.value.candidates == [f"{MACHINE}/0001_base", f"{MACHINE}/0003_base"]
    assert resolve_run("3", storage).name == "0003_base.json"
    assert resolve_run(f"{MACHINE}/0001_base", storage).name == "0001_base.json"


def test_missing_json_path_is_a_typed_error(tmp_path: Path) -> None:
    """A .json path that does not exist is refused like an unknown run name."""
    with pytest.raises(BenchmarkRunError, match="no such file"):
        resolve_run(str(tmp_path / "gone.json"), tmp_path)


@pytest.mark.parametrize("threshold", [0.0, -5.0, math.nan, math.inf])
def test_threshold_must_be_a_finite_positive_percentage(threshold: float) -> None:
    """Zero, negative and non-finite thresholds are refused with a typed error."""
    with pytest.raises(BenchmarkOptionError, match="--threshold"):
        check_threshold(threshold)


def test_bad_threshold_on_the_command_line_exits_2(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--threshold 0` is one error line and exit status 2."""
    assert compare(tmp_path, "base", "again", "--threshold", "0") == 2
    assert capsys.readouterr().err.startswith("kinematics: error: --threshold=0.0 is invalid")


def test_runs_from_two_machines_show_both_machines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each side names its own CPU, cores and versions."""
    folder = tmp_path / "benchmarks"
    save(folder, "0001_here", synthetic_run(TYPICAL), machine="Linux-CPython-3.11-64bit")
    save(
        folder,
        "0001_there",
        synthetic_run(TYPICAL, cpu="Arm Neoverse", cores=64),
        machine="Darwin-CPython-3.12-64bit",
    )
    assert compare(tmp_path, "here", "there") == 0
    out = capsys.readouterr().out
    assert "Test CPU 9000, 8 cores (run on CPU 7)" in out
    assert "Arm Neoverse, 64 cores (run on CPU 63)" in out
    assert out.count("load at start 0.25") == 2


def test_peer_and_tolerance_rows_compare_by_the_reference_next_to_them(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The peers' rows and the tolerance group's (no ikpy row) are judged like any other."""
    save(storage, "0003_peers", synthetic_run(WITH_PEERS))
    doctored = slowed(synthetic_run(WITH_PEERS), 1.5, only="ik-tolerance/ours @ 1e-12 m")
    save(storage, "0004_slower", doctored)
    assert compare(tmp_path, "peers", "slower") == 1
    out = capsys.readouterr().out
    assert cells(out, "ik-target-pick/pinocchio")[:6] == [
        "ik-target-pick/pinocchio",
        "384 µs",
        "384 µs",
        "1.56",
        "1.56",
        "+0.0 %",
    ]
    row = cells(out, "ik-tolerance/ours @ 1e-12 m")
    assert row[1:6] == ["154 µs", "230 µs", "0.624", "0.937", "+50.0 %"]
    assert row[7] == "REGRESSED"


def test_a_run_without_the_peers_extra_lists_their_rows_as_absent(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Against a run with peers, a run without them is not a regression: the rows are only in A."""
    save(storage, "0003_peers", synthetic_run(WITH_PEERS))
    assert compare(tmp_path, "peers", "base") == 0
    out = capsys.readouterr().out
    assert "| ik-sampled/mink | 576 µs | — |" in out
    assert out.count("only in A") == len(WITH_PEERS) - len(TYPICAL)


@pytest.mark.parametrize(
    ("change", "interval", "verdict"),
    [
        (0.40, (0.30, 0.50), Verdict.REGRESSED),  # significant and past the threshold
        (0.40, (-0.05, 0.90), Verdict.TOO_NOISY),  # past the threshold, not significant
        (0.10, (0.08, 0.12), Verdict.OK),  # significant, under the threshold
        (0.00, (-0.20, 0.20), Verdict.TOO_NOISY),  # wider than the threshold
        (-0.40, (-0.50, -0.30), Verdict.FASTER),
        (0.30, None, Verdict.REGRESSED),  # no rounds: the change alone
        (0.20, None, Verdict.OK),
    ],
)
def test_a_row_regresses_only_when_significant_and_past_the_threshold(
    change: float, interval: tuple[float, float] | None, verdict: Verdict
) -> None:
    """The verdict from a change, its interval and the 25 % threshold."""
    assert judge(change, interval, 0.25) is verdict


def test_rows_whose_rounds_spread_widely_are_too_noisy_to_judge_not_flagged(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Five rounds spread +-80 % in B: ours 30 % slower at PICK is said to be too noisy, exit 0."""
    noisy = slowed(synthetic_run(TYPICAL, spread=0.8, rounds=5), 1.3, only="ik-target-pick/ours")
    save(storage, "0003_noisy", noisy)
    assert compare(tmp_path, "base", "noisy") == 0
    out = capsys.readouterr().out
    assert cells(out, "ik-target-pick/ours")[7] == "too noisy to judge"
    assert f"{len(TYPICAL)} row(s) too noisy to judge (interval wider than 25 %)" in out


def test_a_significant_change_under_the_threshold_is_ok(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Ours 10 % slower with rounds 5 % apart: the interval excludes zero, the verdict is ok."""
    save(storage, "0003_10pc", slowed(synthetic_run(TYPICAL), 1.1, only="ik-sampled/ours"))
    assert compare(tmp_path, "base", "10pc") == 0
    row = cells(capsys.readouterr().out, "ik-sampled/ours")
    assert interval(row[6])[0] > 0
    assert row[7] == "ok"


def test_runs_saved_without_rounds_or_reference_are_judged_on_medians_with_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An older run: figures over its MuJoCo FK median, no interval, and the warnings say so."""
    folder = tmp_path / "benchmarks"
    save(folder, "0001_old", synthetic_run(TYPICAL, recorded=False))
    doctored = slowed(synthetic_run(TYPICAL, recorded=False), 1.4, only="ik-sampled/ours")
    save(folder, "0002_older", doctored)
    assert compare(tmp_path, "old", "older") == 1
    out = capsys.readouterr().out
    # 10 ms / 50 targets over MuJoCo FK's 5 us.
    assert cells(out, "ik-sampled/ours")[1:8] == [
        "200 µs",
        "280 µs",
        "40",
        "56",
        "+40.0 %",
        "—",
        "REGRESSED",
    ]
    for name in ("A", "B"):
        assert f"warning: {name} has no reference workload next to its rows" in out
        assert f"warning: {name} kept no rounds (saved without --benchmark-save-data)" in out


def test_runs_of_passes_saved_without_rounds_are_judged_on_their_pass_medians() -> None:
    """Three passes merged without their rounds: each pass's median is its time, no crash."""
    run = merge_passes([synthetic_run(TYPICAL, recorded=False) for _ in range(3)])
    doctored = slowed(run, 1.4, only="ik-sampled/ours")
    comparison = compare_runs(parse_run(run, "a"), parse_run(doctored, "b"))
    verdicts = {row.key: row.verdict for row in comparison.rows}
    assert verdicts.pop("ik-sampled/ours") is Verdict.REGRESSED
    assert set(verdicts.values()) == {Verdict.OK}


def test_runs_that_differ_in_versions_or_ran_busy_are_warned_of(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Another numpy, a load above half the cores and a noisy reference: one warning each."""
    other = synthetic_run(TYPICAL, cores=2)
    ours = other["machine_info"]["kinematics"]
    ours["versions"]["numpy"] = "2.5.0"
    ours["load_average_after"] = 1.9
    for bench in other["benchmarks"]:
        bench["extra_info"]["reference_s"]["python"] = [1e-3, 2e-3, 3e-3]
    save(storage, "0003_other", other)
    assert compare(tmp_path, "base", "other") == 0
    out = capsys.readouterr().out
    assert "warning: A and B differ in numpy 2.4.6 vs 2.5.0" in out
    assert "warning: B ran on a busy machine (load 0.25 at start, 1.90 at end, 2 cores)" in out
    assert "warning: B's reference kernels spread 100.0 % (IQR / median)" in out
    assert out.count("warning") == 3
    assert "frequency governor performance, 3000 of 3000 MHz" in out


def test_rows_with_nothing_to_judge_by_are_said_so_not_flagged(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Another project's JSON: no reference, no MuJoCo FK row; twice as slow is not judged."""
    save(storage, "0003_foreign", synthetic_run({"g/test_x": (1e-3, 1, None)}, recorded=False))
    doctored = slowed(synthetic_run({"g/test_x": (1e-3, 1, None)}, recorded=False), 2.0)
    save(storage, "0004_foreign2", doctored)
    assert compare(tmp_path, "foreign", "foreign2") == 0
    assert cells(capsys.readouterr().out, "g/test_x")[1:] == [
        "1 ms",
        "2 ms",
        "—",
        "—",
        "—",
        "—",
        "no reference to judge by",
    ]
