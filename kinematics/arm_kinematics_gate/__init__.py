"""Kinematics verification for MuJoCo serial arms: spec extraction, three FKs, IK checks.

The import name is the distribution's own (``arm-kinematics-gate``), never ``kinematics``: the
package is a guest in robot repositories, which often hold a ``kinematics`` module of their own.
"""

if __name__ != "arm_kinematics_gate":
    # A checkout's kinematics/ folder on sys.path makes this file reachable as
    # kinematics.arm_kinematics_gate too: a second copy whose classes are not the package's.
    raise ImportError(
        f"the arm-kinematics-gate package was imported as {__name__!r}; "
        "import it as 'arm_kinematics_gate'"
    )
