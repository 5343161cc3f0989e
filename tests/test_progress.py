"""Progress of a child pytest run: the child's events, and the lines a log shows of them."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.progress import LOG_EVERY_S, PLUGIN, Progress, run_watched
from arm_kinematics_gate.verify.junit import Outcome
from arm_kinematics_gate.verify.suite import SuiteOptions, run_suite
from tests.arms import OTHER_ARMS

UR5E = OTHER_ARMS[0]


class Clock:
    """A clock the test sets: seconds since the start."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        """The time set."""
        return self.now


def test_a_log_gets_a_line_per_finished_module_and_at_most_every_10_s() -> None:
    """Lines when a module ends, after 10 s of silence and at the end; each says done / all."""
    out, clock = io.StringIO(), Clock()
    progress = Progress("ur5e", out, live=False, clock=clock)
    progress.event({"total": 3})
    for start, end, nodeid in [(0, 1, "a.py::t1"), (1, 1 + LOG_EVERY_S + 1, "a.py::t2")]:
        clock.now = start
        progress.event({"start": nodeid})
        clock.now = end
        progress.event({"done": nodeid})
    progress.event({"start": "b.py::t3"})
    clock.now += 1
    progress.event({"done": "b.py::t3"})
    assert out.getvalue().splitlines() == [
        "ur5e: 2/3 tests in 12 s, about 6 s left; running a.py::t2",
        "ur5e: 2/3 tests in 12 s, about 6 s left; running b.py::t3",
        "ur5e: 3/3 tests in 13 s",
    ]


def test_a_child_run_reports_its_tests_as_they_finish(tmp_path: Path) -> None:
    """run_watched: the child's total and every finished test reach the progress, in order."""
    (tmp_path / "test_a.py").write_text("def test_1():\n    pass\n\ndef test_2():\n    pass\n")
    (tmp_path / "test_b.py").write_text(
        "import pytest\n\n@pytest.mark.skip\ndef test_3():\n    pass\n"
    )
    seen: list[dict[str, object]] = []

    class Recorder(Progress):
        def event(self, event: dict[str, object]) -> None:
            seen.append(event)
            super().event(event)

    out = io.StringIO()
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)]
    env = {"PATH": "", "PYTHONPATH": ":".join(sys.path)}
    run = run_watched(command, env, Recorder("x", out, live=False), capture=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert seen[0] == {"total": 3}
    done = [e["done"] for e in seen if "done" in e]
    assert [str(d).split("::")[-1] for d in done] == ["test_1", "test_2", "test_3"]
    assert out.getvalue().splitlines()[-1].startswith("x: 3/3 tests in ")
    assert "2 passed, 1 skipped" in run.stdout


def test_progress_changes_no_figure_of_the_derandomised_checks() -> None:
    """With or without progress the child imports the same modules: the same examples, figures."""
    arm = ArmConfig(mjcf=UR5E.mjcf, end_effector=UR5E.end_effector)
    options = SuiteOptions(select="never_jump")
    runs = [
        run_suite(arm=arm, options=options, progress=progress)
        for progress in (None, Progress("ur5e", io.StringIO(), live=False))
    ]
    (quiet,), (shown,) = (run.result.checks for run in runs)
    assert quiet.outcome is Outcome.PASSED
    assert quiet.properties == shown.properties


@pytest.mark.parametrize("quiet", [False, True])
def test_without_progress_the_plugin_is_inert_and_the_output_captured(
    tmp_path: Path, quiet: bool
) -> None:
    """No progress: the child loads the plugin all the same and its output is captured."""
    (tmp_path / "test_a.py").write_text("def test_1():\n    pass\n")
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)]
    env = {"PATH": "", "PYTHONPATH": ":".join(sys.path)}
    progress = None if quiet else Progress("x", io.StringIO(), live=False)
    run = run_watched(command, env, progress, capture=True)
    assert run.returncode == 0
    assert PLUGIN in run.args
    assert "1 passed" in run.stdout
