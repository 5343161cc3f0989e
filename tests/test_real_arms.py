"""Every real arm goes green from the wheel, and an edit of each fails the gate first (slow).

As a user would: the wheel in a fresh venv, a bare repository holding the public arms of
tests/models/third_party/ from outside Menagerie (a 7R with ranges ending at 0 beside free
objects, two planar arms, a 6R with includes and meshes, a bimanual scene, two 5R), an
``init`` per arm (both arms of the bimanual file), then a plain ``pytest``: exit 0, no error,
and every skip says what would enable it. Then a 0.2 mm move of one body of each arm's chain
makes ``pytest -x`` stop at that arm's spec gate, naming the body and the files as the user
wrote them. The shipped checks run in the dev profile (this is about every check adapting to
every arm; their strength is tested on the CX4 in every run).
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from tests.arms import REAL_ARMS, THIRD_PARTY, MenagerieArm
from tests.user_repos import Installed, install

DEV = {"HYPOTHESIS_PROFILE": "dev"}
PYTEST = ["python", "-m", "pytest", "-q", "-p", "no:cacheprovider"]
# What a skip must point to: the thing that would make the check run.
ENABLERS = ("URDF twin", "task table", "[[region]]", "decomposition", "pip install", "workspace")


def repo_mjcf(arm: MenagerieArm) -> str:
    """The arm's MJCF in the repository, as the user types it (models/<folder>/<file>)."""
    return f"models/{arm.mjcf.relative_to(THIRD_PARTY).as_posix()}"


@pytest.fixture(scope="module")
def robots(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Installed, Path]:
    """The wheel in a fresh venv, and a repository of every real arm, each initialised."""
    work = tmp_path_factory.mktemp("real-arms")
    venv = install([wheel], work / "venv")
    repo = work / "robots"
    for folder in {arm.mjcf.relative_to(THIRD_PARTY).parts[0] for arm in REAL_ARMS}:
        shutil.copytree(THIRD_PARTY / folder, repo / "models" / folder)
    for arm in REAL_ARMS:
        init = venv.run(["kinematics", "init", repo_mjcf(arm), "--ee", arm.end_effector], repo)
        assert init.returncode == 0, init.stdout + init.stderr
    return venv, repo


@pytest.mark.slow
def test_every_real_arm_goes_green_and_each_skip_says_what_would_enable_it(
    robots: tuple[Installed, Path],
) -> None:
    """Plain pytest on nine real arms: exit 0, no error, every skip naming its enabler."""
    venv, repo = robots
    run = venv.run([*PYTEST, "-rs"], repo, timeout=1800, **DEV)
    assert run.returncode == 0, run.stdout[-5000:] + run.stderr
    assert not re.search(r"\d+ error", run.stdout.splitlines()[-1]), run.stdout[-2000:]
    skips = [line for line in run.stdout.splitlines() if line.startswith("SKIPPED")]
    assert all(any(e in line for e in ENABLERS) for line in skips), skips


@pytest.mark.slow
@pytest.mark.parametrize("arm", REAL_ARMS, ids=[a.id for a in REAL_ARMS])
def test_a_small_edit_of_each_real_arm_fails_its_gate_first(
    robots: tuple[Installed, Path], arm: MenagerieArm, tmp_path: Path
) -> None:
    """0.2 mm on one chain body: pytest -x stops at the gate, naming it and the user's paths."""
    venv, repo = robots
    copy = shutil.copytree(repo, tmp_path / "robots")
    mjcf = copy / repo_mjcf(arm)
    spec = mujoco.MjSpec.from_file(str(mjcf))
    body_name = _chain_body(mjcf, arm.end_effector)
    body = spec.body(body_name)
    body.pos = np.asarray(body.pos) + np.array([0.0, 0.0, 2e-4])
    spec.compiler.savecompiled = False
    spec.compiler.savecanonical = False
    mjcf.write_text(spec.to_xml(), encoding="utf-8")
    run = venv.run([*PYTEST, "-x"], copy, timeout=600, **DEV)
    assert run.returncode == 1, run.stdout[-3000:]
    failed = [line for line in run.stdout.splitlines() if line.startswith("FAILED")]
    assert len(failed) == 1, failed
    assert "test_spec_gate.py" in failed[0], failed
    assert f"body '{body_name}' translation" in run.stdout
    assert f"{repo_mjcf(arm)} no longer matches the reviewed spec models/" in run.stdout
    assert str(copy) not in run.stdout


def _chain_body(mjcf: Path, end_effector: str) -> str:
    """A body on the arm's chain below its first joint (the one the edit moves)."""
    frames = [f for f in Arm.load(mjcf, end_effector).spec.frames if f.joints]
    return frames[1].name
