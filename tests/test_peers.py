"""The peer solvers (pinocchio CLIK, mink) behind the Solver interface, and without their extra."""

from __future__ import annotations

import functools
import re
import sys

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.suite.cases import bench_solver
from arm_kinematics_gate.checks.strategies import positions_beyond
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import PeerModelError, SolverParameterError, SolverUnavailableError
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M
from arm_kinematics_gate.ik import PeerName, Target, default_seed, make_solver
from arm_kinematics_gate.ik.peers import peer_unavailable
from arm_kinematics_gate.model.workspace import outer_sphere
from tests.arms import (
    ALOHA_LEFT,
    CX4_SPEC,
    MANIPULATOR,
    OTHER_ARMS,
    SO101,
    MenagerieArm,
    cx4_pick,
)

PEERS = list(PeerName)
PICK = np.array(cx4_pick().position)
DOWN = np.array(cx4_pick().rotation)
# Menagerie's UR5e: its root body is turned pi about z, which pinocchio 4.1's MJCF reader
# drops; the Panda with its hand: two finger joints off the chain.
UR5E, PANDA_HAND = OTHER_ARMS[0], OTHER_ARMS[2]
# Importing a module set to None in sys.modules raises ImportError: "not installed".
MODULES = {PeerName.PINOCCHIO: "pinocchio", PeerName.MINK: "mink"}


def installed(name: PeerName) -> None:
    """Skip unless the peer's packages are installed (the optional extra [peers])."""
    reason = peer_unavailable(name)
    if reason is not None:
        pytest.skip(reason)


@pytest.mark.parametrize("name", PEERS)
@pytest.mark.parametrize("rotation", [None, DOWN], ids=["position", "pose"])
def test_peers_reach_pick_from_the_zero_seed_judged_by_mujoco(
    arm: Arm, name: PeerName, rotation: np.ndarray | None
) -> None:
    """Both peers reach PICK (and its gripper-down pose) to 1e-9, by MuJoCo's FK."""
    installed(name)
    result = make_solver(name, arm).solve(Target(PICK, rotation), default_seed(arm.spec))
    assert result.solver is name
    assert result.converged, result
    reached = arm.mujoco.forward(result.q)
    assert np.linalg.norm(reached[:3, 3] - PICK) <= 1e-9
    assert result.within_bounds


@pytest.mark.parametrize("name", PEERS)
@settings(max_examples=5, deadline=None)
@given(data=st.data())
def test_peers_never_report_an_unreachable_target_reached(
    arm: Arm, name: PeerName, data: st.DataObject
) -> None:
    """Beyond the workspace sphere a peer's result is not converged and its error is true."""
    installed(name)
    centre, radius = outer_sphere(arm.spec)
    position = data.draw(positions_beyond(centre, radius, (1e-3, 0.5)), label="position")
    result = make_solver(name, arm, max_iterations=30).solve(position)
    assert not result.converged
    assert result.position_error >= float(np.linalg.norm(position - centre)) - radius - 1e-12
    true = np.linalg.norm(arm.hand.forward(result.q)[:3, 3] - position)
    assert abs(result.position_error - true) <= FK_POSITION_M


@pytest.mark.parametrize("name", PEERS)
@settings(max_examples=5, deadline=None)
@given(data=st.data())
def test_peers_solve_fk_sampled_positions_of_arms_with_offset_roots_and_fingers(
    name: PeerName, data: st.DataObject
) -> None:
    """A turned root body (UR5e) and joints off the chain (Panda fingers) are modelled right."""
    installed(name)
    arm = loaded(data.draw(st.sampled_from([UR5E, PANDA_HAND]), label="arm"))
    low, high = arm.spec.finite_bounds()
    share = data.draw(st.lists(st.floats(0.1, 0.9), min_size=low.size, max_size=low.size))
    q = low + (high - low) * np.array(share)
    position = arm.mujoco.position(q)
    # From the true configuration nudged, away from the limits: a local solve, so a failure
    # is a model error, not a limit the plain CLIK loop cannot leave.
    seed = q + 0.05
    result = make_solver(name, arm).solve(position, seed)
    assert result.converged, result


@functools.cache
def loaded(case: MenagerieArm) -> Arm:
    """A Menagerie arm, loaded once (hypothesis draws the arms many times)."""
    return Arm.load(case.mjcf, case.end_effector)


def test_pinocchio_refuses_an_arm_without_an_mjcf_file() -> None:
    """pinocchio reads the file itself: an arm compiled from a string is a typed error."""
    installed(PeerName.PINOCCHIO)
    xml = """<mujoco><worldbody><body name="a"><joint name="j" axis="0 0 1" range="-1 1"/>
      <geom size="0.1"/><site name="tip" pos="0.5 0 0"/></body></worldbody></mujoco>"""
    arm = Arm.from_model(mujoco.MjModel.from_xml_string(xml), "tip")
    with pytest.raises(PeerModelError, match="pinocchio reads the MJCF file"):
        make_solver(PeerName.PINOCCHIO, arm)


def test_pinocchio_s_parse_failure_is_a_typed_error_naming_the_file(
    arm: Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """pinocchio's own parser raising (a feature it cannot read) is a PeerModelError."""
    installed(PeerName.PINOCCHIO)
    import pinocchio

    def fails(path: str) -> None:
        raise ValueError(f"cannot parse {path}")

    monkeypatch.setattr(pinocchio, "buildModelFromMJCF", fails)
    with pytest.raises(PeerModelError, match="pinocchio cannot build a model") as info:
        make_solver(PeerName.PINOCCHIO, arm)
    assert info.match(arm.mjcf.name)


@pytest.mark.parametrize(
    ("case", "problem"),
    [
        (MANIPULATOR, "cannot reduce its model to the chain"),  # 'thumb' is two frames
        (SO101, "cannot build a model (IndexError"),  # its parser's std::out_of_range
        (ALOHA_LEFT, "model lacks joints ['vx300s_left/waist'"),  # drops the attach prefix
    ],
    ids=lambda v: v.id if isinstance(v, MenagerieArm) else "",
)
def test_a_real_arm_pinocchio_cannot_model_skips_its_bench_rows_naming_why(
    case: MenagerieArm, problem: str
) -> None:
    """Valid arms pinocchio cannot model: a PeerModelError, and the bench row skips with it."""
    installed(PeerName.PINOCCHIO)
    arm = loaded(case)
    with pytest.raises(PeerModelError, match=re.escape(problem)):
        make_solver(PeerName.PINOCCHIO, arm)
    with pytest.raises(pytest.skip.Exception, match=re.escape(problem)):
        bench_solver("pinocchio", arm)


@pytest.mark.parametrize("name", PEERS)
def test_peer_parameters_are_validated(arm: Arm, name: PeerName) -> None:
    """A non-positive tolerance or an unknown parameter is a SolverParameterError."""
    with pytest.raises(SolverParameterError):
        make_solver(name, arm, tolerance=0.0)
    with pytest.raises(SolverParameterError, match="not a parameter"):
        make_solver(name, arm, continuity=True)


@pytest.mark.parametrize("name", PEERS)
def test_without_the_extra_a_peer_is_a_typed_error_naming_it(
    arm: Arm, name: PeerName, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Not installed: make_solver says what to install; the benchmarks skip with that reason."""
    monkeypatch.setitem(sys.modules, MODULES[name], None)
    with pytest.raises(SolverUnavailableError, match=r"pip install 'arm-kinematics-gate\[peers\]'"):
        make_solver(name, arm)
    reason = peer_unavailable(name)
    assert reason is not None
    assert name.value in reason
    with pytest.raises(pytest.skip.Exception, match=r"\[peers\]"):
        bench_solver(name.value, arm)


def test_without_the_extra_the_ik_command_is_one_error_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`kinematics ik --solver pinocchio` without pinocchio: exit 2 and one line, no traceback."""
    monkeypatch.setitem(sys.modules, "pinocchio", None)
    status = main(["ik", str(CX4_SPEC), "-0.18", "-0.3", "0.02", "--solver", "pinocchio"])
    assert status == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("kinematics: error: solver 'pinocchio' needs 'pin'")
