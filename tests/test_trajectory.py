"""Trajectories: straight paths keep their ends and spacing; position-only ikpy jumps (CX4).

That our continuity mode does not jump is a shipped check
(arm_kinematics_gate.checks.test_task_paths on the CX4's task table, and the conditioning-derived
region for every arm).
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.ik import SolverName, make_solver
from arm_kinematics_gate.model.task import load_task
from arm_kinematics_gate.trajectory.path import joint_jumps, solve_path, straight_line
from arm_kinematics_gate.verify.junit import Outcome, parse_junit
from tests.arms import CX4_TASK, MANIPULATOR, OTHER_ARMS, REACHER
from tests.chapter_figures import IKPY_JUMPS_DEG, JUMP_PATH_POINTS
from tests.test_region import TWO_HINGES

SPACING = 0.005  # 5 mm between waypoints
UR5E = OTHER_ARMS[0]


def chapter_path(points: int | None = None) -> np.ndarray:
    """The CX4 task table's chapter path, at its own spacing or with ``points`` waypoints."""
    path = load_task(CX4_TASK).paths[0]
    if points is None:
        return straight_line(path.start, path.end, path.spacing)
    length = float(np.linalg.norm(np.subtract(path.end, path.start)))
    return straight_line(path.start, path.end, length / (points - 1))


def test_straight_line_keeps_both_ends_and_the_spacing() -> None:
    """Waypoints start and end on the segment's ends and are at most the spacing apart."""
    task = load_task(CX4_TASK).paths[0]
    path = straight_line(task.start, task.end, SPACING)
    np.testing.assert_array_equal(path[[0, -1]], [task.start, task.end])
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert steps.max() <= SPACING + 1e-15
    assert len(straight_line(task.start, task.end, 0.045)) == JUMP_PATH_POINTS


def test_position_only_ikpy_jumps_as_the_chapter_found(
    arm: Arm, record_property: pytest.RecordProperty
) -> None:
    """Characterisation: seeded position-only ikpy jumps 10-14 degrees per 4.5 cm step."""
    results = solve_path(make_solver(SolverName.IKPY, arm), chapter_path(JUMP_PATH_POINTS))
    jumps = joint_jumps(arm.spec, [r.q for r in results])
    record_property(
        "chapter_path_ikpy_jump_norms_deg", [round(float(j), 2) for j in jumps.norm_deg]
    )
    assert jumps.max_norm_deg > 10.0
    np.testing.assert_allclose(jumps.norm_deg, IKPY_JUMPS_DEG, atol=0.05)


def test_the_jump_check_runs_in_a_planar_arms_plane_and_on_a_declared_region(
    nested_pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Four arms of a host repository: two planar ones without a task table, two with one.

    The reacher passes in its plane; an elbow of +-1 degree has no room for any cube and skips
    saying how near the best came and how to declare a [[region]]; the UR5e's [[region]] is
    used instead of a search; the manipulator's, out of reach, skips naming it.
    """
    monkeypatch.setenv("HYPOTHESIS_PROFILE", "dev")
    repo = nested_pytester.path
    tables = {
        UR5E: "[[region]]\nname = 'bench'\nlower = [0.40, -0.05, 0.30]\nupper = [0.55, 0.10, 0.45]",
        MANIPULATOR: "[[region]]\nname = 'far'\nlower = [2.0, -0.1, 2.0]\nupper = [2.1, 0.1, 2.1]",
    }
    for case in (REACHER, UR5E, MANIPULATOR):
        folder = shutil.copytree(case.mjcf.parent, repo / "models" / case.mjcf.parent.name)
        mjcf = (Path(folder) / case.mjcf.name).relative_to(repo)
        assert main(["init", str(mjcf), "--ee", case.end_effector]) == 0
        if case in tables:
            task = repo / mjcf.with_name(f"{mjcf.stem}.task.toml")
            task.write_text(f"format = 1\n\n{tables[case]}\n", encoding="utf-8")
    stiff = repo / "models" / "stiff" / "stiff.xml"
    stiff.parent.mkdir()
    stiff.write_text(TWO_HINGES.replace("{axis}", "0 1 0").replace("{range}", "-1 1"), "utf-8")
    assert main(["init", str(stiff.relative_to(repo)), "--ee", "tip"]) == 0
    junit = repo / "junit.xml"
    nested_pytester.runpytest_inprocess(
        "-q", "-p", "no:cacheprovider", "-k", "trajectory_jumps", f"--junitxml={junit}"
    )
    checks = {c.name.partition("[")[2].rstrip("]"): c for c in parse_junit(junit).checks}
    planar = checks["reacher"]
    assert planar.outcome is Outcome.PASSED
    assert (planar.get("jump_region_box_m") or "").endswith("z [0.010, 0.010]")
    assert float(planar.get("jump_worst_step_deg") or "inf") < float(
        planar.get("jump_step_bound_deg") or "0"
    )
    cramped = checks["stiff"]
    assert cramped.outcome is Outcome.SKIPPED
    for part in ("nearest miss: box", "declare a [[region]]", "models/stiff/stiff.task.toml"):
        assert part in cramped.message
    declared = checks["ur5e_kinematic"]
    assert declared.outcome is Outcome.PASSED
    assert declared.get("jump_region_from") == "[[region]] 'bench'"
    assert (
        declared.get("jump_region_box_m") == "x [0.400, 0.550] y [-0.050, 0.100] z [0.300, 0.450]"
    )
    skipped = checks["manipulator"]
    assert skipped.outcome is Outcome.SKIPPED
    table = r"\[\[region\]\] 'far' of \S*models/dm_control_manipulator/manipulator\.task\.toml"
    assert re.search(table, skipped.message)
    assert skipped.message.count("no well-conditioned jump region") == 1
