"""``kinematics bench joints``: time per target against the joint count, from several arms' runs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from arm_kinematics_gate.bench.joints import render_joints
from arm_kinematics_gate.bench.results import parse_run
from arm_kinematics_gate.cli.main import main
from tests.bench_runs import TYPICAL, WITH_PEERS, slowed, synthetic_run


def seven_joints(doc: dict[str, Any]) -> dict[str, Any]:
    """The run as if timed on a 7-joint arm (every IK row records the arm's joint count)."""
    for bench in doc["benchmarks"]:
        if bench["extra_info"].get("joints") is not None:
            bench["extra_info"]["joints"] = 7
    return doc


def test_runs_are_columns_by_joint_count_and_solvers_are_lines() -> None:
    """A 7-joint run given first still comes second; each cell: time, success, FK ratio."""
    six = parse_run(synthetic_run(WITH_PEERS), "cx4.json")
    seven = parse_run(seven_joints(slowed(synthetic_run(WITH_PEERS), 2.0)), "panda.json")
    table = render_joints([seven, six])
    assert (
        "| solver | 6 joints: cx4.json (`ik-sampled`) | 7 joints: panda.json (`ik-sampled`) |"
        in (table)
    )
    # Twice the time on the second arm; its MuJoCo FK control was timed twice as long too.
    assert "| ours | 200 µs (100 %; 40x FK) | 400 µs (100 %; 40x FK) |" in table
    assert "| mink | 600 µs (94 %; 120x FK) | 1.2 ms (94 %; 120x FK) |" in table


def test_a_run_without_ik_sets_is_named_and_left_out() -> None:
    """An FK-only run (bench -k fk) gives no column, and the table says so."""
    fk_only = parse_run(synthetic_run({"fk/mujoco": (5e-6, 1, None)}), "fk.json")
    table = render_joints([parse_run(synthetic_run(TYPICAL), "cx4.json"), fk_only])
    assert "left out): fk.json" in table
    assert "7 joints" not in table


def test_the_command_prints_and_writes_the_table(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`bench joints A.json B.json -o F` prints the table and writes it to F."""
    paths = []
    for name, doc in (("a", synthetic_run(TYPICAL)), ("b", seven_joints(synthetic_run(TYPICAL)))):
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(doc))
        paths.append(str(path))
    out = tmp_path / "joints.md"
    assert main(["bench", "joints", *paths, "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert out.read_text() in printed
    assert "7 joints" in out.read_text()
