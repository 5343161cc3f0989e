"""Temporary git repositories holding real arms, for ``kinematics diff --rev`` and ``log``.

:func:`arm_history` builds one history, each commit tagged: the UR5e's kinematic MJCF
(``start``); a scene written here that ``<include>``s its arm file and reads a mesh from its
``meshdir`` (``scene``); a 0.2 mm move of one body of each arm (``moved``); a new colour of each
(``recoloured``); both specs regenerated (``reviewed``); the scene's include and mesh folder
moved (``reorganised``). The UR5e is edited through MuJoCo's MjSpec at full precision, the scene
by rewriting attributes of the files written here. Git runs with a fixed identity and date and
without the machine's git configuration.
"""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
from pathlib import Path

import mujoco

from arm_kinematics_gate.cli.main import main
from tests.arms import OTHER_ARMS
from tests.model_edits import edit_in_place, shift_body

UR5E = OTHER_ARMS[0]
UR5E_MJCF = "models/ur5e.xml"
UR5E_SPEC = "models/ur5e.kinematics.toml"
SCENE_MJCF = "models/scene/scene.xml"
SCENE_SPEC = "models/scene/scene.kinematics.toml"
SCENE_EE = "tcp"
TAGS = ("start", "scene", "moved", "recoloured", "reviewed", "reorganised")

GIT_ENV = {
    "GIT_CONFIG_GLOBAL": os.devnull,
    "GIT_CONFIG_NOSYSTEM": "1",
    "GIT_AUTHOR_NAME": "Robot Lab",
    "GIT_AUTHOR_EMAIL": "lab@example.org",
    "GIT_AUTHOR_DATE": "2024-05-01T12:00:00Z",
    "GIT_COMMITTER_NAME": "Robot Lab",
    "GIT_COMMITTER_EMAIL": "lab@example.org",
    "GIT_COMMITTER_DATE": "2024-05-01T12:00:00Z",
}

SCENE = """<mujoco model="scene">
  <compiler angle="radian" meshdir="{meshdir}"/>
  <asset>
    <mesh name="tetra" file="tetra.obj"/>
  </asset>
  <include file="{arm}"/>
</mujoco>
"""
ARM = """<mujoco>
  <worldbody>
    <body name="base" pos="0 0 0.1">
      <geom type="mesh" mesh="tetra" rgba="{rgba}"/>
      <joint name="j1" axis="0 0 1" range="-3 3"/>
      <body name="upper" pos="0 0 {upper}">
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
        <site name="tcp" pos="0.3 0 0"/>
        <joint name="j2" axis="0 1 0" range="-2 2"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
# A tetrahedron: the smallest closed mesh MuJoCo compiles.
TETRA_OBJ = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


def git(repo: Path, *args: str) -> str:
    """Run git in ``repo``; its standard output."""
    env = {**os.environ, **GIT_ENV}
    done = subprocess.run(
        ["git", "-C", str(repo), *args], env=env, capture_output=True, text=True, check=True
    )
    return done.stdout


def commit(repo: Path, message: str, tag: str) -> None:
    """Commit every file of the work tree and tag the commit."""
    git(repo, "add", "-A")
    git(repo, "commit", "-q", "-m", message)
    git(repo, "tag", tag)


def kinematics(repo: Path, *args: str) -> int:
    """``kinematics ARGS`` in ``repo``, its output dropped; the exit status."""
    with contextlib.chdir(repo), contextlib.redirect_stdout(io.StringIO()):
        return main(list(args))


def write_scene(
    repo: Path, *, upper: str = "0.3", rgba: str = "0.5 0.5 0.5 1", folder: str = ""
) -> None:
    """The scene's files: the arm file it includes, and the mesh in its meshdir.

    Args:
        repo: the repository.
        upper: the ``pos`` z of body ``upper`` [m], as written.
        rgba: the colour of the base's mesh geom.
        folder: "" for ``arm.xml`` and ``meshes/``; else both go into this folder, the mesh
            under ``assets/`` there (the scene's files moved).
    """
    scene = repo / SCENE_MJCF
    arm, meshdir = (
        ("arm.xml", "meshes") if not folder else (f"{folder}/arm.xml", f"{folder}/assets")
    )
    if folder:
        (scene.parent / "arm.xml").unlink()
        shutil.rmtree(scene.parent / "meshes")
    (scene.parent / meshdir).mkdir(parents=True, exist_ok=True)
    (scene.parent / meshdir / "tetra.obj").write_text(TETRA_OBJ, encoding="utf-8")
    (scene.parent / arm).write_text(ARM.format(upper=upper, rgba=rgba), encoding="utf-8")
    scene.write_text(SCENE.format(meshdir=meshdir, arm=arm), encoding="utf-8")


def recolour(spec: mujoco.MjSpec) -> None:
    spec.geoms[0].rgba = [0.9, 0.1, 0.1, 1.0]


def arm_history(repo: Path) -> dict[str, str]:
    """Build the history of the module docstring in a new repository; its tags' hashes."""
    repo.mkdir(parents=True, exist_ok=True)
    git(repo, "init", "-q", "-b", "main")
    (repo / "models").mkdir()
    shutil.copy(UR5E.mjcf, repo / UR5E_MJCF)
    shutil.copy(UR5E.mjcf.parent / "LICENSE", repo / "models" / "LICENSE")
    assert kinematics(repo, "init", UR5E_MJCF, "--ee", UR5E.end_effector) == 0
    commit(repo, "Add the UR5e", "start")
    write_scene(repo)
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE) == 0
    commit(repo, "Add the scene", "scene")
    edit_in_place(repo / UR5E_MJCF, shift_body("wrist_2_link", (0.0, 0.0, 2e-4)))
    write_scene(repo, upper="0.3002")
    commit(repo, "Move the wrist and the upper arm 0.2 mm", "moved")
    edit_in_place(repo / UR5E_MJCF, recolour)
    write_scene(repo, upper="0.3002", rgba="0.9 0.1 0.1 1")
    commit(repo, "Recolour both arms", "recoloured")
    assert kinematics(repo, "init", UR5E_MJCF, "--ee", UR5E.end_effector, "--force") == 0
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE, "--force") == 0
    commit(repo, "Regenerate both specs", "reviewed")
    write_scene(repo, upper="0.3002", rgba="0.9 0.1 0.1 1", folder="parts")
    commit(repo, "Move the scene's arm file and meshes into parts/", "reorganised")
    return {tag: git(repo, "rev-parse", tag).strip() for tag in TAGS}


def checkout(repo: Path, tag: str) -> None:
    """Make the work tree hold ``tag``'s files (the history's work tree is always clean)."""
    git(repo, "checkout", "-q", "--detach", tag)
