"""Development benchmark (not shipped): ``kinematics log`` over a history of 20 commits.

Run with ``pytest benchmarks/test_log_history.py --benchmark-enable -n0``. The repository holds
four real arms: the UR5e, the Panda and the Lite 6 (Menagerie kinematic files) and the scene of
:mod:`tests.git_repos` (an ``<include>``d arm file and a mesh in its ``meshdir``). Its 20
commits: the arms added, 0.2 mm moves of one body of one arm or another, cosmetic commits (a
colour, joint damping, a file beside the arms), one regenerating every spec. The
log of every arm must list exactly the kinematic commits, and take under 1 s per kinematic
commit (the floor of issue 19).
"""

from __future__ import annotations

import contextlib
import io
import shutil
from collections.abc import Callable
from pathlib import Path

import mujoco
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.cli.main import main
from tests.arms import OTHER_ARMS
from tests.git_repos import SCENE_EE, SCENE_MJCF, commit, git, kinematics, write_scene
from tests.model_edits import edit_in_place, shift_body

FLOOR_S = 1.0
# name: (Menagerie arm, the body a kinematic commit moves)
ARMS = {
    "ur5e": (OTHER_ARMS[0], "wrist_2_link"),
    "panda_nohand_kinematic": (OTHER_ARMS[1], "link4"),
    "lite6_kinematic": (OTHER_ARMS[3], "link3"),
}


# Commit number: the arm its 0.2 mm move is of; commit 12 regenerates every spec.
MOVES = {3: "ur5e", 6: "panda_nohand_kinematic", 9: "lite6_kinematic", 14: "scene"}
MOVES |= {17: "ur5e", 20: "scene"}
REGENERATE = 12


def damp(joint: int) -> Callable[[mujoco.MjSpec], None]:
    def edit(spec: mujoco.MjSpec) -> None:
        spec.joints[joint].damping = spec.joints[joint].damping + 1.0

    return edit


def regenerate(repo: Path) -> None:
    """``kinematics init --force`` on every arm."""
    for name, (arm, _) in ARMS.items():
        command = ["init", f"models/{name}.xml", "--ee", arm.end_effector, "--force"]
        assert kinematics(repo, *command) == 0
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE, "--force") == 0


def twenty_commits(repo: Path) -> dict[str, list[str]]:
    """Build the history in a new repository; per arm, the subjects its log must list."""
    git(repo, "init", "-q", "-b", "main")
    (repo / "models").mkdir()
    for name, (arm, _) in ARMS.items():
        shutil.copy(arm.mjcf, repo / "models" / f"{name}.xml")
        assert kinematics(repo, "init", f"models/{name}.xml", "--ee", arm.end_effector) == 0
    write_scene(repo)
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE) == 0
    commit(repo, "Add four arms", "c1")
    listed = {name: ["Add four arms"] for name in [*ARMS, "scene"]}
    upper, rgba = 0.3, "0.5 0.5 0.5 1"
    for i in range(2, 21):
        name = MOVES.get(i)
        if i == REGENERATE:
            regenerate(repo)
            subject = "Regenerate every spec"
        elif name == "scene":
            upper += 2e-4
            subject = f"Move the scene's upper arm ({i})"
        elif name is not None:
            edit_in_place(repo / "models" / f"{name}.xml", shift_body(ARMS[name][1], (0, 0, 2e-4)))
            subject = f"Move {name}'s {ARMS[name][1]} ({i})"
        elif i % 3 == 0:
            rgba = f"0.{i} 0.1 0.1 1"
            subject = f"Recolour the scene ({i})"
        elif i % 3 == 1:
            other = list(ARMS)[i % 3]
            edit_in_place(repo / "models" / f"{other}.xml", damp(i % 6))
            subject = f"Damp a joint of {other} ({i})"
        else:
            (repo / "models" / "NOTES.md").write_text(f"Commit {i}.\n", encoding="utf-8")
            subject = f"Notes ({i})"
        write_scene(repo, upper=f"{upper:.4f}", rgba=rgba)
        commit(repo, subject, f"c{i}")
        if name is not None:
            listed[name].append(subject)
    return listed


@pytest.fixture(scope="module")
def history(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, list[str]]]:
    repo = tmp_path_factory.mktemp("log-history") / "robot"
    repo.mkdir()
    return repo, twenty_commits(repo)


def listed_subjects(text: str, names: list[str]) -> dict[str, list[str]]:
    """Per arm, the subjects of the commits its section of a log lists."""
    found: dict[str, list[str]] = {}
    for line in text.splitlines():
        if line.split(": ", 1)[0] in names:
            arm = found.setdefault(line.split(": ", 1)[0], [])
        elif not line.startswith(" "):
            arm.append(line.split(" ", 2)[2])
    return found


def test_log_of_twenty_commits_lists_the_kinematic_ones_under_a_second_each(
    benchmark: BenchmarkFixture, history: tuple[Path, dict[str, list[str]]]
) -> None:
    """Every arm's log lists exactly its kinematic commits; under 1 s per kinematic commit."""
    repo, listed = history

    def log() -> str:
        out = io.StringIO()
        with contextlib.chdir(repo), contextlib.redirect_stdout(out):
            assert main(["log"]) == 0
        return out.getvalue()

    benchmark.group = "kinematics log, 4 arms, 20 commits"
    text = benchmark.pedantic(log, rounds=3, warmup_rounds=0)
    assert listed_subjects(text, list(listed)) == listed
    kinematic = {subject for subjects in listed.values() for subject in subjects}
    if benchmark.stats is None:
        pytest.skip("the floor is timed only with --benchmark-enable")
    # pytest-benchmark's fastest round: the least disturbed one on a shared machine.
    per_commit = benchmark.stats.stats.min / len(kinematic)
    benchmark.extra_info["kinematic_commits"] = len(kinematic)
    benchmark.extra_info["s_per_kinematic_commit"] = round(per_commit, 3)
    assert per_commit < FLOOR_S, f"{per_commit:.2f} s per kinematic commit (floor 1 s)"
