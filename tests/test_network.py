"""Nothing reaches the network: importing and using the package opens no connection.

ikpy 4.x fetches an analytics pixel from a thread it starts on import. Each check runs in a
fresh interpreter whose socket layer records every ``connect`` / ``getaddrinfo`` before anything
is imported (see tests/network_guard.py); a ``kinematics verify`` run is checked in every
process it starts, pytest's included.
"""

from __future__ import annotations

from tests.arms import CX4_MJCF
from tests.network_guard import connection_attempts
from tests.verify_runs import CommandRun


def test_importing_and_using_the_package_attempts_no_connection() -> None:
    """Import, arm loading, the three FKs, every IK solver (EAIK's too) and fk/ik: no connection."""
    attempts = connection_attempts(f"""
        import numpy as np
        from arm_kinematics_gate.arm import Arm
        from arm_kinematics_gate.cli.main import main
        from arm_kinematics_gate.ik import SolverName, make_solver
        arm = Arm.load({str(CX4_MJCF)!r}, "end_effector")
        q = np.zeros(arm.spec.n_joints)
        arm.ikpy.forward(q), arm.mujoco.forward(q), arm.hand.forward(q)
        arm.ikpy.chain.inverse_kinematics(target_position=[-0.18, -0.3, 0.02])
        pose = arm.mujoco.forward(np.full(arm.spec.n_joints, 0.3))
        for name in SolverName:
            posed = name in (SolverName.IKPY_POSE, SolverName.ANALYTIC)
            make_solver(name, arm).solve(pose if posed else pose[:3, 3])
        cx4 = [{str(CX4_MJCF)!r}, "--ee", "end_effector"]
        assert main(["fk", *cx4, "0", "0", "0", "0", "0", "0"]) == 0
        assert main(["ik", *cx4, "-0.18", "-0.3", "0.02", "--json"]) == 0
        down = ["--quat", "0", "0", "1", "0"]
        assert main(["ik", *cx4, "--all", *down, "--", "-0.18", "-0.3", "0.02"]) == 0
    """)
    assert attempts == 0


def test_a_verify_run_attempts_no_connection_in_any_of_its_processes(
    altered_verify: CommandRun,
) -> None:
    """`kinematics verify`, its pytest run and everything they start open zero connections."""
    # A verdict (1: the copy is altered), not a crash.
    assert altered_verify.status == 1, altered_verify.stdout + altered_verify.stderr
    # The verify command and its pytest child at least: the guard was active in both.
    assert altered_verify.processes >= 2
    assert altered_verify.attempts == ()


def test_plain_ikpy_import_does_attempt_a_connection() -> None:
    """Control: without our guard, importing ikpy tries to connect (so the check can see it)."""
    assert connection_attempts("import ikpy") >= 1
