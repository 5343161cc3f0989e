"""`kinematics verify`: the shipped checks run on an arm, read back into a report people can read.

The unit checks feed the reader and the report hand-written JUnit records; the end-to-end
check runs a part of the checks (for time) on a kinematically altered CX4 copy, which fails
with the diff in the report; ``--slow`` runs every check through verify on the CX4 and every
Menagerie arm, and compares -n 2 with one process.
"""

from __future__ import annotations

import itertools
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import settings

import arm_kinematics_gate.verify.run
import arm_kinematics_gate.verify.suite
from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.plugin import CHECKS_DIR
from arm_kinematics_gate.checks.profiles import Profile
from arm_kinematics_gate.child_run import child_pytest_env
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import SuiteRunError
from arm_kinematics_gate.model.canonical import canonical_spec
from arm_kinematics_gate.model.spec_file import read_spec_file
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec
from arm_kinematics_gate.verify.junit import Check, Outcome, SuiteResult, parse_junit
from arm_kinematics_gate.verify.report import VerifyRun, render_verify_report
from arm_kinematics_gate.verify.run import VerifyRequest, report_stem, verify
from arm_kinematics_gate.verify.suite import (
    SuiteOptions,
    SuiteRun,
    pytest_command,
    run_suite,
)
from tests.arms import CX4_MJCF, CX4_SPEC, OTHER_ARMS, MenagerieArm
from tests.verify_runs import E2E_ARGS, CommandRun

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

JUNIT = """<?xml version="1.0" encoding="utf-8"?>
<testsuites><testsuite name="pytest" errors="1" failures="1" skipped="1" tests="4" time="2.5">
<testcase classname="tests.test_fk" name="test_agree[ur5e]" time="0.25">
  <properties>
    <property name="description" value="The FKs agree."/>
    <property name="hypothesis_examples" value="111"/>
    <property name="fk_worst_position_m" value="3.6e-15"/>
  </properties>
</testcase>
<testcase classname="tests.test_spec_gate" name="test_gate" time="0.5">
  <failure message="Failed: m.xml no longer matches">m.xml no longer matches (1 change(s)):
- body 'link3' translation: [0, 0, 0.26] -&gt; [0.0001, 0, 0.26]</failure>
</testcase>
<testcase classname="tests.test_cx4" name="test_table" time="0.0">
  <skipped type="pytest.skip" message="CX4-A601C figures">tests/test_cx4.py:3: skip</skipped>
</testcase>
<testcase classname="tests.test_ik" name="test_pick" time="0.1">
  <error message="failed on setup with &quot;RuntimeError: boom&quot;">traceback</error>
</testcase>
</testsuite></testsuites>
"""


def junit_result(tmp_path: Path) -> SuiteResult:
    path = tmp_path / "junit.xml"
    path.write_text(JUNIT, encoding="utf-8")
    return parse_junit(path)


def test_junit_outcomes_messages_and_properties_are_read(tmp_path: Path) -> None:
    """Each test case becomes a Check with its outcome, message, failure text and properties."""
    result = junit_result(tmp_path)
    agree, gate, table, pick = result.checks
    assert [c.outcome for c in result.checks] == [
        Outcome.PASSED,
        Outcome.FAILED,
        Outcome.SKIPPED,
        Outcome.ERROR,
    ]
    assert agree.nodeid == "tests/test_fk.py::test_agree[ur5e]"
    assert (agree.description, agree.examples, agree.duration_s) == ("The FKs agree.", 111, 0.25)
    assert agree.figures == (("fk_worst_position_m", "3.6e-15"),)
    assert gate.message == "Failed: m.xml no longer matches"
    assert "[0, 0, 0.26] -> [0.0001, 0, 0.26]" in gate.details
    assert (table.message, table.examples, table.description) == ("CX4-A601C figures", None, "")
    assert pick.message == 'failed on setup with "RuntimeError: boom"'
    assert result.failed == (gate, pick)
    assert (result.count(Outcome.PASSED), result.time_s) == (1, 2.5)


@pytest.mark.parametrize("text", ["<html><body/></html>", "not xml at all", ""])
def test_a_file_that_is_not_pytest_junit_is_a_suite_run_error(tmp_path: Path, text: str) -> None:
    """A missing, empty or foreign report cannot be taken for a verdict."""
    path = tmp_path / "junit.xml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SuiteRunError, match="JUnit"):
        parse_junit(path)
    with pytest.raises(SuiteRunError, match="cannot read"):
        parse_junit(tmp_path / "missing.xml")


def test_the_checks_run_hermetic_on_the_arm_with_its_paths_as_given(tmp_path: Path) -> None:
    """The command runs the checks package alone, on its own ini, with the arm's options."""
    command = pytest_command(
        arm=ArmConfig(Path("arm.toml"), Path("models/arm.xml"), "tcp"),
        junit=tmp_path / "j.xml",
        options=SuiteOptions(Profile.THOROUGH, workers="auto", select="gate or fk"),
        ini_folder=tmp_path,
    )
    assert command[:3] == (sys.executable, "-m", "pytest")
    pairs = dict(itertools.pairwise(command))
    # Its own ini (none of the host's settings), conftests from the checks folder down only.
    assert pairs["-c"] == str(tmp_path / "pytest.ini")
    assert (tmp_path / "pytest.ini").read_text().startswith("[pytest]\n")
    assert f"--confcutdir={CHECKS_DIR}" in command
    assert str(CHECKS_DIR) in command
    assert f"--rootdir={Path.cwd()}" in command
    assert "--mjcf=models/arm.xml" in command
    assert "--spec=arm.toml" in command
    assert "--ee=tcp" in command
    assert (pairs["-n"], pairs["-k"]) == ("auto", "gate or fk")
    assert f"--junitxml={tmp_path / 'j.xml'}" in command


def test_child_runs_do_not_inherit_an_xdist_workers_identity(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Started from an xdist worker, the suite's pytest child is a top-level run, not a worker."""
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    monkeypatch.setenv("PYTEST_XDIST_WORKER_COUNT", "2")
    monkeypatch.setenv("KEEP_ME", "1")
    env = child_pytest_env(HYPOTHESIS_PROFILE="dev")
    assert not any(name.startswith("PYTEST_XDIST_WORKER") for name in env)
    assert (env["KEEP_ME"], env["HYPOTHESIS_PROFILE"]) == ("1", "dev")


def test_every_verify_profile_is_a_registered_hypothesis_profile() -> None:
    """--profile offers exactly the profiles the suite's conftest registers."""
    examples = {p: settings.get_profile(p.value).max_examples for p in Profile}
    assert examples[Profile.DEV] < examples[Profile.CI] < examples[Profile.THOROUGH]


def test_report_names_are_unique_per_mjcf_file() -> None:
    """Reports are named by MJCF file: the two Lite 6 files share a model name, not a stem."""
    stems = {report_stem(case.mjcf) for case in OTHER_ARMS}
    assert len(stems) == len(OTHER_ARMS)
    assert report_stem(Path("a b/panda nohand.xml")) == "verify-panda_nohand"
    # The second arm of one MJCF (init names it <stem>.<end effector>) gets its own report.
    assert report_stem(Path("scene.xml"), "scene") == "verify-scene"
    assert report_stem(Path("scene.xml"), "scene.arm_right-tcp") == "verify-scene.arm_right-tcp"


TINY = KinematicSpec(
    model="tiny",
    end_effector="tip",
    frames=(
        Frame(
            "a", FrameKind.BODY, (0.0, 0.0, 0.1), joints=(Joint("j|1", JointType.HINGE, (0, 0, 1)),)
        ),
        Frame("tip", FrameKind.SITE, (0.2, 0.0, 0.0)),
    ),
)


def tiny_run(result: SuiteResult, *, extracted: bool = False, status: int = 1) -> VerifyRun:
    suite = SuiteRun(("python", "-m", "pytest", "--junitxml=/tmp/x.xml"), status, "tally", result)
    options = SuiteOptions(Profile.CI, workers="2", select="gate")
    task = "`tiny.task.toml`: 1 target"
    return VerifyRun(
        Path("tiny.xml"), TINY, Path("tiny.toml"), extracted, task, options, suite, "kinematics v"
    )


def test_report_shows_the_verdict_every_check_its_figures_and_the_failure_text(
    tmp_path: Path,
) -> None:
    """Failed checks come first with their full text; every check has one row with its figures."""
    run = tiny_run(junit_result(tmp_path))
    text = render_verify_report(run)
    assert run.status == 1
    assert text.startswith(
        "# Kinematics verification: `tiny.xml`\n\n**FAILED**: 1 passed, 1 failed"
    )
    failures = text[text.index("## Failed checks") : text.index("## Figures")]
    assert "### `tests/test_spec_gate.py::test_gate` (failed)" in failures
    assert "- body 'link3' translation: [0, 0, 0.26] -> [0.0001, 0, 0.26]\n```" in failures
    assert "### `tests/test_ik.py::test_pick` (error)" in failures
    assert "| `fk_worst_position_m` | 3.6e-15 | `test_agree[ur5e]` |" in text
    assert "Hypothesis ran 111 examples in 1 property-based checks (profile `ci`)." in text
    rows = text[text.index("## All checks") :].splitlines()
    assert len([r for r in rows if r.startswith(("| pass", "| **FAIL", "| skip", "| **ERR"))]) == 4
    assert "| pass | `test_agree[ur5e]`: The FKs agree. | 111 examples; fk_worst" in text
    assert "| skip | `test_table`<br>CX4-A601C figures |" in text
    # A pipe in a joint name cannot break the table it stands in.
    assert "`j|1`" not in text
    assert "`j\\|1`" in text.split("## Figures")[0]
    assert "--junitxml" not in text


def test_report_includes_the_benchmark_and_the_extraction_note() -> None:
    """The benchmark nests under its heading; an extracted spec says in line 1 it proves little."""
    result = SuiteResult((Check("tests.test_fk", "test_agree", Outcome.PASSED, 0.1),), 0.1)
    text = render_verify_report(
        tiny_run(result, extracted=True, status=0), benchmark="# Timing\n\n## PICK\n| a |"
    )
    assert text.splitlines()[0] == (
        "# Kinematics verification: `tiny.xml` (extracted spec: the gate only proved the "
        "extraction round trip)"
    )
    assert "**PASSED**: 1 passed, 0 failed, 0 errors, 0 skipped; exit status 0." in text
    assert "the spec was extracted from this MJCF to `tiny.toml`" in text
    assert "| task table | `tiny.task.toml`: 1 target |" in text
    assert "Reproduce: `kinematics v`" in text
    bench = text[text.index("## Benchmark") : text.index("## All checks")]
    assert "### Timing\n\n#### PICK\n| a |" in bench


def test_long_failure_texts_keep_their_end_and_checks_are_sorted_by_id() -> None:
    """The assertion and falsifying example (the end) survive the cut; order is by test id."""
    details = "\n".join(f"line {i}" for i in range(100))
    checks = (
        Check("tests.test_b", "test_y", Outcome.FAILED, 0.1, message="boom", details=details),
        Check("tests.test_a", "test_x", Outcome.PASSED, 0.1),
    )
    text = render_verify_report(tiny_run(SuiteResult(checks, 0.2)))
    assert "```text\n... 40 lines cut: run pytest for all\nline 40\n" in text
    assert "line 99\n```" in text
    assert "line 39\n" not in text
    assert text.index("### `tests/test_a.py`") < text.index("### `tests/test_b.py`")


def fake_suite(calls: list[dict[str, Any]], status: int = 0) -> Any:
    def run(**kwargs: Any) -> SuiteRun:
        calls.append(kwargs)
        check = Check("tests.test_spec_gate", "test_gate", Outcome.PASSED, 0.1)
        return SuiteRun(("pytest",), status, "1 passed in 0.1s", SuiteResult((check,), 0.1))

    return run


def test_extract_spec_writes_the_spec_beside_the_report_and_gates_against_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """--extract-spec: the extracted spec goes to the output folder and is passed to the checks."""
    calls: list[dict[str, Any]] = []
    monkeypatch.setattr(arm_kinematics_gate.verify.run, "run_suite", fake_suite(calls))
    case: MenagerieArm = OTHER_ARMS[0]
    argv = ["verify", str(case.mjcf), "--ee", case.end_effector, "--extract-spec"]
    status = main([*argv, "--output-dir", str(tmp_path)])
    out = capsys.readouterr().out
    spec_path = tmp_path / "ur5e_kinematic.extracted.kinematics.toml"
    assert status == 0
    assert [c["arm"] for c in calls] == [ArmConfig(spec_path, name=case.mjcf.stem)]
    spec_file = read_spec_file(spec_path)
    assert spec_file.spec == canonical_spec(Arm.load(case.mjcf, case.end_effector).spec)
    assert spec_file.mjcf is not None
    assert spec_file.mjcf.resolve() == case.mjcf.resolve()
    assert out.startswith(f"--extract-spec: extracted the spec to {spec_path} and gated")
    report = (tmp_path / "verify-ur5e_kinematic.md").read_text()
    assert "(extracted spec: the gate only proved the extraction round trip)" in report
    assert (tmp_path / "verify-ur5e_kinematic-chain.png").read_bytes().startswith(PNG_SIGNATURE)


def test_an_mjcf_whose_spec_the_repository_lists_is_gated_by_that_spec(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`verify MJCF --ee NAME` where pyproject.toml lists its spec: that spec gates the MJCF."""
    calls: list[dict[str, Any]] = []
    monkeypatch.setattr(arm_kinematics_gate.verify.run, "run_suite", fake_suite(calls))
    monkeypatch.chdir(tmp_path)
    case: MenagerieArm = OTHER_ARMS[0]
    mjcf = Path(shutil.copy(case.mjcf, tmp_path / "arm.xml")).relative_to(tmp_path)
    assert main(["init", str(mjcf), "--ee", case.end_effector]) == 0
    assert main(["verify", str(mjcf), "--ee", case.end_effector, "--output-dir", "out"]) == 0
    (config,) = [c["arm"] for c in calls]
    assert (config.spec, config.mjcf, config.name) == (Path("arm.kinematics.toml"), mjcf, "arm")


def test_without_a_reviewed_spec_verify_refuses_to_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """An MJCF with neither --spec nor --extract-spec is bad input (exit 2), not a green run."""
    calls: list[dict[str, Any]] = []
    monkeypatch.setattr(arm_kinematics_gate.verify.run, "run_suite", fake_suite(calls))
    case: MenagerieArm = OTHER_ARMS[0]
    argv = ["verify", str(case.mjcf), "--ee", case.end_effector, "--output-dir", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "has no reviewed spec: pass one, or --extract-spec" in err
    assert (calls, list(tmp_path.iterdir())) == ([], [])


def test_a_run_that_cannot_finish_leaves_the_previous_report_whole(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A suite that ends without a verdict is exit 2 and the old report stays as it was."""
    report = tmp_path / "verify-cx4_a601c_simulation.md"
    report.write_text("previous report\n")

    def broken(**kwargs: Any) -> SuiteRun:
        raise SuiteRunError("pytest exited with status 3: INTERNALERROR")

    monkeypatch.setattr(arm_kinematics_gate.verify.run, "run_suite", broken)
    argv = ["verify", str(CX4_MJCF), "--ee", "end_effector", "--spec", str(CX4_SPEC)]
    assert main([*argv, "--output-dir", str(tmp_path)]) == 2
    assert capsys.readouterr().err.startswith(
        "kinematics: error: cannot run the verification suite"
    )
    assert report.read_text() == "previous report\n"
    assert [p.name for p in tmp_path.iterdir()] == [report.name]


def test_pytest_without_a_verdict_is_a_suite_run_error(monkeypatch: pytest.MonkeyPatch) -> None:
    """A pytest exit status other than 0 or 1 (4: usage error) is an error, never a verdict."""
    usage_error = "print('ERROR: unrecognized arguments: --x'); raise SystemExit(4)"
    monkeypatch.setattr(
        arm_kinematics_gate.verify.suite,
        "pytest_command",
        lambda *a, **k: (sys.executable, "-c", usage_error),
    )
    with pytest.raises(SuiteRunError, match=r"status 4: ERROR: unrecognized arguments: --x"):
        run_suite(arm=ArmConfig(CX4_SPEC), options=SuiteOptions())


def test_verify_fails_on_an_altered_copy_with_the_diff_in_the_report(
    altered_verify: CommandRun,
) -> None:
    """link3 moved by 0.1 mm: exit 1, the report shows the reviewed and new offsets."""
    run = altered_verify
    assert run.status == 1, run.stdout + run.stderr
    gate = "test_spec_gate.py::test_mjcf_kinematics_match_the_reviewed_spec"
    assert f"FAILED {gate}[copy]" in run.stdout
    assert run.stdout.splitlines()[-2].startswith("FAILED copy (altered.xml): 1 failed")
    report = (run.output_dir / "verify-altered.md").read_text()
    assert report.startswith("# Kinematics verification: `altered.xml`\n\n**FAILED**: ")
    assert report.count("| **FAIL** |") == 1
    failures = report[report.index("## Failed checks") : report.index("## Figures")]
    assert "body 'link3' translation: [0, 0, 0.26] -> [0.0001, 0, 0.26]" in failures
    assert f"| checks | only the checks matching `-k {E2E_ARGS[-1]}`, not every check |" in report
    # The selection held: no IK check ran.
    assert "test_ik_" not in report
    figures = dict(
        (line.split("|")[1].strip(" `"), float(line.split("|")[2]))
        for line in report.splitlines()
        if line.startswith("| `fk_worst")
    )
    # The rest of the suite still passes on the copy: its FKs agree to round-off.
    assert set(figures) == {"fk_worst_position_m", "fk_worst_rotation_rad"}
    assert max(figures.values()) <= 1e-12
    plots = [run.output_dir / f"verify-altered-{name}.png" for name in ("chain", "jump-path")]
    assert all(plot.read_bytes().startswith(PNG_SIGNATURE) for plot in plots)
    written = sorted(p.name for p in run.output_dir.iterdir())
    assert written == sorted([*(p.name for p in plots), "verify-altered.md", "verify-altered.json"])


@pytest.mark.slow
@pytest.mark.parametrize(
    "case", [MenagerieArm(CX4_MJCF, "end_effector"), *OTHER_ARMS], ids=lambda case: case.id
)
def test_verify_passes_every_check_on_every_arm(
    case: MenagerieArm, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The CX4 with its committed spec, each Menagerie arm with one extracted: all pass (ci)."""
    monkeypatch.setenv("HYPOTHESIS_STORAGE_DIRECTORY", str(tmp_path / "hypothesis"))
    if case.mjcf == CX4_MJCF:
        request = VerifyRequest(ArmConfig(CX4_SPEC), output_dir=tmp_path)
    else:
        arm = ArmConfig(None, case.mjcf, case.end_effector)
        request = VerifyRequest(arm, extract_spec=True, output_dir=tmp_path)
    outcome = verify(request)
    assert outcome.run.status == 0, [c.nodeid for c in outcome.run.suite.result.failed]
    # Every shipped check module ran (an arm may skip some checks, never a whole module).
    ran = {Path(check.file).name for check in outcome.run.suite.result.checks}
    assert ran == {path.name for path in CHECKS_DIR.glob("test_*.py")}
    report = outcome.report.read_text()
    assert "**PASSED**" in report
    assert "| checks | every shipped check |" in report
    # A task path (the CX4's), else the jump region's worst segment, is drawn beside the chain
    # whenever the region's jump check ran (it skips where no region qualifies).
    stem = report_stem(case.mjcf)
    jump = next(c for c in outcome.run.suite.result.checks if "own_region_never_jump" in c.name)
    drawn = jump.outcome is Outcome.PASSED or not request.extract_spec
    assert [p.name for p in outcome.plots] == [
        f"{stem}-chain.png",
        *([f"{stem}-jump-path.png"] if drawn else []),
    ]


@pytest.mark.slow
def test_parallel_run_gives_the_same_results_as_one_process() -> None:
    """`-n 2` runs the same checks with the same outcomes as one process (ci: derandomised)."""
    runs = [
        run_suite(arm=ArmConfig(CX4_SPEC), options=SuiteOptions(workers=workers))
        for workers in (None, "2")
    ]
    serial, parallel = ({c.nodeid: c.outcome for c in run.result.checks} for run in runs)
    assert serial == parallel


@pytest.fixture(scope="module")
def passing_verify(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The output folder of a real `kinematics verify` of the CX4 (the gate and the FK batch)."""
    out = tmp_path_factory.mktemp("passing")
    command = [sys.executable, "-m", "arm_kinematics_gate", "verify", str(CX4_SPEC), "-q"]
    command += ["--profile", "dev", "-k", "spec_gate or hand_fk_batch", "--output-dir", str(out)]
    run = subprocess.run(command, env=child_pytest_env(), capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    return out


def test_the_merge_of_real_runs_gives_each_arms_verdict_counts_and_figures(
    altered_verify: CommandRun,
    passing_verify: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """--merge of two runs' folders: one table, each row its run's verdict, counts, figures."""
    folders = [altered_verify.output_dir, passing_verify]
    assert main(["verify", "--merge", *map(str, folders), "--output-dir", str(tmp_path)]) == 1
    assert capsys.readouterr().out.startswith("merged 2 arm(s) into ")
    summary = (tmp_path / "verify-summary.md").read_text()
    assert "**FAILED**: 1 of 2 arm(s) passed." in summary
    for folder in folders:
        (report,) = folder.glob("verify-*.md")
        text = report.read_text()
        link = f"]({Path(os.path.relpath(report, tmp_path)).as_posix()})"
        (row,) = [line for line in summary.splitlines() if link in line]
        worst = next(line for line in text.splitlines() if line.startswith("| `fk_worst_pos"))
        assert f" {worst.split('|')[2].strip()} |" in row
        counts = re.search(r"(\d+) passed, (\d+) failed, (\d+) errors, (\d+) skipped", text)
        assert counts is not None
        assert f"| {' | '.join(counts.groups())} |" in row


def test_merging_a_folder_without_summaries_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A folder with no verify-*.json: one line naming it, exit 2."""
    assert main(["verify", "--merge", str(tmp_path), "--output-dir", str(tmp_path)]) == 2
    assert f"no verify-*.json under {str(tmp_path)!r}" in capsys.readouterr().err
