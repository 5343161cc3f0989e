"""A benchmark run in several passes: merged into one run, judged by the spread between passes."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from arm_kinematics_gate.bench.compare import Verdict, compare_runs
from arm_kinematics_gate.bench.passes import merge_passes
from arm_kinematics_gate.bench.reference import Kernel
from arm_kinematics_gate.bench.results import parse_run
from arm_kinematics_gate.bench.runner import Mode, Timing
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import BenchmarkOptionError
from tests.arms import CX4_SPEC
from tests.bench_runs import TYPICAL, in_passes, synthetic_run

KEY = "ik-sampled/ours"


def test_passes_merge_into_one_run_of_every_round_and_reference_time_in_order() -> None:
    """Three passes: each row's rounds and reference are the passes' in turn, stats recomputed."""
    passes = [synthetic_run(TYPICAL, rounds=10 + k) for k in range(3)]
    passes[2]["machine_info"]["kinematics"]["load_average_after"] = 1.75
    merged = merge_passes(passes)
    run = parse_run(merged, "merged")
    row = run.find("ik-sampled", "ours")
    assert row is not None
    assert row.pass_rounds == (10, 11, 12)
    assert row.rounds == len(row.data) == 33
    firsts = [p["benchmarks"][4]["stats"]["data"] for p in passes]
    assert list(row.data) == [t / row.units for pass_data in firsts for t in pass_data]
    assert [len(rounds) for rounds, _ in row.passes()] == [10, 11, 12]
    assert all(set(reference) == {k.value for k in Kernel} for _, reference in row.passes())
    assert row.median_s == pytest.approx(sorted(row.data)[16])
    assert run.machine.load_average == 0.25
    assert run.machine.load_average_after == 1.75
    assert merged["machine_info"]["kinematics"]["passes"] == 3


def test_a_row_timed_in_the_first_pass_alone_keeps_that_pass() -> None:
    """A row absent from the later passes (one round per run) is the first pass's alone."""
    first = synthetic_run(TYPICAL)
    later = copy.deepcopy(first)
    later["benchmarks"] = [b for b in later["benchmarks"] if b["extra_info"]["row"] != "ikpy"]
    run = parse_run(merge_passes([first, later, later]), "merged")
    once = run.find("ik-sampled", "ikpy")
    twice = run.find("ik-sampled", "ours")
    assert once is not None
    assert twice is not None
    assert (once.pass_rounds, twice.pass_rounds) == ((30,), (30, 30, 30))


def test_no_passes_is_an_error() -> None:
    """A run has at least one pass: a typed error naming the option otherwise."""
    with pytest.raises(ValueError, match="at least one pass"):
        merge_passes([])
    with pytest.raises(BenchmarkOptionError, match="--passes"):
        Timing(min_rounds=1, max_time_s=1.0, min_time_s=1e-3, passes=0)


def test_one_slow_pass_of_three_moves_the_figure_by_nothing() -> None:
    """The figure is the median over the passes: a pass 40 % slow leaves it, and is no regression.

    Drawn passes may hold the slow one twice, so the interval says how uncertain one slow pass
    in three makes the row: too noisy to judge.
    """
    a = parse_run(in_passes(TYPICAL, (1.0, 1.0, 1.0)), "a")
    b = parse_run(in_passes(TYPICAL, (1.0, 1.4, 1.0)), "b")
    row = next(r for r in compare_runs(a, b).rows if r.key == KEY)
    assert row.change == pytest.approx(0.0, abs=1e-12)
    assert row.interval is not None
    assert row.interval[1] > 0.3
    assert row.verdict is Verdict.TOO_NOISY


def test_passes_that_disagree_widen_the_interval_beyond_the_rounds_alone() -> None:
    """Passes 6 % apart give a wider interval than rounds alone; both hold the true change."""
    base = parse_run(in_passes(TYPICAL, (1.0, 1.0, 1.0)), "base")
    agree = parse_run(in_passes(TYPICAL, (1.1, 1.1, 1.1)), "agree")
    disagree = parse_run(in_passes(TYPICAL, (1.04, 1.1, 1.16)), "disagree")
    width = {}
    for name, run in (("agree", agree), ("disagree", disagree)):
        row = next(r for r in compare_runs(base, run).rows if r.key == KEY)
        assert row.interval is not None
        low, high = row.interval
        assert low <= 0.1 + 1e-9 <= high + 1e-9
        width[name] = high - low
    assert width["disagree"] > width["agree"] + 0.05


def test_a_slowdown_in_every_pass_is_flagged_and_one_in_a_single_pass_is_not() -> None:
    """Every row 1.3x in all three passes regresses; 1.3x in one pass of three does not."""
    base = parse_run(in_passes(TYPICAL, (1.0, 1.0, 1.0)), "base")
    for factors, verdict in (
        ((1.3, 1.3, 1.3), Verdict.REGRESSED),
        ((1.0, 1.3, 1.0), Verdict.TOO_NOISY),
    ):
        run = parse_run(in_passes(TYPICAL, factors), "b")
        assert {r.verdict for r in compare_runs(base, run).rows} == {verdict}


def test_the_full_run_has_three_passes_sharing_its_rounds_and_quick_one() -> None:
    """Full: 3 passes of 10 rounds and 1 s each (30 rounds, 3 s a row); quick: 1 pass."""
    full, quick = Timing.for_mode(Mode.FULL), Timing.for_mode(Mode.QUICK)
    assert (full.passes, quick.passes) == (3, 1)
    each = full.per_pass()
    assert (each.min_rounds, each.max_time_s, each.passes) == (10, 1.0, 1)
    assert quick.per_pass() == quick


@pytest.mark.parametrize("passes", ["0", "-1"])
def test_bad_passes_on_the_command_line_exit_2(
    tmp_path: Path, passes: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """--passes must be a whole number >= 1: one error line, exit 2, nothing run."""
    argv = ["bench", "--spec", str(CX4_SPEC), f"--passes={passes}", "--output-dir", str(tmp_path)]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(f"kinematics: error: --passes={passes} is invalid")
    assert not list(tmp_path.iterdir())
