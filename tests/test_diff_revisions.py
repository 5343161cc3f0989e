"""`kinematics diff` across git revisions: `--rev REV`, `REV:path`, the spec naming its arm.

Every test reads the history of :mod:`tests.git_repos` (a UR5e and a scene that includes its
arm file and reads a mesh), with the work tree at one of its tags.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from tests.cli_runs import run_cli
from tests.git_repos import (
    SCENE_EE,
    SCENE_MJCF,
    SCENE_SPEC,
    UR5E_MJCF,
    UR5E_SPEC,
    arm_history,
    checkout,
    git,
)

WRIST = "body 'wrist_2_link' translation: [0, 0.127, 0] -> [0, 0.127, 0.0002]"
At = Callable[[str], Path]
UPPER = "body 'upper' translation: [0, 0, 0.3] -> [0, 0, 0.3002]"


@pytest.fixture(scope="module")
def history(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The repository of :func:`tests.git_repos.arm_history`."""
    repo = tmp_path_factory.mktemp("history") / "robot"
    arm_history(repo)
    return repo


@pytest.fixture
def at(history: Path, monkeypatch: pytest.MonkeyPatch) -> At:
    """``at(tag)``: the work tree at ``tag``, the current folder at its top."""
    monkeypatch.chdir(history)

    def move(tag: str) -> Path:
        checkout(history, tag)
        return history

    return move


def test_a_commit_moving_a_body_of_each_arm_exits_1_naming_each_with_its_tcp_effect(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """After the 0.2 mm moves, `diff --rev HEAD~1` names both bodies, both effects, no review."""
    at("moved")
    status, out = run_cli(capsys, "diff", "--rev", "HEAD~1")
    assert status == 1
    assert f"ur5e: 1 kinematic change(s) HEAD~1:{UR5E_MJCF} -> {UR5E_MJCF}:\n- {WRIST}" in out
    assert f"scene: 1 kinematic change(s) HEAD~1:{SCENE_MJCF} -> {SCENE_MJCF}:\n- {UPPER}" in out
    assert out.count("TCP effect: the TCP moves up to 0.0002 m") == 2
    assert f"not reviewed: {UR5E_SPEC} was not regenerated with the change (the gate fails)" in out


def test_a_cosmetic_commit_exits_0(at: At, capsys: pytest.CaptureFixture[str]) -> None:
    """New colours of both arms: no kinematic change, exit 0, one line per arm."""
    at("recoloured")
    status, out = run_cli(capsys, "diff", "--rev", "HEAD~1")
    assert status == 0
    assert out == (
        f"ur5e: no kinematic change: HEAD~1:{UR5E_MJCF} -> {UR5E_MJCF} (looks and dynamics "
        f"only, if any)\nscene: no kinematic change: HEAD~1:{SCENE_MJCF} -> {SCENE_MJCF} "
        "(looks and dynamics only, if any)\n"
    )


def test_the_old_arm_is_compiled_from_its_revisions_own_includes_and_meshes(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """The work tree no longer holds the scene's old include and mesh folder: REV's are used."""
    repo = at("reorganised")
    assert not (repo / "models/scene/arm.xml").exists()
    assert not (repo / "models/scene/meshes").exists()
    status, out = run_cli(capsys, "diff", "--rev", "scene", SCENE_SPEC)
    assert (status, out.count("kinematic change(s)")) == (1, 1)
    assert UPPER in out
    assert run_cli(capsys, "diff", "--rev", "reviewed")[0] == 0


def test_rev_path_is_compiled_with_that_revisions_includes_and_assets(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """`diff scene:models/scene/scene.xml models/scene/scene.xml --ee tcp` names the move."""
    at("reorganised")
    old = f"scene:{SCENE_MJCF}"
    status, out = run_cli(capsys, "diff", old, SCENE_MJCF, "--ee", SCENE_EE)
    assert status == 1
    assert out.startswith(f"1 kinematic change(s) {old} -> {SCENE_MJCF}:\n- {UPPER}")


def test_a_spec_names_the_end_effector_of_the_mjcf_it_is_compared_with(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """SPEC MJCF needs no --ee, in the work tree and at a revision alike."""
    at("moved")
    status, out = run_cli(capsys, "diff", f"HEAD~1:{SCENE_SPEC}", SCENE_MJCF)
    assert (status, UPPER in out) == (1, True)
    status, out = run_cli(capsys, "diff", UR5E_SPEC, UR5E_MJCF)
    assert (status, WRIST in out) == (1, True)


def test_markdown_is_a_comment_with_a_table_effect_and_review_per_arm(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """One section per arm: the table of changes, the TCP effect, whether it was reviewed."""
    at("reviewed")
    status, out = run_cli(capsys, "diff", "--rev", "scene", "--format", "markdown")
    lines = out.splitlines()
    assert status == 1
    assert lines[0].startswith("## Kinematics, `scene` (")
    assert lines[0].endswith(") -> the work tree")
    assert "2 of 2 arm(s) changed." in lines
    assert "| element | quantity | old -> new | difference |" in lines
    assert "| body 'upper' | translation | [0, 0, 0.3] -> [0, 0, 0.3002] | 0.0002 m |" in lines
    assert (
        sum(line.startswith("**TCP effect**: the TCP moves up to 0.0002 m") for line in lines) == 2
    )
    review = f"**Reviewed**: `{SCENE_SPEC}` was regenerated with the change (the gate passes)."
    assert review in lines
    assert [line for line in lines if line.startswith("### ")] == ["### `ur5e`", "### `scene`"]


def test_markdown_of_no_kinematic_change_is_one_line(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """A cosmetic commit: the comment is one line naming the arms."""
    at("recoloured")
    status, out = run_cli(capsys, "diff", "--rev", "HEAD~1", "--format", "markdown")
    assert status == 0
    assert out.endswith(" -> the work tree: no kinematic change (`ur5e`, `scene`).\n")
    assert out.count("\n") == 1


def test_json_lists_every_arm_with_its_changes_and_review(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """--format json: the revision, its commit, and per arm presence, changes and review."""
    at("moved")
    status, out = run_cli(capsys, "diff", "--rev", "scene", "--format", "json")
    fields = json.loads(out)
    assert (status, fields["rev"], fields["changed"]) == (1, "scene", True)
    assert fields["commit"] == git(Path.cwd(), "rev-parse", "scene").strip()
    arms = {arm["arm"]: arm for arm in fields["arms"]}
    assert [c["where"] for c in arms["scene"]["changes"]] == ["body 'upper'"]
    assert arms["ur5e"]["tcp_effect"]["position_m"] == pytest.approx(2e-4, rel=1e-6)
    assert arms["ur5e"]["review"] == {"spec": UR5E_SPEC, "regenerated": False, "gate_passes": False}


def test_plot_writes_one_linked_png_per_arm_whose_tcp_moves_and_none_for_cosmetics(
    at: At, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """--plot DIR: a PNG per moved arm, linked from markdown and text; nothing when cosmetic."""
    at("moved")
    status, out = run_cli(
        capsys, "diff", "--rev", "HEAD~1", "--format", "markdown", "--plot", str(tmp_path / "p")
    )
    plots = sorted((tmp_path / "p").iterdir())
    assert (status, [p.name for p in plots]) == (1, ["tcp-effect-scene.png", "tcp-effect-ur5e.png"])
    assert all(p.read_bytes().startswith(b"\x89PNG\r\n\x1a\n") for p in plots)
    assert f"![TCP effect of `ur5e`, sampled]({tmp_path / 'p' / 'tcp-effect-ur5e.png'})" in out
    status, out = run_cli(
        capsys, "diff", "--rev", "HEAD~1", UR5E_SPEC, "--plot", str(tmp_path / "q")
    )
    assert f"TCP effect plot: {tmp_path / 'q' / 'tcp-effect-ur5e.png'}\n" in out
    at("recoloured")
    status, out = run_cli(capsys, "diff", "--rev", "HEAD~1", "--plot", str(tmp_path / "r"))
    assert (status, list((tmp_path / "r").iterdir()), "plot" in out) == (0, [], False)


def test_an_arm_added_or_removed_since_the_revision_is_reported_as_such(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """The scene is added after `start`, and gone when the work tree is back at `start`."""
    at("scene")
    status, out = run_cli(capsys, "diff", "--rev", "start")
    assert (status, out.splitlines()[1]) == (1, f"scene: arm added: {SCENE_MJCF}")
    at("start")
    status, out = run_cli(capsys, "diff", "--rev", "scene")
    assert (status, out.splitlines()[1]) == (1, f"scene: arm removed: scene:{SCENE_MJCF}")


def test_comparing_revisions_changes_nothing_in_the_repository(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """No file, index entry or worktree of the repository changes; no snapshot is left."""
    repo = at("moved")
    before = git(repo, "worktree", "list", "--porcelain")
    assert run_cli(capsys, "diff", "--rev", "start", UR5E_SPEC)[0] == 1
    assert git(repo, "status", "--porcelain", "--ignored") == ""
    assert git(repo, "worktree", "list", "--porcelain") == before


def test_the_gate_failure_points_to_diff_across_revisions(
    at: At, capsys: pytest.CaptureFixture[str]
) -> None:
    """`spec --check` (the gate's text) says how to see the change across revisions."""
    at("moved")
    assert main(["spec", "--check", SCENE_SPEC]) == 1
    out = capsys.readouterr().out
    assert f"  kinematics diff --rev REV {SCENE_SPEC}\n" in out
    assert f"  kinematics log {SCENE_SPEC}" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["diff", "--rev", "nope"], "git revision 'nope' in "),
        (["diff", "--rev", "HEAD~9"], "HEAD has 6 commit(s) on its first-parent line"),
        (["diff", "--rev", "nope"], "branches and tags: 'main', 'moved', "),
        (
            ["diff", f"start:{SCENE_MJCF}", SCENE_MJCF, "--ee", SCENE_EE],
            f"start:{SCENE_MJCF}: no such file at that revision; files in models/ there: "
            "'LICENSE', 'ur5e.kinematics.toml', 'ur5e.xml'",
        ),
        (["diff", "--rev", "HEAD", "--ee", "tcp"], "--ee needs ARM"),
        (["diff", "nope:x.xml", UR5E_MJCF, "--ee", "x"], "git revision 'nope' in "),
        (["diff", UR5E_MJCF], "diff takes OLD and NEW, or --rev REV [ARM ...]"),
    ],
)
def test_bad_revision_input_is_one_line_and_exit_2(
    at: At, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    """An unknown revision, a path absent at REV, a wrong combination: one line, exit 2."""
    at("reorganised")
    try:
        status = main(args)
    except SystemExit as exc:  # argparse's own errors exit from inside parse_args
        status = int(exc.code or 0)
    err = capsys.readouterr().err
    assert (status, err.count("\n")) == (2, 1), err
    assert message in err


def test_outside_a_git_repository_is_one_line_and_exit_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`diff --rev` in a folder of no repository: one line naming the folder, exit 2."""
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    monkeypatch.chdir(tmp_path)
    assert main(["diff", "--rev", "HEAD"]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"kinematics: error: {tmp_path.resolve()}: not in a git repository (nor is any folder "
        "above it); comparing revisions reads the arm's history from git\n"
    )


@pytest.mark.parametrize("command", ["diff", "log"])
def test_help_names_the_revision_forms(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    """`diff --help` and `log --help` print their usage, REV and REV_RANGE in it, exit 0."""
    with pytest.raises(SystemExit) as exit_info:
        main([command, "--help"])
    out = capsys.readouterr().out
    assert exit_info.value.code == 0
    assert out.startswith(f"usage: kinematics {command}")
    assert ("--rev REV [ARM ...]" if command == "diff" else "[ARM] [REV_RANGE]") in out
