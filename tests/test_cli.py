"""The command line: `spec` regenerates the reviewed spec, `fk` and `ik` answer, `--help` works.

Bad input of every command is covered by tests/test_bad_input.py.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M
from arm_kinematics_gate.status import ExitStatus
from tests.arms import CX4_MJCF, CX4_SPEC, CX4_TASK, OTHER_ARMS, cx4_pick
from tests.chapter_figures import FIRST_POSE_TCP, ZERO_POSE_TCP
from tests.cli_runs import CX4, run_cli


def test_spec_command_regenerates_the_committed_spec_byte_for_byte(tmp_path: Path) -> None:
    """Regenerating from the unchanged MJCF reproduces the committed file exactly."""
    # Beside a copy of the MJCF, so the spec names it by the same relative path.
    mjcf = shutil.copy(CX4_MJCF, tmp_path / CX4_MJCF.name)
    out = tmp_path / "regenerated.toml"
    assert main(["spec", str(mjcf), "--ee", "end_effector", "-o", str(out)]) == 0
    assert out.read_text() == CX4_SPEC.read_text()


def test_spec_command_prints_to_stdout_without_output_file(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Without -o the spec goes to standard output."""
    assert main(["spec", str(CX4_MJCF), "--ee", "end_effector"]) == 0
    assert 'end_effector = "end_effector"' in capsys.readouterr().out


PICK = cx4_pick().position


def test_fk_prints_the_chapter_zero_pose(capsys: pytest.CaptureFixture[str]) -> None:
    """`kinematics fk` at q = 0 prints the chapter's TCP (-0.4605, 0, 0.612535) and no rotation."""
    status, out = run_cli(capsys, "fk", *CX4, *["0"] * 6, "--json")
    fields = json.loads(out)
    assert status == 0
    np.testing.assert_allclose(fields["position_m"], ZERO_POSE_TCP, rtol=0, atol=FK_POSITION_M)
    np.testing.assert_allclose(fields["rotation"], np.eye(3), rtol=0, atol=FK_POSITION_M)
    np.testing.assert_allclose(fields["quaternion_wxyz"], (1, 0, 0, 0), rtol=0, atol=1e-15)
    assert fields["joint_names"] == ["j1", "j2", "j3", "j4", "j5", "j6"]


def test_fk_reproduces_the_chapter_first_pose(capsys: pytest.CaptureFixture[str]) -> None:
    """The chapter's first random pose (seed 42) prints its TCP to the chapter's 5 decimals."""
    q = np.random.default_rng(42).uniform(-0.5, 0.5, 6)
    status, out = run_cli(capsys, "fk", *CX4, *(repr(float(v)) for v in q))
    position = next(line for line in out.splitlines() if line.startswith("position [m]:"))
    assert status == 0
    printed = [float(v) for v in position.split(":")[1].split()]
    np.testing.assert_allclose(printed, FIRST_POSE_TCP, rtol=0, atol=5e-6)


def test_fk_accepts_values_outside_the_limits_only_when_allowed(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """j5 = 3 rad is past its 2.356 rad limit: exit 2 by default, a pose with the flag."""
    q = ("0", "0", "0", "0", "3", "0")
    assert main(["fk", *CX4, *q]) == 2
    assert "j5 not in [-2.35619, 2.35619]" in capsys.readouterr().err
    status, out = run_cli(capsys, "fk", *CX4, *q, "--allow-out-of-range")
    assert status == 0
    assert out.startswith("cx4_a601c: end effector 'end_effector'")


def test_ik_default_solver_reaches_pick_to_1e_9_m(
    capsys: pytest.CaptureFixture[str], arm: Arm
) -> None:
    """`kinematics ik` uses our solver at 1e-9 m; its q puts the hand FK on PICK to 1e-9 m."""
    status, out = run_cli(capsys, "ik", *CX4, *(str(v) for v in PICK), "--json")
    fields = json.loads(out)
    assert status == 0
    assert (fields["solver"], fields["converged"], fields["within_bounds"]) == ("ours", True, True)
    assert fields["tolerance_m"] == 1e-9
    reached = arm.hand.forward(fields["q"])[:3, 3]
    # The solver's 1e-9 m, judged by MuJoCo, plus the FK agreement round-off.
    assert np.linalg.norm(reached - PICK) <= 1e-9 + FK_POSITION_M
    assert {"q", "converged", "error_m", "iterations", "solver", "within_bounds"} <= set(fields)


def test_ik_exits_3_when_the_target_is_out_of_reach(capsys: pytest.CaptureFixture[str]) -> None:
    """A target 3 m away is never reached: exit status 3 and a NOT converged verdict."""
    status, out = run_cli(capsys, "ik", *CX4, "3", "0", "0", "--max-iterations", "5")
    assert status == 3
    assert out.startswith("ours: NOT converged")


def test_ik_other_solvers_by_name_with_a_seed(capsys: pytest.CaptureFixture[str]) -> None:
    """--solver picks the solver, --seed its start; the JSON names the solver used."""
    status, out = run_cli(
        capsys,
        "ik",
        *CX4,
        *(str(v) for v in PICK),
        "--solver",
        "dls-mujoco",
        "--seed",
        *["0.1"] * 6,
        "--json",
    )
    fields = json.loads(out)
    assert (status, fields["solver"], fields["converged"]) == (0, "dls-mujoco", True)
    assert fields["error_m"] <= fields["tolerance_m"] == 1e-4


@pytest.mark.parametrize("command", [[], ["spec"], ["verify"], ["fk"], ["ik"]])
def test_help_is_available_for_every_command(
    command: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    """`--help` prints the usage of the command and exits 0."""
    with pytest.raises(SystemExit) as exit_info:
        main([*command, "--help"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: {' '.join(['kinematics', *command])}")


def test_output_cut_short_by_its_reader_ends_quietly() -> None:
    """`kinematics spec ... | head` with head gone: no traceback, SIGPIPE's status 141."""
    command = [
        sys.executable,
        "-m",
        "arm_kinematics_gate",
        "spec",
        str(CX4_MJCF),
        "--ee",
        "end_effector",
    ]
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert child.stdout is not None
    child.stdout.close()  # the reader goes away before the command writes
    _, err = child.communicate(timeout=120)
    assert (child.returncode, err) == (ExitStatus.OUTPUT_CLOSED, b"")


def test_arms_lists_every_configured_arm_for_people_and_for_a_ci_matrix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`arms --json`: name, spec, MJCF, end effector, task table and twin of each listed arm."""
    monkeypatch.chdir(tmp_path)
    models = tmp_path / "models"
    models.mkdir()
    for path in (CX4_MJCF, CX4_SPEC, CX4_TASK):
        shutil.copy(path, models / path.name)
    (tmp_path / "pyproject.toml").write_text(
        f'[tool.kinematics]\nspecs = ["models/{CX4_SPEC.name}"]\n', encoding="utf-8"
    )
    shutil.copy(OTHER_ARMS[0].mjcf, models / "ur5e.xml")
    assert main(["init", "models/ur5e.xml", "--ee", OTHER_ARMS[0].end_effector]) == 0
    capsys.readouterr()
    status, out = run_cli(capsys, "arms", "--json")
    assert status == 0
    assert json.loads(out) == [
        {
            "name": "cx4_a601c",
            "spec": f"models/{CX4_SPEC.name}",
            "mjcf": f"models/{CX4_MJCF.name}",
            "end_effector": "site:end_effector",
            "task": f"models/{CX4_TASK.name}",
            "urdf": None,
        },
        {
            "name": "ur5e",
            "spec": "models/ur5e.kinematics.toml",
            "mjcf": "models/ur5e.xml",
            "end_effector": f"site:{OTHER_ARMS[0].end_effector}",
            "task": None,
            "urdf": None,
        },
    ]
    status, text = run_cli(capsys, "arms")
    assert (status, len(text.splitlines())) == (0, 2)
    assert text.startswith(f"cx4_a601c: models/{CX4_SPEC.name} -> models/{CX4_MJCF.name}")
