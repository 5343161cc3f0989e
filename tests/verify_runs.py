"""The end-to-end ``kinematics verify`` run the tests share, and what it leaves behind."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

# The end-to-end verify run of the default suite checks the command's mechanics, so it runs a
# part of the checks in the dev profile: the gate, a check that records figures (the FK
# batch), a property test (example counts) and the task paths (the joint-path plot). The
# checks themselves run at full strength in this very session; `pytest --slow` runs verify
# with every check on every arm (20-30 s a run here, past the default suite's budget).
# -k matches every parent node's name too: "gate" alone would select every check (they live in
# arm_kinematics_gate), so the gate is named "spec_gate".
E2E_SELECTION = "spec_gate or hand_fk_batch_agrees or end_effector_pose_agrees or task_paths"
E2E_ARGS = ("--profile", "dev", "-k", E2E_SELECTION)


@dataclass(frozen=True)
class CommandRun:
    """A finished ``kinematics`` command.

    Attributes:
        status: exit status.
        stdout: its standard output.
        stderr: its standard error.
        output_dir: the folder it wrote into.
        processes: Python processes of the run that loaded the network guard.
        attempts: network connection attempts they logged.
    """

    status: int
    stdout: str
    stderr: str
    output_dir: Path
    processes: int
    attempts: tuple[str, ...]
