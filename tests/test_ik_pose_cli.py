"""`kinematics ik` for pose targets: --quat, --rpy, --all, --lock, and the analytic default.

Bad pose input (a refused arm, bad locks, a zero quaternion) is in tests/test_bad_input.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.fk.tolerance import FK_ROTATION_RAD
from arm_kinematics_gate.ik import AnalyticSolver, Target
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.transforms import quat_to_matrix, rotation_angle
from tests.arms import OTHER_ARMS, cx4_pick
from tests.cli_runs import CX4, run_json


def numbers(values: object) -> list[str]:
    """Command-line words of numbers, exactly (repr of Python floats)."""
    return [repr(float(v)) for v in np.asarray(values, dtype=float).ravel()]


# The task table's PICK, with the gripper pointing down (TOP_DOWN, given as a quaternion
# w x y z); options go before the lone -- that lets PICK's negative coordinates through.
PICK = cx4_pick().position
TOP_DOWN = np.array(cx4_pick().rotation)
DOWN = ("--quat", *numbers(Rotation.from_matrix(TOP_DOWN).as_quat(scalar_first=True)))
AT_PICK = ("--", *numbers(PICK))
# MuJoCo FK reaches an analytic solution to round-off; 1e-9 is the solver's tolerance.
REACHED = 1e-9


def test_a_pose_target_defaults_to_the_analytic_solver(
    arm: Arm, capsys: pytest.CaptureFixture[str]
) -> None:
    """PICK, gripper down: analytic by default, and MuJoCo FK of its q is that pose."""
    status, fields = run_json(capsys, "ik", *CX4, *DOWN, *AT_PICK)
    assert (status, fields["solver"], fields["converged"]) == (0, "analytic", True)
    pose = arm.mujoco.forward(fields["q"])
    assert np.linalg.norm(pose[:3, 3] - PICK) <= REACHED
    assert rotation_angle(pose[:3, :3], TOP_DOWN) <= REACHED
    echoed = quat_to_matrix(fields["target_quaternion_wxyz"])
    assert rotation_angle(echoed, TOP_DOWN) <= FK_ROTATION_RAD


def test_a_position_target_still_defaults_to_ours(capsys: pytest.CaptureFixture[str]) -> None:
    """Without --quat or --rpy nothing changes: ours solves the position."""
    status, fields = run_json(capsys, "ik", *CX4, *AT_PICK)
    assert (status, fields["solver"], fields["orientation_error_rad"]) == (0, "ours", None)


def test_rpy_is_roll_pitch_yaw_about_the_fixed_axes(capsys: pytest.CaptureFixture[str]) -> None:
    """--rpy R P Y is scipy's extrinsic 'xyz' rotation: the same pose as the equal --quat."""
    rpy = (0.3, -2.6, 1.1)
    quat = Rotation.from_euler("xyz", rpy).as_quat(scalar_first=True)
    _, by_rpy = run_json(capsys, "ik", *CX4, "--rpy", *numbers(rpy), *AT_PICK)
    _, by_quat = run_json(capsys, "ik", *CX4, "--quat", *numbers(quat), *AT_PICK)
    expected = Rotation.from_euler("xyz", rpy).as_matrix()
    echoed = quat_to_matrix(by_rpy["target_quaternion_wxyz"])
    assert rotation_angle(echoed, expected) <= FK_ROTATION_RAD
    assert by_rpy["q"] == pytest.approx(by_quat["q"], abs=1e-12)


def test_all_lists_every_solution_with_its_branch(
    arm: Arm, capsys: pytest.CaptureFixture[str]
) -> None:
    """--all --json: one entry per solution, as solve_all finds them, each with its verdict."""
    status, fields = run_json(capsys, "ik", *CX4, "--all", *DOWN, *AT_PICK)
    down = quat_to_matrix([float(v) for v in DOWN[1:]])  # as the command reads --quat
    expected = AnalyticSolver(arm).solve_all(Target(np.array(PICK), down))
    solutions = fields["solutions"]
    assert isinstance(solutions, list)
    assert status == 0
    assert len(solutions) == len(expected.solutions)
    assert fields["branches"] == len(expected.exact)
    for entry, result in zip(solutions, expected.solutions, strict=True):
        assert set(entry) >= {"q", "converged", "error_m", "orientation_error_rad", "within_bounds"}
        assert entry["q"] == result.q.tolist()
        assert entry["converged"] == result.converged
        if entry["converged"]:  # and, independently of the solver, MuJoCo FK reaches PICK
            reached = arm.mujoco.forward(entry["q"])
            assert np.linalg.norm(reached[:3, 3] - PICK) <= REACHED
            assert rotation_angle(reached[:3, :3], TOP_DOWN) <= REACHED


def test_all_prints_each_branch_in_text(capsys: pytest.CaptureFixture[str]) -> None:
    """The text form names the family and lists the solutions branch by branch."""
    assert main(["ik", *CX4, "--all", *DOWN, *AT_PICK]) == 0
    out = capsys.readouterr().out
    assert out.startswith("analytic (6R-SPHERICAL_SECOND_TWO_PARALLEL): ")
    assert "\nbranch 0: " in out
    assert "  converged: error " in out


def test_an_unreachable_pose_exits_3_with_no_converged_solution(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """2 m away: --all lists EAIK's least-squares outputs, none converged, and exits 3."""
    status, fields = run_json(capsys, "ik", *CX4, "--all", "2", "0", "0.5", "--rpy", "0", "0", "0")
    solutions = fields["solutions"]
    assert isinstance(solutions, list)
    assert status == 3
    assert not any(s["converged"] for s in solutions)


def test_lock_solves_a_7_joint_arm_analytically(capsys: pytest.CaptureFixture[str]) -> None:
    """--lock joint7=0.3 on the Panda: analytic, converged, joint7 held at 0.3."""
    case = OTHER_ARMS[1]
    panda = Arm.load(case.mjcf, case.end_effector)
    q = np.array([0.2, 0.3, -0.1, -1.8, 0.4, 1.9, 0.3])
    pose = panda.mujoco.forward(q)
    quat = Rotation.from_matrix(pose[:3, :3]).as_quat(scalar_first=True)
    args = [str(case.mjcf), "--ee", case.end_effector, "--lock", "joint7=0.3"]
    status, fields = run_json(
        capsys, "ik", *args, "--quat", *numbers(quat), "--", *numbers(pose[:3, 3])
    )
    assert (status, fields["solver"], fields["converged"]) == (0, "analytic", True)
    assert fields["q"][6] == 0.3
    reached = panda.mujoco.forward(fields["q"])
    assert np.linalg.norm(reached[:3, 3] - pose[:3, 3]) <= REACHED
    assert rotation_angle(reached[:3, :3], pose[:3, :3]) <= REACHED


def batch_rows(text: str) -> list[dict[str, str]]:
    """The CSV rows of ``ik --batch``, by column name (after its comment line)."""
    comment, header, *rows = text.splitlines()
    assert comment.startswith("# solver ")
    names = header.split(",")
    return [dict(zip(names, row.split(","), strict=True)) for row in rows]


def test_a_batch_of_poses_gives_one_judged_row_each_from_npy_or_csv(
    arm: Arm, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """(N, 4, 4) .npy poses and the same poses as x y z qw qx qy qz CSV rows: the same q.

    The batch path of the analytic solver reaches each pose (MuJoCo FK of the printed q); a
    pose out of reach is a row not converged, and exit status 3.
    """
    q = uniform_configs(arm.spec, np.random.default_rng(8), 4)
    poses = arm.mujoco.forward(q)
    np.save(tmp_path / "poses.npy", poses)
    quats = Rotation.from_matrix(poses[:, :3, :3]).as_quat(scalar_first=True)
    rows = [[*p[:3, 3], *quat] for p, quat in zip(poses, quats, strict=True)]
    rows.append([2.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0])  # out of reach
    lines = ["x,y,z,qw,qx,qy,qz", *(",".join(repr(float(v)) for v in row) for row in rows)]
    (tmp_path / "targets.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert main(["ik", *CX4, "--batch", str(tmp_path / "poses.npy")]) == 0
    from_npy = batch_rows(capsys.readouterr().out)
    assert main(["ik", *CX4, "--batch", str(tmp_path / "targets.csv")]) == 3
    from_csv = batch_rows(capsys.readouterr().out)
    assert [r["converged"] for r in from_csv] == ["true"] * 4 + ["false"]
    for npy_row, csv_row, pose in zip(from_npy, from_csv, poses, strict=False):
        solved = np.array([float(npy_row[name]) for name in arm.spec.joint_names])
        again = np.array([float(csv_row[name]) for name in arm.spec.joint_names])
        np.testing.assert_allclose(solved, again, atol=1e-9)
        reached = arm.mujoco.forward(solved)
        assert np.linalg.norm(reached[:3, 3] - pose[:3, 3]) <= REACHED
        assert rotation_angle(reached[:3, :3], pose[:3, :3]) <= REACHED
        assert float(npy_row["error_m"]) <= REACHED


def test_a_batch_of_positions_is_solved_by_ours_and_bad_files_are_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """x y z rows go to ours; a row of another width or a mixed command line is exit 2."""
    good, bad = tmp_path / "positions.csv", tmp_path / "bad.csv"
    good.write_text("# the chapter's PICK\n" + ",".join(map(repr, PICK)) + "\n", encoding="utf-8")
    bad.write_text("0.1,0.2\n", encoding="utf-8")
    assert main(["ik", *CX4, "--batch", str(good)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# solver ours, judged by MuJoCo FK\n")
    assert batch_rows(out)[0]["orientation_error_rad"] == ""
    assert main(["ik", *CX4, "--batch", str(bad)]) == 2
    assert "rows of 3 numbers" in capsys.readouterr().err
    assert main(["ik", *CX4, *DOWN, "--batch", str(good)]) == 2
    assert "--batch FILE takes its targets from the file, not --quat" in capsys.readouterr().err
