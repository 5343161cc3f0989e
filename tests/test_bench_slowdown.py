"""``KINEMATICS_BENCH_SLOWDOWN``, the self-test of ``bench compare``, and the reference workload.

The end-to-end self-test (two real runs, ~1 min) is marked slow: ``pytest --slow``.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest

from arm_kinematics_gate.bench.compare import compare_runs
from arm_kinematics_gate.bench.reference import REPEATS, Kernel, ReferenceWorkload, reference_time
from arm_kinematics_gate.bench.results import load_run
from arm_kinematics_gate.bench.runner import Timing, run_benchmarks
from arm_kinematics_gate.bench.suite.slowdown import VARIABLE, Slowdown
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import BenchmarkOptionError
from tests.arms import CX4_SPEC

ARM = ArmConfig(CX4_SPEC, name="cx4")


def test_a_slowdown_names_a_solver_and_a_factor() -> None:
    """``ours:1.3`` is ours, 1.3 times as long."""
    assert Slowdown.parse("ours:1.3") == Slowdown("ours", 1.3)


@pytest.mark.parametrize(
    ("value", "problem"),
    [
        ("nobody:1.3", "SOLVER one of 'analytic', 'dls-mujoco'"),
        ("ours", "FACTOR must be a finite number > 1"),
        ("ours:fast", "FACTOR must be a finite number > 1"),
        ("ours:0.5", "FACTOR must be a finite number > 1"),
        ("ours:inf", "FACTOR must be a finite number > 1"),
    ],
)
def test_a_bad_slowdown_is_a_typed_error_naming_the_choices(value: str, problem: str) -> None:
    """An unknown solver lists the solvers; a factor must be a finite number > 1."""
    with pytest.raises(BenchmarkOptionError, match=VARIABLE) as info:
        Slowdown.parse(value)
    assert problem in str(info.value)


def test_bench_with_a_bad_slowdown_is_one_line_and_exit_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Refused before the benchmarks start."""
    monkeypatch.setenv(VARIABLE, "ours:1")
    assert main(["bench", "--spec", str(CX4_SPEC), "--output-dir", str(tmp_path), "-q"]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"kinematics: error: {VARIABLE}='ours:1' is invalid")


class _Solver:
    def __init__(self, name: str, clock: list[float]) -> None:
        self.name = name
        self.clock = clock

    def solve(self, target: Any) -> Any:
        self.clock[0] += 1.0  # one second of CPU time
        return target


def test_the_named_solver_lasts_factor_times_as_long_and_no_other(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """By clocks that each read advances 1 ms: 1.3 s for ours' 1 s solve, 1 s for ikpy's."""
    clock = [0.0]

    def read() -> float:
        clock[0] += 1e-3
        return clock[0]

    monkeypatch.setattr(time, "perf_counter", read)
    slowed = Slowdown("ours", 1.3).wrap(_Solver.solve)
    for name, lasts in (("ours", 1.3), ("ikpy", 1.0)):
        solver = _Solver(name, clock)
        start = clock[0]
        assert slowed(solver, "target") == "target"
        assert lasts - 5e-3 <= clock[0] - start <= lasts + 5e-3


def test_the_reference_times_each_kernel_interleaved_and_takes_their_geometric_mean() -> None:
    """REPEATS times per kernel, all three; kernels whose 10th percentiles are 1, 4, 16 ms: 4 ms."""
    times = ReferenceWorkload().measure()
    assert set(times) == {k.value for k in Kernel}
    assert all(len(v) == REPEATS and min(v) > 0 for v in times.values())
    assert reference_time({"a": [1e-3, 1e-3], "b": [4e-3], "c": [16e-3, 16e-3, 17e-3]}) == (
        pytest.approx(4e-3, rel=1e-12)
    )


@pytest.mark.slow
def test_a_run_with_ours_slowed_is_flagged_in_ours_rows_and_no_other(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two real runs of the FK and PICK groups, the second with ours 3x slower: as a user would.

    3x rather than the documented 1.3x: a margin no load on a shared machine can close.
    """
    timing = Timing(min_rounds=5, max_time_s=0.2, min_time_s=1e-3)
    selection = "fk or (ik_targets and pick)"
    base = run_benchmarks(ARM, tmp_path / "a", timing, keyword=selection)
    monkeypatch.setenv(VARIABLE, "ours:3")
    slowed = run_benchmarks(ARM, tmp_path / "c", timing, keyword=selection)
    assert base.json is not None
    assert slowed.json is not None
    comparison = compare_runs(load_run(base.json), load_run(slowed.json))
    assert {r.key for r in comparison.regressions} == {
        "ik-target-pick/ours",
        "ik-target-pick/ours-pose",
    }
    assert main(["bench", "compare", str(base.json), str(slowed.json)]) == 1
