"""Nothing reaches the network: importing and using the package opens no connection.

ikpy 4.x fetches an analytics pixel from a thread it starts on import. Each check runs in a
fresh interpreter whose socket layer records every ``connect`` / ``getaddrinfo`` before anything
is imported, then waits for all other threads to finish so a late request would be seen.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

from conftest import CX4_MJCF, ROOT

RECORDER = """
import socket, threading
attempts = []
def refuse(*args, **kwargs):
    attempts.append(args[:2])
    raise OSError("network disabled by test")
socket.socket.connect = lambda self, *a: refuse(*a)
socket.socket.connect_ex = lambda self, *a: refuse(*a)
socket.create_connection = refuse
socket.getaddrinfo = refuse
"""

FINISH = """
for thread in threading.enumerate():
    if thread is not threading.main_thread():
        thread.join(timeout=5)
print("ATTEMPTS", len(attempts))
"""


def connection_attempts(body: str) -> int:
    script = RECORDER + textwrap.dedent(body) + FINISH
    result = subprocess.run(
        [sys.executable, "-c", script],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return int(result.stdout.split("ATTEMPTS")[-1])


def test_importing_and_using_the_package_attempts_no_connection() -> None:
    """Import, arm loading, ikpy/MuJoCo/hand FK and ikpy IK open zero connections."""
    attempts = connection_attempts(f"""
        import numpy as np
        from kinematics.arm import Arm
        arm = Arm.load({str(CX4_MJCF)!r}, "end_effector")
        q = np.zeros(arm.spec.n_joints)
        arm.ikpy.forward(q), arm.mujoco.forward(q), arm.hand(q)
        arm.ikpy.chain.inverse_kinematics(target_position=[-0.18, -0.3, 0.02])
    """)
    assert attempts == 0


def test_plain_ikpy_import_does_attempt_a_connection() -> None:
    """Control: without our guard, importing ikpy tries to connect (so the check can see it)."""
    assert connection_attempts("import ikpy") >= 1
