"""``kinematics bench compare``: saved runs side by side, regressions by same-run ratios."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from arm_kinematics_gate.bench.compare import check_threshold, compare_runs
from arm_kinematics_gate.bench.results import load_run
from arm_kinematics_gate.bench.storage import resolve_run
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import BenchmarkOptionError, BenchmarkRunError
from tests.bench_runs import MACHINE, TYPICAL, WITH_PEERS, save, slowed, synthetic_run


def compare(tmp_path: Path, *args: str) -> int:
    return main(["bench", "compare", *args, "--output-dir", str(tmp_path)])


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
    assert (
        "| ik-target-pick/ours | 250 µs | 250 µs | 0.01 | 0.01 | +0.0 % | 50 | 50 | +0.0 % | ok |"
        in out
    )
    assert "no figure regressed past +25 %" in out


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
    """A copy of a run with ours 40 % slower at PICK is a regression of both of its figures."""
    doctored = slowed(synthetic_run(TYPICAL), 1.4, only="ik-target-pick/ours")
    save(storage, "0003_slower", doctored)
    assert compare(tmp_path, "base", "slower") == 1
    out = capsys.readouterr().out
    row = "| ik-target-pick/ours | 250 µs | 350 µs | 0.01 | 0.014 | +40.0 % | 50 | 70 | +40.0 % |"
    assert f"{row} REGRESSED |" in out
    assert "2 figure(s) regressed past +25 %" in out
    assert out.count("REGRESSED") == 1


def test_doctored_json_file_is_compared_by_path(tmp_path: Path) -> None:
    """Runs can be JSON paths anywhere, e.g. benchmark.json against an edited copy."""
    a = save(tmp_path, "a", synthetic_run(TYPICAL), machine="x")
    b = save(tmp_path, "b", slowed(synthetic_run(TYPICAL), 2.0, only="fk/mujoco"), machine="x")
    # A slower control makes every other row look relatively faster: only the control regressed.
    comparison = compare_runs(load_run(a), load_run(b))
    assert {(f.key, f.figure.value) for f in comparison.regressions} == {
        ("fk/mujoco", "median / ikpy")
    }
    assert compare(tmp_path, str(a), str(b)) == 1


def test_a_uniformly_slower_machine_is_not_a_regression(tmp_path: Path, storage: Path) -> None:
    """Every median three times longer (another machine) leaves every ratio as it was."""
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
    assert "| ik-target-pick/dls-mujoco | 400 µs | — |" in capsys.readouterr().out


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
    assert "Test CPU 9000, 8 cores" in out
    assert "Arm Neoverse, 64 cores" in out
    assert out.count("load at start 0.25") == 2


def test_peer_and_tolerance_rows_compare_by_both_ratios(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The new rows carry both figures; a slower pinocchio row relative to ikpy is flagged."""
    save(storage, "0003_peers", synthetic_run(WITH_PEERS))
    doctored = slowed(synthetic_run(WITH_PEERS), 1.5, only="ik-tolerance/ours @ 1e-12 m")
    save(storage, "0004_slower", doctored)
    assert compare(tmp_path, "peers", "slower") == 1
    out = capsys.readouterr().out
    assert "| ik-target-pick/pinocchio | 400 µs | 400 µs | 0.016 | 0.016 | +0.0 % |" in out
    # No ikpy row in the tolerance group: its rows are compared by the MuJoCo FK ratio alone.
    row = "| ik-tolerance/ours @ 1e-12 m | 160 µs | 240 µs | — | — | — | 32 | 48 | +50.0 % |"
    assert f"{row} REGRESSED |" in out


def test_a_run_without_the_peers_extra_lists_their_rows_as_absent(
    tmp_path: Path, storage: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Against a run with peers, a run without them is not a regression: the rows are only in A."""
    save(storage, "0003_peers", synthetic_run(WITH_PEERS))
    assert compare(tmp_path, "peers", "base") == 0
    out = capsys.readouterr().out
    assert "| ik-sampled/mink | 600 µs | — |" in out
    assert out.count("only in A") == len(WITH_PEERS) - len(TYPICAL)
