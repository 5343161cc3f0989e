"""The pytest plugin in a host repository: which arms it checks, when it adds the checks.

Each test builds a small repository with pytester (arms configured by ``kinematics init``) and
runs pytest in it, in process; the installed-wheel path is tests/test_user_repository.py.
"""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.model.spec_file import read_spec_file, save_spec
from tests.arms import OTHER_ARMS

UR5E, LITE6 = OTHER_ARMS[0], OTHER_ARMS[3]
GATE = "test_spec_gate.py::test_mjcf_kinematics_match_the_reviewed_spec"


@pytest.fixture
def repo(nested_pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> pytest.Pytester:
    """An empty host repository as the current folder; nested runs are top-level runs."""
    monkeypatch.setenv("HYPOTHESIS_PROFILE", "dev")
    return nested_pytester


def init(repo: pytest.Pytester, mjcf: Path, end_effector: str) -> Path:
    """Copy an MJCF into the repository's models/ and run `kinematics init` on it."""
    models = repo.path / "models"
    models.mkdir(exist_ok=True)
    copy = shutil.copy(mjcf, models / mjcf.name)
    assert main(["init", str(Path(copy).relative_to(repo.path)), "--ee", end_effector]) == 0
    return models / f"{mjcf.stem}.kinematics.toml"


def collected(result: pytest.RunResult) -> list[str]:
    """The test ids of a ``--collect-only -q`` run."""
    return [line for line in result.outlines if "::" in line]


def test_two_configured_arms_are_both_checked_with_distinct_ids(repo: pytest.Pytester) -> None:
    """Both arms of [tool.kinematics] get every check, each id naming its arm."""
    init(repo, UR5E.mjcf, UR5E.end_effector)
    init(repo, LITE6.mjcf, LITE6.end_effector)
    ids = collected(repo.runpytest_inprocess("--collect-only", "-q", "-p", "no:cacheprovider"))
    assert len(ids) == len(set(ids))
    ur5e = [i for i in ids if "[ur5e_kinematic" in i]
    lite6 = [i for i in ids if "[lite6_kinematic" in i]
    assert len(ur5e) == len(lite6) > 10
    assert sorted(ur5e + lite6) == sorted(ids)
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider", "-k", "spec_gate")
    result.assert_outcomes(passed=2)


def test_the_spec_gate_of_every_arm_runs_before_any_other_check(repo: pytest.Pytester) -> None:
    """Both arms' gates come first among the checks (-x stops at an edit); host tests keep place."""
    init(repo, UR5E.mjcf, UR5E.end_effector)
    init(repo, LITE6.mjcf, LITE6.end_effector)
    repo.makepyfile(test_aaa="def test_host():\n    pass\n")
    ids = collected(repo.runpytest_inprocess("--collect-only", "-q", "-p", "no:cacheprovider"))
    assert ids[0] == "test_aaa.py::test_host"
    assert [i.split("[")[0] for i in ids[1:3]] == [GATE, GATE]
    assert not any(i.startswith(GATE) for i in ids[3:])


def two_link_arm(side: str, x: float) -> str:
    """MJCF of one two-joint arm of a bimanual scene, its names prefixed ``arm_<side>/``."""
    p = f"arm_{side}/"
    link = '<geom type="capsule" fromto="0 0 0 {}" size="0.02"/>'
    return (
        f'<body name="{p}base" pos="{x} 0 0"><joint name="{p}j1" axis="0 0 1" range="-3 3"/>'
        f'{link.format("0 0 0.3")}<body name="{p}link" pos="0 0 0.3">'
        f'<joint name="{p}j2" axis="0 1 0" range="-2 2"/>{link.format("0.3 0 0")}'
        f'<site name="{p}tcp" pos="0.3 0 0"/></body></body>'
    )


# Two arms beside a free box, as the two-arm teleoperation scenes ship them.
TWO_ARMS = (
    '<mujoco model="bimanual"><worldbody><body name="box" pos="0 0.5 0.1"><freejoint/>'
    '<geom type="box" size="0.02 0.02 0.02"/></body>'
    f"{two_link_arm('left', -0.3)}{two_link_arm('right', 0.3)}</worldbody></mujoco>"
)


def test_two_arms_of_one_mjcf_each_get_a_spec_and_are_both_gated(
    repo: pytest.Pytester,
) -> None:
    """init per end effector of a bimanual file: a spec each, both gated with distinct ids."""
    (repo.path / "models").mkdir()
    (repo.path / "models" / "scene.xml").write_text(TWO_ARMS, encoding="utf-8")
    for side in ("left", "right"):
        assert main(["init", "models/scene.xml", "--ee", f"arm_{side}/tcp"]) == 0
    specs = sorted(p.name for p in (repo.path / "models").glob("*.kinematics.toml"))
    assert specs == ["scene.arm_right-tcp.kinematics.toml", "scene.kinematics.toml"]
    assert main(["init", "models/scene.xml", "--ee", "arm_right/tcp"]) == 2  # reviewed: kept
    result = repo.runpytest_inprocess("-q", "-rA", "-p", "no:cacheprovider", "-k", "spec_gate")
    result.assert_outcomes(passed=2)
    passed = set(result.outlines)
    assert {f"PASSED {GATE}[scene]", f"PASSED {GATE}[scene.arm_right-tcp]"} <= passed


def test_explicit_test_paths_run_without_the_checks(repo: pytest.Pytester) -> None:
    """`pytest tests/x.py` in a configured repository runs that file alone."""
    init(repo, UR5E.mjcf, UR5E.end_effector)
    repo.makepyfile(test_x="def test_x():\n    pass\n")
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider", "test_x.py")
    result.assert_outcomes(passed=1)


def test_the_checks_by_name_without_an_arm_fail_saying_how_to_configure_one(
    repo: pytest.Pytester,
) -> None:
    """`pytest --pyargs arm_kinematics_gate.checks`, no arm: errors naming the fix, never skips."""
    result = repo.runpytest_inprocess(
        "-q", "-p", "no:cacheprovider", "--pyargs", "arm_kinematics_gate.checks", "-k", "spec_gate"
    )
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*no arm configured: list its spec in [[]tool.kinematics[]]*"])


def test_a_listed_spec_that_is_missing_fails_the_checks_of_that_arm(repo: pytest.Pytester) -> None:
    """A spec in [tool.kinematics] that does not exist is an error per check, never a skip."""
    repo.makepyprojecttoml('[tool.kinematics]\nspecs = ["models/gone.kinematics.toml"]\n')
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider", "-k", "spec_gate")
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*arm 'gone': bad kinematic spec*no such file*"])


def test_a_stale_spec_fails_the_gate(repo: pytest.Pytester) -> None:
    """A spec's shoulder 1 mm higher than the MJCF's: the gate names it, and the files as given."""
    path = init(repo, UR5E.mjcf, UR5E.end_effector)
    spec_file = read_spec_file(path)
    frames = list(spec_file.spec.frames)
    shoulder = next(i for i, f in enumerate(frames) if f.name == "shoulder_link")
    x, y, z = frames[shoulder].translation
    frames[shoulder] = dataclasses.replace(frames[shoulder], translation=(x, y, z + 1e-3))
    stale = dataclasses.replace(spec_file.spec, frames=tuple(frames))
    save_spec(stale, path, mjcf=spec_file.mjcf)
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider", "-k", "spec_gate")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*body 'shoulder_link' translation:*"])
    result.stdout.fnmatch_lines(
        ["*models/ur5e_kinematic.xml no longer matches the reviewed spec models/ur5e_kinematic*"]
    )
    assert str(repo.path) not in result.stdout.str()


def test_a_malformed_kinematics_table_is_a_usage_error(repo: pytest.Pytester) -> None:
    """A [tool.kinematics] whose specs is not a list of paths stops the run with one message."""
    repo.makepyprojecttoml('[tool.kinematics]\nspecs = "models/arm.kinematics.toml"\n')
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    assert "must be a list of spec file paths" in result.stderr.str()


def test_the_command_line_arm_replaces_the_configured_ones(repo: pytest.Pytester) -> None:
    """--spec checks that arm alone, even where pyproject.toml lists others."""
    init(repo, UR5E.mjcf, UR5E.end_effector)
    lite6 = init(repo, LITE6.mjcf, LITE6.end_effector)
    args = ("--collect-only", "-q", "-p", "no:cacheprovider", f"--spec={lite6}")
    ids = collected(repo.runpytest_inprocess(*args))
    assert ids
    assert all("[lite6_kinematic" in i for i in ids)


def test_the_task_table_beside_the_spec_gives_the_arm_its_own_task_checks(
    repo: pytest.Pytester,
) -> None:
    """An arm's task table adds checks named by its targets and paths."""
    spec = init(repo, UR5E.mjcf, UR5E.end_effector)
    spec.with_name("ur5e_kinematic.task.toml").write_text(
        "format = 1\n\n[[target]]\nname = 'reach'\nposition = [0.3, 0.3, 0.4]\n\n"
        "[[path]]\nname = 'sweep'\nstart = [0.3, 0.3, 0.4]\nend = [0.3, 0.1, 0.4]\n",
        encoding="utf-8",
    )
    ids = collected(repo.runpytest_inprocess("--collect-only", "-q", "-p", "no:cacheprovider"))
    assert any("[ur5e_kinematic-reach-ours]" in i for i in ids)
    assert any("[ur5e_kinematic-sweep]" in i for i in ids)
    result = repo.runpytest_inprocess("-q", "-p", "no:cacheprovider", "-k", "reach-ours or sweep")
    result.assert_outcomes(passed=2)


@pytest.mark.slow
def test_parallel_run_of_two_arms_gives_the_same_outcomes(repo: pytest.Pytester) -> None:
    """`pytest -n 2` on two arms: the same ids with the same outcomes as one process."""
    init(repo, UR5E.mjcf, UR5E.end_effector)
    init(repo, LITE6.mjcf, LITE6.end_effector)
    selection = ("-k", "spec_gate or fk_agreement", "-p", "no:cacheprovider", "-rA", "-q")
    serial = repo.runpytest_subprocess(*selection)
    parallel = repo.runpytest_subprocess(*selection, "-n", "2")
    outcomes = [
        sorted(line for line in run.outlines if line.startswith(("PASSED", "FAILED", "ERROR")))
        for run in (serial, parallel)
    ]
    assert serial.ret == parallel.ret == 0
    assert len(outcomes[0]) == 10
    assert outcomes[0] == outcomes[1]
