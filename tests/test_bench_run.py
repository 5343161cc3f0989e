"""``kinematics bench``: the pytest-benchmark subprocess, its report files and its saved runs.

One end-to-end check runs the real FK benchmarks (``-k fk``) for one round each: it takes a
few seconds and says nothing about timings. The failure path replaces the subprocess.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
from pathlib import Path

import pytest

from arm_kinematics_gate.bench.compare import compare_runs
from arm_kinematics_gate.bench.reference import REPEATS, Kernel
from arm_kinematics_gate.bench.results import load_run
from arm_kinematics_gate.bench.runner import SUITE, Mode, Timing, pytest_command, run_benchmarks
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import BenchmarkOptionError
from tests.arms import CX4_SPEC, OTHER_ARMS
from tests.bench_runs import MACHINE, TYPICAL, save, slowed, synthetic_run

ARM = ArmConfig(CX4_SPEC, name="cx4")
# One round of each benchmark, no warm-up: enough to produce a real JSON file.
TINY = Timing(min_rounds=1, max_time_s=1e-4, min_time_s=1e-5, warmup=False)


def test_command_times_one_pass_of_the_shipped_suite_on_the_arm_into_json(
    tmp_path: Path,
) -> None:
    """The subprocess times the packaged suite, hermetic, on the arm, as pass 2 of 3, into JSON."""
    timing = Timing.for_mode(Mode.FULL).per_pass()
    command = pytest_command(ARM, tmp_path / "b.json", timing, tmp_path, bench_pass=(2, 3))
    assert command[1:3] == ["-m", "pytest"]
    assert str(SUITE) in command
    assert f"--confcutdir={SUITE}" in command
    assert f"--spec={CX4_SPEC}" in command
    assert f"--benchmark-json={tmp_path / 'b.json'}" in command
    assert "--bench-pass=2/3" in command
    # The run saves the merged passes itself: no child saves into the storage.
    assert not [a for a in command if a.startswith(("--benchmark-save=", "--benchmark-storage"))]
    assert "--benchmark-min-rounds=10" in command


def test_quick_mode_measures_less_than_the_full_run() -> None:
    """--quick lowers the rounds and the time per benchmark."""
    quick, full = Timing.for_mode(Mode.QUICK), Timing.for_mode(Mode.FULL)
    assert quick.min_rounds < full.min_rounds
    assert quick.max_time_s < full.max_time_s


def test_run_writes_three_reports_and_saves_its_passes_as_one_run_without_overwriting(
    tmp_path: Path,
) -> None:
    """A real (tiny) run of two passes writes md, json and png and saves 0002 beside 0001."""
    earlier = save(tmp_path / "benchmarks", "0001_e2e", synthetic_run(TYPICAL))
    before = earlier.read_bytes()
    two_passes = dataclasses.replace(TINY, min_rounds=2, passes=2)
    outcome = run_benchmarks(ARM, tmp_path, two_passes, save="e2e", keyword="fk")
    assert outcome.status == 0
    assert {p.name for p in tmp_path.iterdir()} == {
        "benchmark-cx4.md",
        "benchmark-cx4.json",
        "benchmark-cx4.png",
        "benchmarks",
    }
    assert [p.name for p in outcome.saved] == ["0002_e2e.json"]
    assert outcome.saved[0].parent.name == MACHINE
    assert earlier.read_bytes() == before
    run = load_run(tmp_path / "benchmark-cx4.json")
    assert {r.row for r in run.rows} == {"ikpy", "mujoco", "hand", "hand-batched"}
    assert run.machine.version("mujoco") != "unknown"
    assert run.machine.load_average_after is not None
    # What bench compare judges from, in the report's JSON and in the saved run: every round
    # of both passes, and in each pass each reference kernel timed REPEATS times before the row
    # and as many after it.
    for recorded in (run, load_run(outcome.saved[0])):
        for row in recorded.rows:
            assert len(row.data) == row.rounds == sum(row.pass_rounds)
            assert len(row.pass_rounds) == 2
            assert [
                (sorted(reference), {len(v) for v in reference.values()})
                for _, reference in row.passes()
            ] == [(sorted(k.value for k in Kernel), {2 * REPEATS})] * 2
    assert "| hand-batched |" in (tmp_path / "benchmark-cx4.md").read_text()
    # The real JSON, doctored: MuJoCo FK 3x slower relative to ikpy must be flagged.
    real = json.loads((tmp_path / "benchmark-cx4.json").read_text())
    doctored = slowed(real, 3.0, only="fk/mujoco")
    assert compare_runs(run, load_run(save(tmp_path, "doctored", doctored))).regressions


def test_an_mjcf_and_end_effector_alone_are_benchmarked_without_a_spec(tmp_path: Path) -> None:
    """bench --mjcf --ee: no --spec passed on, a real (tiny) run on a Menagerie arm."""
    ur5e = OTHER_ARMS[0]
    arm = ArmConfig(None, ur5e.mjcf, ur5e.end_effector)
    command = pytest_command(arm, tmp_path / "b.json", TINY, tmp_path)
    assert not [a for a in command if a.startswith("--spec")]
    assert f"--mjcf={ur5e.mjcf}" in command
    outcome = run_benchmarks(arm, tmp_path, TINY, keyword="fk")
    assert outcome.status == 0
    run = load_run(tmp_path / f"benchmark-{ur5e.mjcf.stem}.json")
    assert {r.row for r in run.rows} == {"ikpy", "mujoco", "hand", "hand-batched"}


def test_failed_benchmark_writes_no_report_and_keeps_no_partial_save(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """When a check fails, earlier reports and saves stay and the failed run is not kept."""
    reports = tmp_path / "reports"
    earlier = save(reports / "benchmarks", "0001_good", synthetic_run(TYPICAL))
    (reports / "benchmark-cx4.md").write_text("previous")

    def failing_pytest(command: list[str], **kwargs: object) -> subprocess.CompletedProcess[str]:
        # A benchmark's assertion failed: pytest exits 1 (its JSON holds the failed row).
        json_path = next(a for a in command if a.startswith("--benchmark-json="))
        Path(json_path.partition("=")[2]).write_text(json.dumps(synthetic_run(TYPICAL)))
        return subprocess.CompletedProcess(command, 1)

    monkeypatch.setattr(subprocess, "run", failing_pytest)
    outcome = run_benchmarks(ARM, reports, TINY, save="broken")
    assert (outcome.status, outcome.markdown, outcome.saved) == (1, None, ())
    assert (reports / "benchmark-cx4.md").read_text() == "previous"
    assert sorted(p.name for p in reports.rglob("*.json")) == [earlier.name]
    assert {p.name for p in reports.iterdir()} == {"benchmark-cx4.md", "benchmarks"}


@pytest.mark.parametrize("name", ["", "../escape", "a b", "-dash"])
def test_save_names_must_be_portable_file_names(
    tmp_path: Path, name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A --save name that is not a plain file name is one error line and exit 2."""
    with pytest.raises(BenchmarkOptionError, match="--save"):
        run_benchmarks(ARM, tmp_path, TINY, save=name)
    argv = ["bench", "--spec", str(CX4_SPEC), "--quick", f"--save={name}"]
    assert main([*argv, "--output-dir", str(tmp_path)]) == 2
    assert capsys.readouterr().err.startswith("kinematics: error: --save=")
