"""`kinematics log`: the commits that changed an arm's kinematics, oldest first, and no others.

The history is :mod:`tests.git_repos`'s; a second, small one has commits where the scene
does not load.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from tests.cli_runs import run_cli
from tests.git_repos import (
    SCENE_EE,
    SCENE_MJCF,
    SCENE_SPEC,
    arm_history,
    commit,
    git,
    kinematics,
    write_scene,
)


@pytest.fixture(scope="module")
def history(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str]]:
    """The repository of :func:`tests.git_repos.arm_history` and its tags' hashes."""
    repo = tmp_path_factory.mktemp("log") / "robot"
    return repo, arm_history(repo)


@pytest.fixture
def tags(history: tuple[Path, dict[str, str]], monkeypatch: pytest.MonkeyPatch) -> dict[str, str]:
    """The history's tags' hashes, the current folder at the top of its work tree."""
    monkeypatch.chdir(history[0])
    return history[1]


def commit_lines(out: str) -> list[str]:
    """The lines of a log that name a commit (they start with its hash)."""
    return [line for line in out.splitlines() if not line.startswith((" ", "ur5e:", "scene:"))]


def test_log_lists_exactly_the_kinematic_commits_oldest_first_and_counts_the_rest(
    tags: dict[str, str], capsys: pytest.CaptureFixture[str]
) -> None:
    """The scene's log: its arrival and its move; recolouring, review and moving files counted."""
    status, out = run_cli(capsys, "log", SCENE_SPEC)
    assert status == 0
    assert out.splitlines()[0] == (
        "scene: 2 of 6 commit(s) in HEAD changed its kinematics; 3 more changed its model or "
        f"spec without changing them; the spec was regenerated in {tags['reviewed'][:10]}"
    )
    assert commit_lines(out) == [
        f"{tags['scene'][:10]} 2024-05-01 Add the scene",
        f"{tags['moved'][:10]} 2024-05-01 Move the wrist and the upper arm 0.2 mm",
    ]
    assert f"  arm added: {SCENE_MJCF}\n" in out
    assert "  - body 'upper' translation: [0, 0, 0.3] -> [0, 0, 0.3002]" in out
    assert "  TCP effect: the TCP moves up to 0.0002 m" in out
    assert f"  not reviewed: {SCENE_SPEC} was not regenerated with the change" in out


def test_log_of_every_configured_arm_over_a_range(
    tags: dict[str, str], capsys: pytest.CaptureFixture[str]
) -> None:
    """`log scene..HEAD`: the one argument is a range; each arm lists the move alone."""
    status, out = run_cli(capsys, "log", "scene..HEAD")
    moved = f"{tags['moved'][:10]} 2024-05-01 Move the wrist and the upper arm 0.2 mm"
    assert (status, commit_lines(out)) == (0, [moved, moved])
    assert out.startswith("ur5e: 1 of 4 commit(s) in scene..HEAD changed its kinematics; 2 more")


def test_a_commit_after_which_the_arm_does_not_load_is_listed_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A lost include: listed with MuJoCo's reason (no temporary path), once; the fix is not."""
    repo = tmp_path / "robot"
    repo.mkdir()
    git(repo, "init", "-q")
    write_scene(repo)
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE) == 0
    commit(repo, "Add the scene", "scene")
    (repo / "models/scene/arm.xml").unlink()
    commit(repo, "Remove the arm file", "broken")
    mesh = repo / "models/scene/meshes/tetra.obj"
    mesh.write_text("# a tetrahedron\n" + mesh.read_text(encoding="utf-8"), encoding="utf-8")
    commit(repo, "Comment the mesh", "still-broken")
    write_scene(repo)
    commit(repo, "Restore the arm file", "fixed")
    monkeypatch.chdir(repo)
    status, out = run_cli(capsys, "log", SCENE_SPEC)
    assert status == 0
    assert [line.split(" ", 2)[2] for line in commit_lines(out)] == [
        "Add the scene",
        "Remove the arm file",
    ]
    assert f"  does not load: cannot load MJCF '{SCENE_MJCF}': " in out
    assert "kinematics-rev-" not in out


def test_an_unknown_range_is_one_line_and_exit_2(
    tags: dict[str, str], capsys: pytest.CaptureFixture[str]
) -> None:
    """`log nope..HEAD`: git's reason and the branches and tags, one line, exit 2."""
    assert main(["log", "nope..HEAD"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinematics: error: git revision 'nope..HEAD' in ")
    assert err.count("\n") == 1
